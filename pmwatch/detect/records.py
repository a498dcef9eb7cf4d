"""Tracebacks: every verdict traced to the execution, motion command, program and boot behind it.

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
import pyarrow.compute as pc

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.roles import of_role
from pmwatch.tables import LEVEL_NAMES, rows_to_table, table_rows
from pmwatch.timebase import iso_utc, iso_utc_many

_DETAIL_FIELDS = ("e_pmi", "e_rep", "rep_pmi_idx", "residual", "relative_residual")


def _num(x: Any) -> float | None:
    x = float(x)
    return None if np.isnan(x) or np.isinf(x) else x


def settled_anomalies(
    engine: DetectionEngine, groups: set[int] | None = None, detectors: set[str] | None = None
) -> list[tuple[dict[str, Any], list | None]]:
    """The anomalies settled groups left (of ``groups`` and ``detectors`` only, if given): each
    row of the ``anomalies`` table (times in ms) and, for a combined verdict's, its reasons."""
    table = engine.settled["anomalies"].table()
    if groups is not None:
        table = table.filter(pc.is_in(table["pm_idx"], value_set=pa.array(sorted(groups), pa.int32())))
    if detectors is not None:
        table = table.filter(pc.is_in(table["detector"], value_set=pa.array(sorted(detectors), pa.string())))
    return settled_anomalies_of(table)


def settled_anomalies_of(table: pa.Table) -> list[tuple[dict[str, Any], list | None]]:
    """Rows of a ``settled_anomalies`` table: (the anomalies row, its reasons or None)."""
    out = []
    for row in table_rows(table):
        why = row.pop("reasons")
        out.append((row, None if why is None else json.loads(why)))
    return out


def settled_anomaly_table(engine: DetectionEngine, groups: list[int]) -> pa.Table:
    """What the anomalies of ``groups`` leave when they settle: their rows with, for a combined
    verdict's, its reasons as JSON (see :meth:`DetectionEngine.run`)."""
    rows = [
        dict(row, reasons=None if (why := _why(engine, row)) is None else json.dumps(why)) for row in anomaly_rows(engine, groups)
    ]
    return rows_to_table("settled_anomalies", engine.device, rows)


def anomaly_table(engine: DetectionEngine) -> pa.Table:
    """The ``anomalies`` table: the rows settled groups left, then those of the groups in memory."""
    settled = engine.settled["anomalies"].table().drop_columns(["reasons"])
    live = rows_to_table("anomalies", engine.device, anomaly_rows(engine, sorted(engine.groups)))
    return pa.concat_tables([settled, live])


def variance_table(engine: DetectionEngine) -> pa.Table:
    """The ``pm_variance`` table: settled PM_idx first, then those in memory."""
    live = rows_to_table("pm_variance", engine.device, variance_rows(engine, groups=sorted(engine.groups)))
    return pa.concat_tables([engine.settled["variance"].table(), live])


def variance_texts(engine: DetectionEngine, stored: pa.Table, table: pa.Table) -> pa.ChunkedArray:
    """The report texts of ``table``'s rows (a :func:`variance_table`) that ``stored``, the
    store's ``settled_variance`` table, holds; null for the rest (the groups in memory, rows
    settled since the last commit), and for all if the store does not hold them in this order."""
    unknown = pa.chunked_array([pa.nulls(table.num_rows, pa.string())])
    if "json" not in stored.column_names:
        return unknown  # written before texts were kept
    ours = pc.is_in(stored["program_idx"], value_set=pa.array(sorted(engine.settled_runs), pa.int32()))
    if pc.all(ours).as_py() is False:
        stored = stored.filter(ours)  # as the engine took them at its load (all, but after a crash)
    n = stored.num_rows
    if n > table.num_rows or any(not stored[k].equals(table[k].slice(0, n)) for k in ("pm_idx", "joint", "parameter")):
        return unknown
    return pa.chunked_array([*stored["json"].chunks, pa.nulls(table.num_rows - n, pa.string())], pa.string())


def anomaly_rows(
    engine: DetectionEngine, groups: list[int] | None = None, detectors: set[str] | None = None
) -> list[dict[str, Any]]:
    """Every current anomaly of the PM detectors (of ``detectors`` only, if given) as a row of
    the ``anomalies`` table (times in ms): of settled groups, then of the groups in memory (or
    only of ``groups``)."""
    rows = [row for row, _ in settled_anomalies(engine, detectors=detectors)] if groups is None else []
    wanted = None if groups is None else set(groups)
    for det in engine.detectors:
        if detectors is not None and det.name not in detectors:
            continue
        for g, verdict in sorted(engine.results[det.name].items()):
            if not verdict.anomalous.any() or (wanted is not None and g not in wanted):
                continue
            ctx = engine.context(g)
            pmi_idx, start_ms, end_ms = engine.outline(g)
            hits = np.argwhere(verdict.anomalous) if verdict.per_channel else [(i, -1) for i in np.flatnonzero(verdict.anomalous)]
            for i, c in hits:
                i, c = int(i), int(c)
                joint, parameter = engine.channels[c] if c >= 0 else (None, None)
                details = {
                    k: (_num(v[i, c]) if c >= 0 else _num(v[i])) for k, v in verdict.details.items() if k in _DETAIL_FIELDS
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
                        "score": _num(verdict.score[i, c] if c >= 0 else verdict.score[i]),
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


def variance_rows(engine: DetectionEngine, groups: list[int] | None = None) -> list[dict[str, Any]]:
    """Per PM_idx and channel: σ of the residuals and whether it is a candidate, as the run's
    filter (``role = "filter"``, the paper's variance filter) says (settled PM_idx first; only
    ``groups`` if given)."""
    filters = of_role(engine.detectors, "filter")
    results = engine.results.get(filters[0], {}) if filters else {}
    rows = engine.settled["variance"].rows() if groups is None else []
    wanted = None if groups is None else set(groups)
    for g, verdict in sorted(results.items()):
        if len(verdict.score) == 0 or "sigma" not in verdict.details or (wanted is not None and g not in wanted):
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


def events_near(
    engine: DetectionEngine, start_ms: int, end_ms: int, before_ms: int, after_ms: int, pmi_idx: int | None = None
) -> list[dict[str, Any]]:
    """WARN/ERROR events inside the execution or within the fault window around it."""
    return events_near_each(engine, [(start_ms, end_ms, pmi_idx)], before_ms, after_ms)[0]


def events_near_each(
    engine: DetectionEngine, spans: list[tuple[int, int, int | None]], before_ms: int, after_ms: int
) -> list[list[dict[str, Any]]]:
    """:func:`events_near` of each (start_ms, end_ms, pmi_idx) of ``spans``, in the events' order,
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


def default_detectors(engine: DetectionEngine) -> set[str] | None:
    """Whose anomalies are reported by default: the combined verdict's when it runs, else all."""
    return set(of_role(engine.detectors, "verdict")) or None


def reasons(engine: DetectionEngine, pm_idx: int, pmi_idx: int) -> list[dict[str, Any]]:
    """The components behind a combined verdict for one execution: each anomalous detector with
    its score over its cut and, for a per-channel one, its strongest channel and its figures."""
    i = int(np.flatnonzero(engine.outline(pm_idx)[0] == pmi_idx)[0])
    combined = [d for d in engine.detectors if d.role == "verdict" and pm_idx in engine.results[d.name]]
    names = list(combined[0].requires) if combined else [d.name for d in engine.detectors if d.role != "verdict"]
    out = []
    for name in names:
        v = engine.results[name].get(pm_idx)
        if v is None or not v.pmi_anomalous()[i]:
            continue
        entry: dict[str, Any] = {
            "detector": name,
            "score": _num(v.pmi_score()[i]),
            "over_cut": _num(v.pmi_score()[i] / v.cut) if v.cut else None,
        }
        if v.per_channel:
            scores = np.where(v.anomalous[i], np.nan_to_num(v.score[i], nan=-np.inf), -np.inf)
            c = int(np.argmax(scores))
            entry["joint"], entry["parameter"] = engine.channels[c]
            for k, arr in v.details.items():
                if arr.ndim == 2:
                    value = _num(arr[i, c])
                    entry[k] = int(value) if k == "rep_pmi_idx" and value is not None else value
        else:
            entry.update({k: _num(arr[i]) for k, arr in v.details.items() if arr.ndim == 1 and k not in ("reason", "channel")})
            c = (
                int(v.details["channel"][i]) if "channel" in v.details else -1
            )  # a whole-execution score may name its strongest channel
            if c >= 0:
                entry["joint"], entry["parameter"] = engine.channels[c]
        out.append(entry)
    return out


def anomaly_records(
    engine: DetectionEngine, before_ms: int, after_ms: int, detectors: set[str] | None = None, groups: set[int] | None = None
) -> list[dict[str, Any]]:
    """Anomalies for JSON output: the table rows with names, ISO times, ticks and nearby events.

    ``detectors`` chooses whose (all when None); a combined verdict's anomalies list their
    ``reasons`` and take channel and figures from the strongest one. ``groups`` limits them to
    those PM_idx (and leaves the stream detectors' intervals out)."""
    out = []
    tick = engine.tick_ms
    if groups is None:
        found, live = settled_anomalies(engine, None, detectors), sorted(engine.groups)
    else:
        gone = groups - engine.groups.keys()
        found, live = settled_anomalies(engine, gone, detectors) if gone else [], sorted(groups & engine.groups.keys())
    found += [(row, _why(engine, row)) for row in anomaly_rows(engine, live, detectors)]
    events = events_near_each(engine, [(row["start_ms"], row["end_ms"], row["pmi_idx"]) for row, _ in found], before_ms, after_ms)
    starts, ends = iso_utc_many([row["start_ms"] for row, _ in found]), iso_utc_many([row["end_ms"] for row, _ in found])
    for (row, why), near, start, end in zip(found, events, starts, ends):
        if why is not None:
            row = dict(row, reasons=why)
            per_channel = [r for r in why if "joint" in r]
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
        record = {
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
        out.append(record)
    for i in _intervals(engine, detectors) if groups is None else ():
        out.append(
            {
                "device": engine.device,
                "detector": i["detector"],
                "joint": i["joint"],
                "parameter": i["parameter"],
                "score": i["score"],
                "start": iso_utc(i["start_ms"]),
                "end": iso_utc(i["end_ms"]),
                "start_ms": i["start_ms"],
                "end_ms": i["end_ms"],
                "start_tick": i["start_ms"] // tick,
                "end_tick": i["end_ms"] // tick,
            }
        )
    return out


def _intervals(engine: DetectionEngine, detectors: set[str] | None) -> list[dict[str, Any]]:
    """The stream detectors' intervals (of ``detectors`` only, if given) as rows, times in ms, in
    time order: the order they were found in depends on where the reads of the logs ended."""
    if detectors is not None and not detectors & engine.stream_state.keys():
        return []  # (without reading them)
    if detectors is None:
        rows = engine.intervals.rows()
    else:
        table = engine.intervals.table()
        rows = table_rows(table.filter(pc.is_in(table["detector"], value_set=pa.array(sorted(detectors), pa.string()))))
    return sorted(rows, key=lambda r: (r["start_ms"], r["end_ms"], r["detector"], r["joint"], r["parameter"]))


def _why(engine: DetectionEngine, row: dict[str, Any]) -> list[dict[str, Any]] | None:
    """The reasons behind a whole-execution combined verdict's anomaly row (None for others)."""
    combined = row["joint"] is None and row["detector"] in of_role(engine.detectors, "verdict")
    return reasons(engine, row["pm_idx"], row["pmi_idx"]) if combined else None


def score_records(engine: DetectionEngine) -> list[dict[str, Any]]:
    """Every judged PMI's score and verdict per detector (higher score: more anomalous)."""
    out = []
    for (detector, pmi), (anomalous, score) in sorted(engine.verdicts.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        out.append(
            {
                "device": engine.device,
                "pmi_idx": pmi,
                "detector": detector,
                "score": None if score is None else _num(score),
                "anomalous": anomalous,
            }
        )
    return out


def trace(engine: DetectionEngine, pmi_idx: int, before_ms: int, after_ms: int) -> dict[str, Any] | None:
    """The whole chain of one PMI (paper Fig. 27): index, names, every channel's E_PMI and E_rep,
    each detector's verdict, the reasons behind an anomalous one (see :func:`reasons`), and the
    events near it."""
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
            "e_pmi": _num(group.mean[i, c]),
            "samples": int(group.count[i, c]),
            "flagged": False,
        }
        for name, verdict in group.results.items():
            if not verdict.per_channel:
                continue
            entry[name] = {"score": _num(verdict.score[i, c]), "anomalous": bool(verdict.anomalous[i, c])}
            entry["flagged"] |= name not in filters and entry[name]["anomalous"]  # a filter's candidate is not an anomaly
            for k in _DETAIL_FIELDS:
                if k in verdict.details and k not in entry:
                    v = _num(verdict.details[k][i, c])
                    entry[k] = int(v) if k == "rep_pmi_idx" and v is not None else v
        channels.append(entry)
    verdicts = {
        name: {"score": _num(v.pmi_score()[i]), "anomalous": bool(v.pmi_anomalous()[i])} for name, v in group.results.items()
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
