"""The verdicts of the PM groups in memory, the notes of what each execution's verdict last was
(from which the changes are reported), and a restart's take-over of verdicts judged before it
(what ``pmwatch.pipeline.judged`` saves and reads back)."""

from __future__ import annotations

from dataclasses import dataclass
from operator import attrgetter

import numpy as np

from pmwatch.detect.base import Detector, Verdicts
from pmwatch.detect.group import PMGroup
from pmwatch.detect.memory import GroupMemory


@dataclass
class Change:
    """A PMI's verdict by one detector, first made or changed since the previous run."""

    detector: str
    pmi_idx: int
    pm_idx: int
    anomalous: bool
    score: float | None  # None: not judged


@dataclass
class Judged:
    """The verdicts of one PM group and what they were made from (see :meth:`VerdictMemory.judged`)."""

    closed: bool
    pmi_idx: np.ndarray  # its executions
    reference: np.ndarray  # the PMI_idx of its history reference
    verdicts: dict[str, Verdicts]  # per detector
    measures: dict[str, np.ndarray]  # per population detector
    level: tuple[int, np.ndarray] | None  # see GroupMemory.level


class VerdictMemory(GroupMemory):
    """Per detector and PM group in memory: its verdicts and (population detectors) its measure;
    per population detector the summary of the last population; per (detector, PMI_idx) the
    verdict last reported."""

    detectors: list[Detector]

    def __post_init__(self) -> None:
        super().__post_init__()
        self.results: dict[str, dict[int, Verdicts]] = {d.name: {} for d in self.detectors}
        self.measures: dict[str, dict[int, np.ndarray]] = {d.name: {} for d in self.detectors if d.population}
        self.summaries: dict[str, np.ndarray] = {}
        self.verdicts: dict[tuple[str, int], tuple[bool, float | None]] = {}

    def group(self, g: int) -> PMGroup:
        """The PM group ``g`` with every detector's verdicts attached."""
        group = self._group(g)
        group.results = {name: res[g] for name, res in self.results.items() if g in res}
        return group

    def _changes(self, groups: set[int], report: bool = True) -> list[Change]:
        """Note the PMI verdicts of ``groups`` that are new or changed since last noted; return
        them as changes, in PMI order (none without ``report``: the notes alone)."""
        out = []
        verdicts = self.verdicts
        for det in self.detectors:
            name, results = det.name, self.results[det.name]
            for g in sorted(groups):
                verdict = results.get(g)
                if verdict is None:
                    continue
                scores = np.asarray(verdict.pmi_score(), np.float64).tolist()  # Python floats and bools, whatever a plugin gave
                flags = np.asarray(verdict.pmi_anomalous(), bool).tolist()
                for pmi, s, a in zip(self.outline(g)[0].tolist(), scores, flags):
                    now = (a, None if s != s else s)  # None: not judged (a NaN never equals itself)
                    if verdicts.get((name, pmi)) != now:
                        verdicts[name, pmi] = now
                        if report:
                            out.append(Change(name, pmi, g, a, now[1]))
        out.sort(key=attrgetter("pmi_idx", "detector"))
        return out

    # --- restarts ---------------------------------------------------------------------------------
    def judged(self) -> tuple[dict[str, np.ndarray], dict[int, Judged]]:
        """The population summaries, and every group in memory that every detector has judged and
        that is not waiting to be judged again: what a restart takes over with
        :meth:`take_judged` instead of judging it again."""
        out: dict[int, Judged] = {}
        for g in sorted(self.groups):
            if g in self._dirty or any(
                g not in self.results[d.name] or (d.population and g not in self.measures[d.name]) for d in self.detectors
            ):
                continue
            out[g] = Judged(
                self.row(g)["program_idx"] in self.closed_runs,
                self.outline(g)[0],
                self.references.key(g, self.row(g)),
                {d.name: self.results[d.name][g] for d in self.detectors},
                {d.name: self.measures[d.name][g] for d in self.detectors if d.population},
                self.level(g),
            )
        return dict(self.summaries), out

    def take_judged(self, summaries: dict[str, np.ndarray], judged: dict[int, Judged], report: bool = True) -> list[Change]:
        """Take over the verdicts of groups judged before a restart by the same detectors (see
        :meth:`judged`) whose executions, closing and history reference are the same now; the
        other groups are judged by the engine's next run (which judges every group again if the
        population's summary has moved, as it would have without the restart). Returns the
        verdicts taken, as changes (none without ``report``, for a run with no live output)."""
        names = {d.name for d in self.detectors}
        population = {d.name for d in self.detectors if d.population}
        taken = set()
        for g, j in judged.items():
            if (
                g not in self.groups
                or j.verdicts.keys() != names
                or j.measures.keys() != population
                or (self.row(g)["program_idx"] in self.closed_runs) != j.closed
                or not np.array_equal(self.outline(g)[0], j.pmi_idx)
                or not np.array_equal(self.references.key(g, self.row(g)), j.reference)
            ):
                continue
            for name, verdict in j.verdicts.items():
                self.results[name][g] = verdict
            for name, measure in j.measures.items():
                self.measures[name][g] = measure
            self._levels_cache[g] = ((len(self.groups[g]), len(self.channels)), j.level)
            taken.add(g)
        if not taken:
            return []
        self.summaries.update({name: summary for name, summary in summaries.items() if name in population})
        self._dirty -= taken
        self.revision += 1
        return self._changes(taken, report)
