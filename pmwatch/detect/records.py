"""Detection's records of the PM groups in memory: anomaly and variance rows, a combined
verdict's reasons, and anomaly records traced to the execution, motion command, program and boot
behind them. The pipeline keeps these of groups as they settle; ``pmwatch.results`` adds what
settled groups left and answers the outputs.

An anomaly names its PMI_idx, PM_idx, PM_id, motion_id with its command, program_id with name and
version, program_idx, boot_idx, joint and parameter, E_PMI, E_rep and the representative's
PMI_idx, the residual and relative residual, the detector and its score, the start and end (ISO
8601 UTC and device ticks), and the WARN/ERROR events inside it or within the fault window.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.roles import of_role
from pmwatch.tables import LEVEL_NAMES, rows_to_table
from pmwatch.timebase import iso_utc_many

#: the figures of an anomaly row a detector's details may give
DETAIL_FIELDS = ("e_pmi", "e_rep", "rep_pmi_idx", "residual", "relative_residual")


def finite(x: Any) -> float | None:
    """``x`` as a float, None if it is NaN or infinite (JSON has neither)."""
    x = float(x)
    return None if np.isnan(x) or np.isinf(x) else x


def settled_anomaly_table(engine: DetectionEngine, groups: list[int]) -> pa.Table:
    """What the anomalies of ``groups`` leave when they settle: their rows with, for a combined
    verdict's, its reasons as JSON (see :class:`DetectionEngine`)."""
    rows = [
        dict(row, reasons=None if (found := why(engine, row)) is None else json.dumps(found))
        for row in anomaly_rows(engine, groups)
    ]
    return rows_to_table("settled_anomalies", engine.device, rows)


def anomaly_rows(engine: DetectionEngine, groups: list[int], detectors: set[str] | None = None) -> list[dict[str, Any]]:
    """The current anomalies of the PM detectors (of ``detectors`` only, if given) in the groups
    ``groups`` in memory, as rows of the ``anomalies`` table (times in ms)."""
    rows: list[dict[str, Any]] = []
    wanted = set(groups)
    for det in engine.detectors:
        if detectors is not None and det.name not in detectors:
            continue
        for g, verdict in sorted(engine.results[det.name].items()):
            if not verdict.anomalous.any() or g not in wanted:
                continue
            ctx = engine.context(g)
            pmi_idx, start_ms, end_ms = engine.outline(g)
            hits = np.argwhere(verdict.anomalous) if verdict.per_channel else [(i, -1) for i in np.flatnonzero(verdict.anomalous)]
            for i, c in hits:
                i, c = int(i), int(c)
                joint, parameter = engine.channels[c] if c >= 0 else (None, None)
                details = {
                    k: (finite(v[i, c]) if c >= 0 else finite(v[i])) for k, v in verdict.details.items() if k in DETAIL_FIELDS
                }
                rep = details.get("rep_pmi_idx")
                rows.append(
                    {
                        "detector": det.name,
                        "pmi_idx": int(pmi_idx[i]),
                        "pm_idx": g,
                        "pm_id": ctx.pm_id,
                        "motion_id": ctx.motion_id,
                        "program_id": ctx.program_id,
                        "program_idx": ctx.program_idx,
                        "boot_idx": ctx.boot_idx,
                        "joint": joint,
                        "parameter": parameter,
                        "score": finite(verdict.score[i, c] if c >= 0 else verdict.score[i]),
                        "e_pmi": details.get("e_pmi"),
                        "e_rep": details.get("e_rep"),
                        "rep_pmi_idx": int(rep) if rep is not None and rep >= 0 else None,
                        "residual": details.get("residual"),
                        "relative_residual": details.get("relative_residual"),
                        "start_ms": int(start_ms[i]),
                        "end_ms": int(end_ms[i]),
                    }
                )
    return rows


def variance_rows(engine: DetectionEngine, groups: list[int]) -> list[dict[str, Any]]:
    """Per PM_idx of ``groups`` in memory and channel: σ of the residuals and whether it is a
    candidate, as the run's filter (``role = "filter"``, the paper's variance filter) says."""
    filters = of_role(engine.detectors, "filter")
    results = engine.results.get(filters[0], {}) if filters else {}
    rows: list[dict[str, Any]] = []
    wanted = set(groups)
    for g, verdict in sorted(results.items()):
        if len(verdict.score) == 0 or "sigma" not in verdict.details or g not in wanted:
            continue
        ctx = engine.context(g)
        sigma, candidate = (
            verdict.details["sigma"][0].tolist(),
            verdict.anomalous[0].tolist(),
        )  # Python numbers: a row is made at a time
        for (joint, parameter), s, a in zip(engine.channels, sigma, candidate):
            if s != s:  # NaN
                continue
            rows.append(
                {
                    "pm_idx": g,
                    "pm_id": ctx.pm_id,
                    "program_idx": ctx.program_idx,
                    "joint": joint,
                    "parameter": parameter,
                    "sigma": float(s),
                    "candidate": bool(a),
                    "n_pmis": len(verdict.score),
                }
            )
    return rows


def events_near_each(
    engine: DetectionEngine, spans: list[tuple[int, int, int | None]], before_ms: int, after_ms: int
) -> list[list[dict[str, Any]]]:
    """The WARN/ERROR events inside each (start_ms, end_ms, pmi_idx) of ``spans`` or within the
    fault window around it, in the events' order,
    found by bisection in the events sorted by time (a report's thousands of anomalies each
    compared every event before)."""
    times, pmis = engine.event_index()
    if not len(times) or not spans:
        return [[] for _ in spans]
    order = np.argsort(times, kind="stable")
    bounds = np.array([(start - before_ms, end + after_ms) for start, end, _ in spans], np.int64)
    first, last = (np.searchsorted(times[order], bounds[:, k]).tolist() for k in (0, 1))
    of_pmi: dict[int, list[int]] = {}
    for at in np.flatnonzero(pmis >= 0).tolist():
        of_pmi.setdefault(int(pmis[at]), []).append(at)
    found = []  # per span: the events near it, and those inside it
    for (_, _, pmi_idx), lo, hi in zip(spans, first, last):
        inside = of_pmi.get(pmi_idx, []) if pmi_idx is not None else []
        found.append((sorted({*order[lo:hi].tolist(), *inside}), inside))
    needed = sorted({at for near, _ in found for at in near})
    made = {at: _event_record(engine.events[at], time) for at, time in zip(needed, iso_utc_many(times[needed]))}
    return [[dict(made[at], inside=at in inside) for at in near] for near, inside in found]


def _event_record(e: dict[str, Any], time: str) -> dict[str, Any]:
    return {
        "event_idx": e["event_idx"],
        "time": time,
        "level": LEVEL_NAMES.get(e["level"], str(e["level"])),
        "identifier": e["identifier"],
        "message": e["message"],
        "pmi_idx": e.get("pmi_idx"),
    }


def reasons(engine: DetectionEngine, pm_idx: int, pmi_idx: int) -> list[dict[str, Any]]:
    """The components behind a combined verdict for one execution: each anomalous detector with
    its score over its cut and, for a per-channel one, its strongest channel and its figures; and,
    when the verdict found the execution to be the consequence of an earlier one's fault, an entry
    of the verdict itself with ``follows_pmi`` (see :func:`follows`)."""
    i = int(np.flatnonzero(engine.outline(pm_idx)[0] == pmi_idx)[0])
    combined = [d for d in engine.detectors if d.role == "verdict" and pm_idx in engine.results[d.name]]
    names = list(combined[0].requires) if combined else [d.name for d in engine.detectors if d.role != "verdict"]
    out = []
    if combined:
        cause = engine.results[combined[0].name][pm_idx].details.get("follows_pmi")
        if cause is not None and cause.ndim == 1 and cause[i] >= 0:
            out.append({"detector": combined[0].name, "follows_pmi": int(cause[i])})
    for name in names:
        v = engine.results[name].get(pm_idx)
        if v is None or not v.pmi_anomalous()[i]:
            continue
        entry: dict[str, Any] = {
            "detector": name,
            "score": finite(v.pmi_score()[i]),
            "over_cut": finite(v.pmi_score()[i] / v.cut) if v.cut else None,
        }
        if v.per_channel:
            scores = np.where(v.anomalous[i], np.nan_to_num(v.score[i], nan=-np.inf), -np.inf)
            c = int(np.argmax(scores))
            entry["joint"], entry["parameter"] = engine.channels[c]
            for k, arr in v.details.items():
                if arr.ndim == 2:
                    value = finite(arr[i, c])
                    entry[k] = int(value) if k == "rep_pmi_idx" and value is not None else value
        else:
            entry.update({k: finite(arr[i]) for k, arr in v.details.items() if arr.ndim == 1 and k not in ("reason", "channel")})
            c = (
                int(v.details["channel"][i]) if "channel" in v.details else -1
            )  # a whole-execution score may name its strongest channel
            if c >= 0:
                entry["joint"], entry["parameter"] = engine.channels[c]
        out.append(entry)
    return out


def follows(reasons_of: list[dict[str, Any]]) -> int | None:
    """The PMI_idx whose fault an execution's deviation follows from, if its verdict found one."""
    return next((int(r["follows_pmi"]) for r in reasons_of if r.get("follows_pmi") is not None), None)


def why(engine: DetectionEngine, row: dict[str, Any]) -> list[dict[str, Any]] | None:
    """The reasons behind a whole-execution combined verdict's anomaly row (None for others)."""
    combined = row["joint"] is None and row["detector"] in of_role(engine.detectors, "verdict")
    return reasons(engine, row["pm_idx"], row["pmi_idx"]) if combined else None


def group_anomaly_records(
    engine: DetectionEngine, groups: set[int], before_ms: int, after_ms: int, detectors: set[str] | None = None
) -> list[dict[str, Any]]:
    """:func:`anomaly_records` of the anomalies of ``groups`` in memory."""
    live = sorted(groups & engine.groups.keys())
    return anomaly_records(
        engine, [(row, why(engine, row)) for row in anomaly_rows(engine, live, detectors)], before_ms, after_ms
    )


def anomaly_records(
    engine: DetectionEngine, found: list[tuple[dict[str, Any], list[dict[str, Any]] | None]], before_ms: int, after_ms: int
) -> list[dict[str, Any]]:
    """Anomalies for JSON output: rows of the ``anomalies`` table with, for a combined verdict's,
    its reasons (as ``found`` pairs them) made records with names, ISO times, ticks and nearby
    events. A combined verdict's anomaly lists its ``reasons`` and takes channel and figures
    from the strongest per-channel one."""
    out = []
    tick = engine.tick_ms
    events = events_near_each(engine, [(row["start_ms"], row["end_ms"], row["pmi_idx"]) for row, _ in found], before_ms, after_ms)
    starts, ends = iso_utc_many([row["start_ms"] for row, _ in found]), iso_utc_many([row["end_ms"] for row, _ in found])
    for (row, reasons_of), near, start, end in zip(found, events, starts, ends):
        if reasons_of is not None:
            cause = follows(reasons_of)
            reasons_of = [r for r in reasons_of if "follows_pmi" not in r]
            row = dict(row, reasons=reasons_of, **({"follows_pmi": cause} if cause is not None else {}))
            per_channel = [r for r in reasons_of if "joint" in r]
            if per_channel:
                top = max(per_channel, key=lambda r: r["over_cut"] or 0)
                row.update(
                    {
                        k: top.get(k)
                        for k in ("joint", "parameter", "e_pmi", "e_rep", "rep_pmi_idx", "residual", "relative_residual")
                    }
                )
        program, version = engine.programs.get(row["program_id"], ("", ""))
        motion, command = engine.motions.get(row["motion_id"], ("", ""))
        out.append(
            {
                "device": engine.device,
                **row,
                "program": program,
                "version": version,
                "motion": motion,
                "command": command,
                "start": start,
                "end": end,
                "start_tick": row["start_ms"] // tick,
                "end_tick": row["end_ms"] // tick,
                "events": near,
            }
        )
    return out
