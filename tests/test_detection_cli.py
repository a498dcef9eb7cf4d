"""Detection through the real command line: JSON output, tracebacks, thresholds, evaluation, live."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import table

from pmwatch.sim import SimOptions, simulate


def _pmwatch(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    result = subprocess.run([sys.executable, "-m", "pmwatch", *args], capture_output=True, text=True)
    if check:  # --once exits 1 or 2 when it reports anomalies (docs/operations.md)
        assert result.returncode in ((0, 1, 2) if "--once" in args else (0,)), result.stderr
    return result


@pytest.fixture(scope="module")
def labelled(tmp_path_factory):
    out = tmp_path_factory.mktemp("labelled")
    truth = simulate(
        out,
        SimOptions(seed=44, fault_rate=0.05, boots_per_day=(2, 2), runs_per_boot=(2, 2), iterations=(5, 6), power_loss_rate=0.0),
    )
    store = tmp_path_factory.mktemp("store") / "s"
    doc = json.loads(_pmwatch(str(out), "--once", "--json", "--scores", "--all-detectors", "--store", str(store)).stdout)
    return out, truth["devices"][0], store, doc


def test_the_combined_verdict_is_what_anomalies_report_by_default(labelled):
    out, truth, store, full = labelled
    doc = json.loads(_pmwatch(str(out), "--once", "--json", "--all", "--store", str(store)).stdout)
    assert doc["anomalies"] and {a["detector"] for a in doc["anomalies"]} == {"verdict"}
    flagged = {s["pmi_idx"] for s in full["scores"] if s["detector"] == "verdict" and s["anomalous"]}
    assert {a["pmi_idx"] for a in doc["anomalies"]} == flagged
    components = {"pm_method", "history_residual", "duration_residual", "shape_residual", "spread_residual", "feature_residual"}
    for a in doc["anomalies"]:
        assert a["reasons"] and {r["detector"] for r in a["reasons"]} <= components
        assert all(r["over_cut"] is None or r["over_cut"] > 0 for r in a["reasons"])
        for key in ("pmi_idx", "pm_idx", "pm_id", "command", "program", "version", "program_idx", "boot_idx", "start", "end"):
            assert a[key] is not None
    # anything the paper's method flags, the combined verdict flags too
    paper = {s["pmi_idx"] for s in full["scores"] if s["detector"] == "pm_method" and s["anomalous"]}
    assert paper <= flagged
    by_detector = {}
    for s in full["scores"]:
        by_detector.setdefault(s["detector"], set()).add(s["pmi_idx"])
    assert by_detector["verdict"] == set(range(1, truth["counts"]["pmi_idx"] + 1))


def test_anomalies_carry_the_whole_traceback(labelled):
    _, truth, _, doc = labelled
    pm = [a for a in doc["anomalies"] if a["detector"] == "pm_method"]
    assert pm, "no anomaly found"
    runs = {r["program_idx"]: r for r in truth["program_runs"]}
    for a in pm:
        for key in (
            "pmi_idx",
            "pm_idx",
            "pm_id",
            "motion_id",
            "command",
            "program_id",
            "program",
            "version",
            "program_idx",
            "boot_idx",
            "joint",
            "parameter",
            "e_pmi",
            "e_rep",
            "rep_pmi_idx",
            "residual",
            "relative_residual",
            "score",
            "start",
            "end",
            "start_tick",
            "end_tick",
            "events",
        ):
            assert a[key] is not None or key == "events", key
        assert a["relative_residual"] > 0.15 and a["e_pmi"] - a["e_rep"] == pytest.approx(a["residual"])
        assert a["program"] == runs[a["program_idx"]]["program"] and a["boot_idx"] == runs[a["program_idx"]]["boot_idx"]
        assert a["start"].endswith("Z") and a["start_tick"] * 10 <= int(a["end_tick"]) * 10
    # every anomaly with a logged fault lists the WARN/ERROR event inside it
    logged = {f["pmi_idx"]: f for f in truth["faults"] if f["logged"]}
    for a in pm:
        if a["pmi_idx"] in logged:
            assert any(e["inside"] and e["level"] == logged[a["pmi_idx"]]["logged"] for e in a["events"])
    static = [a for a in doc["anomalies"] if a["detector"] == "static_window"]
    assert static and all("pmi_idx" not in a and a["start_tick"] < a["end_tick"] for a in static)
    assert {v["candidate"] for v in doc["pm_variance"]} == {True, False}


def test_scores_cover_every_judged_execution(labelled):
    _, truth, _, doc = labelled
    by_detector: dict[str, set] = {}
    for s in doc["scores"]:
        by_detector.setdefault(s["detector"], set()).add(s["pmi_idx"])
    n = truth["counts"]["pmi_idx"]
    for name in ("median_residual", "variance_filter", "pm_method"):
        assert by_detector[name] == set(range(1, n + 1))
    flagged = {s["pmi_idx"] for s in doc["scores"] if s["detector"] == "pm_method" and s["anomalous"]}
    assert flagged == {a["pmi_idx"] for a in doc["anomalies"] if a["detector"] == "pm_method"}


def test_threshold_is_the_operators_knob_and_reproducible(labelled, tmp_path):
    out, _, store, doc = labelled

    def count(threshold: str) -> int:
        d = json.loads(
            _pmwatch(
                str(out), "--once", "--json", "--all", "--all-detectors", "--threshold", threshold, "--store", str(store)
            ).stdout
        )
        return len({a["pmi_idx"] for a in d["anomalies"] if a["detector"] == "pm_method"})

    strict, default, loose = count("0.05"), count("0.15"), count("0.40")
    assert strict >= default >= loose and strict > loose
    assert default == len({a["pmi_idx"] for a in doc["anomalies"] if a["detector"] == "pm_method"})
    assert count("0.05") == strict  # the same threshold gives the same verdicts


def test_detector_selection_and_bad_names(labelled, tmp_path):
    out, _, _, _ = labelled
    only = json.loads(_pmwatch(str(out), "--once", "--json", "--detector", "pm_method", "--store", str(tmp_path / "s")).stdout)
    assert [d["name"] for d in only["detectors"]] == ["median_residual", "variance_filter", "pm_method"]
    assert only["anomalies"] and {a["detector"] for a in only["anomalies"]} == {"pm_method"}  # what was asked for
    flagged = {s["pmi_idx"] for s in labelled[3]["scores"] if s["detector"] == "pm_method" and s["anomalous"]}
    assert only["exit_status"] in (1, 2) and {a["pmi_idx"] for a in only["anomalies"]} == flagged
    every = json.loads(
        _pmwatch(
            str(out), "--once", "--json", "--all", "--detector", "pm_method", "--all-detectors", "--store", str(tmp_path / "s")
        ).stdout
    )
    # what pm_method requires is shown on request; a filter's candidates are never anomalies
    assert {a["detector"] for a in every["anomalies"]} == {"median_residual", "pm_method"}
    assert every["pm_variance"]  # the variance filter's candidates are the PM_idx variance table
    bad = _pmwatch(str(out), "--once", "--detector", "nope", "--store", str(tmp_path / "s"), check=False)
    assert bad.returncode == 3 and "no detector named 'nope'" in bad.stderr and "Traceback" not in bad.stderr


def test_trace_prints_the_chain_of_one_execution(labelled):
    out, truth, store, doc = labelled
    a = next(a for a in doc["anomalies"] if a["detector"] == "pm_method")
    t = json.loads(_pmwatch("trace", str(out), str(a["pmi_idx"]), "--json", "--store", str(store)).stdout)
    assert (t["pmi_idx"], t["pm_idx"], t["program"], t["command"], t["boot_idx"]) == (
        a["pmi_idx"],
        a["pm_idx"],
        a["program"],
        a["command"],
        a["boot_idx"],
    )
    assert t["verdicts"]["pm_method"]["anomalous"]
    text = _pmwatch("trace", str(out), str(a["pmi_idx"]), "--store", str(store)).stdout
    assert a["command"] in text and "ANOMALOUS" in text and f"J{a['joint']} {a['parameter']}" in text
    missing = _pmwatch("trace", str(out), "999999", "--store", str(store), check=False)
    assert missing.returncode == 3 and "no judged motion execution" in missing.stderr


def test_evaluate_reports_the_papers_figures(labelled):
    out, truth, store, _ = labelled
    doc = json.loads(_pmwatch("evaluate", str(out), "--json", "--store", str(store)).stdout)
    r = doc["evaluation"][0]
    pm, static = r["detectors"]["pm_method"], r["detectors"]["static_window"]
    assert r["faulty_pmis"] == len(truth["faults"])
    assert pm["precision"] > 0.8 and pm["recall"] > 0.3
    mean_shifting = [k for k in ("overload", "interrupted", "stop_and_go") if k in pm["recall_by_fault"]]
    assert mean_shifting and all(pm["recall_by_fault"][k]["recall"] >= 0.5 for k in mean_shifting)
    if pm["false_positive_intervals"]:
        assert r["static_window_fp_ratio"] >= 1.5
    else:  # no false-positive interval at all for the PM method: the ratio is undefined
        assert r["static_window_fp_ratio"] is None and static["false_positive_intervals"] > 0
    assert static["precision"] < pm["precision"]
    normal = r["pmis"] - r["faulty_pmis"]
    assert all(d["false_alarm_rate"] == pytest.approx(d["fp"] / normal) for d in r["detectors"].values())
    assert "recall by fault type" in _pmwatch("evaluate", str(out), "--store", str(store)).stdout


def test_fault_records_keep_the_window_around_every_warning(labelled):
    _, truth, store, _ = labelled
    faults = table(store, "faults").to_pylist()
    events = [e for e in table(store, "events").to_pylist() if e["level"] >= 2]
    assert faults and len(faults) == len(events)
    samples = table(store, "fault_samples").to_pandas()
    records = table(store, "fault_records").to_pandas()
    for f in faults:
        mine = samples[samples.fault_id == f["fault_id"]]
        assert len(mine) > 30 * 900  # about 10 s of 30 channels at 100 Hz
        assert mine.time.min() >= f["window_start"] and mine.time.max() < f["window_end"]
        assert (records.fault_id == f["fault_id"]).sum() >= 3  # the event and the motion records around it


def test_live_jsonl_verdicts_end_where_once_does(tmp_path):
    logs = tmp_path / "logs"
    writer = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "pmwatch",
            "simulate",
            str(logs),
            "--seed",
            "12",
            "--boots",
            "1-1",
            "--runs",
            "2-2",
            "--iterations",
            "4-4",
            "--fault-rate",
            "0.08",
            "--power-loss-rate",
            "0",
            "--live",
            "--speed",
            "40",
        ]
    )
    while not logs.exists():
        time.sleep(0.01)
    live_out = tmp_path / "live.jsonl"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    with open(live_out, "w") as sink:
        follower = subprocess.Popen(
            [sys.executable, "-m", "pmwatch", str(logs), "--jsonl", "--all-detectors", "--store", str(tmp_path / "s1")],
            stdout=sink,
            env=env,
        )
        assert writer.wait(timeout=300) == 0
        last, stable = -1, 0
        while stable < 3:  # wait until the follower has said everything
            time.sleep(0.5)
            size = live_out.stat().st_size
            stable = stable + 1 if size == last else 0
            last = size
        follower.send_signal(signal.SIGINT)
        assert follower.wait(timeout=30) == 0
    lines = [json.loads(line) for line in live_out.read_text().splitlines()]
    assert lines
    live = {}
    for line in lines:
        if line["type"] == "verdict":
            live[(line["detector"], line["pmi_idx"])] = (line["anomalous"], line["score"])
    batch = json.loads(
        _pmwatch(str(logs), "--once", "--json", "--scores", "--all-detectors", "--store", str(tmp_path / "s2")).stdout
    )
    # every detector's verdicts but the variance filter's, whose candidates are no anomalies
    once = {
        (s["detector"], s["pmi_idx"]): (s["anomalous"], s["score"]) for s in batch["scores"] if s["detector"] != "variance_filter"
    }
    assert live == once
    live_intervals = sorted(
        (line["joint"], line["parameter"], line["start_ms"], line["end_ms"]) for line in lines if line["type"] == "interval"
    )
    once_intervals = sorted(
        (a["joint"], a["parameter"], a["start_ms"], a["end_ms"]) for a in batch["anomalies"] if a["detector"] == "static_window"
    )
    assert live_intervals == once_intervals
    flagged = [line for line in lines if line["type"] == "verdict" and line["anomalous"] and line["detector"] == "pm_method"]
    assert all(line["anomalies"] and line["anomalies"][0]["command"] for line in flagged)


def test_plugins_listing(tmp_path):
    text = _pmwatch("plugins").stdout
    for name in (
        "median_residual",
        "variance_filter",
        "pm_method",
        "static_window",
        "history_residual",
        "duration_residual",
        "shape_residual",
        "spread_residual",
        "feature_residual",
        "verdict",
    ):
        assert name in text
    doc = json.loads(_pmwatch("plugins", "--json").stdout)
    by_name = {d["name"]: d for p in doc["plugins"] for d in p["detectors"]}
    assert by_name["static_window"]["parameters"]["window_ticks"] == 40
    assert by_name["variance_filter"]["parameters"] == {"variance_top": 0.1, "min_groups": 10}
    assert by_name["pm_method"]["requires"] == ["median_residual", "variance_filter"]
    assert by_name["verdict"]["requires"] == [
        "pm_method",
        "history_residual",
        "duration_residual",
        "shape_residual",
        "spread_residual",
        "feature_residual",
    ]


def test_paths_are_reported_relative_to_logdir(labelled):
    out, _, _, doc = labelled
    assert all(not Path(f["path"]).is_absolute() for d in doc["devices"] for f in d["files"])
