"""Snapshots: what the live views show, as plain data built from the pipeline (no Textual here).

The pipeline thread builds a :class:`Snapshot` after each round and hands it to the UI, which
only renders it. Building one is cheap: per device, counts, what is running now, a row per PM_idx
(with σ of every channel) and a row per anomaly; tracebacks and curves are built on request.
"""

from __future__ import annotations

import time
import weakref
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyarrow.compute as pc

from pmwatch.detect.base import Detector, StreamDetector
from pmwatch.detect.isolation import problem_counts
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
        tuple(anomalies[:MAX_ANOMALY_ROWS]),
        anomalous_pmis,
        problem_counts(p.problems.counts, engine.isolation if engine else None),
        tuple(str(m) for m in p.problems.messages[-50:]) + tuple(engine.isolation.messages if engine else ()),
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
                    )
                )
            continue
        for i in np.flatnonzero(verdict.anomalous):
            pmi = int(group.pmi_idx[i])
            why = reasons(engine, g, pmi)
            top = max(why, key=lambda r: r.get("over_cut") or 0) if why else {}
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
                )
            )
    return anomalies, anomalous_pmis


def _settled_anomalies(p: DevicePipeline, main: str) -> tuple[list[AnomalyRow], int]:
    """The newest settled anomalies of the ``main`` detector as rows (as many as can be shown:
    a live run keeps no more), and how many executions they flag in all."""
    engine, view = p.engine, p.settled_view
    if view is None or engine is None:
        return [], 0
    table = view.newest(main)
    rows = []
    for a, why in settled_anomalies_of(table.slice(0, MAX_ANOMALY_ROWS)) if table is not None else []:
        top = max(why or [{}], key=lambda r: r.get("over_cut") or 0)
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
    """A traceback (see :func:`pmwatch.detect.records.trace`) with the curves to plot."""

    chain: dict[str, Any]
    joint: int
    parameter: str
    curve: tuple[np.ndarray, np.ndarray]
    rep_pmi_idx: int | None
    rep_curve: tuple[np.ndarray, np.ndarray] | None


def trace_view(ingest: Ingest, device: str, pmi_idx: int, joint: int, parameter: str) -> TraceView | None:
    """The traceback of one PMI and its curve against the representative's, on one channel."""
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
    # an execution that is its own representative has nothing to be drawn against
    rep_curve = p.curve(rows[rep]["start_ms"], rows[rep]["end_ms"], channel, joint) if rep in rows and rep != pmi_idx else None
    return TraceView(chain, joint, parameter, curve, rep, rep_curve)
