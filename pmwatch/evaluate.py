"""Evaluation of verdicts against a truth file (docs/truth.md): the paper's figures, per detector.

- PMI level: precision, recall and F1 of "this execution is anomalous" (on any channel).
- Program-run level: accuracy of "this run had a faulty execution" (the paper's 92.6 %).
- False-positive intervals: per channel (joint × parameter), the time spans a detector flagged
  (an anomalous execution, or a stream detector's windows), merged where they touch, that
  overlap no faulty execution (the paper reports the static window with 27.3 % more of them
  than the PM method). A detector that judges whole executions counts them as one channel.
- AUROC of each detector's per-execution score for faulty against normal executions (the
  probability that a faulty execution scores higher than a normal one; ties count half), over
  the executions the detector judged (a score that is NaN was not judged).
- Recall per fault type, and the anomaly rate per joint × parameter × program (Table 2).

A stream detector, which knows no executions, flags an execution when one of its intervals
overlaps it.
"""

from __future__ import annotations

from collections import defaultdict
from typing import Any

import numpy as np

from pmwatch.results import DeviceResults
from pmwatch.timebase import parse_iso_ms


def _merge(spans: list[tuple[int, int]]) -> list[tuple[int, int]]:
    out: list[tuple[int, int]] = []
    for a, b in sorted(spans):
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def _overlaps(span: tuple[int, int], others: np.ndarray) -> bool:
    if len(others) == 0:
        return False
    return bool(((others[:, 0] < span[1]) & (others[:, 1] > span[0])).any())


def auroc(faulty: np.ndarray, normal: np.ndarray) -> float | None:
    """P(a faulty score > a normal score), ties counting half (the Mann–Whitney statistic)."""
    if len(faulty) == 0 or len(normal) == 0:
        return None
    values = np.concatenate([faulty, normal])
    order = np.argsort(values, kind="mergesort")
    ranks = np.empty(len(values))
    sorted_values = values[order]
    # average ranks over ties
    starts = np.flatnonzero(np.concatenate([[True], sorted_values[1:] != sorted_values[:-1]]))
    ends = np.concatenate([starts[1:], [len(values)]])
    for a, b in zip(starts, ends):
        ranks[order[a:b]] = (a + b + 1) / 2.0
    u = ranks[: len(faulty)].sum() - len(faulty) * (len(faulty) + 1) / 2.0
    return float(u / (len(faulty) * len(normal)))


def device_report(found: DeviceResults, truth: dict[str, Any]) -> dict[str, Any]:
    """Every detector's figures for one device against its truth entry."""
    pmis = found.executions()
    verdicts = found.verdicts()
    faulty = {f["pmi_idx"] for f in truth["faults"]}
    fault_kind = {f["pmi_idx"]: f["fault"] for f in truth["faults"]}
    faulty_spans = np.array(
        [(parse_iso_ms(f["start"]), parse_iso_ms(f["end"])) for f in truth["faults"]], dtype=np.int64
    ).reshape(-1, 2)
    run_of = {p: row["program_idx"] for p, row in pmis.items()}
    truth_runs = {r["program_idx"]: r["faulty"] for r in truth["program_runs"]}

    flagged: dict[str, set[int]] = defaultdict(set)
    spans: dict[str, dict[object, list[tuple[int, int]]]] = defaultdict(lambda: defaultdict(list))
    for (detector, pmi), (anomalous, _) in verdicts.items():
        if anomalous and pmi in pmis:
            flagged[detector].add(pmi)
    for detector, group, verdict in found.judged_groups():
        cells = np.argwhere(verdict.anomalous) if verdict.per_channel else [(i, None) for i in np.flatnonzero(verdict.anomalous)]
        for i, c in cells:
            spans[detector][None if c is None else int(c)].append((int(group.start_ms[i]), int(group.end_ms[i])))
    pmi_spans = np.array([(r["start_ms"], r["end_ms"]) for r in pmis.values()], dtype=np.int64).reshape(-1, 2)
    pmi_ids = np.array(list(pmis), dtype=np.int64)
    for interval in found.intervals():
        start, end = interval["start_ms"], interval["end_ms"]
        spans[interval["detector"]][(interval["joint"], interval["parameter"])].append((start, end))
        hit = (pmi_spans[:, 0] < end) & (pmi_spans[:, 1] > start) if len(pmi_spans) else np.zeros(0, bool)
        flagged[interval["detector"]].update(int(p) for p in pmi_ids[hit])

    normal = len(set(pmis) - faulty)  # the false-alarm rate: flagged normal PMIs of these
    report: dict[str, Any] = {
        "device": found.device,
        "pmis": len(pmis),
        "faulty_pmis": len(faulty & set(pmis)),
        "program_runs": len(truth_runs),
        "faulty_runs": sum(truth_runs.values()),
        "detectors": {},
    }
    for name in found.detectors():
        hits = flagged.get(name, set())
        tp, fp, fn = len(hits & faulty), len(hits - faulty), len((faulty & set(pmis)) - hits)
        precision = tp / (tp + fp) if tp + fp else 0.0
        recall = tp / (tp + fn) if tp + fn else 0.0
        f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
        predicted_runs = {run_of[p] for p in hits if p in run_of}
        correct = sum((run in predicted_runs) == bad for run, bad in truth_runs.items())
        merged = [m for per_channel in spans.get(name, {}).values() for m in _merge(per_channel)]
        false_intervals = sum(not _overlaps(s, faulty_spans) for s in merged)
        by_kind: dict[str, list[int]] = defaultdict(lambda: [0, 0])
        for p, kind in fault_kind.items():
            by_kind[kind][1] += 1
            by_kind[kind][0] += p in hits
        scored = [
            (pmi, score) for (det, pmi), (_, score) in verdicts.items() if det == name and pmi in pmis and score is not None
        ]
        area = auroc(np.array([s for p, s in scored if p in faulty]), np.array([s for p, s in scored if p not in faulty]))
        report["detectors"][name] = {
            "precision": precision,
            "recall": recall,
            "f1": f1,
            "tp": tp,
            "fp": fp,
            "fn": fn,
            "auroc": area,
            "judged": len(scored),
            "run_accuracy": correct / len(truth_runs) if truth_runs else 0.0,
            "false_alarm_rate": fp / normal if normal else 0.0,
            "intervals": len(merged),
            "false_positive_intervals": false_intervals,
            "recall_by_fault": {k: {"caught": v[0], "faults": v[1], "recall": v[0] / v[1]} for k, v in sorted(by_kind.items())},
        }
    pm = report["detectors"].get("pm_method")
    static = report["detectors"].get("static_window")
    if pm and static:
        report["static_window_fp_ratio"] = (
            static["false_positive_intervals"] / pm["false_positive_intervals"] if pm["false_positive_intervals"] else None
        )
    return report
