"""The rows the live views show: a row per PM_idx (σ of every channel) and a row per anomaly,
of settled groups and of those in memory (plain data: no Textual here)."""

from __future__ import annotations

import bisect
import weakref
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pyarrow.compute as pc

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.records import reasons
from pmwatch.detect.roles import of_role
from pmwatch.pipeline.settled_view import SettledAnomalies
from pmwatch.results.anomalies import settled_anomalies_of
from pmwatch.tables import RowLog, table_rows


@dataclass(frozen=True)
class PMRow:
    """One PM_idx of the variance table; ``sigma`` and ``candidate`` per channel of the device."""

    pm_idx: int
    pm_id: int
    program: str
    version: str
    program_idx: int
    motion: str
    command: str
    n_pmis: int
    sigma: tuple[float, ...]
    candidate: tuple[bool, ...]


@dataclass(frozen=True)
class AnomalyRow:
    """One anomaly of the anomalies table."""

    detector: str
    t_ms: int
    pmi_idx: int | None
    joint: int | None
    parameter: str | None
    relative: float | None
    score: float | None
    program: str
    motion: str
    command: str
    boot_idx: int | None
    program_idx: int | None
    reasons: tuple[str, ...] = ()  # the detectors behind a combined verdict
    relatives: tuple[float, ...] = ()  # their relative residuals (those that have one)
    end_ms: int | None = None
    error_near: bool = False  # an ERROR event inside the execution or in its fault window
    final: bool = False  # its verdict cannot change any more (its run settled; an interval): see pmwatch.lifecycle


def pm_rows(engine: DetectionEngine) -> list[PMRow]:
    """The variance table's rows: of the newest settled PM_idx (those a live run keeps), then of
    every PM_idx in memory, with σ and candidacy as the run's filter says."""
    filters = of_role(engine.detectors, "filter")
    variance = engine.results.get(filters[0], {}) if filters else {}
    out = list(settled_pm_rows(engine))
    for g in sorted(engine.groups):
        row = engine.pm_rows.get(g)
        if row is None:
            continue
        v = variance.get(g)
        if v is not None and len(v.score):
            sigma = tuple(float(x) for x in v.details["sigma"][0])
            candidate = tuple(bool(x) for x in v.anomalous[0])
        else:
            sigma, candidate = (), ()
        out.append(_pm_row(engine, g, row, len(engine.groups[g]), sigma, candidate))
    return out


def _pm_row(
    engine: DetectionEngine,
    pm_idx: int,
    row: dict[str, Any],
    n_pmis: int,
    sigma: tuple[float, ...],
    candidate: tuple[bool, ...],
) -> PMRow:
    """The view's row of PM_idx ``pm_idx`` (``row``: its ``pm_idx`` table row), named."""
    program, version = engine.programs.get(row["program_id"], ("", ""))
    motion, command = engine.motions.get(row["motion_id"], ("", ""))
    return PMRow(pm_idx, row["pm_id"], program, version, row["program_idx"], motion, command, n_pmis, sigma, candidate)


def newest_intervals(engine: DetectionEngine, limit: int) -> list[AnomalyRow]:
    """The stream detectors' newest ``limit`` intervals, in the order they were found, as rows."""
    return [
        AnomalyRow(
            i["detector"], i["start_ms"], None, i["joint"], i["parameter"], None, i["score"], "", "", "", None, None, final=True
        )
        for i in engine.intervals.rows(max(0, len(engine.intervals) - limit))
    ]


def shown_anomalies(
    engine: DetectionEngine, view: SettledAnomalies | None, main: str, limit: int
) -> tuple[list[AnomalyRow], int]:
    """The anomalies of detector ``main`` as rows, the newest ``limit`` settled ones (those a live
    run keeps, in ``view``) and those in memory, and how many executions it flags in all."""
    anomalies, anomalous_pmis = _settled_anomalies(engine, view, main, limit)
    for g, verdict in engine.results.get(main, {}).items():
        if not verdict.anomalous.any():
            continue
        group = engine.group(g)
        ctx = group.context
        anomalous_pmis += int(verdict.pmi_anomalous().sum())
        if verdict.per_channel:
            relative = verdict.details.get("relative_residual")
            for i, c in np.argwhere(verdict.anomalous):
                joint, parameter = engine.channels[c]
                anomalies.append(
                    AnomalyRow(
                        main,
                        int(group.start_ms[i]),
                        int(group.pmi_idx[i]),
                        joint,
                        parameter,
                        float(relative[i, c]) if relative is not None else None,
                        float(verdict.score[i, c]),
                        ctx.program,
                        ctx.motion,
                        ctx.command,
                        ctx.boot_idx,
                        ctx.program_idx,
                        end_ms=int(group.end_ms[i]),
                    )
                )
            continue
        for i in np.flatnonzero(verdict.anomalous):
            pmi = int(group.pmi_idx[i])
            why = _components(reasons(engine, g, pmi)) or []
            top = _top(why)
            anomalies.append(
                AnomalyRow(
                    main,
                    int(group.start_ms[i]),
                    pmi,
                    top.get("joint"),
                    top.get("parameter"),
                    top.get("relative_residual"),
                    float(verdict.score[i]),
                    ctx.program,
                    ctx.motion,
                    ctx.command,
                    ctx.boot_idx,
                    ctx.program_idx,
                    tuple(r["detector"] for r in why),
                    _relatives(why),
                    int(group.end_ms[i]),
                )
            )
    return anomalies, anomalous_pmis


def _components(why: list[dict[str, Any]] | None) -> list[dict[str, Any]] | None:
    """The components among a combined verdict's reasons (not the link to a cause)."""
    return None if why is None else [r for r in why if "follows_pmi" not in r]


def _top(why: list[dict[str, Any]] | None) -> dict[str, Any]:
    """The reason whose channel a combined verdict's row names: the strongest with a channel (as
    in the ``--once`` report), else the strongest."""
    with_channel = [r for r in why or () if r.get("joint") is not None]
    return max(with_channel or why or [{}], key=lambda r: r.get("over_cut") or 0)


def _relatives(why: list[dict[str, Any]] | None) -> tuple[float, ...]:
    return tuple(float(r["relative_residual"]) for r in why or () if r.get("relative_residual") is not None)


#: per engine (by id, with a reference to tell a new engine at a reused id): how many of its events
#: were looked at, and the times (sorted) and PMIs of the ERROR ones
_ERRORS: dict[int, tuple[weakref.ref[DetectionEngine], int, list[int], set[int]]] = {}


def _errors(engine: DetectionEngine) -> tuple[list[int], set[int]]:
    """The times and PMIs of an engine's ERROR events, kept up to date by looking at new events only
    (its events only ever grow)."""
    cached = _ERRORS.get(id(engine))
    if cached is None or cached[0]() is not engine:
        for key in [k for k, c in _ERRORS.items() if c[0]() is None]:
            del _ERRORS[key]
        cached = (weakref.ref(engine), 0, [], set())
    ref, seen, times, pmis = cached
    for e in engine.events[seen:]:
        if e["level"] >= 3:
            bisect.insort(times, e["t_ms"])
            if e.get("pmi_idx") is not None:
                pmis.add(e["pmi_idx"])
    _ERRORS[id(engine)] = (ref, len(engine.events), times, pmis)
    return times, pmis


def mark_errors(engine: DetectionEngine, rows: list[AnomalyRow], before_ms: int, after_ms: int) -> list[AnomalyRow]:
    """``rows`` with ``error_near`` set on those with an ERROR event inside or in the fault window
    (the events an anomaly's record lists)."""
    times, pmis = _errors(engine)
    if not times:
        return rows

    def near(a: AnomalyRow) -> bool:
        if a.pmi_idx is None or a.end_ms is None:
            return False
        at = bisect.bisect_left(times, a.t_ms - before_ms)
        return a.pmi_idx in pmis or (at < len(times) and times[at] < a.end_ms + after_ms)

    return [replace(a, error_near=True) if near(a) else a for a in rows]


def _settled_anomalies(
    engine: DetectionEngine, view: SettledAnomalies | None, main: str, limit: int
) -> tuple[list[AnomalyRow], int]:
    """The newest ``limit`` settled anomalies of the ``main`` detector as rows, and how many
    executions they flag in all."""
    if view is None:
        return [], 0
    table = view.newest(main)
    rows = []
    for a, stored in settled_anomalies_of(table.slice(0, limit)) if table is not None else []:
        why = _components(stored)
        top = _top(why)
        program, _ = engine.programs.get(a["program_id"], ("", ""))
        motion, command = engine.motions.get(a["motion_id"], ("", ""))
        rows.append(
            AnomalyRow(
                main,
                a["start_ms"],
                a["pmi_idx"],
                a["joint"] if a["joint"] is not None else top.get("joint"),
                a["parameter"] or top.get("parameter"),
                a["relative_residual"] if a["joint"] is not None else top.get("relative_residual"),
                a["score"],
                program,
                motion,
                command,
                a["boot_idx"],
                a["program_idx"],
                tuple(r["detector"] for r in why or ()),
                _relatives(why),
                a["end_ms"],
                final=True,
            )
        )
    return rows, view.flagged.get(main, 0)


#: per settled-variance log: (its length and the channel count, the rows built from it)
_SETTLED_PM_ROWS: weakref.WeakKeyDictionary[RowLog, tuple[tuple[int, int], list[PMRow]]] = weakref.WeakKeyDictionary()


def settled_pm_rows(engine: DetectionEngine) -> list[PMRow]:
    """The variance table's rows of the newest settled PM_idx, those a live run keeps (built
    again only when more have settled)."""
    log = engine.settled["variance"]
    key = (len(log), len(engine.channels))
    cached = _SETTLED_PM_ROWS.get(log)
    if cached is None or cached[0] != key:
        cached = _SETTLED_PM_ROWS[log] = (key, _build_settled_pm_rows(engine))
    return cached[1]


def _build_settled_pm_rows(engine: DetectionEngine) -> list[PMRow]:
    """The variance table's rows of the settled PM_idx whose rows memory holds, from what they
    left (see the engine)."""
    column = {key: c for c, key in enumerate(engine.channels)}
    by_group: dict[int, list[dict[str, Any]]] = {}
    log = engine.settled["variance"]
    held = log.in_memory()
    if held.num_rows < len(log) and held.num_rows:  # the oldest PM_idx held may have lost some of its rows
        held = held.filter(pc.not_equal(held["pm_idx"], held["pm_idx"][0]))
    for r in table_rows(held):
        by_group.setdefault(r["pm_idx"], []).append(r)
    out = []
    for g, rows in sorted(by_group.items()):
        sigma, candidate = [float("nan")] * len(column), [False] * len(column)
        for r in rows:
            c = column[(r["joint"], r["parameter"])]
            sigma[c], candidate[c] = r["sigma"], r["candidate"]
        out.append(_pm_row(engine, g, engine.pm_rows[g], rows[0]["n_pmis"], tuple(sigma), tuple(candidate)))
    return out
