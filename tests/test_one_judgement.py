"""One judgement: the same logs give the same verdict for every execution through ``--once``
(which settles runs), ``--once --scores`` and ``evaluate`` (which judge the whole log, as the
paper does) and ``trace`` (docs/evaluation.md, "Settling against the paper's whole-log filter")."""

from __future__ import annotations

import json

from helpers import in_process


def pmwatch(*argv: str) -> str:
    return in_process(*argv)[1]


def test_once_evaluate_and_trace_give_every_execution_the_same_verdict(three_days, tmp_path):
    logs, truth = three_days
    settled = json.loads(pmwatch(str(logs), "--once", "--json", "--all", "--all-detectors", "--store", str(tmp_path / "a")))
    assert len({r["program_idx"] for r in truth["program_runs"]}) > 20  # runs settle (settle_after_runs 20)
    whole = json.loads(pmwatch(str(logs), "--once", "--json", "--scores", "--store", str(tmp_path / "b")))
    per_pmi = {(a["detector"], a["pmi_idx"]) for a in settled["anomalies"] if a.get("pmi_idx") is not None}
    judged = {(s["detector"], s["pmi_idx"]) for s in whole["scores"] if s["anomalous"] and s["detector"] != "variance_filter"}
    assert per_pmi and per_pmi == judged
    evaluation = json.loads(pmwatch("evaluate", str(logs), "--json", "--store", str(tmp_path / "b")))["evaluation"][0]
    for name, figures in evaluation["detectors"].items():
        if name not in ("variance_filter", "static_window"):
            assert figures["tp"] + figures["fp"] == sum(d == name for d, _ in per_pmi), name
    for detector, pmi in sorted(per_pmi)[:: max(1, len(per_pmi) // 4)]:  # a sample: each trace is a run
        chain = json.loads(pmwatch("trace", str(logs), str(pmi), "--json", "--store", str(tmp_path / "b")))
        assert chain["verdicts"][detector]["anomalous"] is True, (detector, pmi)
