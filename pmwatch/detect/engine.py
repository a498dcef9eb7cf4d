"""The detection engine of one device: feeds detectors, keeps their verdicts, reports changes.

What it holds is in :class:`~pmwatch.detect.memory.GroupMemory` (executions, identities, built
groups), :class:`~pmwatch.detect.takeover.VerdictMemory` (verdicts, change notes, a restart's
take-over) and :class:`~pmwatch.detect.references.HistoryReferences`; this module judges (the
one call of a detector's ``judge`` is in :meth:`DetectionEngine._judge`) and settles.

Executions arrive as they complete; their PM group becomes *dirty*. A run judges the dirty
groups with every detector in dependency order. A population detector (the variance filter)
compares all groups of the device: when its cut moves, every group is judged again by it and by
the detectors that depend on it. The verdicts after the last execution therefore equal a batch
computation over the same data, whatever order and chunking the data came in.

Settling keeps memory and work bounded on a store that grows for weeks. With ``settle_after``
= h > 0, when a program run closes, the run that closed h runs earlier is *settled*: its groups
are judged a last time against the population of the runs settled before it and its own (a set
fixed by the logs, not by how or when they were read), handed to ``on_settle``, and forgotten.
What stays of them is their population measures, one row each (later cuts still cover every
PM_idx), their E_PMI level per channel (for drift) and, per PM_id, what the history reference
reads of the last ``history_window`` INFO-only executions, of which only the last
``profile_window`` keep their profile (the profile reference is made of no more). Settled
verdicts are final: a later cut or threshold does not change them. ``settle_after`` = 0 keeps
every group (evaluation, traces).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from pmwatch.channels import by_channel
from pmwatch.detect.base import Detector, Interval, Population, StreamDetector, Verdicts, nan_median, quiet_nan
from pmwatch.detect.execution import Execution
from pmwatch.detect.group import PMGroup
from pmwatch.detect.isolation import Isolation
from pmwatch.detect.population import SettledRows, stack
from pmwatch.detect.takeover import Change, VerdictMemory
from pmwatch.errors import PmwatchError
from pmwatch.tables import RowLog


def dependency_order(detectors: list[Detector]) -> list[Detector]:
    """Detectors sorted so that every one comes after those it requires."""
    by_name = {d.name: d for d in detectors}
    order: list[Detector] = []
    state: dict[str, int] = {}

    def visit(d: Detector, path: tuple[str, ...]) -> None:
        if state.get(d.name) == 2:
            return
        if state.get(d.name) == 1:
            raise PmwatchError(f"detectors require each other in a circle: {' -> '.join(path + (d.name,))}")
        state[d.name] = 1
        for req in d.requires:
            if req not in by_name:
                raise PmwatchError(f"detector {d.name!r} requires {req!r}, which is not enabled")
            visit(by_name[req], path + (d.name,))
        state[d.name] = 2
        order.append(d)

    for d in detectors:
        visit(d, ())
    return order


@dataclass
class DetectionEngine(VerdictMemory):
    """Detection for one device (see the module docstring)."""

    device: str
    detectors: list[Detector]
    stream_detectors: list[StreamDetector] = field(default_factory=list)
    tick_ms: int = 10
    curve_source: Any = None
    history_window: int = 50
    #: the profile's median and MAD are over the last this many executions of the history
    #: reference: a profile is four fifths of what a history execution holds (30 channels × 32
    #: bins), and it serves only runs with too few executions of their own
    profile_window: int = 10
    settle_after: int = 0
    on_settle: Callable[[list[int]], None] | None = None
    level_runs: int = 50  # E_PMI levels kept per PM_id of settled runs (the drift window)
    #: fills in the features of executions given without them (``filled=False``), all at once
    #: when some are first needed: a restart whose verdicts were saved may need none
    features_source: Callable[[list[Execution]], None] | None = None
    isolation: Isolation = field(default_factory=Isolation)  # the detectors' failures (see pmwatch.detect.isolation)

    def __post_init__(self) -> None:
        if self.history_window < 1 or self.profile_window < 1:
            raise ValueError("history_window and profile_window must be at least 1")
        self.detectors = dependency_order(self.detectors)
        super().__post_init__()
        self.closed_order: list[int] = []  # program_idx in the order the runs closed
        #: what settled groups leave for reports (filled by ``on_settle``), columnar: "anomalies"
        #: (rows of the anomalies table with their reasons) and "variance" (PM_idx variances);
        #: the ingest may leave their first rows in the store until they are asked for
        self.settled: dict[str, RowLog] = {
            "anomalies": RowLog("settled_anomalies", self.device),
            "variance": RowLog("pm_variance", self.device),
        }
        self.levels: dict[
            int, list[tuple[int, int, np.ndarray]]
        ] = {}  # per PM_id of settled runs: (program_idx, t_ms, E_PMI medians)
        self._to_settle: list[int] = []  # closed runs due to settle, in order
        self.stream_state: dict[str, dict[int, dict[str, Any]]] = {d.name: {} for d in self.stream_detectors}
        self.intervals = RowLog("intervals", self.device)  # every interval of the stream detectors
        self._run_program: dict[int, int] = {}  # program_idx -> program_id of closed runs
        #: program_ids whose PM_ids keep no history of settled runs (a newer version settled)
        self.superseded: set[int] = set()
        #: per population detector: the measures of the groups of settled runs, as rows (they are
        #: kept only so: a settled group's measure is one row of the population, for ever)
        self._settled_rows: dict[str, SettledRows] = {}

    # --- runs and samples -----------------------------------------------------------------------------------
    def add_runs(self, runs: list[dict]) -> None:
        """Program runs that ended, in the order they ended, each once every execution of it has
        been given: their PM groups are closed (and judged once more); older runs settle."""
        for r in runs:
            run = r["program_idx"]
            if run in self.closed_runs:
                continue
            self.closed_runs.add(run)
            self.closed_order.append(run)
            self.revision += 1
            self._run_program[run] = r["program_id"]
            self._dirty.update(g for g in self._run_groups.get(run, ()) if g in self.groups)
            if self.settle_after and len(self.closed_order) > self.settle_after:
                target = self.closed_order[-1 - self.settle_after]
                if target not in self.settled_runs:
                    self._to_settle.append(target)

    def add_samples(self, t: np.ndarray, ch: np.ndarray, val: np.ndarray) -> list[tuple[str, Interval]]:
        """Samples in time order (as released by the indexer) for the stream detectors."""
        found: list[tuple[str, Interval]] = []
        if not self.stream_detectors or len(t) == 0:
            return found
        order = by_channel(ch)
        ch_sorted, t_sorted, val_sorted = ch[order], t[order], val[order]  # each channel's samples one slice
        t_sorted.flags.writeable = val_sorted.flags.writeable = False  # shared by the stream detectors
        edges = np.flatnonzero(np.diff(ch_sorted)) + 1
        for lo, hi in zip(np.concatenate([[0], edges]).tolist(), np.concatenate([edges, [len(ch_sorted)]]).tolist()):
            c = int(ch_sorted[lo])
            joint, parameter = self.channels[c]
            for det in self.stream_detectors:
                state = self.stream_state[det.name].setdefault(c, {"tick_ms": self.tick_ms})
                feed = partial(det.feed, t_sorted[lo:hi], val_sorted[lo:hi], state, joint, parameter)
                for interval in self.isolation.feed(det, feed):
                    found.append((det.name, interval))
        self.intervals.extend(interval_rows(found))
        return found

    def replace_detectors(self, detectors: list[Detector]) -> None:
        """Judge every group in memory again with these detectors (e.g. after a threshold change);
        settled groups keep their verdicts and their part of the population.

        Verdicts that end up the same are not reported as changes."""
        self.detectors = dependency_order(detectors)
        self.results = {d.name: {} for d in self.detectors}
        population = {d.name for d in self.detectors if d.population}
        self.measures = {name: {} for name in population}
        self.summaries = {}
        self._settled_rows = {name: rows for name, rows in self._settled_rows.items() if name in population}
        self.verdicts = {k: v for k, v in self.verdicts.items() if k[0] in self.results}
        self._dirty.update(self.groups)
        self.revision += 1

    # --- judging ---------------------------------------------------------------------------------
    def run(self, settle_only: bool = False) -> list[Change]:
        """Settle what is due and judge what changed (``settle_only``: leave that for the next
        run); return every PMI verdict first made or changed."""
        changes: list[Change] = []
        if self._to_settle or (self._dirty and not settle_only):
            self.revision += 1
        while self._to_settle:
            run = self._to_settle.pop(0)
            members = self.settled_runs | {run}
            groups = sorted(g for g in self._run_groups.get(run, ()) if g in self.groups)
            if groups:
                self._dirty.difference_update(groups)
                changes += self._judge(set(groups), members)
            self._settle(run, groups)
        if settle_only:
            return changes
        dirty = self._dirty & self.groups.keys()
        self._dirty = set()
        if dirty:
            changes += self._judge(dirty, None)
        return changes

    def _judge(self, dirty: set[int], runs: set[int] | None) -> list[Change]:
        """Judge ``dirty`` groups with every detector in dependency order. A population comes
        from the groups of program ``runs`` (to settle them); None: from every group, and when a
        cut moves every group is judged again."""
        for g in dirty:
            self._built.pop(g, None)
        touched = set(dirty)
        changed: dict[str, set[int]] = {}
        for det in self.detectors:
            targets = set(dirty)
            for req in det.requires:
                targets |= changed.get(req, set())
            targets = self.isolation.judgeable(det, targets, self.results)  # those its requirements judged
            population = None
            if det.population:
                store = self.measures[det.name]
                for group in self._groups(targets):
                    self._attach_requirements(det, group)
                    self.isolation.measure(det, group, store)
                population = Population(self._population(det.name, runs))
                summary = self.isolation.summary(det, population, self.summaries)
                before = self.summaries.get(det.name)
                if (
                    summary is not None
                    and runs is None
                    and (before is None or before.shape != summary.shape or not np.array_equal(before, summary, equal_nan=True))
                ):
                    # every group may be judged differently now
                    targets = self.isolation.judgeable(det, self.groups, self.results)
                    self.summaries[det.name] = summary
            mine: set[int] = set()
            for g, group in zip(targets, self._groups(targets)):
                self._attach_requirements(det, group)
                verdict = self.isolation.judge(det, group, population, self.measures.get(det.name))
                previous = self.results[det.name].pop(g, None)
                if verdict is not None:
                    self.results[det.name][g] = verdict
                if previous is None or verdict is None or not _same(previous, verdict):
                    mine.add(g)
            changed[det.name] = mine
            touched |= mine
        return self._changes(touched)

    def _settle(self, run: int, groups: list[int]) -> None:
        """Keep the E_PMI levels of the judged groups of ``run``, hand the groups to ``on_settle``,
        keep the history they still serve, and forget the rest."""
        for g in groups:
            group = self._group(g)
            trusted = group.info_only
            if trusted.any():
                with quiet_nan():
                    level = nan_median(group.mean[trusted])
                kept = self.levels.setdefault(group.context.pm_id, [])
                kept.append((run, int(group.start_ms[trusted].min()), level))
                del kept[: -self.level_runs]
        if groups and self.on_settle is not None:
            self.on_settle(groups)
        for g in groups:
            group = self._group(g)
            for pmi in group.pmi_idx.tolist():
                self._pm_idx_of.pop(pmi, None)
                for det in self.results:
                    self.verdicts.pop((det, pmi), None)
            for res in self.results.values():
                res.pop(g, None)
            self._forget(g)
            for cache in (self.groups, self._outlines, self._levels_cache):
                cache.pop(g, None)
        width = len(self.channels)
        for name, store in self.measures.items():
            self._settled_rows.setdefault(name, SettledRows()).extend(stack([store.pop(g) for g in groups if g in store], width))
        self.settled_runs.add(run)
        self._supersede(run)
        self.references.settle({self.pm_rows[g]["pm_id"] for g in groups}, self.settled_runs)

    def _supersede(self, run: int) -> None:
        """Forget the settled history of older versions of ``run``'s program that did not run in
        the ``settle_after`` runs closed after it: programs are edited, and the PM_ids of an old
        version would otherwise keep their history tails for ever. A group of such a version still
        in memory (the old version runs again) is judged again without that history; whether
        and when a version is superseded depends on the order runs closed in, not on reading."""
        program = self._run_program.get(run)
        if program not in self.programs:
            return
        at = self.closed_order.index(run)
        recent = {self._run_program[r] for r in self.closed_order[at + 1 : at + 1 + self.settle_after]}
        name = self.programs[program][0]
        older = {q for q, (n, _) in self.programs.items() if n == name and q < program and q not in recent} - self.superseded
        if not older:
            return
        self.superseded |= older
        self.references.drop_settled(older, self.settled_runs)
        for g in self.groups:
            if self.pm_rows[g]["program_id"] in older:
                self._forget(g)
                self._dirty.add(g)

    def _attach_requirements(self, det: Detector, group: PMGroup) -> None:
        g = group.context.pm_idx
        group.results = {req: self.results[req][g] for req in det.requires}

    def _population(self, name: str, runs: set[int] | None) -> np.ndarray:
        """The measures of detector ``name`` of the groups of program ``runs`` (None: of every
        group; else the settled runs and the one settling) as rows, in no particular order: those
        of settled runs as they were stacked when each settled, then the rest."""
        store = self.measures[name]
        if runs is None:
            rest = [g for g in self.groups if g in store]
        else:
            rest = [
                g
                for r in sorted(runs - self.settled_runs)
                for g in self._run_groups.get(r, ())
                if g in store and g in self.groups
            ]
        return self._settled_rows.setdefault(name, SettledRows()).joined(stack((store[g] for g in rest), len(self.channels)))

    def add_settled_rows(self, name: str, rows: np.ndarray) -> None:
        """The measures of detector ``name`` of groups of settled runs (a restart's), as the rows
        of :func:`pmwatch.detect.population.stack`, in the order they settled."""
        if name in self.measures:
            self._settled_rows.setdefault(name, SettledRows()).extend(rows)

    @property
    def settle_due(self) -> bool:
        """Runs are waiting to settle (the next :meth:`run` settles them)."""
        return bool(self._to_settle)


def _same(a: Verdicts, b: Verdicts) -> bool:
    """Would a detector that requires these verdicts see any difference?"""
    if a.anomalous.shape != b.anomalous.shape or not np.array_equal(a.anomalous, b.anomalous):
        return False
    if not np.array_equal(a.score, b.score, equal_nan=True) or a.details.keys() != b.details.keys():
        return False
    return all(np.array_equal(a.details[k], b.details[k], equal_nan=True) for k in a.details)


def interval_rows(found: list[tuple[str, Interval]]) -> list[dict[str, Any]]:
    """Rows of the ``intervals`` table for intervals the stream detectors found, as (detector, interval)."""
    return [
        {
            "detector": name,
            "joint": i.joint,
            "parameter": i.parameter,
            "start_ms": i.start_ms,
            "end_ms": i.end_ms,
            "score": i.score,
        }
        for name, i in found
    ]
