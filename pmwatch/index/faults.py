"""Fault & failure records: what the logs hold around every WARN or ERROR event.

For each WARN/ERROR event, the operation records and sensing samples from ``before_ms`` before it
to ``after_ms`` after it are kept together as a *fault record* (the paper's §III-C), so that the
moments before a fault survive even when the raw samples are dropped by retention. A record is
complete once both logs have passed the end of its window.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pmwatch.parse.operation import OpEvent
from pmwatch.parse.sensing import Samples


@dataclass
class _Pending:
    row: dict[str, Any]
    records: list[dict[str, Any]]
    samples: list[Samples]


@dataclass
class FaultCollector:
    """Builds fault records from the operation events and released samples of one device."""

    before_ms: int
    after_ms: int
    pending: list[_Pending] = field(default_factory=list)
    _recent_ops: deque = field(default_factory=deque)
    _recent_samples: list[Samples] = field(default_factory=list)

    def op(self, event: OpEvent, event_idx: int | None, pmi_idx: int | None) -> None:
        """An operation record was read (in file order); a WARN/ERROR one opens a fault record."""
        record = {"time": event.t_ms, "level": event.level, "identifier": event.identifier, "message": event.message}
        for p in self.pending:
            if p.row["window_start"] <= event.t_ms < p.row["window_end"]:
                p.records.append(record)
        if event.level >= 2 and event_idx is not None:
            start, end = event.t_ms - self.before_ms, event.t_ms + self.after_ms
            earlier = [r for r in self._recent_ops if start <= r["time"] < end]
            samples = [s.take((s.t >= start) & (s.t < end)) for s in self._recent_samples]
            row = {
                "fault_id": event_idx,
                "t_ms": event.t_ms,
                "level": event.level,
                "identifier": event.identifier,
                "message": event.message,
                "pmi_idx": pmi_idx,
                "window_start": start,
                "window_end": end,
            }
            self.pending.append(_Pending(row, earlier + [record], [s for s in samples if len(s)]))
        self._recent_ops.append(record)
        while self._recent_ops and self._recent_ops[0]["time"] < event.t_ms - self.before_ms:
            self._recent_ops.popleft()

    def samples(self, released: Samples, op_ms: int) -> None:
        """Samples released in time order: kept for open windows and for windows still to come
        (events up to ``before_ms`` after the latest operation time ``op_ms``)."""
        if len(released) == 0:
            return
        t = released.t
        for p in self.pending:  # the samples are in time order: a window is a slice (a view)
            lo, hi = np.searchsorted(t, [p.row["window_start"], p.row["window_end"]])
            if hi > lo:
                p.samples.append(released.take(slice(lo, hi)))
        recent = self._recent_samples
        recent.append(released)
        horizon = min(int(released.t[-1]), op_ms) - self.before_ms
        # parts come in time order: drop the ones wholly before the horizon, trim the first one
        # left (live, a part is a frame: re-filtering every part each time was quadratic)
        gone = 0
        while gone < len(recent) and (not len(recent[gone]) or recent[gone].t[-1] < horizon):
            gone += 1
        del recent[:gone]
        if recent and recent[0].t[0] < horizon:
            recent[0] = recent[0].take(slice(int(np.searchsorted(recent[0].t, horizon)), None))

    def complete(self, op_wm: int, sense_wm: int) -> list[tuple[dict[str, Any], list[dict[str, Any]], Samples]]:
        """Fault records whose windows both logs have passed: (fault row, op records, samples)."""
        done, keep = [], []
        for p in self.pending:
            if op_wm >= p.row["window_end"] and sense_wm >= p.row["window_end"]:
                samples = Samples.concat(p.samples)
                order = np.argsort(samples.t, kind="stable")
                done.append((p.row, sorted(p.records, key=lambda r: r["time"]), samples.take(order)))
            else:
                keep.append(p)
        self.pending = keep
        return done

    def state(self) -> tuple[dict[str, Any], dict[str, Samples]]:
        """JSON-able state and the samples it holds (per open record, and the recent ones)."""
        held = {f"fault{i}": Samples.concat(p.samples) for i, p in enumerate(self.pending)}
        held["fault_recent"] = Samples.concat(self._recent_samples)
        return {
            "pending": [{"row": p.row, "records": p.records} for p in self.pending],
            "recent_ops": list(self._recent_ops),
        }, held

    def restore(self, state: dict[str, Any], held: dict[str, Samples]) -> None:
        self._recent_ops = deque(state.get("recent_ops", []))
        self.pending = [
            _Pending(d["row"], d["records"], [held.get(f"fault{i}", Samples.empty())])
            for i, d in enumerate(state.get("pending", []))
        ]
        self._recent_samples = [held.get("fault_recent", Samples.empty())]
