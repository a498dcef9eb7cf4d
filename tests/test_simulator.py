"""The simulator: deterministic, well-formed, physically plausible, and truthful about its counts."""

from __future__ import annotations

import gzip
import hashlib
import json
import os
import re
import subprocess
import sys
import threading
import time
import xml.parsers.expat
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np
import pytest
from reference import motion_sections, operation_records, sensing_samples

from pmwatch.sim import SimOptions, output, simulate
from pmwatch.sim import rotation as rotation_module
from pmwatch.sim.rotation import Rotation
from pmwatch.sim.scenario import build_history
from pmwatch.sim.truth import motion_identity


def _digest(directory: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(directory.iterdir())}


def _strict_parse(path: Path) -> None:
    data = gzip.decompress(path.read_bytes()) if path.suffix == ".gz" else path.read_bytes()
    parser = xml.parsers.expat.ParserCreate()
    parser.Parse(data, True)


def _logs(directory: Path, kind: str) -> list[Path]:
    """Log files of one kind, oldest first (rotated ``.N`` files are older for larger N)."""
    files = [p for p in directory.iterdir() if kind in p.name]

    def age(p: Path) -> tuple:
        parts = p.name.split(".")
        rotation = next((int(x) for x in parts if x.isdigit()), 0)
        return (-rotation, p.name)

    return sorted(files, key=age)


def test_same_seed_gives_identical_bytes(tmp_path):
    args = ["simulate", "--seed", "5", "--boots", "2-2", "--runs", "1-1", "--iterations", "2-2"]
    for name in ("one", "two"):
        subprocess.run(
            [sys.executable, "-m", "pmwatch", args[0], str(tmp_path / name), *args[1:]], check=True, capture_output=True
        )
    assert _digest(tmp_path / "one") == _digest(tmp_path / "two")
    other = tmp_path / "three"
    subprocess.run(
        [sys.executable, "-m", "pmwatch", "simulate", str(other), "--seed", "6", *args[3:]], check=True, capture_output=True
    )
    assert _digest(other)["SensingData-2020-05-19.xml"] != _digest(tmp_path / "one")["SensingData-2020-05-19.xml"]


@pytest.mark.parametrize("style,shape", [("A", "frame"), ("B", "value"), ("A", "value"), ("B", "frame")])
def test_every_closed_file_is_strict_xml(simulated, style, shape):
    out, _ = simulated(seed=3, style=style, shape=shape)
    files = [p for p in out.iterdir() if p.suffix != ".json"]
    assert {p.name.split("-")[0] for p in files} == {"OperationData", "SensingData"}
    for path in files:
        _strict_parse(path)


def test_rotated_gzip_archives_are_strict_xml(simulated):
    out, _ = simulated(seed=4, gzip_archives=True, rotate_bytes=2_000_000)
    names = sorted(p.name for p in out.iterdir())
    assert "SensingData.xml" in names and "SensingData.xml.1.gz" in names
    for path in out.iterdir():
        if path.suffix != ".json":
            _strict_parse(path)


@pytest.mark.parametrize("style", ["A", "B"])
def test_truth_counts_equal_an_independent_count_of_the_records(simulated, style):
    out, truth = simulated(seed=8, style=style, power_loss_rate=0.5, days=2)
    device = truth["devices"][0]
    ops = operation_records(_logs(out, "Operation"))
    sections, orphans = motion_sections(ops, style)
    boots = sum(1 for op in ops if op.identifier == "#BOOT" and op.message.upper().endswith("ON"))
    program_on = re.compile(r"\w+:ON(\(|$)" if style == "A" else r"ON:")
    runs = sum(1 for op in ops if op.identifier == "#PROGRAM" and program_on.match(op.message))
    programs = {(s.program.casefold(), s.version) for s in sections}
    motions = {(s.program.casefold(), s.version, s.name.casefold(), s.command) for s in sections}
    counts = device["counts"]
    assert counts["boot_idx"] == boots
    assert counts["program_idx"] == runs
    assert counts["motion_idx"] == counts["pmi_idx"] == len(sections)
    assert counts["program_id"] == len(programs)
    assert counts["motion_id"] == counts["pm_id"] == len(motions)
    assert device["problems"]["orphan_end"] == orphans
    assert device["problems"]["truncated_motion"] == sum(s.end_ms is None for s in sections)


def test_both_styles_and_shapes_are_written(simulated):
    a_frame, _ = simulated(seed=3, style="A", shape="frame")
    b_value, _ = simulated(seed=3, style="B", shape="value")
    a_ops = (a_frame / "OperationData-2020-05-19.xml").read_text()
    b_ops = (b_value / "OperationData-2020-05-19.xml").read_text()
    assert "Boot:ON" in a_ops and ":INFO, motion=" in a_ops and "programVersion=" in a_ops
    assert "<Message>ON</Message>" in b_ops and "START: move_" in b_ops and " ver_1." in b_ops
    assert "<Frame tick=" in (a_frame / "SensingData-2020-05-19.xml").read_text()[:500]
    assert "<sensingValue>" in (b_value / "SensingData-2020-05-19.xml").read_text()[:500]


def test_quirks_can_be_switched_off(simulated):
    out, _ = simulated(seed=9, quirks=False)
    text = (out / "OperationData-2020-05-19.xml").read_text()
    assert not any(f"<{tag}>" in text for tag in ("dataframe", "datetime", "level", "identifier", "message"))
    assert "<Level>1</Level>" not in text and "<Level>2</Level>" not in text
    quirky, _ = simulated(seed=9, quirks=True, days=3)
    quirky_text = "".join(p.read_text() for p in quirky.glob("Operation*"))
    assert "<Level>1</Level>" in quirky_text  # numeric levels, as some controllers write


# --- physics ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def faulty(tmp_path_factory):
    """A log with many faults of every kind, read back independently."""
    out = tmp_path_factory.mktemp("faulty")
    truth = simulate(
        out,
        SimOptions(seed=12, fault_rate=0.12, boots_per_day=(3, 3), runs_per_boot=(3, 3), iterations=(5, 6), power_loss_rate=0.0),
    )
    ops = operation_records(_logs(out, "Operation"))
    sections, _ = motion_sections(ops, "A")
    samples = sensing_samples(_logs(out, "Sensing"))
    return truth["devices"][0], sections, samples


def _window(samples, key, section):
    t, v = samples[key]
    mask = (t >= section.start_ms) & (t < section.end_ms)
    return v[mask]


def _by_kind(device, sections, kind):
    """(faulty section, normal sections of the same program motion) pairs for a fault kind."""
    pairs = []
    for f in device["faults"]:
        if f["fault"] != kind or f.get("cause"):
            continue
        s = sections[f["pmi_idx"] - 1]
        normal = [
            o
            for i, o in enumerate(sections)
            if (o.program, o.version, o.name, o.command) == (s.program, s.version, s.name, s.command)
            and i + 1 not in {g["pmi_idx"] for g in device["faults"]}
            and o.end_ms is not None
        ]
        if len(normal) >= 3:
            pairs.append((f, s, normal))
    assert pairs, f"the log has no {kind} fault to check"
    return pairs


def test_overload_draws_more_current_on_the_loaded_joints(faulty):
    device, sections, samples = faulty
    for f, s, normal in _by_kind(device, sections, "overload"):
        for joint in f["joints"]:
            loaded = np.abs(_window(samples, (joint, "current"), s)).mean()
            usual = np.median([np.abs(_window(samples, (joint, "current"), o)).mean() for o in normal])
            assert loaded > 1.08 * usual, (f["pmi_idx"], joint, loaded, usual)
        assert (s.end_ms - s.start_ms) > np.median([o.end_ms - o.start_ms for o in normal])  # slower


def test_interrupted_motion_stops_short_of_its_target(faulty):
    device, sections, samples = faulty
    for f, s, normal in _by_kind(device, sections, "interrupted"):
        joint = max(f["joints"], key=lambda j: abs(np.ptp(_window(samples, (j, "angle"), normal[0]))))
        target = np.median([_window(samples, (joint, "angle"), o)[-1] for o in normal])
        start = np.median([_window(samples, (joint, "angle"), o)[0] for o in normal])
        reached = _window(samples, (joint, "angle"), s)[-1]
        # it stopped somewhere between start and target, clearly away from the target
        assert abs(reached - target) > 0.1 * abs(target - start), (f["pmi_idx"], reached, target, start)
        assert (s.end_ms - s.start_ms) < np.median([o.end_ms - o.start_ms for o in normal])


def _high_frequency(x: np.ndarray) -> float:
    """Spread of a signal around its 70 ms moving average (what a vibration adds)."""
    smooth = np.convolve(x, np.ones(7) / 7, "valid")
    return float(np.std(x[3:-3] - smooth))


def test_vibration_keeps_the_mean_but_not_the_shape(faulty):
    device, sections, samples = faulty
    for f, s, normal in _by_kind(device, sections, "vibration"):
        ratios, shifts = [], []
        for joint in f["joints"]:
            shaky = _window(samples, (joint, "angle"), s)
            usual = [_window(samples, (joint, "angle"), o) for o in normal]
            ratios.append(_high_frequency(shaky) / np.median([_high_frequency(u) for u in usual]))
            shifts.append(abs(shaky.mean() - np.median([u.mean() for u in usual])))
        assert max(ratios) > 2.0, (f["pmi_idx"], ratios)
        assert max(shifts) < 0.005, (f["pmi_idx"], shifts)  # the paper's mean barely moves


def test_rushed_motion_covers_the_same_path_faster(faulty):
    device, sections, samples = faulty
    for f, s, normal in _by_kind(device, sections, "rushed"):
        assert (s.end_ms - s.start_ms) < 0.8 * np.median([o.end_ms - o.start_ms for o in normal])
        joint = max(f["joints"], key=lambda j: np.ptp(_window(samples, (j, "angle"), normal[0])))
        path = np.ptp(_window(samples, (joint, "angle"), s))
        usual_path = np.median([np.ptp(_window(samples, (joint, "angle"), o)) for o in normal])
        assert abs(path - usual_path) < 0.1 * usual_path + 0.01
        speed = np.abs(np.diff(_window(samples, (joint, "angle"), s))).max()
        usual_speed = np.median([np.abs(np.diff(_window(samples, (joint, "angle"), o))).max() for o in normal])
        assert speed > 1.2 * usual_speed, (f["pmi_idx"], speed, usual_speed)


def test_voltage_sags_with_current_and_temperature_drifts_slowly(faulty):
    _, _, samples = faulty
    t, current = samples[(2, "current")]
    tv, voltage = samples[(2, "voltage")]
    both, ci, vi = np.intersect1d(t, tv, return_indices=True)
    assert np.corrcoef(np.abs(current[ci]), voltage[vi])[0, 1] < -0.5
    tt, temp = samples[(2, "temperature")]
    assert temp.max() - temp.min() > 1.0  # the motor warms up over a day
    powered = np.diff(tt) <= 30  # consecutive samples of one boot (it cools while off)
    assert np.abs(np.diff(temp))[powered].max() <= 0.25  # but never jumps while powered
    assert np.allclose(np.round(temp * 16) / 16, temp)  # 1/16 degC resolution


def test_programs_start_and_end_at_the_same_pose(faulty):
    device, sections, samples = faulty
    t, z = samples[(0, "z")]
    disturbed = {f["pmi_idx"] for f in device["faults"]} | {f["pmi_idx"] + 1 for f in device["faults"]}
    first = [s for i, s in enumerate(sections, 1) if s.name == "Motion1" and s.end_ms and i not in disturbed]
    z_at_start = [z[np.searchsorted(t, s.start_ms)] for s in first]
    assert np.ptp(z_at_start) < 0.02


def test_identity_rules_name_motions_as_the_logs_do():
    assert motion_identity("A", 2, "movePose(1,2,3,0,0,0)") == ("Motion3", "movePose(1,2,3,0,0,0)")
    assert motion_identity("B", 2, "move_pose(0.1,0,0.2,0,0,0)") == ("move_pose", "move_pose(0.1,0,0.2,0,0,0)")


def test_history_is_deterministic_and_versions_change_commands():
    a = build_history(SimOptions(seed=2, days=3, revision_rate=0.5))
    b = build_history(SimOptions(seed=2, days=3, revision_rate=0.5))
    assert [r.message for r in a.records] == [r.message for r in b.records]
    versions = {run.program.version for boot in a.boots for run in boot.runs}
    assert len(versions) > 1


# --- live mode ---------------------------------------------------------------------------


def test_live_mode_grows_files_with_the_root_left_open(tmp_path):
    options = SimOptions(seed=1, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(2, 2), power_loss_rate=0.0)
    done = threading.Event()

    def run():
        simulate(tmp_path, options, live=True, speed=40.0)
        done.set()

    threading.Thread(target=run, daemon=True).start()
    sizes = []
    deadline = time.monotonic() + 60
    while not done.is_set() and time.monotonic() < deadline:
        path = tmp_path / "SensingData.xml"
        if path.exists():
            sizes.append(path.stat().st_size)
        time.sleep(0.1)
    assert done.is_set()
    growth = [b - a for a, b in zip(sizes, sizes[1:])]
    assert sum(g > 0 for g in growth) >= 5, sizes
    for name in ("OperationData.xml", "SensingData.xml"):
        data = (tmp_path / name).read_bytes()
        assert data.startswith(b"<?xml") and b"</OperationData>" not in data and b"</SensingData>" not in data
        parser = xml.parsers.expat.ParserCreate()
        parser.Parse(data, False)  # well-formed so far, just not finished


def test_live_mode_rotates_by_size(tmp_path):
    options = SimOptions(seed=1, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(2, 2), power_loss_rate=0.0)
    simulate(tmp_path, options, live=True, speed=200.0, rotate_bytes=1_000_000, rotation="copytruncate")
    rotated = sorted(p.name for p in tmp_path.glob("SensingData.xml.*"))
    assert len(rotated) >= 2
    total = sum(p.stat().st_size for p in tmp_path.glob("SensingData.xml*"))
    frames = sum(p.read_bytes().count(b"<Frame ") for p in tmp_path.glob("SensingData.xml*"))
    assert total > 2_000_000 and frames > 2000


def test_the_truth_file_appears_whole(tmp_path, monkeypatch):
    """A live run's reader opens the truth file as soon as it appears: it is written under a
    hidden name and renamed into place, never seen half written."""
    seen = []
    rename = os.replace

    def spy(src, dst):
        seen.append((Path(dst).exists(), json.loads(Path(src).read_text())))
        rename(src, dst)

    monkeypatch.setattr(output.os, "replace", spy)
    output.write_truth({"devices": [{"device": "1"}]}, tmp_path / "truth.json")
    assert seen == [(False, {"devices": [{"device": "1"}]})]
    assert [p.name for p in tmp_path.iterdir()] == ["truth.json"]
    assert json.loads((tmp_path / "truth.json").read_text()) == {"devices": [{"device": "1"}]}


# --- logrotate's directives (live rotation) ------------------------------------------------


def _rotate_three_times(tmp_path: Path, directives: str, name: str = "SensingData.xml", step_s: int = 1) -> dict[str, bytes]:
    """Append ``b"one"`` to ``name``, rotate, ``b"two"``, rotate, ``b"three"``, rotate, ``b"four"``
    (``step_s`` of robot time apart, from 2026-12-25 08:00 UTC); what the directory then holds,
    archives uncompressed."""
    rotation = Rotation.parse(directives)
    path = tmp_path / name
    t0 = datetime(2026, 12, 25, 8, 0, tzinfo=UTC)
    for i, text in enumerate((b"one", b"two", b"three", b"four")):
        with open(path, "ab") as fh:  # the writer appends (to a new file after a rotation)
            fh.write(text)
        if i < 3 and (rotated := rotation.rotate(path, t0 + timedelta(seconds=i * step_s))) is not None:
            rotation.after_create(rotated)
    return {p.name: gzip.decompress(p.read_bytes()) if p.name.endswith(".gz") else p.read_bytes() for p in tmp_path.iterdir()}


@pytest.mark.parametrize(
    "directives, step_s, files",
    [
        (
            "rename",
            1,
            {"SensingData.xml": b"four", "SensingData.xml.1": b"three", "SensingData.xml.2": b"two", "SensingData.xml.3": b"one"},
        ),
        (
            "compress",
            1,
            {
                "SensingData.xml": b"four",
                "SensingData.xml.1.gz": b"three",
                "SensingData.xml.2.gz": b"two",
                "SensingData.xml.3.gz": b"one",
            },
        ),
        # the newest rotated file stays plain until the next rotation compresses it
        (
            "compress delaycompress",
            1,
            {
                "SensingData.xml": b"four",
                "SensingData.xml.1": b"three",
                "SensingData.xml.2.gz": b"two",
                "SensingData.xml.3.gz": b"one",
            },
        ),
        (
            "copytruncate compress",
            1,
            {
                "SensingData.xml": b"four",
                "SensingData.xml.1.gz": b"three",
                "SensingData.xml.2.gz": b"two",
                "SensingData.xml.3.gz": b"one",
            },
        ),
        # one rotation a day with the default dateformat: the later ones are skipped, the file grows on
        ("dateext compress", 1, {"SensingData.xml": b"twothreefour", "SensingData.xml-20261225.gz": b"one"}),
        (
            "dateext compress delaycompress dateformat -%Y%m%d-%H%M%S",
            1,
            {
                "SensingData.xml": b"four",
                "SensingData.xml-20261225-080002": b"three",
                "SensingData.xml-20261225-080001.gz": b"two",
                "SensingData.xml-20261225-080000.gz": b"one",
            },
        ),
        (
            "dateext dateformat -%s extension .xml compress",
            60,
            {
                "SensingData.xml": b"four",
                "SensingData-1798185600.xml.gz": b"one",
                "SensingData-1798185660.xml.gz": b"two",
                "SensingData-1798185720.xml.gz": b"three",
            },
        ),
        (
            "dateext extension .xml compress delaycompress dateformat -%Y%m%d%H%M",
            60,
            {
                "SensingData.xml": b"four",
                "SensingData-202612250802.xml": b"three",
                "SensingData-202612250801.xml.gz": b"two",
                "SensingData-202612250800.xml.gz": b"one",
            },
        ),
    ],
)
def test_live_rotation_names_and_compresses_as_logrotate_does(tmp_path, directives, step_s, files):
    assert _rotate_three_times(tmp_path, directives, step_s=step_s) == files


def test_an_archive_is_written_in_place_then_given_the_original_times(tmp_path, monkeypatch):
    """logrotate's compressLogFile: the archive is created under its final name (a reader may find
    it half written) and gets the original's times; the original goes only once it is complete."""
    path = tmp_path / "SensingData.xml.1"
    data = os.urandom(100_000)
    path.write_bytes(data)
    os.utime(path, (1_000_000, 2_000_000))
    seen = []
    write = os.write

    def spy(fd, chunk):
        seen.append((path.exists(), (tmp_path / "SensingData.xml.1.gz").stat().st_size))
        return write(fd, chunk)

    monkeypatch.setattr(rotation_module.os, "write", spy)
    archive = rotation_module.compress(path)
    assert len(seen) > 1 and all(original for original, _ in seen) and seen[-1][1] > 0
    assert not path.exists() and gzip.decompress(archive.read_bytes()) == data
    assert archive.stat().st_mtime == 2_000_000


@pytest.mark.parametrize(
    "directives, message",
    [
        ("compress nocompress", "unknown rotation directive 'nocompress'"),
        ("dateext dateformat", "dateformat needs a value"),
        ("dateext dateformat -%Y%b", "not %b"),
        ("delaycompress", "delaycompress needs compress"),
    ],
)
def test_unknown_rotation_directives_are_refused_with_their_name(directives, message):
    with pytest.raises(ValueError, match=message):
        Rotation.parse(directives)
