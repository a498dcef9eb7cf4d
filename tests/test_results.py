"""The results layer: anomalies with whether each verdict is final, settled and in memory together."""

from __future__ import annotations

from pathlib import Path

import pytest

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.pipeline import Ingest
from pmwatch.results import Anomaly, Results
from pmwatch.sim import SimOptions, simulate
from pmwatch.store import Store

#: detectors whose verdicts do not depend on a population cut: settling does not change them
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


def _once(logdir: Path, store: Path, settle_after: int) -> Ingest:
    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": settle_after})
    ingest = Ingest(logdir, Store(store, logdir), config, build_detectors(config, None, None))
    ingest.run_once()
    return ingest


def _key(a: Anomaly) -> tuple:
    return a.record["detector"], a.record["pmi_idx"], a.record["joint"], a.record["parameter"]


def test_anomalies_now_say_which_verdicts_are_final(runs_log, tmp_path):
    settling = Results(_once(runs_log, tmp_path / "settling", 2)).device("1")
    keeping = Results(_once(runs_log, tmp_path / "keeping", 0)).device("1")
    assert settling is not None and keeping is not None
    now = [a for a in settling.anomalies_now() if "pmi_idx" in a.record]  # (not the stream detectors' intervals)
    kept = [a for a in keeping.anomalies_now() if "pmi_idx" in a.record]
    # settled groups' anomalies first, all of runs before those still in memory, which may change
    settled = [a for a in now if a.settled]
    assert settled and now[: len(settled)] == settled and all(a.provisional for a in now[len(settled) :])
    assert max(a.record["program_idx"] for a in settled) < min(a.record["program_idx"] for a in now[len(settled) :])
    # without settling, nothing is final, and only the last run can still be open
    assert kept and not any(a.settled for a in kept)
    assert {a.record["program_idx"] for a in kept if a.run_open} <= {max(a.record["program_idx"] for a in kept)}
    # the same anomalies either way, where no population cut is involved
    assert {_key(a) for a in now if a.record["detector"] in CUT_FREE} == {
        _key(a) for a in kept if a.record["detector"] in CUT_FREE
    }
    # the report's records are these, and only an execution in memory has a trace
    assert settling.anomalies() == [a.record for a in settling.anomalies_now()]
    last = now[-1].record["pmi_idx"]
    assert settling.trace(last)["pmi_idx"] == last and settling.trace(settled[0].record["pmi_idx"]) is None
