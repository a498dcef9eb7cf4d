"""The paper's math on hand-made PM groups, the static window, and the engine's incremental runs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.detect.base import ParameterError, Population, nan_median, quiet_nan
from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.execution import Execution
from pmwatch.detect.group import Context, PMGroup
from pmwatch.detectors.median_residual import MedianResidual, representative
from pmwatch.detectors.pm_method import PMMethod
from pmwatch.detectors.static_window import StaticWindow
from pmwatch.detectors.variance_filter import VarianceFilter
from pmwatch.testing import make_group

pytestmark = pytest.mark.unit  # in-process and quick: `python -m pytest -m unit` runs in seconds

CHANNELS = [(2, "current"), (1, "angle")]


def group(means: list[list[float]], warn: list[int] | None = None, first_pmi: int = 1, pm_idx: int = 1) -> PMGroup:
    e = np.array(means, dtype=float)
    n = len(e)
    ctx = Context("1", pm_idx, 1, 1, 1, 1, 1, "P", "1.0", "Motion1", "movePose(1)")
    z = np.zeros(n, np.int64)
    return PMGroup(
        ctx,
        CHANNELS[: e.shape[1]],
        np.arange(first_pmi, first_pmi + n),
        np.arange(1, n + 1),
        z,
        z + 100,
        z + 100,
        np.array(warn or [0] * n),
        z,
        np.zeros(n, bool),
        e,
        e * 0,
        e * 0 + 10,
        e,
        e,
    )


def test_paper_fig18_19_representative_and_residuals():
    values = [30.1, 30.8, 28.4, 30.4, 31.1, 31.9, 29.5, 30.6]
    g = group([[v] for v in values], first_pmi=109, pm_idx=14)
    rows, e_rep = representative(g)
    assert e_rep[0] == 30.4 and g.pmi_idx[rows[0]] == 112  # the lower middle of eight
    v = MedianResidual().judge(g, None)
    residuals = v.details["residual"][:, 0]
    assert residuals == pytest.approx([-0.3, 0.4, -2.0, 0.0, 0.7, 1.5, -0.9, 0.2])
    assert residuals.min() == pytest.approx(-2.0) and residuals.max() == pytest.approx(1.5)
    assert set(v.details["rep_pmi_idx"][:, 0]) == {112}


def test_representative_is_a_real_execution_per_channel():
    g = group([[1.0, 5.0], [2.0, 3.0], [3.0, 4.0], [4.0, 1.0]])
    rows, e_rep = representative(g)
    assert list(e_rep) == [2.0, 3.0]  # lower middle of an even count, never an average
    assert list(rows) == [1, 1]
    g3 = group([[1.0, 9.0], [3.0, 8.0], [2.0, 7.0]])
    _, e_rep3 = representative(g3)
    assert list(e_rep3) == [2.0, 8.0]


def test_warn_and_error_executions_never_represent():
    g = group([[1.0], [2.0], [3.0], [100.0], [101.0]], warn=[0, 0, 1, 0, 1])
    rows, e_rep = representative(g)
    assert e_rep[0] == 2.0 and rows[0] == 1  # candidates 1, 2, 100 → median 2
    g_all_warn = group([[1.0], [2.0]], warn=[1, 1])
    _, none = representative(g_all_warn)
    assert np.isnan(none[0])
    assert not MedianResidual().judge(g_all_warn, None).anomalous.any()


def test_a_truncated_execution_is_not_judged_as_a_motion():
    """A power loss cut the fourth execution: its features are not a motion's (issue 31 saw it
    reported as a 30 % current fault), so no channel of it is judged and the others are judged
    as if it were not there."""
    whole = group([[1.0, 5.0], [1.1, 5.1], [0.9, 4.9], [3.0, 0.1]])
    cut = PMGroup(
        whole.context,
        whole.channels,
        whole.pmi_idx,
        whole.iteration,
        whole.start_ms,
        whole.end_ms,
        whole.duration_ms,
        whole.n_warn,
        whole.n_error,
        np.array([False, False, False, True]),
        whole.mean,
        whole.std,
        whole.count,
        whole.minimum,
        whole.maximum,
    )
    assert MedianResidual().judge(whole, None).anomalous[3].all()
    v = MedianResidual().judge(cut, None)
    assert not v.anomalous[3].any() and np.isnan(v.details["residual"][3]).all()
    first_three = MedianResidual().judge(group([[1.0, 5.0], [1.1, 5.1], [0.9, 4.9]]), None)
    assert np.array_equal(v.details["residual"][:3], first_three.details["residual"])
    assert whole.mean[3, 0] == 3.0  # the arrays handed in are left as they were


def test_relative_residual_uses_the_floor_near_zero():
    g = group([[0.5, 0.003], [0.5, 0.004], [0.5, 0.0035], [0.5, 0.012]])
    v = MedianResidual(threshold=0.15, floors={"angle": 0.05, "current": 0.1}).judge(g, None)
    # angle residual 0.0085 over the floor 0.05 = 17 % > 15 %; without a floor it would be 243 %
    assert v.details["relative_residual"][3, 1] == pytest.approx(0.0085 / 0.05)
    assert v.anomalous[3, 1] and not v.anomalous[:3, 1].any()
    loose = MedianResidual(threshold=0.2, floors={"angle": 0.05}).judge(g, None)
    assert not loose.anomalous.any()


def test_variance_filter_top_fraction_per_channel():
    spreads = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 5.0, 6.0, 0.0]
    groups = [
        group([[10.0, 1.0], [10.0 + s, 1.0 + (s if i == 0 else 0)], [10.0 - s, 1.0]], pm_idx=i + 1) for i, s in enumerate(spreads)
    ]
    mr, vf = MedianResidual(), VarianceFilter(variance_top=0.10)
    for g in groups:
        g.results["median_residual"] = mr.judge(g, None)
    population = Population(np.array([vf.measure(g) for g in groups]))
    # σ of residuals (s, 0, -s) is s·sqrt(2/3); top 10 % of 12 groups = ceil(1.2) = 2 groups
    candidates = [bool(vf.judge(g, population).anomalous[0, 0]) for g in groups]
    assert candidates == [False] * 9 + [True, True, False]
    # channel 2 varies in the first group only: one group with σ > 0, and it is the candidate
    second = [bool(vf.judge(g, population).anomalous[0, 1]) for g in groups]
    assert second == [True] + [False] * 11
    assert vf.judge(groups[-1], population).score[0, 0] == 0.0  # σ = 0 is never a candidate


def test_variance_filter_does_not_judge_too_few_groups():
    groups = [group([[10.0], [10.0 + s], [10.0 - s]], pm_idx=i + 1) for i, s in enumerate([0.1, 2.0])]
    mr, vf = MedianResidual(), VarianceFilter()  # min_groups = 10
    for g in groups:
        g.results["median_residual"] = mr.judge(g, None)
    population = Population(np.array([vf.measure(g) for g in groups]))
    verdicts = [vf.judge(g, population) for g in groups]
    assert not any(v.anomalous.any() for v in verdicts)  # the top 10 % of two runs would be half the data
    assert all(np.isnan(v.score).all() for v in verdicts)
    for g, v in zip(groups, verdicts):
        g.results["variance_filter"] = v
        assert np.isnan(PMMethod().judge(g, None).score).all()  # so the PM method does not judge either


def test_pm_method_needs_both_a_candidate_and_a_large_residual():
    g = group([[10.0], [10.0], [10.0], [12.0]])
    g.results["median_residual"] = MedianResidual().judge(g, None)
    vf = VarianceFilter(min_groups=1)
    g.results["variance_filter"] = vf.judge(g, Population(np.array([vf.measure(g)])))
    v = PMMethod(threshold=0.15).judge(g, None)
    assert list(v.anomalous[:, 0]) == [False, False, False, True]
    assert v.score[3, 0] >= 1 > v.score[0, 0]
    strict = PMMethod(threshold=0.25).judge(g, None)
    assert not strict.anomalous.any()  # 20 % is within a 25 % tolerance (gluing, not chip assembly)


def test_pm_method_leaves_the_pose_out_as_the_paper_does_unless_asked():
    channels = [(1, "angle"), (0, "z")]
    g = make_group([[10.0, 10.0], [10.0, 10.0], [10.0, 10.0], [12.0, 12.0]], channels=channels)
    g.results["median_residual"] = MedianResidual().judge(g, None)
    vf = VarianceFilter(min_groups=1)
    g.results["variance_filter"] = vf.judge(g, Population(np.array([vf.measure(g)])))
    paper = PMMethod().judge(g, None)
    assert list(paper.anomalous[3]) == [True, False]  # the same 20 % residual on both channels
    assert np.isnan(paper.score[:, 1]).all()  # the pose is not judged, not judged normal
    with_pose = PMMethod(include_pose=True).judge(g, None)
    assert list(with_pose.anomalous[3]) == [True, True]
    with pytest.raises(ParameterError, match="include_pose"):
        PMMethod(include_pose="yes")  # type: ignore[arg-type]


def test_static_window_flags_jumps_between_consecutive_windows():
    sw = StaticWindow(window_ticks=4, threshold=0.15, floors={"current": 0.1})
    t = np.arange(0, 400, 10, dtype=np.int64)  # 40 samples, windows of 40 ms
    v = np.ones(40)
    v[20:24] = 2.0  # window 5 jumps up, window 6 comes back down
    state = {"tick_ms": 10}
    intervals = sw.feed(t, v, state, 2, "current")
    assert [(i.start_ms, i.end_ms) for i in intervals] == [(200, 280)]
    assert intervals[0].score == pytest.approx(1.0)
    # a gap: no comparison across it
    gap_state = {"tick_ms": 10}
    t2 = np.concatenate([np.arange(0, 40, 10), np.arange(400, 440, 10), np.arange(440, 480, 10)])
    v2 = np.concatenate([np.ones(4), np.full(4, 5.0), np.full(4, 5.0)])
    assert sw.feed(t2, v2, gap_state, 2, "current") == []


@pytest.mark.parametrize("sizes", [[1], [3], [7, 1, 13], [40, 1, 2], [500]])
def test_static_window_finds_the_same_intervals_however_the_stream_is_cut(sizes):
    sw = StaticWindow(window_ticks=4, threshold=0.15, floors={"current": 0.1})
    rng = np.random.default_rng(5)
    t = np.cumsum(rng.choice([10, 10, 10, 30, 90], 500)).astype(np.int64)  # gaps now and then
    v = 1.0 + (rng.random(500) < 0.05) * rng.uniform(0.5, 2.0, 500)
    whole = {"tick_ms": 10}
    expected = sw.feed(t, v, whole, 2, "current")
    state, got, at, k = {"tick_ms": 10}, [], 0, 0
    while at < len(t):
        n = sizes[k % len(sizes)]
        got += sw.feed(t[at : at + n], v[at : at + n], state, 2, "current")
        at, k = at + n, k + 1
    assert expected and got == expected and state == whole


def _engine_executions(n_groups=12, per_group=6, seed=0):
    rng = np.random.default_rng(seed)
    out = []
    pmi = 0
    for g in range(1, n_groups + 1):
        base = rng.uniform(0.5, 2.0, 2)
        for k in range(per_group):
            pmi += 1
            mean = base * (1 + rng.normal(0, 0.03, 2))
            if rng.random() < 0.1:
                mean = mean * 1.4
            row = {
                "pmi_idx": pmi,
                "pm_idx": g,
                "pm_id": g,
                "motion_id": g,
                "program_id": 1,
                "program_idx": (g - 1) // 3 + 1,
                "boot_idx": 1,
                "iteration": k + 1,
                "start_ms": pmi * 1000,
                "end_ms": pmi * 1000 + 500,
                "duration_ms": 500,
                "n_warn": int(rng.random() < 0.1),
                "n_error": 0,
                "truncated": False,
            }
            out.append(
                Execution(
                    row,
                    np.array([0, 1], np.int32),
                    np.array([50.0, 50.0]),
                    mean,
                    mean * 0.01,
                    mean,
                    mean,
                    mean * 0.001,
                    np.repeat(mean[:, None], 4, axis=1),
                )
            )
    return out


def _new_engine():
    engine = DetectionEngine("1", [PMMethod(), VarianceFilter(), MedianResidual()])
    engine.set_channels(CHANNELS)
    return engine


def test_engine_incremental_runs_end_where_a_batch_run_does():
    executions = _engine_executions()
    batch = _new_engine()
    batch.add_executions(executions)
    batch.run()
    for order_seed in range(3):
        live = _new_engine()
        order = np.random.default_rng(order_seed).permutation(len(executions))
        for i in order:
            live.add_executions([executions[i]])
            live.run()
        assert live.verdicts == batch.verdicts
    assert any(a for a, _ in batch.verdicts.values())


def test_engine_reports_each_verdict_change_once():
    engine = _new_engine()
    executions = _engine_executions(n_groups=4)
    engine.add_executions(executions[:10])
    first = engine.run()
    assert {(c.detector, c.pmi_idx) for c in first} == {
        (d, e.row["pmi_idx"]) for d in ("median_residual", "variance_filter", "pm_method") for e in executions[:10]
    }
    assert engine.run() == []  # nothing new
    engine.add_executions(executions[10:])
    later = engine.run()
    assert {c.pmi_idx for c in later} >= {e.row["pmi_idx"] for e in executions[10:]}


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(0, 2**32 - 1), st.lists(st.integers(1, 399), max_size=6, unique=True))
def test_static_window_gives_the_same_intervals_for_any_chunking(seed, cuts):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.choice(np.arange(0, 40_000, 10), 400, replace=False)).astype(np.int64)  # gaps included
    v = 1 + np.cumsum(rng.normal(0, 0.2, 400))
    whole = StaticWindow(window_ticks=4, threshold=0.15).feed(t, v, {"tick_ms": 10}, 1, "current")
    sw, state, parts = StaticWindow(window_ticks=4, threshold=0.15), {"tick_ms": 10}, []
    for lo, hi in zip([0, *sorted(cuts)], [*sorted(cuts), 400]):
        parts += sw.feed(t[lo:hi], v[lo:hi], state, 1, "current")
    assert whole and [(i.start_ms, i.end_ms, i.score) for i in parts] == [(i.start_ms, i.end_ms, i.score) for i in whole]


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.lists(st.integers(0, 7), min_size=1, max_size=3), st.integers(0, 2), st.floats(0, 1), st.integers(0, 2**32 - 1))
def test_nan_median_is_numpys_nanmedian(shape, axis, nan_share, seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=shape).round(1)  # ties included
    a[rng.random(a.shape) < nan_share] = np.nan
    axis %= a.ndim
    with quiet_nan():
        want = np.nanmedian(a, axis=axis) if a.shape[axis] else np.full(np.delete(a.shape, axis), np.nan)
        assert np.array_equal(nan_median(a, axis=axis), want, equal_nan=True)
