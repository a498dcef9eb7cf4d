"""Drift: a motion's E_PMI trending over program runs, found and traced to the worn joint."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.execution import Execution
from pmwatch.results.drift import DAY_MS, drift_rows, theil_sen

CHANNELS = [(2, "current"), (3, "current")]


def test_theil_sen_ignores_a_few_odd_points():
    t = np.arange(10, dtype=float)
    y = 2.0 * t + 1
    y[3], y[7] = 100.0, -50.0
    assert theil_sen(t, y) == pytest.approx(2.0)
    assert np.isnan(theil_sen(np.zeros(3), np.ones(3)))  # no two distinct times


def _engine(slope_per_run: float, runs: int = 8, warn_last: bool = False) -> DetectionEngine:
    engine = DetectionEngine("1", [])
    engine.set_channels(CHANNELS)
    pm_idx = [
        {"pm_idx": run, "pm_id": 1, "motion_id": 1, "program_id": 1, "program_idx": run, "boot_idx": 1}
        for run in range(1, runs + 1)
    ]
    engine.add_identities(
        [{"program_id": 1, "name": "P", "version": "1.0"}],
        [{"motion_id": 1, "name": "Motion1", "command": "movePose(1)"}],
        pm_idx,
    )
    rng = np.random.default_rng(0)
    pmi = 0
    for run in range(1, runs + 1):
        for it in range(4):
            pmi += 1
            level = np.array([1.0 * (1 + slope_per_run * (run - 1)), 0.5]) + rng.normal(0, 0.002, 2)
            warn = int(warn_last and run == runs)
            row = {
                "pmi_idx": pmi,
                "pm_idx": run,
                "pm_id": 1,
                "motion_id": 1,
                "program_id": 1,
                "program_idx": run,
                "boot_idx": 1,
                "iteration": it + 1,
                "start_ms": run * DAY_MS + it * 1000,
                "end_ms": run * DAY_MS + it * 1000 + 900,
                "duration_ms": 900,
                "n_warn": warn,
                "n_error": 0,
                "truncated": False,
            }
            z = np.zeros(2)
            engine.add_executions(
                [Execution(row, np.array([0, 1], np.int32), z + 100, level, z + 0.01, level, level, z, np.zeros((2, 0)))]
            )
    return engine


def test_a_steady_rise_is_reported_relative_to_the_level_and_a_flat_channel_is_not():
    rows = drift_rows(_engine(0.02), {"default": 0.01})
    assert [(r["joint"], r["parameter"]) for r in rows] == [(2, "current")]
    r = rows[0]
    assert r["runs"] == 8 and r["program"] == "P" and r["command"] == "movePose(1)"
    assert r["slope_per_day"] == pytest.approx(0.02, rel=0.1)
    assert r["change"] == pytest.approx(0.02 * 7 / 1.07, rel=0.1)  # seven days of 2 % against the median level


def test_small_changes_and_too_few_runs_are_not_drift():
    assert drift_rows(_engine(0.002), {"default": 0.01}) == []
    assert drift_rows(_engine(0.05, runs=2), {"default": 0.01}) == []
    assert drift_rows(_engine(0.02), {"default": 0.01}, window=2) == []  # the last two runs only: too few


def test_executions_with_warnings_do_not_shape_the_trend():
    rows = drift_rows(_engine(0.02, warn_last=True), {"default": 0.01})
    assert rows[0]["last_run"] == 7


def test_simulated_wear_shows_as_drift_of_the_worn_joint(tmp_path):
    logs = tmp_path / "logs"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pmwatch",
            "simulate",
            str(logs),
            "--seed",
            "5",
            "--days",
            "6",
            "--boots",
            "2-2",
            "--programs",
            "2",
            "--fault-rate",
            "0",
            "--power-loss-rate",
            "0",
            "--revision-rate",
            "0",
            "--wear-per-day",
            "0.08",
            "--wear-joint",
            "3",
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    assert json.loads((logs / "truth.json").read_text())["devices"][0]["wear"] == {"joint": 3, "friction_per_day": 0.08}
    out = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--store", str(tmp_path / "s")],
        capture_output=True,
        text=True,
    )
    assert out.returncode in (0, 1, 2), out.stderr  # 1 or 2: it found anomalies
    drift = json.loads(out.stdout)["drift"]
    assert drift, "no drift found"
    assert {(r["joint"], r["parameter"]) for r in drift[:5]} == {(3, "current")}
    assert {(r["joint"], r["parameter"]) for r in drift if r["parameter"] != "temperature"} == {
        (3, "current")
    }  # nothing else wears
