"""The PM index: exact counts on the paper's example and on simulated logs, irregular input, E_PMI."""

from __future__ import annotations

import shutil
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from helpers import T0, device_doc, fig8_records, frames, op_log, op_record, run_once, table
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import motion_sections, operation_records, sensing_samples

from pmwatch.index import join
from pmwatch.index.join import NEVER, PROFILE_BINS, features
from pmwatch.parse.sensing import Samples

FIG8 = {
    "boot_idx": 1,
    "program_id": 4,
    "program_idx": 5,
    "motion_id": 10,
    "motion_idx": 48,
    "pm_id": 10,
    "pm_idx": 13,
    "pmi_idx": 48,
}


@pytest.mark.parametrize("style", ["A", "B"])
def test_paper_fig8_counts(tmp_path, style):
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "OperationData.xml").write_text(op_log(fig8_records(style)))
    doc = run_once(logs, tmp_path / "store")
    d = device_doc(doc)
    assert d["counts"] == FIG8
    assert d["style"] == style
    assert d["problems"] == {}
    pmis = table(tmp_path / "store", "pmis").to_pandas()
    assert list(pmis["pmi_idx"]) == list(range(1, 49))
    # PM_idx of program A's first run: three motions, five iterations each
    first = pmis[pmis.program_idx == 1]
    assert sorted(first.groupby("pm_idx").size()) == [5, 5, 5]
    assert sorted(first.iteration.unique()) == [1, 2, 3, 4, 5]
    # the second run of A is a new program_idx with new PM_idx but the same program_id and PM_ids
    second = pmis[pmis.program_idx == 3]
    assert set(second.pm_idx).isdisjoint(first.pm_idx)
    assert set(second.pm_id) == set(first.pm_id) and set(second.program_id) == set(first.program_id)


def _run_records(tmp_path, records: list[str], name: str = "OperationData.xml") -> dict:
    logs = tmp_path / "logs"
    logs.mkdir(exist_ok=True)
    (logs / name).write_text(op_log(records))
    return device_doc(run_once(logs, tmp_path / "store"))


def test_info_before_start_case_and_numeric_levels(tmp_path):
    t = T0
    recs = [
        op_record(t, "#BOOT", "boot:on", tag_case="lower"),
        op_record(t + 10, "#program", "GlueA:ON(1/255)"),
        op_record(t + 11, "#PROGRAM", "GlueA:INFO, programName=GlueA,\n   programVersion=2.0.1"),
        # the INFO comes first in the file and carries an earlier time than its START (Fig. 14)
        op_record(
            t + 15, "#MOTION", "Motion1:INFO, motion=movePose(1,2,3,0,0,0), startPos=(0,0,0,0,0,0), targetPos=(1,2,3,0,0,0)"
        ),
        op_record(t + 20, "#MOTION", "MOTION1:start", level="1"),
        op_record(t + 520, "#MOTION", "Motion1:END", level="2"),
        op_record(t + 530, "#MOTION", "Motion2:START"),
        op_record(t + 529, "#MOTION", "Motion2:INFO, motion=movePose(4,5,6,0,0,0)"),  # stamped before START
        op_record(t + 900, "#MOTION", "Motion2:END"),
        op_record(t + 950, "#PROGRAM", "GlueA:OFF"),
        op_record(t + 990, "#BOOT", "Boot:OFF", tag_case="lower"),
    ]
    d = _run_records(tmp_path, recs)
    assert d["counts"]["motion_id"] == 2 and d["counts"]["pmi_idx"] == 2
    assert d["problems"] == {}
    motions = table(tmp_path / "store", "motions").to_pylist()
    assert [m["command"] for m in motions] == ["movePose(1,2,3,0,0,0)", "movePose(4,5,6,0,0,0)"]
    programs = table(tmp_path / "store", "programs").to_pylist()
    assert (programs[0]["name"], programs[0]["version"]) == ("GlueA", "2.0.1")
    pmis = table(tmp_path / "store", "pmis").to_pylist()
    assert pmis[0]["n_warn"] == 1  # its END was logged at WARN level


def test_power_loss_truncates_open_sections_and_orphans_are_counted(tmp_path):
    t = T0
    recs = [
        op_record(t, "#BOOT", "Boot:ON"),
        op_record(t + 10, "#MOTION", "Motion9:END"),  # END for a motion that never started
        op_record(t + 20, "#PROGRAM", "P:ON"),
        op_record(t + 21, "#PROGRAM", "P:INFO, programName=P, programVersion=1"),
        op_record(t + 30, "#MOTION", "Motion1:START"),
        op_record(t + 31, "#MOTION", "Motion1:INFO, motion=movePose(1,0,0,0,0,0)"),
        op_record(t + 200, "#FAULT", "Overcurrent J2", level="ERROR"),
        # power lost: no END, no OFF; the controller boots again
        op_record(t + 60_000, "#BOOT", "Boot:ON"),
        op_record(t + 60_010, "#PROGRAM", "P:ON"),
        op_record(t + 60_011, "#PROGRAM", "P:INFO, programName=P, programVersion=1"),
        op_record(t + 60_020, "#MOTION", "Motion1:START"),
        op_record(t + 60_021, "#MOTION", "Motion1:INFO, motion=movePose(1,0,0,0,0,0)"),
        op_record(t + 60_500, "#MOTION", "Motion1:END"),
        op_record(t + 60_510, "#MOTION", "Motion1:END"),  # logged twice: the second is an orphan
        op_record(t + 60_600, "#PROGRAM", "P:OFF"),
        op_record(t + 60_700, "#MOTION", "Motion3:START"),  # outside any program run
        op_record(t + 60_800, "#MOTION", "Motion3:END"),
        op_record(t + 60_900, "#BOOT", "Boot:OFF"),
    ]
    d = _run_records(tmp_path, recs)
    assert d["counts"]["boot_idx"] == 2 and d["counts"]["program_idx"] == 2 and d["counts"]["pmi_idx"] == 2
    assert d["counts"]["program_id"] == 1 and d["counts"]["motion_id"] == 1 and d["counts"]["pm_idx"] == 2
    assert d["problems"] == {
        "orphan_end": 2,
        "truncated_boot": 1,
        "truncated_program": 1,
        "truncated_motion": 1,
        "motion_outside_program": 1,
    }
    pmis = table(tmp_path / "store", "pmis").to_pylist()
    assert pmis[0]["truncated"] and not pmis[1]["truncated"]
    assert pmis[0]["n_error"] == 1
    # closed at the last time seen, not at the next boot
    assert pmis[0]["end_time"].timestamp() * 1000 == pytest.approx(t + 200)
    boots = table(tmp_path / "store", "boots").to_pylist()
    assert boots[0]["truncated"] and not boots[1]["truncated"]
    events = table(tmp_path / "store", "events").to_pylist()
    assert [(e["identifier"], e["pmi_idx"], e["level_name"]) for e in events] == [("#FAULT", 1, "ERROR")]
    assert any("OperationData.xml:" in m and "never" not in m for m in d["messages"])


def test_bad_records_are_skipped_with_file_and_offset(tmp_path):
    t = T0
    good = [op_record(t, "#BOOT", "Boot:ON"), op_record(t + 10, "#PROGRAM", "P:ON")]
    bad = [
        op_record(t + 11, "#PROGRAM", "P:INFO, programName=P, programVersion=1").replace("2020-05-19", "2020-13-45"),
        op_record(t + 12, "#EVENT", "x", level="LOUD"),
        op_record(t + 13, "", "no identifier"),
        op_record(t + 14, "#MOTION", "Motion1:WIGGLE"),
        "  <DataFrame><DateTime>2020-05-19 06:20:00.015</DateTime><Level>INFO</Level><Identifier>#EVENT</Identifier><Message>\udcff</Message></DataFrame>\n",
    ]
    tail = [
        op_record(t + 20, "#MOTION", "Motion1:START"),
        op_record(t + 500, "#MOTION", "Motion1:END"),
        op_record(t + 600, "#PROGRAM", "P:OFF"),
        op_record(t + 700, "#BOOT", "Boot:OFF"),
    ]
    logs = tmp_path / "logs"
    logs.mkdir()
    text = op_log(good + bad + tail)
    (logs / "OperationData.xml").write_bytes(text.encode("utf-8", "surrogateescape"))
    d = device_doc(run_once(logs, tmp_path / "store"))
    assert d["problems"] == {"bad_time": 1, "bad_level": 1, "bad_identifier": 1, "unrecognized_message": 1, "skipped_record": 1}
    assert d["counts"]["pmi_idx"] == 1 and d["counts"]["program_idx"] == 1
    data = text.encode("utf-8", "surrogateescape")
    for message in d["messages"]:
        file, offset, _ = message.split(":", 2)
        assert file == "OperationData.xml"
        assert data[int(offset) : int(offset) + 10] == b"<DataFrame"


def test_motion_features_are_exact_on_a_hand_made_log(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    start_tick = T0 // 10
    ticks = list(range(start_tick, start_tick + 200))
    values = {
        (1, "angle"): [0.001 * i for i in range(200)],
        (1, "current"): [1.0 + (i % 7) for i in range(200)],
        (0, "x"): [0.2] * 200,
    }
    (logs / "SensingData.xml").write_text(frames(ticks, values))
    recs = [
        op_record(T0, "#BOOT", "Boot:ON"),
        op_record(T0 + 1, "#PROGRAM", "P:ON"),
        op_record(T0 + 100, "#MOTION", "Motion1:START"),
        op_record(T0 + 600, "#MOTION", "Motion1:END"),
        op_record(T0 + 1990, "#PROGRAM", "P:OFF"),
        op_record(T0 + 1995, "#BOOT", "Boot:OFF"),
    ]
    (logs / "OperationData.xml").write_text(op_log(recs))
    run_once(logs, tmp_path / "store")
    f = table(tmp_path / "store", "features").to_pandas().set_index(["joint", "parameter"])
    sel = slice(10, 60)  # ticks 10..59 lie in [START, END) = [100 ms, 600 ms)
    assert f.loc[(1, "angle"), "count"] == 50
    assert f.loc[(1, "angle"), "mean"] == pytest.approx(np.mean(values[(1, "angle")][sel]), rel=1e-12)
    assert f.loc[(1, "current"), "max"] == max(values[(1, "current")][sel])
    assert f.loc[(0, "x"), "min"] == 0.2


# --- simulated logs ------------------------------------------------------------------------------


def _sorted_logs(directory: Path, kind: str) -> list[Path]:
    def age(p: Path):
        parts = p.name.split(".")
        return (-next((int(x) for x in parts if x.isdigit()), 0), p.name)

    return sorted((p for p in directory.iterdir() if kind in p.name), key=age)


@pytest.mark.parametrize("style,shape", [("A", "frame"), ("B", "value"), ("A", "value"), ("B", "frame")])
def test_counts_and_features_match_truth_and_brute_force(simulated, tmp_path, style, shape):
    days = 2 if shape == "frame" else 1  # the value shape is 30 records per tick: keep it small
    out, truth = simulated(seed=31, style=style, shape=shape, power_loss_rate=0.5, days=days, gzip_archives=True)
    doc = run_once(out, tmp_path / "store")
    d = device_doc(doc)
    expected = truth["devices"][0]
    assert d["counts"] == expected["counts"]
    for kind in ("orphan_end", "truncated_boot", "truncated_program", "truncated_motion"):
        assert d["problems"].get(kind, 0) == expected["problems"][kind]
    assert set(d["problems"]) <= {"orphan_end", "truncated_boot", "truncated_program", "truncated_motion"}

    # every PMI's E_PMI against a brute-force computation over an independent reading of the logs
    sections, _ = motion_sections(operation_records(_sorted_logs(out, "Operation")), style)
    samples = sensing_samples(_sorted_logs(out, "Sensing"))
    feats = table(tmp_path / "store", "features").to_pandas()
    pmis = table(tmp_path / "store", "pmis").to_pandas().set_index("pmi_idx")
    assert len(pmis) == len(sections)
    means = {k: (m, c) for k, m, c in zip(zip(feats.pmi_idx, feats.joint, feats.parameter), feats["mean"], feats["count"])}
    checked = 0
    for pmi_idx, s in enumerate(sections, start=1):
        assert pmis.loc[pmi_idx, "start_time"].value // 1_000_000 == s.start_ms
        if s.end_ms is None:
            assert pmis.loc[pmi_idx, "truncated"]
            continue
        for (joint, parameter), (t, v) in samples.items():
            window = v[(t >= s.start_ms) & (t < s.end_ms)]
            got = means.get((pmi_idx, joint, parameter))
            if len(window) == 0:
                assert got is None
                continue
            assert got[1] == len(window)
            assert got[0] == pytest.approx(window.mean(), rel=1e-9, abs=1e-12)
            checked += 1
    assert checked > 1000


def test_a_robot_cell_with_several_devices(simulated, tmp_path):
    cell = tmp_path / "cell"
    for i, (style, shape) in enumerate([("A", "frame"), ("B", "value"), ("B", "frame")], start=1):
        out, _ = simulated(seed=40 + i, style=style, shape=shape, device=f"robot{i}")
        shutil.copytree(out, cell / f"robot{i}")
    doc = run_once(cell, tmp_path / "store")
    assert [d["device"] for d in doc["devices"]] == ["robot1", "robot2", "robot3"]
    for i, d in enumerate(doc["devices"], start=1):
        truth = __import__("json").loads((cell / f"robot{i}" / "truth.json").read_text())
        assert d["counts"] == truth["devices"][0]["counts"]


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    st.lists(
        st.tuples(st.sampled_from([0, 1, 2, 3, 40, 300]), st.integers(0, 2000), st.sampled_from([1, 6, 31])),
        min_size=1,
        max_size=8,
    ),
    st.integers(0, 2**32 - 1),
)
@pytest.mark.parametrize("compiled", [True, False], ids=["C module", "numpy"])
def test_features_of_several_executions_at_once_equal_each_computed_alone(compiled, shapes, seed):
    if compiled and join._features is None:
        pytest.skip("pmwatch was built without its C modules")
    rng = np.random.default_rng(seed)
    windows = []
    for n, span, n_channels in shapes:
        start = int(rng.integers(0, 10_000))
        t = np.sort(rng.integers(start, start + span + 1, n)).astype(np.int64)
        val = rng.normal(0, 1, n)
        if n > 3:
            val[int(rng.integers(0, n))] = np.nan
        windows.append((Samples(t, rng.integers(0, n_channels, n).astype(np.int32), val), start, start + span))
    with mock.patch.object(join, "_features", join._features if compiled else None):
        together = features(windows)
    for (samples, start, end), got in zip(windows, together):
        want = _one_execution(samples, start, end)
        for name in ("channels", "count", "sum", "sumsq", "min", "max", "rough", "profile"):
            assert np.array_equal(getattr(got, name), want[name], equal_nan=True), name
        assert got.last_t == (int(samples.t[-1]) if len(samples) else NEVER)


def _one_execution(samples: Samples, start: int, end: int) -> dict[str, np.ndarray]:
    """The features of one execution, channel by channel with plain Python loops (the reference)."""
    out: dict[str, list] = {k: [] for k in ("channels", "count", "sum", "sumsq", "min", "max", "rough", "profile")}
    span = max(1, end - start)
    for c in sorted(set(samples.ch.tolist())):
        mine = samples.ch == c
        t, v = samples.t[mine], samples.val[mine]
        total = squares = 0.0
        for x in v.tolist():
            total += x
            squares += x * x
        second = [abs(v[i + 2] - 2 * v[i + 1] + v[i]) for i in range(len(v) - 2)]
        rough = sum(second[1:], second[0]) / len(second) if second else np.nan
        bins = np.minimum(((t - start) * PROFILE_BINS) // span, PROFILE_BINS - 1)
        with np.errstate(invalid="ignore"):
            profile = [
                sum(v[bins == b].tolist()) / np.count_nonzero(bins == b) if (bins == b).any() else np.nan
                for b in range(PROFILE_BINS)
            ]
        for name, value in (
            ("channels", c),
            ("count", len(v)),
            ("sum", total),
            ("sumsq", squares),
            ("min", np.min(v)),
            ("max", np.max(v)),
            ("rough", rough),
            ("profile", profile),
        ):
            out[name].append(value)
    arrays = {k: np.array(v, dtype=float) if k not in ("channels", "count") else np.array(v, dtype=int) for k, v in out.items()}
    arrays["profile"] = arrays["profile"].reshape(-1, PROFILE_BINS).astype(np.float32)  # as stored
    return arrays


def test_the_checkpoint_state_of_a_motion_is_every_field_of_it():
    """The state of the motions awaiting their samples is taken field by field, without
    ``asdict``'s recursive copy: that stays right only while every field is a scalar."""
    from dataclasses import asdict, fields

    from pmwatch.index.checkpoint import _flat
    from pmwatch.index.sections import OpenMotion

    motion = OpenMotion(7, 2, 1, "pick", "MoveL", 1_000, "op.xml", 123, 1_500, "p1", "p2", 1, 2, 3, 4, 5, 6, 9)
    assert _flat(motion) == asdict(motion)
    assert all(isinstance(getattr(motion, f.name), (int, str, type(None))) for f in fields(motion))


@pytest.mark.skipif(join._features is None, reason="pmwatch was built without its C modules")
def test_compiled_features_refuse_what_would_write_outside_their_outputs():
    def call(ch, offsets, size=2, bins=1, keys=2):
        n = len(offsets) - 1
        zeros = [np.zeros(n * size * (bins if i >= 6 else 1), np.int64 if i in (0, 6) else np.float64) for i in range(8)]
        join._features.accumulate(
            np.array(ch, np.int32),
            np.zeros(len(ch), np.int64),
            np.zeros(len(ch)),
            np.array(offsets, np.int64),
            np.zeros(n * (bins - 1), np.int64),
            size,
            bins,
            *zeros,
        )

    call([0, 1], [0, 2])  # well formed
    for ch, offsets, message in (
        ([0, 2], [0, 2], "channel id 2"),
        ([0, -1], [0, 2], "channel id -1"),
        ([0, 1], [0, 3], "offsets"),
        ([0, 1], [0, 2, 1], "offsets"),
    ):
        with pytest.raises(ValueError, match=message):
            call(ch, offsets)
    with pytest.raises(ValueError, match="count"):
        join._features.accumulate(
            np.zeros(1, np.int32),
            np.zeros(1, np.int64),
            np.zeros(1),
            np.array([0, 1], np.int64),
            np.zeros(0, np.int64),
            2,
            1,
            np.zeros(1, np.int64),
            *[np.zeros(2)] * 5,
            np.zeros(2, np.int64),
            np.zeros(2),
        )


@pytest.mark.parametrize("off_ms", [60_000, 5 * 3_600_000 + 12 * 60_000])
def test_an_execution_cut_by_a_power_loss_ends_at_its_last_record_not_at_the_next_boot(tmp_path, off_ms):
    """The Boot:ON that cuts a motion short belongs to the next boot: the motion's duration is
    what was seen of it (issue 31: a 5 h 12 min "execution"), however long the robot was off."""
    t = T0
    recs = [
        op_record(t, "#BOOT", "Boot:ON"),
        op_record(t + 20, "#PROGRAM", "P:ON"),
        op_record(t + 21, "#PROGRAM", "P:INFO, programName=P, programVersion=1"),
        op_record(t + 30, "#MOTION", "Motion1:START"),
        op_record(t + 31, "#MOTION", "Motion1:INFO, motion=movePose(1,0,0,0,0,0)"),
        op_record(t + off_ms, "#BOOT", "Boot:ON"),
        op_record(t + off_ms + 10, "#PROGRAM", "P:ON"),
    ]
    d = _run_records(tmp_path, recs)
    assert d["problems"]["truncated_motion"] == 1
    (pmi,) = table(tmp_path / "store", "pmis").to_pylist()
    assert pmi["truncated"] and pmi["duration_ms"] == 1
    (message,) = [m for m in d["messages"] if "motion execution" in m]
    assert "OperationData.xml:" in message and "interrupted (power loss / no END), boot 1, last sample at 20" in message
