"""Settling: old program runs leave memory with their verdicts final, whatever way the logs were read."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.detect.execution import HISTORY_KEYS
from pmwatch.detect.records import anomaly_rows
from pmwatch.pipeline import Ingest
from pmwatch.results.anomalies import anomalies_now, settled_anomalies
from pmwatch.results.drift import drift_rows
from pmwatch.sim import SimOptions, simulate
from pmwatch.store import Store

AFTER = 2  # a run settles once two later runs have closed
#: detectors whose verdicts do not depend on a population cut: settling must not change them
CUT_FREE = {"median_residual", "history_residual", "duration_residual", "shape_residual", "spread_residual"}


@pytest.fixture(scope="module")
def runs_log(tmp_path_factory):
    """Twelve program runs of one robot, with faults."""
    out = tmp_path_factory.mktemp("runs")
    simulate(
        out,
        SimOptions(seed=21, boots_per_day=(4, 4), runs_per_boot=(3, 3), iterations=(3, 3), fault_rate=0.08, power_loss_rate=0.0),
    )
    return out


def _result(ingest) -> dict:
    engine = ingest.pipelines["1"].engine
    every = [row for row, _ in settled_anomalies(engine)] + anomaly_rows(engine, sorted(engine.groups))
    rows = sorted(json.dumps(r, sort_keys=True) for r in every)
    records = sorted(
        json.dumps({k: v for k, v in a.record.items() if k != "events"}, sort_keys=True, default=str)
        for a in anomalies_now(engine, 0, 0)
    )
    drift = sorted(json.dumps(r, sort_keys=True) for r in drift_rows(engine, {"default": 0.01}, min_runs=3, min_change=0.0))
    return {"rows": rows, "records": records, "drift": drift}


def _ingest(logdir: Path, store: Path, after: int = AFTER) -> Ingest:
    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": after})
    return Ingest(logdir, Store(store, logdir), config, build_detectors(config, None, None))


def _once(logdir: Path, store: Path, after: int) -> Ingest:
    ingest = _ingest(logdir, store, after)
    ingest.run_once()
    return ingest


def _assert_slim(history: list) -> None:
    """Settled history executions keep only what a reference reads."""
    assert all(set(e.row) == set(HISTORY_KEYS) for e in history)
    assert not any(e.count.size or e.minimum.size or e.maximum.size for e in history)
    assert any(e.mean.size for e in history) and all(
        len(e.channels) == len(e.mean) == len(e.std) == len(e.rough) for e in history
    )


@pytest.fixture(scope="module")
def settled_once(runs_log, tmp_path_factory):
    ingest = _once(runs_log, tmp_path_factory.mktemp("s") / "store", AFTER)
    yield ingest, _result(ingest)
    ingest.close()


def test_old_runs_leave_memory_and_keep_their_anomalies(settled_once):
    ingest, result = settled_once
    engine = ingest.pipelines["1"].engine
    closed = engine.closed_order
    assert len(closed) == 12 and engine.settled_runs == set(closed[:-AFTER])
    # only the last AFTER runs (and any open one) are still held as groups
    assert {engine.pm_rows[g]["program_idx"] for g in engine.groups} <= set(closed[-AFTER:])
    # per PM_id, settled runs keep at most the history window of INFO-only executions
    for executions, runs in engine.references.by_pm_id.values():
        old = [e for e, r in zip(executions, runs) if r in engine.settled_runs]
        assert len(old) <= engine.history_window and all(e.row["n_warn"] == 0 and e.row["n_error"] == 0 for e in old)
        # only the last profile_window keep their profile (an execution without samples has none)
        assert not any(e.profile.size for e in old[: -engine.profile_window])
        assert all(e.profile.size for e in old[-engine.profile_window :] if e.mean.size)
        _assert_slim(old)
    assert (
        max(sum(r in engine.settled_runs for r in runs) for _, runs in engine.references.by_pm_id.values())
        > engine.profile_window
    )
    assert engine.settled["anomalies"] and any(r["program_idx"] in engine.settled_runs for r in map(json.loads, result["rows"]))
    assert result["drift"]  # levels of settled runs still make trends


def test_settling_leaves_every_cut_free_verdict_as_it_was(runs_log, settled_once, tmp_path):
    kept = _once(runs_log, tmp_path / "store", 0)
    try:
        everything = _result(kept)
    finally:
        kept.close()
    pick = lambda rows: [r for r in rows if json.loads(r)["detector"] in CUT_FREE]  # noqa: E731
    assert pick(settled_once[1]["rows"]) == pick(everything["rows"])
    assert settled_once[1]["drift"] == everything["drift"]


@settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(
        st.tuples(st.integers(50_000, 3_000_000), st.sampled_from(["go", "judge", "commit", "restart", "crash"])),
        min_size=1,
        max_size=10,
    )
)
def test_what_settles_does_not_depend_on_how_the_logs_were_read(runs_log, settled_once, tmp_path_factory, steps):
    store = tmp_path_factory.mktemp("chunked") / "store"
    ingest = _ingest(runs_log, store)
    ingest.scan()
    for budget, then in steps:
        ingest.pump(budget=budget)
        if then == "judge":
            ingest.judge()
        if then in ("commit", "restart"):
            ingest.commit()
        if then in ("restart", "crash"):  # a crash loses what was not committed
            ingest.close()
            ingest = _ingest(runs_log, store)
            ingest.scan()
    ingest.run_once()
    try:
        assert _result(ingest) == settled_once[1]
    finally:
        ingest.close()


def test_a_restart_loads_only_the_runs_that_have_not_settled(runs_log, settled_once, tmp_path):
    store = tmp_path / "store"
    _once(runs_log, store, AFTER).close()
    again = _ingest(runs_log, store)
    try:
        engine = again.pipelines["1"].engine
        held = {e.row["program_idx"] for executions, _ in engine.references.by_pm_id.values() for e in executions}
        assert {engine.pm_rows[g]["program_idx"] for g in engine.groups} <= set(engine.closed_order[-AFTER:])
        assert len(engine.settled_runs) == 10 and held  # history tails only, besides the live runs
        again.run_once()
        assert again.pipelines["1"].read_bytes == 0
        engine._fill()  # as a judgement that needs the history does: the older profiles go again
        for executions, runs in engine.references.by_pm_id.values():
            old = [e for e, r in zip(executions, runs) if r in engine.settled_runs]
            assert not any(e.profile.size for e in old[: -engine.profile_window])
            assert all(e.profile.size for e in old[-engine.profile_window :] if e.mean.size)
            _assert_slim(old)
        assert _result(again) == settled_once[1]
    finally:
        again.close()


def test_each_population_holds_the_measures_of_its_runs(runs_log, tmp_path, monkeypatch):
    """The measures of settled groups are kept only stacked, as runs settle: every population must
    still hold exactly the measures of its runs (settling: the settled runs and the one settling;
    otherwise every group), across a restart, and a settled group's measure is not kept twice."""
    from pmwatch.detect.engine import DetectionEngine
    from pmwatch.detect.population import stack

    seen = []
    settled: dict[tuple[str, int], np.ndarray] = {}  # the measure of each group, as it settled
    population, settle = DetectionEngine._population, DetectionEngine._settle

    def recording(self, run, groups):
        settled.update({(name, g): store[g] for name, store in self.measures.items() for g in groups if g in store})
        settle(self, run, groups)
        assert not any(g in store for store in self.measures.values() for g in groups)

    def checked(self, name, runs):
        got = population(self, name, runs)
        live = [v for g, v in self.measures[name].items() if runs is None or self.pm_rows[g]["program_idx"] in runs]
        want = stack(
            [v for (n, g), v in settled.items() if n == name and self.pm_rows[g]["program_idx"] in self.settled_runs] + live,
            len(self.channels),
        )
        assert got.shape == want.shape
        order = lambda m: m[np.lexsort(np.nan_to_num(m, nan=np.inf).T[::-1])] if len(m) else m  # noqa: E731
        np.testing.assert_array_equal(order(got), order(want))
        seen.append(runs is None)
        return got

    monkeypatch.setattr(DetectionEngine, "_population", checked)
    monkeypatch.setattr(DetectionEngine, "_settle", recording)
    store = tmp_path / "store"
    for budget in (400_000, None):  # a commit part way, then a restart that reads on
        ingest = _ingest(runs_log, store)
        try:
            ingest.scan()
            ingest.pump(budget=budget)
            ingest.judge()
            ingest.commit()
        finally:
            ingest.close()
    assert seen.count(False) >= 8 and seen.count(True) >= 2
