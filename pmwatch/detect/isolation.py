"""Detector isolation: a detector that raises is left out, never the run.

A detector whose ``measure`` or ``judge`` raises on a PM group (or returns something that is not
verdicts of that group) has no verdict for that group; one whose ``summary`` raises has none in
that round; a stream detector whose ``feed`` raises is left out for the rest of the run; a
detector that requires one without a verdict for a group is skipped for that group the same
way. Every other detector goes on. Each failure is counted per detector and its first messages
kept, for the run's ``problems`` (kind ``detector_error``) and ``pmwatch_detector_errors_total``.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from pmwatch.detect.base import Detector, Interval, Population, StreamDetector, Verdicts

if TYPE_CHECKING:
    from pmwatch.detect.group import PMGroup

#: the problem kind of a detector failure (see :data:`pmwatch.problems.KINDS`)
KIND = "detector_error"
MESSAGES_KEPT = 20


def describe(exc: BaseException) -> str:
    """An exception as one line: its type and its first line."""
    text = str(exc).strip().splitlines()
    return type(exc).__name__ + (f": {text[0]}" if text else "")


@dataclass
class Isolation:
    """The failures of one engine's detectors: counts per detector and the first messages."""

    counts: Counter[str] = field(default_factory=Counter)
    messages: list[str] = field(default_factory=list)
    #: detectors left out for the rest of the run (a stream detector that raised)
    disabled: set[str] = field(default_factory=set)
    #: population detectors whose summary raised in this round (no verdicts until it works again)
    _no_summary: set[str] = field(default_factory=set)

    def note(self, detector: str, message: str) -> None:
        """Count one failure of ``detector`` (or of ``plugin NAME``, whose hook raised), keeping
        the message while few are kept."""
        self.counts[detector] += 1
        if len(self.messages) < MESSAGES_KEPT:
            self.messages.append(f"{detector if detector.startswith('plugin ') else 'detector ' + detector}: {message}")

    def judgeable(self, det: Detector, targets: Iterable[int], results: dict[str, dict[int, Verdicts]]) -> set[int]:
        """Of ``targets``, the groups every requirement of ``det`` has a verdict for; for the
        others ``det`` is skipped (its earlier verdict dropped), counted as a failure."""
        out = set()
        for g in targets:
            missing = [req for req in det.requires if g not in results.get(req, {})]
            if missing:
                results[det.name].pop(g, None)
                self.note(det.name, f"skipped for PM_idx {g}: {', '.join(missing)} gave no verdict for it")
            else:
                out.add(g)
        return out

    def measure(self, det: Detector, group: PMGroup, measures: dict[int, np.ndarray]) -> None:
        """``det.measure(group)`` into ``measures``; on failure the group has none (and no verdict)."""
        g = group.context.pm_idx
        try:
            measures[g] = det.measure(group)
        except Exception as exc:
            measures.pop(g, None)
            self.note(det.name, f"measure raised {describe(exc)} on PM_idx {g}; it gives no verdict for that group")

    def summary(self, det: Detector, population: Population, summaries: dict[str, np.ndarray]) -> np.ndarray | None:
        """``det.summary(population)``; None when it raised: ``det`` judges nothing this round, and
        its summary in ``summaries`` is forgotten (the next that works judges every group again)."""
        try:
            summary = det.summary(population)
        except Exception as exc:
            summaries.pop(det.name, None)
            self._no_summary.add(det.name)
            self.note(det.name, f"summary raised {describe(exc)}; it gives no verdict in this round")
            return None
        self._no_summary.discard(det.name)
        return summary

    def judge(
        self, det: Detector, group: PMGroup, population: Population | None, measures: dict[int, np.ndarray] | None = None
    ) -> Verdicts | None:
        """``det.judge(group, population)``, checked; None when it raised or returned no verdicts
        of this group (or its measure or summary failed): ``det`` has no verdict for the group."""
        g = group.context.pm_idx
        if det.name in self._no_summary or (det.population and measures is not None and g not in measures):
            return None
        try:
            verdict = det.judge(group, population)
        except Exception as exc:
            self.note(det.name, f"raised {describe(exc)} on PM_idx {g}; it gives no verdict for that group")
            return None
        wrong = _wrong(verdict, len(group.pmi_idx))
        if wrong:
            self.note(det.name, f"returned {wrong} for PM_idx {g}; it gives no verdict for that group")
            return None
        return verdict

    def feed(self, det: StreamDetector, feed: Callable[[], Iterable[Interval]]) -> list[Interval]:
        """The intervals of one ``feed`` call; nothing (and ``det`` disabled for the run) when it raised."""
        if det.name in self.disabled:
            return []
        try:
            return list(feed())
        except Exception as exc:
            self.disabled.add(det.name)
            self.note(det.name, f"feed raised {describe(exc)}; it is left out for the rest of the run")
            return []


def _wrong(verdict: Any, n: int) -> str:
    """What is wrong with ``verdict`` as verdicts of ``n`` executions ('' if nothing)."""
    if not isinstance(verdict, Verdicts):
        return f"{type(verdict).__name__}, not Verdicts"
    score, anomalous = np.asarray(verdict.score), np.asarray(verdict.anomalous)
    if score.ndim not in (1, 2) or score.shape[:1] != (n,) or anomalous.shape != score.shape:
        return f"verdicts of shape {score.shape} / {anomalous.shape}, not ({n},) or ({n}, C)"
    return ""


def problem_counts(counts: dict[str, int], isolation: Isolation | None) -> dict[str, int]:
    """``counts`` (problems by kind) with the detector failures of ``isolation`` added, sorted."""
    out = Counter(counts)
    if isolation is not None and isolation.counts:
        out[KIND] += sum(isolation.counts.values())
    return dict(sorted(out.items()))
