"""The traceback of one execution: every verdict traced to the execution, motion command,
program and boot behind it, with the events near it (paper Fig. 27)."""

from __future__ import annotations

from typing import Any

import numpy as np

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.records import DETAIL_FIELDS, events_near_each, finite, reasons
from pmwatch.detect.roles import of_role
from pmwatch.timebase import iso_utc


def events_near(
    engine: DetectionEngine, start_ms: int, end_ms: int, before_ms: int, after_ms: int, pmi_idx: int | None = None
) -> list[dict[str, Any]]:
    """WARN/ERROR events inside the execution or within the fault window around it."""
    return events_near_each(engine, [(start_ms, end_ms, pmi_idx)], before_ms, after_ms)[0]


def trace(engine: DetectionEngine, pmi_idx: int, before_ms: int, after_ms: int) -> dict[str, Any] | None:
    """The whole chain of one PMI (paper Fig. 27): index, names, every channel's E_PMI and E_rep,
    each detector's verdict, the reasons behind an anomalous one, and the events near it."""
    g = engine.pm_idx_of(pmi_idx)
    if g is None:
        return None
    group = engine.group(g)
    i = int(np.flatnonzero(group.pmi_idx == pmi_idx)[0])
    ctx = group.context
    channels = []
    filters = set(of_role(engine.detectors, "filter"))
    for c, (joint, parameter) in enumerate(group.channels):
        if np.isnan(group.mean[i, c]):
            continue
        entry: dict[str, Any] = {
            "joint": joint,
            "parameter": parameter,
            "e_pmi": finite(group.mean[i, c]),
            "samples": int(group.count[i, c]),
            "flagged": False,
        }
        for name, verdict in group.results.items():
            if not verdict.per_channel:
                continue
            entry[name] = {"score": finite(verdict.score[i, c]), "anomalous": bool(verdict.anomalous[i, c])}
            entry["flagged"] |= name not in filters and entry[name]["anomalous"]  # a filter's candidate is not an anomaly
            for k in DETAIL_FIELDS:
                if k in verdict.details and k not in entry:
                    v = finite(verdict.details[k][i, c])
                    entry[k] = int(v) if k == "rep_pmi_idx" and v is not None else v
        channels.append(entry)
    verdicts = {
        name: {"score": finite(v.pmi_score()[i]), "anomalous": bool(v.pmi_anomalous()[i])} for name, v in group.results.items()
    }
    start, end = int(group.start_ms[i]), int(group.end_ms[i])
    return {
        "device": engine.device,
        "pmi_idx": pmi_idx,
        "pm_idx": g,
        "pm_id": ctx.pm_id,
        "motion_id": ctx.motion_id,
        "motion": ctx.motion,
        "command": ctx.command,
        "program_id": ctx.program_id,
        "program": ctx.program,
        "version": ctx.version,
        "program_idx": ctx.program_idx,
        "boot_idx": ctx.boot_idx,
        "iteration": int(group.iteration[i]),
        "executions_in_pm_idx": len(group),
        "start": iso_utc(start),
        "end": iso_utc(end),
        "start_tick": start // engine.tick_ms,
        "end_tick": end // engine.tick_ms,
        "duration_ms": int(group.duration_ms[i]),
        "truncated": bool(group.truncated[i]),
        "n_warn": int(group.n_warn[i]),
        "n_error": int(group.n_error[i]),
        "verdicts": verdicts,
        "reasons": reasons(engine, g, pmi_idx) if g in engine.groups else [],
        "channels": channels,
        "events": events_near(engine, start, end, before_ms, after_ms, pmi_idx),
    }
