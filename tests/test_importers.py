"""The importers of real robot data (tests/data, see its README): logs pmwatch reads without a
problem, counts equal to the truth file's, labels only in truth.json, and faults that stand out."""

from __future__ import annotations

import argparse
import csv
import json
import re
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

from pmwatch.errors import PmwatchError
from pmwatch.importers import cli, rad
from pmwatch.importers.csvsource import Column, CsvSource, read_csv, seconds_ms
from pmwatch.importers.model import ImportReport, RecordingBuilder
from pmwatch.importers.rad import import_rad
from pmwatch.importers.segments import executions_by_boot
from pmwatch.importers.ur3_cobotops import import_ur3_cobotops
from pmwatch.importers.writer import Layout, convert
from pmwatch.timebase import parse_iso_ms

DATA = Path(__file__).parent / "data"
UR3_CSV = DATA / "ur3_cobotops" / "dataset_02052023.csv"
RAD = DATA / "rad_ur3e_power"
LOADED_JOINTS = (2, 3, 4)  # RAD columns _1.._3: shoulder, elbow, wrist 1 carry the payload


def _pmwatch(*args: str) -> dict:
    result = subprocess.run([sys.executable, "-m", "pmwatch", *map(str, args)], capture_output=True, text=True)
    assert result.returncode in ((0, 1, 2) if "--once" in args else (0,)), (
        result.stderr
    )  # --once: 1 or 2 when it reports anomalies
    return json.loads(result.stdout)


def _once(logdir: Path, store: Path) -> dict:
    return _pmwatch(logdir, "--once", "--json", "--scores", "--all-detectors", "--store", store)


def _assert_read_cleanly(doc: dict, truth: dict) -> None:
    device = truth["devices"][0]
    (seen,) = doc["devices"]
    assert seen["device"] == device["device"] and seen["style"] == "A"
    assert seen["counts"] == device["counts"]
    assert seen["problems"] == {} and seen["messages"] == [] and doc["problems"] == {}
    judged = {s["pmi_idx"] for s in doc["scores"] if s["detector"] == "median_residual"}
    assert judged == set(range(1, device["counts"]["pmi_idx"] + 1))


def _scores(doc: dict, detector: str) -> dict[int, float]:
    return {s["pmi_idx"]: s["score"] for s in doc["scores"] if s["detector"] == detector}


@pytest.fixture(scope="module")
def ur3(tmp_path_factory):
    out = tmp_path_factory.mktemp("ur3") / "logs"
    result = import_ur3_cobotops(UR3_CSV, out)
    return result, _once(out, tmp_path_factory.mktemp("ur3store") / "s")


@pytest.fixture(scope="module")
def weights(tmp_path_factory):
    out = tmp_path_factory.mktemp("weights") / "logs"
    store = tmp_path_factory.mktemp("wstore") / "s"
    result = import_rad("weights", RAD / "WEIGHTS-PLOT.csv", out)
    return result, _once(out, store), store


# --- UR3 CobotOps ------------------------------------------------------------------------------


def test_ur3_logs_are_read_without_problems_and_counts_match_the_truth(ur3):
    result, doc = ur3
    _assert_read_cleanly(doc, result.truth)
    assert result.truth["devices"][0]["counts"] == {
        "boot_idx": 2,
        "program_id": 1,
        "program_idx": 2,
        "motion_id": 1,
        "motion_idx": 250,
        "pm_id": 1,
        "pm_idx": 2,
        "pmi_idx": 250,
    }
    assert result.truth["schema"] == "pmwatch-truth/1" and result.truth["generator"]["dataset"]["doi"] == "10.24432/C5J891"


def _independent_executions(path: Path) -> list[tuple[int, str, bool, bool]]:
    """(start ms, cycle, protective stop, grip lost) per execution, straight from the CSV."""
    out: list[list] = []
    last_t = last_cycle = None
    with path.open(newline="") as f:
        rows = csv.reader(f, delimiter=";")
        header = [h.strip() for h in next(rows)]
        for row in rows:
            r = dict(zip(header, row))
            t = parse_iso_ms(r["Timestamp"])
            new_boot = last_t is not None and t - last_t > 600_000
            if new_boot or r["cycle"] != last_cycle:
                out.append([t, r["cycle"], False, False])
            out[-1][2] |= r["Robot_ProtectiveStop"] == "True"
            out[-1][3] |= r["grip_lost"] == "True"
            last_t, last_cycle = t, r["cycle"]
    return [tuple(e) for e in out]


def test_ur3_executions_and_labels_follow_the_csv(ur3):
    result, _ = ur3
    device = result.truth["devices"][0]
    expected = _independent_executions(UR3_CSV)
    assert [(parse_iso_ms(e["start"]), e["segment"]) for e in device["executions"]] == [(t, c) for t, c, _, _ in expected]
    faults = {f["pmi_idx"]: f for f in device["faults"]}
    for pmi, (_, _, stop, grip) in enumerate(expected, start=1):
        assert (pmi in faults) == (stop or grip)
        if pmi in faults:
            assert faults[pmi]["fault"] == ("protective_stop" if stop else "grip_lost")
            assert set(faults[pmi]["params"]["labelled_rows"]) == {
                k for k, on in (("protective_stop", stop), ("grip_lost", grip)) if on
            }
    # the data set's README counts cycle values: 78 with a protective stop, 51 with a lost grip, 107 either
    by_cycle = {
        kind: {f["params"]["segment"] for f in device["faults"] if kind in f["params"]["labelled_rows"]}
        for kind in ("protective_stop", "grip_lost")
    }
    assert (len(by_cycle["protective_stop"]), len(by_cycle["grip_lost"])) == (78, 51)
    assert len(by_cycle["protective_stop"] | by_cycle["grip_lost"]) == 107
    # the five-hour pause: boot 2 and run 2 start inside cycle 105, which is two executions
    first, second = result.boots
    assert first[-1].segment == second[0].segment == "105" and second[0].start_ms - first[-1].end_ms > 5 * 3_600_000
    assert [r["pmis"] for r in device["program_runs"]] == [len(first), len(second)] and all(
        r["faulty"] for r in device["program_runs"]
    )


def test_ur3_executions_tile_the_samples_and_keep_gaps(ur3):
    result, _ = ur3
    rec = result.recording
    executions = [e for boot in result.boots for e in boot]
    for e, nxt in zip(executions, executions[1:]):
        assert e.start_ms < e.end_ms <= nxt.start_ms
        inside = (rec.t_ms >= e.start_ms) & (rec.t_ms < e.end_ms)
        assert np.flatnonzero(inside).tolist() == list(range(e.first, e.stop))
    assert result.report.rows == 7409 and dict(result.report.counts) == {"empty_row": 46, "incomplete_row": 8}
    frames = (result.outdir / "SensingData.xml").read_text().count("<Frame ")
    assert frames == 7409 - 54  # rows without values are gaps, not zeros: no frame
    assert 'Tool current="0.082731843"' in (result.outdir / "SensingData.xml").read_text()[:2000]


def test_ur3_labels_are_only_in_the_truth_file(ur3):
    result, _ = ur3
    op = (result.outdir / "OperationData.xml").read_text()
    assert set(re.findall(r"<Identifier>(.*?)</Identifier>", op)) == {"#BOOT", "#PROGRAM", "#MOTION"}
    assert set(re.findall(r"<Level>(.*?)</Level>", op)) == {"INFO"}
    sensing = (result.outdir / "SensingData.xml").read_text()
    for log in (op, sensing):
        assert not re.search(r"stop|grip|cycle", log, re.IGNORECASE)
    assert sorted(p.name for p in result.outdir.iterdir()) == ["OperationData.xml", "SensingData.xml", "truth.json"]


_BAD_ROWS = [
    "9001;2022-10-26T16:00:00.000Z;0,1;27;x,5" + ";0" * 17 + ";300;False;False",  # a value that is no number
    "9002;yesterday" + ";0" * 19 + ";300;False;False",  # a time that is no time
    "9003;2022-10-26T16:00:02.000Z" + ";0" * 19 + ";;False;False",  # no cycle
    "9004;2022-10-26T16:00:03.000Z" + ";0" * 19 + ";300;maybe;False",  # a label that is neither True nor False
    "9005;2022-10-26T08:00:00.000Z" + ";0" * 19 + ";300;False;False",  # back in time
    "9006;2022-10-26T16:00:0",  # a half-written last line
]


def test_ur3_bad_rows_are_skipped_and_reported_by_line(tmp_path):
    lines = UR3_CSV.read_text().splitlines()
    small = tmp_path / "small.csv"
    small.write_text("\n".join(lines[:61] + _BAD_ROWS) + "\n")
    result = import_ur3_cobotops(small, tmp_path / "logs")
    counts = result.report.counts
    assert counts == {"bad_value": 2, "bad_time": 2, "no_segment": 1, "time_not_increasing": 1}
    messages = [m for kind in result.report.messages.values() for m in kind]
    assert f"{small}:62: column 'Current_J1': expected a number, got 'x,5'; row skipped" in messages
    assert any(m.startswith(f"{small}:63: column 'Timestamp'") for m in messages)
    assert any(m.startswith(f"{small}:65: column 'Robot_ProtectiveStop'") for m in messages)
    assert len(result.recording) == 60
    _assert_read_cleanly(_once(result.outdir, tmp_path / "store"), result.truth)


# --- RAD -----------------------------------------------------------------------------------------


def test_rad_weights_heavier_payloads_stand_out(weights):
    result, doc, store = weights
    _assert_read_cleanly(doc, result.truth)
    device = result.truth["devices"][0]
    group = {e["pmi_idx"]: e["group"] for e in device["executions"]}
    assert list(group.values()) == ["W1", "W1", "W1", "W2", "W3"]
    assert {f["pmi_idx"]: f["fault"] for f in device["faults"]} == {4: "overload", 5: "overload"}
    assert device["program_runs"][0]["overloaded"] is True
    # more current on the loaded joints, in the imported samples ...
    rec = result.recording
    executions = [e for boot in result.boots for e in boot]
    mean_abs = {p: np.nanmean(np.abs(rec.values[e.first : e.stop]), axis=0) for p, e in enumerate(executions, start=1)}
    for j in LOADED_JOINTS:
        k = rec.channels.index((j, "current"))
        assert mean_abs[1][k] < mean_abs[4][k] < mean_abs[5][k]
    # ... as pmwatch sees them (E_PMI against the nominal representative) ...
    for pmi in (4, 5):
        trace = _pmwatch("trace", result.outdir, pmi, "--json", "--store", store)
        loaded = {c["joint"]: c for c in trace["channels"] if c["parameter"] == "current" and c["joint"] in LOADED_JOINTS}
        assert all(c["e_pmi"] > c["e_rep"] and group[c["rep_pmi_idx"]] == "W1" for c in loaded.values())
    # ... and scored as more anomalous by the median residual than any nominal execution
    scores = _scores(doc, "median_residual")
    assert max(scores[p] for p in (1, 2, 3)) < scores[4] < scores[5]
    assert {a["pmi_idx"] for a in doc["anomalies"] if a["detector"] == "median_residual"} == {4, 5}


def test_rad_iterations_and_velocity(tmp_path):
    iterations = import_rad("ITERATIONS", RAD / "ITERATION-PLOTS.csv", tmp_path / "it")
    _assert_read_cleanly(_once(iterations.outdir, tmp_path / "s1"), iterations.truth)
    device = iterations.truth["devices"][0]
    assert [e["group"] for e in device["executions"]] == ["itr1", "itr2", "itr3"] and device["faults"] == []
    assert [e["samples"] for e in device["executions"]] == [277, 287, 277]
    assert iterations.report.counts == {"no_sample_number": 10}  # itr2's last ten rows have no TimeStamp

    velocity = import_rad("velocity", RAD / "VELOCITY-PLOT.csv", tmp_path / "v", period_ms=8, pause_ms=500)
    doc = _once(velocity.outdir, tmp_path / "s2")
    _assert_read_cleanly(doc, velocity.truth)
    device = velocity.truth["devices"][0]
    assert device["tick_unit_ms"] == 1
    assert [e["group"] for e in device["executions"]] == ["V100"] * 5 + ["V10", "V50", "V200", "V250"]
    assert {f["params"]["group"]: f["fault"] for f in device["faults"]} == dict.fromkeys(["V10", "V50", "V200", "V250"], "speed")
    scores = _scores(doc, "median_residual")
    assert max(scores[p] for p in range(1, 6)) < min(scores[p] for p in range(6, 10))
    # the nominal copies replay the nominal samples, spaced by the chosen period
    rec = velocity.recording
    copies = [e for e in velocity.boots[0] if e.segment.startswith("V100")]
    assert all(np.array_equal(rec.values[c.first : c.stop], rec.values[copies[0].first : copies[0].stop]) for c in copies)
    assert set(np.diff(rec.t_ms[copies[0].first : copies[0].stop]).tolist()) == {8}


def test_rad_bad_rows(tmp_path):
    path = tmp_path / "w.csv"
    path.write_text(
        "TimeStamp,W01,W1_0,W1_1,W2_0,W2_1\n1,0.1,0.1,1.0,0.2,1.1\n2,0.1,0.1,oops,0.2,1.1\n3,0.1,0.1,,0.2,1.2\n"
        "3,0.1,0.1,1.0,0.2,1.1\nx,0.1,0.1,1.0,0.2,1.1\n,0.1,0.1,1.0,,\n"
    )
    result = import_rad("weights", path, tmp_path / "logs", nominal_copies=1)
    assert result.report.counts == {"bad_value": 1, "time_not_increasing": 1, "bad_time": 1, "no_sample_number": 1}
    assert result.report.notes[0] == "columns ignored: W01"
    rec = result.recording
    assert rec.segment == ["W1", "W1", "W1", "W2", "W2"]
    assert np.isnan(rec.values[1, 1]) and rec.values[1, 0] == 0.1  # an empty value is a gap, the rest of the row stays
    # W1's samples 1, 3, 4 keep their places on the time axis: sample 2 was skipped, not closed up
    assert np.diff(rec.t_ms[:3]).tolist() == [20, 10]


# --- the core: a new source in a few lines -------------------------------------------------------


def test_a_new_csv_source_is_a_small_addition(tmp_path):
    """A UR RTDE recording (seconds, actual_q/actual_current per joint, a cycle register)."""
    rtde = CsvSource(
        time_column="timestamp",
        time=seconds_ms,
        segment_column="output_int_register_0",
        columns=tuple(
            Column(f"actual_{name}_{j}", j + 1, parameter)
            for j in range(6)
            for name, parameter in (("q", "angle"), ("current", "current"))
        ),
    )
    path = tmp_path / "rtde.csv"
    header = ["timestamp", *(c.name for c in rtde.columns), "output_int_register_0"]
    rows = [
        [f"{1_700_000_000 + i * 0.008:.3f}", *(f"{0.1 * j + 0.01 * (i % 7)}" for j in range(12)), str(1 + i // 50)]
        for i in range(200)
    ]
    path.write_text("\n".join(",".join(r) for r in [header, *rows]) + "\n")
    report = ImportReport(str(path))
    recording = read_csv(path, rtde, report)
    result = convert(
        recording,
        report,
        tmp_path / "logs",
        Layout(program="Palletize", command="moveJ()"),
        gap_ms=60_000,
        period_ms=recording.sample_period_ms(),
        generator={"name": "rtde example"},
    )
    assert result.truth["devices"][0]["counts"]["pmi_idx"] == 4 and recording.sample_period_ms() == 8
    _assert_read_cleanly(_once(result.outdir, tmp_path / "store"), result.truth)


def test_executions_end_one_period_after_their_last_sample_or_at_the_next_start():
    b = RecordingBuilder([(1, "current")])
    for t, seg in [(0, "1"), (1000, "1"), (2000, "2"), (2900, "2"), (3100, "3"), (9_000_000, "3"), (9_001_000, "1")]:
        b.add(t, [1.0], seg, t)
    boots = executions_by_boot(b.build(), gap_ms=600_000, period_ms=1000)
    assert [[(e.segment, e.start_ms, e.end_ms) for e in boot] for boot in boots] == [
        [("1", 0, 2000), ("2", 2000, 3100), ("3", 3100, 4100)],
        [("3", 9_000_000, 9_001_000), ("1", 9_001_000, 9_002_000)],  # one sample period after its last row, like the others
    ]


# --- the command line ----------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pmwatch")
    cli.add_parser(parser.add_subparsers(dest="command", required=True))
    return parser


def test_cli_imports_and_refuses_user_errors(tmp_path, capsys):
    parser = _parser()
    args = parser.parse_args(
        [
            "import",
            "rad",
            "WEIGHTS",
            str(RAD / "WEIGHTS-PLOT.csv"),
            str(tmp_path / "w"),
            "--nominal-copies",
            "1",
            "--device",
            'cell<1>&"a"',
        ]
    )
    assert args.run(args) == 0
    assert "wrote" in capsys.readouterr().out
    for log in ("OperationData.xml", "SensingData.xml"):  # escaped, so that it reads back as written
        assert ElementTree.parse(tmp_path / "w" / log).getroot().get("device") == 'cell<1>&"a"'
    truth = json.loads((tmp_path / "w" / "truth.json").read_text())
    assert truth["devices"][0]["device"] == 'cell<1>&"a"' and truth["generator"]["options"]["nominal_copies"] == 1
    for argv in (
        ["import", "rad", "weights", str(RAD / "WEIGHTS-PLOT.csv"), str(tmp_path / "w")],  # OUTDIR not empty
        ["import", "ur3-cobotops", str(tmp_path / "missing.csv"), str(tmp_path / "u")],
        ["import", "ur3-cobotops", str(RAD / "WEIGHTS-PLOT.csv"), str(tmp_path / "u")],  # not the expected CSV
        ["import", "rad", "velocity", str(RAD / "WEIGHTS-PLOT.csv"), str(tmp_path / "v")],
        ["import", "rad", "weights", str(RAD / "WEIGHTS-PLOT.csv"), str(tmp_path / "v"), "--nominal", "W9"],
    ):
        args = parser.parse_args(argv)
        with pytest.raises(PmwatchError):
            args.run(args)
    assert not (tmp_path / "u").exists() and not (tmp_path / "v").exists()
    assert cli.RAD_KINDS == tuple(rad.KINDS)


def test_pmwatch_reads_an_escaped_device_name(tmp_path):
    result = import_rad("iterations", RAD / "ITERATION-PLOTS.csv", tmp_path / "logs", device="a&b")
    assert _once(result.outdir, tmp_path / "store")["devices"][0]["device"] == "a&b"
