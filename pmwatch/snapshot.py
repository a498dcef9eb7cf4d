"""Snapshots: what the live views show, as plain data built from the pipeline and its results
(``pmwatch.results``; no Textual here).

The pipeline thread builds a :class:`Snapshot` after each round and hands it to the UI, which
only renders it. Building one is cheap: per device, counts, what is running now, a row per PM_idx
(with σ of every channel) and a row per anomaly; tracebacks and curves are built on request.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pmwatch.detect.base import Detector, StreamDetector
from pmwatch.detect.isolation import problem_counts
from pmwatch.detect.roles import headline, of_role, relative_threshold
from pmwatch.pipeline import DevicePipeline, Ingest
from pmwatch.results import DeviceResults, Results
from pmwatch.results.views import AnomalyRow, PMRow

MAX_ANOMALY_ROWS = 2000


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


def device_view(p: DevicePipeline, found: DeviceResults | None) -> DeviceView:
    """What the views show of device ``p`` (``found``: its results, None if it judges nothing)."""
    channels = tuple(p.channels.keys)
    pm_rows: list[PMRow] = []
    anomalies: list[AnomalyRow] = []
    anomalous_pmis = 0
    if found is not None:
        pm_rows.extend(found.pm_rows())
        for main in found.headline():
            shown, flagged = found.shown_anomalies(main, MAX_ANOMALY_ROWS)
            anomalies.extend(shown)
            anomalous_pmis += flagged
        anomalies.extend(found.newest_intervals(MAX_ANOMALY_ROWS))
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
        tuple(found.mark_errors(anomalies[:MAX_ANOMALY_ROWS]) if found is not None else anomalies[:MAX_ANOMALY_ROWS]),
        anomalous_pmis,
        problem_counts(p.problems.counts, failed := found.failures() if found else None),
        tuple(str(m) for m in p.problems.messages[-50:]) + tuple(failed.messages if failed else ()),
        backlog,
        p.indexer.join.sense_wm,
    )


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
    results = Results(ingest)
    views = tuple(device_view(ingest.pipelines[name], results.device(name)) for name in sorted(ingest.pipelines))
    rate = meter.update(sum(p.samples_read for p in ingest.pipelines.values()))
    every: list[Detector | StreamDetector] = [*ingest.detectors.pm, *ingest.detectors.stream] if ingest.detectors else []
    return Snapshot(
        views,
        relative_threshold(every),
        tuple(d.name for d in every),
        tuple(headline(every, ingest.detectors.selected if ingest.detectors else ())),
        tuple(of_role(every, "baseline")),
        {d.name: d.short_name() for d in every},
        rate,
        sum(v.backlog_bytes for v in views),
        sum(p.read_bytes for p in ingest.pipelines.values()),
        paused,
    )


@dataclass(frozen=True)
class TraceView:
    """A traceback (see :meth:`pmwatch.results.DeviceResults.trace`) with the curves to plot: the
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
    p, found = ingest.pipelines.get(device), Results(ingest).device(device)
    if p is None or found is None:
        return None
    chain = found.trace(pmi_idx)
    if chain is None:
        return None
    try:
        channel = list(p.channels.keys).index((joint, parameter))
    except ValueError:
        channel = 0
        joint, parameter = p.channels.keys[0]
    rows = found.executions(chain["pm_idx"])
    curve = p.curve(rows[pmi_idx]["start_ms"], rows[pmi_idx]["end_ms"], channel, joint)
    entry: dict[str, Any] = next((c for c in chain["channels"] if (c["joint"], c["parameter"]) == (joint, parameter)), {})
    rep = entry.get("rep_pmi_idx")
    if rep in rows and rep != pmi_idx:
        rep_curve = p.curve(rows[rep]["start_ms"], rows[rep]["end_ms"], channel, joint)
        return TraceView(chain, joint, parameter, curve, rep, rep_curve, f"representative PMI {rep}")
    other, h = found.reference_curve(chain["pm_idx"], pmi_idx)
    if other is not None and other in rows:
        rep_curve = p.curve(rows[other]["start_ms"], rows[other]["end_ms"], channel, joint)
        return TraceView(
            chain, joint, parameter, curve, rep, rep_curve, f"PMI {other} (another execution; this one is its own representative)"
        )
    if h is not None:
        median = h.profile_median[channel]
        if np.isfinite(median).any():
            bins = len(median)
            times = (np.arange(bins) + 0.5) * h.duration_median / bins
            label = f"median of PM_id {chain['pm_id']}'s last {h.n} executions"
            return TraceView(chain, joint, parameter, curve, rep, (times, median.astype(float)), label)
    return TraceView(chain, joint, parameter, curve, rep, None)
