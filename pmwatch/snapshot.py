"""Snapshots: what the live views show, as plain data built from the pipeline (no Textual here).

The pipeline thread builds a :class:`Snapshot` after each round and hands it to the UI, which
only renders it. Building one is cheap: per device, counts, what is running now, a row per PM_idx
(with σ of every channel) and a row per anomaly; tracebacks and curves are built on request.
"""

from __future__ import annotations

import bisect
import time
import weakref
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pyarrow.compute as pc

from pmwatch.detect.base import Detector, StreamDetector
from pmwatch.detect.records import reasons, settled_anomalies_of, trace
from pmwatch.detect.roles import headline, of_role, relative_threshold
from pmwatch.pipeline import DevicePipeline, Ingest
from pmwatch.tables import table_rows

MAX_ANOMALY_ROWS = 2000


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


@dataclass(frozen=True)
class DeviceView:
    """One device: index counts, activity now, its PM_idx and anomalies, its problems."""

    device: str
    style: str | None
    counts: dict[str, int]
    channels: tuple[tuple[int, str], ...]
    boot_idx: int | None
    program: str | None
    motion: str | None
    pm_rows: tuple[PMRow, ...]
    anomalies: tuple[AnomalyRow, ...]
    anomalous_pmis: int
    problems: dict[str, int]
    messages: tuple[str, ...]
    backlog_bytes: int
    samples: int


@dataclass(frozen=True)
class Snapshot:
    """Everything the UI shows at one moment."""

    devices: tuple[DeviceView, ...]
    threshold: float | None
    detectors: tuple[str, ...]
    headline: tuple[str, ...]  # whose anomalies are shown (pmwatch.detect.roles)
    baseline: tuple[str, ...]  # whose are shown on request
    labels: dict[str, str]  # each detector's short name
    rate_per_s: float  # sensing values read per second, recently
    backlog_bytes: int
    read_bytes: int
    paused: bool
    taken: float = field(default_factory=time.time)


def _now(p: DevicePipeline) -> tuple[int | None, str | None, str | None]:
    ix = p.indexer
    program = motion = None
    if ix.run is not None:
        program = f"{ix.run.name} {ix.run.version or ''} (run {ix.run.program_idx})".replace("  ", " ")
    if ix.motion is not None:
        motion = f"{ix.motion.name} {ix.motion.command or ''} (PMI {ix.motion.pmi_idx})".replace("  ", " ")
    return (ix.boot.boot_idx if ix.boot else None), program, motion


def device_view(p: DevicePipeline, ingest: Ingest) -> DeviceView:
    engine = p.engine
    channels = tuple(p.channels.keys)
    pm_rows: list[PMRow] = []
    anomalies: list[AnomalyRow] = []
    anomalous_pmis = 0
    if engine is not None:
        filters = of_role(engine.detectors, "filter")
        variance = engine.results.get(filters[0], {}) if filters else {}
        pm_rows.extend(_settled_pm_rows(engine))
        for g in sorted(engine.groups):
            row = engine.pm_rows.get(g)
            if row is None:
                continue
            program, version = engine.programs.get(row["program_id"], ("", ""))
            motion, command = engine.motions.get(row["motion_id"], ("", ""))
            v = variance.get(g)
            if v is not None and len(v.score):
                sigma = tuple(float(x) for x in v.details["sigma"][0])
                candidate = tuple(bool(x) for x in v.anomalous[0])
            else:
                sigma, candidate = (), ()
            pm_rows.append(
                PMRow(
                    g,
                    row["pm_id"],
                    program,
                    version,
                    row["program_idx"],
                    motion,
                    command,
                    len(engine.groups[g]),
                    sigma,
                    candidate,
                )
            )
        for main in headline(engine.detectors):
            found, flagged = _anomalies_of(p, main)
            anomalies.extend(found)
            anomalous_pmis += flagged
        for i in engine.intervals.rows(max(0, len(engine.intervals) - MAX_ANOMALY_ROWS)):
            anomalies.append(
                AnomalyRow(
                    i["detector"], i["start_ms"], None, i["joint"], i["parameter"], None, i["score"], "", "", "", None, None
                )
            )
    anomalies.sort(key=lambda a: (a.t_ms, a.pmi_idx or 0), reverse=True)
    boot, current_program, current_motion = _now(p)
    backlog = sum(max(0, s.size - s.read_pos) for s in p.streams if s.readable and not s.compressed and s.attached)
    return DeviceView(
        p.device,
        p.style,
        p.indexer.counts(),
        channels,
        boot,
        current_program,
        current_motion,
        tuple(pm_rows),
        tuple(_mark_errors(p, ingest, anomalies[:MAX_ANOMALY_ROWS])),
        anomalous_pmis,
        dict(p.problems.counts),
        tuple(str(m) for m in p.problems.messages[-50:]),
        backlog,
        p.indexer.join.sense_wm,
    )


def _anomalies_of(p: DevicePipeline, main: str) -> tuple[list[AnomalyRow], int]:
    """The anomalies of detector ``main`` as rows, settled and live, and how many executions it flags."""
    engine = p.engine
    assert engine is not None
    anomalies, anomalous_pmis = _settled_anomalies(p, main)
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
            why = reasons(engine, g, pmi)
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


def _top(why: list[dict[str, Any]] | None) -> dict[str, Any]:
    """The reason whose channel a combined verdict's row names: the strongest with a channel (as
    in the ``--once`` report), else the strongest."""
    with_channel = [r for r in why or () if r.get("joint") is not None]
    return max(with_channel or why or [{}], key=lambda r: r.get("over_cut") or 0)


def _relatives(why: list[dict[str, Any]] | None) -> tuple[float, ...]:
    return tuple(float(r["relative_residual"]) for r in why or () if r.get("relative_residual") is not None)


#: per engine (by id, with a reference to tell a new engine at a reused id): how many of its events
#: were looked at, and the times (sorted) and PMIs of the ERROR ones
_ERRORS: dict[int, tuple[weakref.ref, int, list[int], set[int]]] = {}


def _errors(engine: Any) -> tuple[list[int], set[int]]:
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


def _mark_errors(p: DevicePipeline, ingest: Ingest, rows: list[AnomalyRow]) -> list[AnomalyRow]:
    """``rows`` with ``error_near`` set on those with an ERROR event inside or in the fault window
    (the events :func:`pmwatch.detect.records.events_near` gives an anomaly)."""
    if p.engine is None:
        return rows
    times, pmis = _errors(p.engine)
    if not times:
        return rows
    before, after = int(ingest.config.get("faults.before_ms")), int(ingest.config.get("faults.after_ms"))

    def near(a: AnomalyRow) -> bool:
        if a.pmi_idx is None or a.end_ms is None:
            return False
        at = bisect.bisect_left(times, a.t_ms - before)
        return a.pmi_idx in pmis or (at < len(times) and times[at] < a.end_ms + after)

    return [replace(a, error_near=True) if near(a) else a for a in rows]


def _settled_anomalies(p: DevicePipeline, main: str) -> tuple[list[AnomalyRow], int]:
    """The newest settled anomalies of the ``main`` detector as rows (as many as can be shown:
    a live run keeps no more), and how many executions they flag in all."""
    engine, view = p.engine, p.settled_view
    if view is None or engine is None:
        return [], 0
    table = view.newest(main)
    rows = []
    for a, why in settled_anomalies_of(table.slice(0, MAX_ANOMALY_ROWS)) if table is not None else []:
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
            )
        )
    return rows, view.flagged.get(main, 0)


#: per settled-variance log: (its length and the channel count, the rows built from it)
_SETTLED_PM_ROWS: weakref.WeakKeyDictionary[Any, tuple[tuple[int, int], list[PMRow]]] = weakref.WeakKeyDictionary()


def _settled_pm_rows(engine: Any) -> list[PMRow]:
    """The variance table's rows of the newest settled PM_idx, those a live run keeps (built
    again only when more have settled)."""
    log = engine.settled["variance"]
    key = (len(log), len(engine.channels))
    cached = _SETTLED_PM_ROWS.get(log)
    if cached is None or cached[0] != key:
        cached = _SETTLED_PM_ROWS[log] = (key, _build_settled_pm_rows(engine))
    return cached[1]


def _build_settled_pm_rows(engine: Any) -> list[PMRow]:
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
        row = engine.pm_rows[g]
        program, version = engine.programs.get(row["program_id"], ("", ""))
        motion, command = engine.motions.get(row["motion_id"], ("", ""))
        sigma, candidate = [float("nan")] * len(column), [False] * len(column)
        for r in rows:
            c = column[(r["joint"], r["parameter"])]
            sigma[c], candidate[c] = r["sigma"], r["candidate"]
        out.append(
            PMRow(
                g,
                row["pm_id"],
                program,
                version,
                row["program_idx"],
                motion,
                command,
                rows[0]["n_pmis"],
                tuple(sigma),
                tuple(candidate),
            )
        )
    return out


@dataclass
class RateMeter:
    """Sensing values indexed per second over the last few seconds."""

    window_s: float = 5.0
    _marks: list[tuple[float, int]] = field(default_factory=list)

    def update(self, total: int) -> float:
        now = time.monotonic()
        self._marks.append((now, total))
        while len(self._marks) > 2 and now - self._marks[0][0] > self.window_s:
            self._marks.pop(0)
        (t0, n0), (t1, n1) = self._marks[0], self._marks[-1]
        return (n1 - n0) / (t1 - t0) if t1 > t0 else 0.0


def build_snapshot(ingest: Ingest, meter: RateMeter, paused: bool = False) -> Snapshot:
    """A snapshot of every device of ``ingest`` (call from the pipeline thread)."""
    views = tuple(device_view(ingest.pipelines[name], ingest) for name in sorted(ingest.pipelines))
    rate = meter.update(sum(p.samples_read for p in ingest.pipelines.values()))
    every: list[Detector | StreamDetector] = [*ingest.detectors.pm, *ingest.detectors.stream] if ingest.detectors else []
    return Snapshot(
        views,
        relative_threshold(every),
        tuple(d.name for d in every),
        tuple(headline(every)),
        tuple(of_role(every, "baseline")),
        {d.name: d.short_name() for d in every},
        rate,
        sum(v.backlog_bytes for v in views),
        sum(p.read_bytes for p in ingest.pipelines.values()),
        paused,
    )


@dataclass(frozen=True)
class TraceView:
    """A traceback (see :func:`pmwatch.detect.records.trace`) with the curves to plot: the
    execution's and a reference (``reference`` names it)."""

    chain: dict[str, Any]
    joint: int
    parameter: str
    curve: tuple[np.ndarray, np.ndarray]
    rep_pmi_idx: int | None
    rep_curve: tuple[np.ndarray, np.ndarray] | None
    reference: str = ""


def trace_view(ingest: Ingest, device: str, pmi_idx: int, joint: int, parameter: str) -> TraceView | None:
    """The traceback of one PMI and its curve on one channel against a reference: the
    representative's; when the PMI is its own, another INFO-only execution of its PM_idx (the
    nearest); without one, the median curve of its PM_id's history."""
    p = ingest.pipelines.get(device)
    if p is None or p.engine is None:
        return None
    chain = trace(p.engine, pmi_idx, int(ingest.config.get("faults.before_ms")), int(ingest.config.get("faults.after_ms")))
    if chain is None:
        return None
    try:
        channel = list(p.channels.keys).index((joint, parameter))
    except ValueError:
        channel = 0
        joint, parameter = p.channels.keys[0]
    rows = {e.row["pmi_idx"]: e.row for e in p.engine.groups[chain["pm_idx"]]}
    curve = p.curve(rows[pmi_idx]["start_ms"], rows[pmi_idx]["end_ms"], channel, joint)
    entry: dict[str, Any] = next((c for c in chain["channels"] if (c["joint"], c["parameter"]) == (joint, parameter)), {})
    rep = entry.get("rep_pmi_idx")
    if rep in rows and rep != pmi_idx:
        rep_curve = p.curve(rows[rep]["start_ms"], rows[rep]["end_ms"], channel, joint)
        return TraceView(chain, joint, parameter, curve, rep, rep_curve, f"representative PMI {rep}")
    group = p.engine.group(chain["pm_idx"])
    others = [int(x) for x in group.pmi_idx[group.info_only] if int(x) != pmi_idx and int(x) in rows]
    if others:
        other = min(others, key=lambda x: abs(x - pmi_idx))
        rep_curve = p.curve(rows[other]["start_ms"], rows[other]["end_ms"], channel, joint)
        return TraceView(
            chain, joint, parameter, curve, rep, rep_curve, f"PMI {other} (another execution; this one is its own representative)"
        )
    h = group.history
    if h is not None and h.n and np.isfinite(h.duration_median):
        median = h.profile_median[channel]
        if np.isfinite(median).any():
            bins = len(median)
            times = (np.arange(bins) + 0.5) * h.duration_median / bins
            label = f"median of PM_id {chain['pm_id']}'s last {h.n} executions"
            return TraceView(chain, joint, parameter, curve, rep, (times, median.astype(float)), label)
    return TraceView(chain, joint, parameter, curve, rep, None)
