"""What every importer produces: a recording of samples, and the report of what was skipped."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

MESSAGES_PER_KIND = 10


@dataclass
class ImportReport:
    """Rows read, irregular rows counted by kind (with the first messages of each kind, naming
    file and line) and notes about the source."""

    source: str
    rows: int = 0
    counts: Counter = field(default_factory=Counter)
    messages: dict[str, list[str]] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def count(self, kind: str, line: int, message: str) -> None:
        """Count one irregular row and keep its message while its kind has few."""
        self.counts[kind] += 1
        kept = self.messages.setdefault(kind, [])
        if len(kept) < MESSAGES_PER_KIND:
            kept.append(f"{self.source}:{line}: {message}")

    def as_dict(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "rows": self.rows,
            "irregular_rows": dict(sorted(self.counts.items())),
            "messages": {k: list(v) for k, v in sorted(self.messages.items())},
            "notes": list(self.notes),
        }


@dataclass
class Recording:
    """One device's samples in time order, one row per sampling instant.

    ``values[i, k]`` is channel ``channels[k]`` (joint, parameter) at ``t_ms[i]``; NaN is a gap.
    ``segment[i]`` names the execution row ``i`` belongs to (a cycle number, a column group);
    ``labels[i, j]`` says whether the source labels row ``i`` with fault ``label_kinds[j]``;
    ``lines[i]`` is the row's line (or sample number) in the source, for the traceback.
    ``segment_info`` holds extra facts per segment that go into the truth file unchanged.
    """

    channels: list[tuple[int, str]]
    t_ms: np.ndarray
    values: np.ndarray
    segment: list[str]
    labels: np.ndarray
    label_kinds: tuple[str, ...]
    lines: np.ndarray
    segment_info: dict[str, dict[str, Any]] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.t_ms)

    def sample_period_ms(self) -> int:
        """The median interval between consecutive rows (at least 1 ms)."""
        if len(self.t_ms) < 2:
            return 1
        return max(1, int(round(float(np.median(np.diff(self.t_ms))))))


class RecordingBuilder:
    """Collects rows, then builds a :class:`Recording`."""

    def __init__(self, channels: list[tuple[int, str]], label_kinds: tuple[str, ...] = ()) -> None:
        self.channels, self.label_kinds = channels, label_kinds
        self._t: list[int] = []
        self._values: list[list[float]] = []
        self._segment: list[str] = []
        self._labels: list[list[bool]] = []
        self._lines: list[int] = []
        self.segment_info: dict[str, dict[str, Any]] = {}

    @property
    def last_ms(self) -> int | None:
        return self._t[-1] if self._t else None

    def add(self, t_ms: int, values: list[float], segment: str, line: int, labels: list[bool] | None = None) -> None:
        self._t.append(t_ms)
        self._values.append(values)
        self._segment.append(segment)
        self._labels.append(labels if labels is not None else [False] * len(self.label_kinds))
        self._lines.append(line)

    def build(self) -> Recording:
        k, n_labels = len(self.channels), len(self.label_kinds)
        return Recording(
            channels=list(self.channels),
            t_ms=np.array(self._t, dtype=np.int64),
            values=np.array(self._values, dtype=np.float64).reshape(len(self._t), k),
            segment=list(self._segment),
            labels=np.array(self._labels, dtype=bool).reshape(len(self._t), n_labels),
            label_kinds=self.label_kinds,
            lines=np.array(self._lines, dtype=np.int64),
            segment_info=dict(self.segment_info),
        )


@dataclass
class ImportResult:
    """What an import wrote: the directory, the recording and its executions by boot, the truth."""

    outdir: Any
    recording: Recording
    boots: list
    truth: dict[str, Any]
    report: ImportReport
