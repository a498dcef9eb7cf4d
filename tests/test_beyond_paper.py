"""Beyond the paper: history per PM_id, duration and shape residuals, the combined verdict."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from pmwatch.detect.base import Population
from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.execution import Execution
from pmwatch.detect.group import Context, History, PMGroup
from pmwatch.detectors.duration_residual import DurationResidual
from pmwatch.detectors.feature_residual import FeatureResidual
from pmwatch.detectors.history_residual import HistoryResidual
from pmwatch.detectors.median_residual import MedianResidual
from pmwatch.detectors.pm_method import PMMethod
from pmwatch.detectors.shape_residual import ShapeResidual
from pmwatch.detectors.spread_residual import SpreadResidual
from pmwatch.detectors.variance_filter import VarianceFilter
from pmwatch.detectors.verdict import Verdict

CHANNELS = [(2, "current"), (1, "angle")]
BINS = 8


def make_group(n: int = 6, durations=None, warn=None, history: History | None = None, seed: int = 0) -> PMGroup:
    rng = np.random.default_rng(seed)
    c = len(CHANNELS)
    ramp = np.linspace(0, 1, BINS)  # e.g. a joint moving from one angle to the next
    profile = np.stack(
        [np.stack([1.0 + 0.5 * ramp + rng.normal(0, 0.002, BINS), 0.3 * ramp + rng.normal(0, 0.002, BINS)]) for _ in range(n)]
    )
    mean = np.nanmean(profile, axis=2)
    rough = np.full((n, c), 0.01) + rng.normal(0, 0.0005, (n, c))
    d = np.array(durations if durations is not None else [1000] * n)
    z = np.zeros(n, np.int64)
    ctx = Context("1", 1, 1, 1, 1, 2, 1, "P", "1.0", "Motion1", "movePose(1)")
    return PMGroup(
        ctx,
        CHANNELS,
        np.arange(1, n + 1),
        np.arange(1, n + 1),
        z,
        d,
        d,
        np.array(warn or [0] * n),
        z,
        np.zeros(n, bool),
        mean,
        mean * 0.01,
        np.full((n, c), 100.0),
        mean - 1,
        mean + 1,
        rough,
        profile,
        history=history,
    )


def history_of(group: PMGroup, scale: float = 1.0) -> History:
    spread = np.nanmedian(np.log(group.std), axis=0)
    return History(
        20,
        3,
        np.nanmedian(group.mean, axis=0) * scale,
        np.full(2, 0.001),
        spread,
        np.full(2, 0.01),
        np.nanmedian(group.rough, axis=0),
        np.nanmedian(group.profile, axis=0),
        np.full((2, BINS), 0.001),
        float(np.median(group.duration_ms)),
        2.0,
    )


def test_duration_catches_rushed_and_stretched_but_not_the_sampling_resolution():
    g = make_group(durations=[1000, 1010, 990, 1000, 650, 1400])
    v = DurationResidual(threshold=0.10).judge(g, None)
    assert list(v.anomalous) == [False, False, False, False, True, True]
    assert v.score[4] == pytest.approx((350 - 10) / 1000)  # one 10 ms sample period is not evidence


def test_duration_prefers_the_history_of_earlier_runs():
    first_run = make_group(durations=[1000] * 6)
    crowded = make_group(durations=[1300, 1300, 1300, 1300, 1000, 1000], history=history_of(first_run))  # a run full of stops
    v = DurationResidual().judge(crowded, None)
    assert list(v.anomalous) == [True] * 4 + [False] * 2
    assert (
        DurationResidual().judge(make_group(durations=[1300, 1300, 1300, 1300, 1000, 1000]), None).anomalous[4:].all()
    )  # without history the stops look normal


def test_history_judges_the_first_execution_of_a_run():
    earlier = make_group()
    lone = make_group(n=1, history=history_of(earlier, scale=1.5))
    v = HistoryResidual().judge(lone, None)
    assert v.anomalous.any() and v.details["drift"][0, 0] < 0  # 1.5x the usual mean: below its history
    assert not HistoryResidual().judge(make_group(n=1, history=history_of(earlier)), None).anomalous.any()
    assert np.isnan(HistoryResidual().judge(make_group(n=1), None).score).all()  # no history (a new version): not judged


def test_shape_catches_a_vibration_and_a_paused_motion_that_leave_the_mean_alone():
    g = make_group(n=7)
    g.rough[5, 0] = 0.05  # an oscillation: five times rougher
    g.profile[6, 0] = 1.0 + 0.5 * np.array([0, 0.4, 0.5, 0.5, 0.5, 0.5, 0.5, 1.0])  # half way, held still, then the rest
    v = ShapeResidual().judge(g, None)
    assert list(v.pmi_anomalous()) == [False] * 5 + [True, True]
    assert v.details["rough_ratio"][5, 0] == pytest.approx(5.0, rel=0.1)


def test_shape_reference_is_the_median_curve_not_the_mean_representative():
    g = make_group(n=5)
    g.rough[2] = 0.08  # the execution whose mean is the median vibrates
    v = ShapeResidual().judge(g, None)
    assert list(v.pmi_anomalous()) == [False, False, True, False, False]


def test_shape_does_not_judge_what_the_sampling_cannot_resolve():
    g = make_group(n=5)
    g.count[:] = 20  # 20 samples over 1 s: 20 Hz is the least the roughness test accepts
    g.duration_ms[:] = 4000
    assert np.isnan(ShapeResidual().judge(g, None).details["rough_ratio"]).all()


def test_spread_catches_a_lost_payload_spread_over_several_joints_but_not_one_noisy_channel():
    g = make_group(n=8, seed=2)
    g.std *= 1 + np.random.default_rng(2).normal(0, 0.02, g.std.shape)
    g.std[6] *= 0.6  # no payload: every joint swings less
    g.std[7, 1] *= 1.5  # one channel a little noisier than usual: RMS over channels keeps it below
    v = SpreadResidual(threshold=3.0).judge(g, None)
    assert list(v.anomalous) == [False] * 6 + [True, False]
    assert v.details["spread_ratio"][6] == pytest.approx(0.6, rel=0.05)
    assert np.isnan(SpreadResidual().judge(make_group(n=2), None).score).all()  # too few executions, no history: not judged
    assert not np.isnan(SpreadResidual().judge(make_group(n=2, history=history_of(g)), None).score).any()


def test_verdict_any_combines_components_at_their_own_cuts():
    g = make_group(durations=[1000, 1000, 1000, 1000, 1000, 1500])
    g.rough[3, 1] = 0.05
    groups = {"duration_residual": DurationResidual(), "shape_residual": ShapeResidual()}
    for name, det in groups.items():
        g.results[name] = det.judge(g, None)
    v = Verdict(components=list(groups), mode="any").judge(g, None)
    assert list(v.anomalous) == [False, False, False, True, False, True]
    assert v.score[5] == pytest.approx(g.results["duration_residual"].score[5] / 0.10)
    assert [int(r) for r in v.details["reason"][[3, 5]]] == [1, 0]


def test_verdict_calibrated_scales_by_normal_executions():
    g = make_group(durations=[1000, 1000, 1000, 1000, 1000, 1500])
    g.results["duration_residual"] = DurationResidual().judge(g, None)
    det = Verdict(components=["duration_residual"], mode="calibrated", quantile=0.5)
    v = det.judge(g, Population(det.measure(g)))
    assert v.anomalous[5] and not v.anomalous[:5].any()


def _executions(seed: int = 3):
    """Four runs of two PM_ids, with faults of every kind the new detectors see."""
    rng = np.random.default_rng(seed)
    out, pmi = [], 0
    for run in range(1, 5):
        for pm in (1, 2):
            for it in range(1, 7):
                pmi += 1
                mean = np.array([1.0 + pm, 0.5]) * (1 + rng.normal(0, 0.01, 2))
                rough = np.array([0.02, 0.001]) * (1 + rng.normal(0, 0.05, 2))
                profile = np.outer(mean, 1 + 0.3 * np.sin(np.linspace(0, np.pi, BINS))) + rng.normal(0, 0.001, (2, BINS))
                duration = 1000 + int(rng.integers(-5, 5))
                if pmi % 11 == 0:
                    duration = 1400
                if pmi % 13 == 0:
                    rough = rough * 5
                row = {
                    "pmi_idx": pmi,
                    "pm_idx": (run - 1) * 2 + pm,
                    "pm_id": pm,
                    "motion_id": pm,
                    "program_id": 1,
                    "program_idx": run,
                    "boot_idx": 1,
                    "iteration": it,
                    "start_ms": pmi * 2000,
                    "end_ms": pmi * 2000 + duration,
                    "duration_ms": duration,
                    "n_warn": 0,
                    "n_error": 0,
                    "truncated": False,
                }
                out.append(
                    Execution(
                        row,
                        np.array([0, 1], np.int32),
                        np.array([100.0, 100.0]),
                        mean,
                        mean * 0.01,
                        mean - 1,
                        mean + 1,
                        rough,
                        profile,
                    )
                )
    return out


def _engine(**options):
    detectors = [
        MedianResidual(),
        VarianceFilter(min_groups=2),
        PMMethod(),
        HistoryResidual(),
        DurationResidual(),
        ShapeResidual(),
        SpreadResidual(),
        FeatureResidual(),
        Verdict(),
    ]
    engine = DetectionEngine("1", detectors, **options)
    engine.set_channels(CHANNELS)
    return engine


def test_live_runs_with_history_end_where_a_batch_run_does():
    executions = _executions()
    batch = _engine()
    batch.add_executions(executions)
    batch.run()
    live = _engine()
    for e in executions:  # in log order, judged after each, as the pipeline does
        live.add_executions([e])
        live.run()
    assert live.verdicts == batch.verdicts
    flagged = {pmi for (det, pmi), (a, _) in batch.verdicts.items() if det == "verdict" and a}
    assert {p for p in range(1, 49) if p % 11 == 0 or p % 13 == 0} <= flagged


def test_a_new_program_version_does_not_inherit_the_old_history():
    executions = _executions()
    for e in executions:
        if e.row["program_idx"] == 4:
            e.row.update(pm_id=e.row["pm_id"] + 10, program_id=2)  # edited program: new PM_ids
    engine = _engine()
    engine.add_executions(executions)
    engine.run()
    for g in (7, 8):  # run 4's PM_idx
        assert engine.group(g).history is None
    assert engine.group(5).history is not None and engine.group(5).history.runs == 2


def test_live_a_fault_in_the_first_iterations_is_flagged_when_its_end_arrives(tmp_path):
    """Seed 1 (one boot, three runs): a stop-and-go in the first iteration of a program's third
    run. With the PM_id's history its first verdict is already anomalous."""
    logs = tmp_path / "logs"
    args = [
        "--seed",
        "1",
        "--boots",
        "1-1",
        "--runs",
        "3-3",
        "--iterations",
        "5-5",
        "--programs",
        "2",
        "--revision-rate",
        "0",
        "--power-loss-rate",
        "0",
        "--fault-rate",
        "0.03",
    ]
    writer = subprocess.Popen(
        [sys.executable, "-m", "pmwatch", "simulate", str(logs), *args, "--live", "--speed", "30"], stdout=subprocess.DEVNULL
    )
    while not (logs / "truth.json").exists():
        time.sleep(0.01)
    truth = json.loads((logs / "truth.json").read_text())["devices"][0]
    runs_seen: dict[str, int] = {}
    target = None
    for run in truth["program_runs"]:
        runs_seen[run["program"]] = runs_seen.get(run["program"], 0) + 1
        if runs_seen[run["program"]] >= 2:  # the program ran before: it has a history
            target = next(
                (f for f in truth["faults"] if f["program_idx"] == run["program_idx"] and f["iteration"] == 1 and not f["cause"]),
                None,
            )
            if target:
                break
    assert target is not None and target["fault"] == "stop_and_go"
    out = tmp_path / "live.jsonl"
    with open(out, "w") as sink:
        follower = subprocess.Popen(
            [sys.executable, "-m", "pmwatch", str(logs), "--jsonl", "--store", str(tmp_path / "s")],
            stdout=sink,
            env=dict(os.environ, PYTHONUNBUFFERED="1"),
        )
        try:
            first = None
            deadline = time.monotonic() + 240
            while first is None and time.monotonic() < deadline:
                time.sleep(0.2)
                for line in out.read_text().splitlines():
                    d = json.loads(line)
                    if d["type"] == "verdict" and d["pmi_idx"] == target["pmi_idx"]:
                        first = d
                        break
            assert first is not None, "never judged"
            assert first["anomalous"] and first["detector"] == "verdict"
            assert {r["detector"] for a in first["anomalies"] for r in a["reasons"]} & {
                "duration_residual",
                "shape_residual",
                "history_residual",
            }
        finally:
            follower.send_signal(signal.SIGINT)
            follower.wait(timeout=30)
            writer.kill()
            writer.wait()


def test_the_history_profile_is_the_median_of_the_last_profile_window_executions():
    executions = _executions()
    engine = _engine(profile_window=4)
    engine.add_executions(executions)
    engine.run()
    h = engine.group(7).history  # run 4, PM_id 1: runs 1-3 are its history
    reference = [e for e in executions if e.row["pm_id"] == 1 and e.row["program_idx"] < 4]
    assert h is not None and h.n == len(reference) == 18
    last = np.stack([e.profile for e in reference[-4:]])
    assert np.array_equal(h.profile_median, np.median(last, axis=0))
    assert np.array_equal(h.profile_mad, np.median(np.abs(last - np.median(last, axis=0)), axis=0))
    assert np.array_equal(h.mean_median, np.median(np.stack([e.mean for e in reference]), axis=0))  # the rest over all 18
