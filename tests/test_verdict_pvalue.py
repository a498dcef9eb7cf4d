"""The combined verdict's default rule: Bonferroni over the components' tail probabilities, and
consequences linked to their causes."""

from __future__ import annotations

import numpy as np
import pytest

from pmwatch.detect import Population, Verdicts
from pmwatch.detectors.feature_residual import FeatureResidual
from pmwatch.detectors.verdict import Verdict
from pmwatch.testing import make_group

pytestmark = pytest.mark.unit

BINS = 32


def scored(scores: np.ndarray):
    """A group whose two components gave ``scores`` (n × 2, over their cuts of 1)."""
    g = make_group(np.ones((len(scores), 1)))
    for k, name in enumerate(("a", "b")):
        g.results[name] = Verdicts(scores[:, k], scores[:, k] > 1, cut=1.0)
    return g


def judged(det: Verdict, groups):
    population = Population(np.vstack([det.measure(g) for g in groups]))
    return [det.judge(g, population) for g in groups]


def test_holds_its_false_alarm_rate_on_normal_executions():
    rng = np.random.default_rng(5)
    groups = [scored(np.exp(rng.normal(-1.0, 0.6, (20, 2)))) for _ in range(200)]
    det = Verdict(components=["a", "b"], false_alarm=0.01)
    flagged = sum(v.anomalous.sum() for v in judged(det, groups))
    assert flagged <= 0.01 * 20 * 200
    assert all(np.isfinite(v.score).all() and (v.details["p_value"] <= 1).all() for v in judged(det, groups))


def test_flags_a_score_far_beyond_the_normal_body_and_names_its_component():
    rng = np.random.default_rng(6)
    normal = np.exp(rng.normal(-1.0, 0.6, (40, 2)))
    normal[7, 1] = 30.0
    det = Verdict(components=["a", "b"])
    (v,) = judged(det, [scored(normal)])
    assert np.flatnonzero(v.anomalous).tolist() == [7]
    assert v.details["reason"][7] == 1 and v.details["p_value"][7] <= 0.01


def test_a_component_without_spread_among_normal_executions_keeps_its_own_cut():
    scores = np.zeros((30, 2))
    scores[:, 1] = np.linspace(0.1, 0.9, 30)
    scores[4, 0] = 1.5  # a duration off where every normal one is exact
    (v,) = judged(Verdict(components=["a", "b"]), [scored(scores)])
    assert np.flatnonzero(v.anomalous).tolist() == [4]


def ramp_group(starts, ends, first_pmi):
    """Executions of one angle channel ramping from each start to each end."""
    s = np.linspace(0.0, 1.0, BINS)
    rng = np.random.default_rng(first_pmi)
    curves = np.array([a + (b - a) * s + rng.normal(0, 1e-4, BINS) for a, b in zip(starts, ends)])
    g = make_group(curves.mean(axis=1)[:, None], channels=[(1, "angle")], count=np.full((len(starts), 1), 320.0))
    g.profile = curves[:, None, :].astype(np.float32)
    g.rough = np.full((len(starts), 1), 2e-4)
    g.pmi_idx = np.arange(first_pmi, first_pmi + 2 * len(starts), 2)
    g.results["feature_residual"] = FeatureResidual().judge(g, None)
    return g


def test_an_execution_that_starts_where_a_faulty_one_ended_follows_it():
    # moves 0 → 1 (PMI 1, 3, 5 …) and back 1 → 0 (PMI 2, 4, 6 …); PMI 7 stops at 0.4, so PMI 8 starts there
    n = 30
    ends = [1.0] * n
    ends[3] = 0.4
    out = ramp_group([0.0] * n, ends, 1)
    starts = [1.0] * n
    starts[3] = 0.4
    back = ramp_group(starts, [0.0] * n, 2)
    det = Verdict(components=["feature_residual"])
    v_out, v_back = judged(det, [out, back])
    assert np.flatnonzero(v_out.anomalous).tolist() == [3] and v_out.details["follows_pmi"][3] == -1
    assert np.flatnonzero(v_back.anomalous).tolist() == [3]
    assert np.flatnonzero(v_back.details["follows_pmi"] >= 0).tolist() == [3] and v_back.details["follows_pmi"][3] == 7


def test_an_offset_start_not_where_the_faulty_one_ended_is_no_consequence():
    n = 30
    ends = [1.0] * n
    ends[3] = 0.4
    out = ramp_group([0.0] * n, ends, 1)
    starts = [1.0] * n
    starts[3] = 1.3  # off its start, but not where PMI 7 ended
    back = ramp_group(starts, [0.0] * n, 2)
    _, v_back = judged(Verdict(components=["feature_residual"]), [out, back])
    assert v_back.anomalous[3] and v_back.details["follows_pmi"][3] == -1


def test_a_kept_component_flags_at_its_own_cut_so_the_operators_threshold_still_counts():
    scores = np.column_stack([np.linspace(0.1, 0.9, 30), np.linspace(0.1, 0.9, 30)])
    scores[12, 0] = 1.2  # over the kept component's cut, in the tail the body allows
    (plain,) = judged(Verdict(components=["a", "b"], keep=[]), [scored(scores)])
    (kept,) = judged(Verdict(components=["a", "b"], keep=["a"]), [scored(scores)])
    assert not plain.anomalous.any()
    assert np.flatnonzero(kept.anomalous).tolist() == [12] and kept.score[12] > kept.cut


def test_a_consequence_names_its_cause_in_the_report_and_the_trace(three_days, tmp_path):
    import json

    from helpers import in_process

    logs, truth = three_days  # its interruptions leave the next motion off its start pose

    def run(*argv: str) -> str:
        return in_process(*argv, "--store", str(tmp_path / "s"))[1]

    doc = json.loads(run(str(logs), "--once", "--json", "--all"))
    anomalous = {a["pmi_idx"]: a for a in doc["anomalies"]}
    linked = {a["pmi_idx"]: a["follows_pmi"] for a in doc["anomalies"] if "follows_pmi" in a}
    consequences_of_truth = {f["pmi_idx"] for f in truth["faults"] if f.get("cause")}
    assert consequences_of_truth and consequences_of_truth <= set(linked)  # every one the simulator made
    for pmi, cause in linked.items():
        assert cause in anomalous and 1 <= pmi - cause <= 3
        assert anomalous[cause]["program_idx"] == anomalous[pmi]["program_idx"]
        assert all("follows_pmi" not in r for r in anomalous[pmi]["reasons"])
    pmi, cause = next(iter(linked.items()))
    assert f"follows PMI {cause}" in run(str(logs), "--once", "--all")
    assert f"follows PMI {cause}" in run("trace", str(logs), str(pmi))
