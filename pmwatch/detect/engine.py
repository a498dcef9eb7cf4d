"""The detection engine of one device: feeds detectors, keeps their verdicts, reports changes.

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

import bisect
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import partial
from operator import attrgetter
from typing import Any

import numpy as np

from pmwatch.channels import by_channel
from pmwatch.detect.base import Detector, Interval, Population, StreamDetector, Verdicts, nan_median, quiet_nan
from pmwatch.detect.group import Context, History, PMGroup, log_spread
from pmwatch.detect.isolation import Isolation
from pmwatch.detect.pmrows import PMRows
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


_NO_FEATURES = np.empty(0)  # of an execution whose features are not given yet (shared: it has nothing to change)
#: what a settled history execution keeps of its ``pmis`` row (see ``DetectionEngine._slim_history``)
_HISTORY_KEYS = ("pmi_idx", "pm_id", "program_id", "program_idx", "duration_ms", "n_warn", "n_error", "truncated")


def _unfilled() -> Any:
    return field(default_factory=lambda: _NO_FEATURES)


@dataclass
class Execution:
    """One completed PMI: its ``pmis`` row (times in ms) and its features per channel id (given
    later for one restored from the store: see ``DetectionEngine.features_source``). One kept
    as history after its run settled keeps only part of them (see ``DetectionEngine._slim_history``)."""

    row: dict[str, Any]
    channels: np.ndarray = _unfilled()
    count: np.ndarray = _unfilled()
    mean: np.ndarray = _unfilled()
    std: np.ndarray = _unfilled()
    minimum: np.ndarray = _unfilled()
    maximum: np.ndarray = _unfilled()
    rough: np.ndarray = _unfilled()
    profile: np.ndarray = _unfilled()  # (channels, bins), float32 (as stored)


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
    """The verdicts of one PM group and what they were made from (see :meth:`DetectionEngine.judged`)."""

    closed: bool
    pmi_idx: np.ndarray  # its executions
    reference: np.ndarray  # the PMI_idx of its history reference
    verdicts: dict[str, Verdicts]  # per detector
    measures: dict[str, np.ndarray]  # per population detector
    level: tuple[int, np.ndarray] | None  # see DetectionEngine._level


@dataclass
class DetectionEngine:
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
        self.channels: list[tuple[int, str]] = []
        self.groups: dict[int, list[Execution]] = {}
        self.pm_rows = PMRows()  # of every PM_idx seen, settled ones included
        self.programs: dict[int, tuple[str, str]] = {}
        self.motions: dict[int, tuple[str, str]] = {}
        self.closed_runs: set[int] = set()
        self.closed_order: list[int] = []  # program_idx in the order the runs closed
        self.settled_runs: set[int] = set()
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
        self.events: list[dict[str, Any]] = []  # WARN and ERROR records
        self._event_index: tuple[np.ndarray, np.ndarray] = (np.empty(0, np.int64), np.empty(0, np.int64))
        self.results: dict[str, dict[int, Verdicts]] = {d.name: {} for d in self.detectors}
        self.measures: dict[str, dict[int, np.ndarray]] = {d.name: {} for d in self.detectors if d.population}
        self.summaries: dict[str, np.ndarray] = {}
        self.verdicts: dict[tuple[str, int], tuple[bool, float | None]] = {}
        self.stream_state: dict[str, dict[int, dict[str, Any]]] = {d.name: {} for d in self.stream_detectors}
        self.intervals = RowLog("intervals", self.device)  # every interval of the stream detectors
        self._built: dict[int, PMGroup] = {}
        self._dirty: set[int] = set()
        self._reference: dict[int, list[Execution]] = {}  # per group: the history executions
        self._by_pm_id: dict[int, tuple[list[Execution], list[int]]] = {}  # executions and their runs
        self._pm_idx_of: dict[int, int] = {}  # PMI_idx -> PM_idx
        self._run_groups: dict[int, list[int]] = {}  # program_idx -> its PM_idx
        self._run_program: dict[int, int] = {}  # program_idx -> program_id of closed runs
        #: program_ids whose PM_ids keep no history of settled runs (a newer version settled)
        self.superseded: set[int] = set()
        self._history_cache: dict[int, tuple[int, History]] = {}  # per group: (channels, its history)
        self._outlines: dict[int, tuple[int, np.ndarray, np.ndarray, np.ndarray]] = {}  # per group: (executions, its outline)
        #: counts changes of what the verdicts are made of or say: while it stays, what was
        #: saved of them (the store's snapshots) is still what they are
        self.revision = 0
        self._unfilled: list[Execution] = []  # given without their features (see features_source)
        self._levels_cache: dict[
            int, tuple[tuple[int, int], tuple[int, np.ndarray] | None]
        ] = {}  # per group: ((executions, channels), level)
        #: per population detector: the measures of the groups of settled runs, as rows (they are
        #: kept only so: a settled group's measure is one row of the population, for ever)
        self._settled_rows: dict[str, _Rows] = {}

    # --- input -----------------------------------------------------------------------------------
    def set_channels(self, channels: list[tuple[int, str]]) -> None:
        if len(channels) != len(self.channels):
            self.channels = list(channels)
            self._dirty.update(self.groups)  # every group gains columns
            self.revision += 1

    def add_identities(self, programs: list[dict], motions: list[dict], pm_idx: list[dict]) -> None:
        if programs or motions or pm_idx:
            self.revision += 1
        for p in programs:
            self.programs[p["program_id"]] = (p["name"], p["version"])
        for m in motions:
            self.motions[m["motion_id"]] = (m["name"], m["command"])
        for r in pm_idx:
            self.pm_rows.add(r)
            self._run_groups.setdefault(r["program_idx"], []).append(r["pm_idx"])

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

    def add_history(self, executions: list[Execution], filled: bool = True) -> None:
        """Executions of settled runs that still serve as their PM_id's history reference."""
        if not filled:
            self._unfilled.extend(executions)
        for e in executions:
            self._file_by_pm_id(e)

    def add_events(self, events: list[dict]) -> None:
        self.events.extend(e for e in events if e["level"] >= 2)

    def add_executions(self, executions: list[Execution], filled: bool = True) -> None:
        if executions:
            self.revision += 1
        if not filled:
            self._unfilled.extend(executions)
        for e in executions:
            self.groups.setdefault(e.row["pm_idx"], []).append(e)
            self._dirty.add(e.row["pm_idx"])
            self._pm_idx_of[e.row["pmi_idx"]] = e.row["pm_idx"]
            self._file_by_pm_id(e)

    def _fill(self) -> None:
        """Have the features of every execution at hand."""
        if self._unfilled:
            assert self.features_source is not None, "executions were given without their features, and no features_source"
            unfilled, self._unfilled = self._unfilled, []
            self.features_source(unfilled)
            self._slim_history({e.row["pm_id"] for e in unfilled if e.row["program_idx"] in self.settled_runs})

    def _file_by_pm_id(self, e: Execution) -> None:
        same, runs = self._by_pm_id.setdefault(e.row["pm_id"], ([], []))
        at = bisect.bisect_right(runs, e.row["program_idx"])  # they come in log order; keep it so
        same.insert(at, e)
        runs.insert(at, e.row["program_idx"])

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
    def _build(self, g: int, history: History | None) -> PMGroup:
        self._fill()
        execs = sorted(self.groups[g], key=lambda e: e.row["pmi_idx"])
        n, c = len(execs), len(self.channels)
        arrays = {k: np.full((n, c), np.nan) for k in ("mean", "std", "count", "minimum", "maximum", "rough")}
        bins = next((e.profile.shape[1] for e in execs if e.profile.size), 1)
        # in float32, as the executions hold it: every group in memory stays built between
        # rounds, and a float64 copy doubled what their profiles take (paper scale: 16 → 8 MB)
        profile = np.full((n, c, bins), np.nan, np.float32)
        for i, e in enumerate(execs):
            for name in arrays:
                arrays[name][i, e.channels] = getattr(e, name)
            if e.profile.size:
                profile[i, e.channels] = e.profile
        row = self._row(g)
        context = self.context(g)

        def col(key: str, dtype: Any = np.int64) -> np.ndarray:
            return np.array([e.row[key] for e in execs], dtype=dtype)

        return PMGroup(
            context,
            self.channels,
            col("pmi_idx"),
            col("iteration"),
            col("start_ms"),
            col("end_ms"),
            col("duration_ms"),
            col("n_warn"),
            col("n_error"),
            col("truncated", bool),
            arrays["mean"],
            arrays["std"],
            arrays["count"],
            arrays["minimum"],
            arrays["maximum"],
            arrays["rough"],
            profile,
            closed=row["program_idx"] in self.closed_runs,
            history=history,
            curve_source=self.curve_source,
        )

    def _row(self, g: int) -> dict[str, Any]:
        return self.pm_rows.get(g) or self.groups[g][0].row

    def context(self, g: int) -> Context:
        """Where the PM group ``g`` sits in the index, and the names of its program and motion."""
        row = self._row(g)
        program, version = self.programs.get(row["program_id"], ("", ""))
        motion, command = self.motions.get(row["motion_id"], ("", ""))
        return Context(
            self.device,
            g,
            row["pm_id"],
            row["motion_id"],
            row["program_id"],
            row["program_idx"],
            row["boot_idx"],
            program,
            version,
            motion,
            command,
        )

    def outline(self, g: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """PMI_idx, start and end (ms) of the executions of group ``g`` in PMI_idx order (the rows
        of :meth:`group`, without building its features)."""
        executions = self.groups[g]
        cached = self._outlines.get(g)
        if cached is None or cached[0] != len(executions):  # executions are only ever added
            rows = sorted((e.row for e in executions), key=lambda r: r["pmi_idx"])
            pmi_idx, start, end = (np.array([r[k] for r in rows], dtype=np.int64) for k in ("pmi_idx", "start_ms", "end_ms"))
            cached = self._outlines[g] = (len(rows), pmi_idx, start, end)
        return cached[1], cached[2], cached[3]

    def _reference_of(self, g: int) -> list[Execution]:
        """The executions of the PM_id's reference from runs before this group's (fixed once
        computed: earlier runs are complete when a group first appears, so live and batch runs agree)."""
        reference = self._reference.get(g)
        if reference is None:
            row = self._row(g)
            executions, runs = self._by_pm_id.get(row["pm_id"], ([], []))
            stop = bisect.bisect_left(runs, row["program_idx"])  # executions of earlier runs
            reference = []
            for e in reversed(executions[:stop]):
                if _info_only(e.row):
                    reference.append(e)
                    if len(reference) == self.history_window:
                        break
            reference.reverse()
            self._reference[g] = reference
        return reference

    def _histories(self, gs: Iterable[int]) -> dict[int, History | None]:
        """The robust reference of :meth:`_reference_of` of each group (None for a PM_id's first
        run). Those not cached are computed together, one median per statistic for all the
        references of a length (the same sorts, row by row, as one at a time)."""
        c = len(self.channels)
        out: dict[int, History | None] = {}
        due: dict[tuple[int, int], list[int]] = {}  # (bins, length) -> groups
        for g in gs:
            reference = self._reference_of(g)
            if not reference:
                out[g] = None
                continue
            self._fill()
            cached = self._history_cache.get(g)
            if cached is not None and cached[0] == c:
                out[g] = cached[1]
                continue
            bins = next((e.profile.shape[1] for e in reference[-self.profile_window :] if e.profile.size), 1)
            due.setdefault((bins, len(reference)), []).append(g)
        for (bins, _), members in due.items():
            for g, history in zip(members, _robust([self._reference_of(g) for g in members], c, bins, self.profile_window)):
                self._history_cache[g] = (c, history)
                out[g] = history
        return out

    def _group(self, g: int) -> PMGroup:
        return self._groups([g])[0]

    def _groups(self, gs: Iterable[int]) -> list[PMGroup]:
        """The PM groups ``gs``; those not built yet are built, their histories together."""
        gs = list(gs)
        missing = [g for g in gs if g not in self._built]
        if missing:
            histories = self._histories(missing)
            for g in missing:
                self._built[g] = self._build(g, histories[g])
        return [self._built[g] for g in gs]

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
            for cache in (self.groups, self._built, self._reference, self._history_cache, self._outlines, self._levels_cache):
                cache.pop(g, None)
        for name, store in self.measures.items():
            self._settled_rows.setdefault(name, _Rows()).extend(self._stack([store.pop(g) for g in groups if g in store]))
        self.settled_runs.add(run)
        self._supersede(run)
        pm_ids = {self.pm_rows[g]["pm_id"] for g in groups}
        for pm_id in pm_ids:
            executions, runs = self._by_pm_id[pm_id]
            old = [i for i, r in enumerate(runs) if r in self.settled_runs]
            keep = set([i for i in old if _info_only(executions[i].row)][-self.history_window :])
            drop = set(old) - keep
            self._by_pm_id[pm_id] = (
                [e for i, e in enumerate(executions) if i not in drop],
                [r for i, r in enumerate(runs) if i not in drop],
            )
        self._slim_history(pm_ids)

    def _slim_history(self, pm_ids: Iterable[int]) -> None:
        """Keep of the settled history executions of these PM_ids only what a reference reads:
        their row's :data:`_HISTORY_KEYS`, and their channels, means, spreads and roughness; the
        profile only of the last ``profile_window`` of each PM_id. A reference is the last
        executions before its group's run, and a device's runs follow each other (they settle in
        the order they ran), so the settled part of a reference's last ``profile_window`` is among
        these. A history execution keeps about half of what it held, and no profile but for those
        last ones (the rest is in the store)."""
        for pm_id in pm_ids:
            executions, runs = self._by_pm_id.get(pm_id, ([], []))
            settled = [e for e, r in zip(executions, runs) if r in self.settled_runs]
            for e in settled:
                if len(e.row) > len(_HISTORY_KEYS):
                    e.row = {k: e.row[k] for k in _HISTORY_KEYS}  # a new row: the indexer's may be shared
                e.count = e.minimum = e.maximum = _NO_FEATURES
            for e in settled[: -self.profile_window]:
                e.profile = _NO_FEATURES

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
        for pm_id, (executions, runs) in list(self._by_pm_id.items()):
            if executions and executions[0].row["program_id"] in older:
                kept = [(e, r) for e, r in zip(executions, runs) if r not in self.settled_runs]
                self._by_pm_id[pm_id] = ([e for e, _ in kept], [r for _, r in kept])
        for g in self.groups:
            if self.pm_rows[g]["program_id"] in older:
                for cache in (self._built, self._reference, self._history_cache):
                    cache.pop(g, None)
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
        return self._settled_rows.setdefault(name, _Rows()).joined(self._stack(store[g] for g in rest))

    def add_settled_rows(self, name: str, rows: np.ndarray) -> None:
        """The measures of detector ``name`` of groups of settled runs (a restart's), as the rows
        of :meth:`_stack`, in the order they settled."""
        if name in self.measures:
            self._settled_rows.setdefault(name, _Rows()).extend(rows)

    def _stack(self, measures: Iterable[np.ndarray]) -> np.ndarray:
        """Groups' measures as rows: a (C,) measure is one row, an (m, k) one m rows."""
        rows = [np.atleast_2d(v) for v in measures if np.size(v) or np.ndim(v) == 1]
        width = max((r.shape[1] for r in rows), default=len(self.channels))
        out = np.full((sum(len(r) for r in rows), width), np.nan)
        at = 0
        for r in rows:
            out[at : at + len(r), : r.shape[1]] = r
            at += len(r)
        return out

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
                self._row(g)["program_idx"] in self.closed_runs,
                self.outline(g)[0],
                self._reference_key(g),
                {d.name: self.results[d.name][g] for d in self.detectors},
                {d.name: self.measures[d.name][g] for d in self.detectors if d.population},
                self._level(g),
            )
        return dict(self.summaries), out

    def take_judged(self, summaries: dict[str, np.ndarray], judged: dict[int, Judged], report: bool = True) -> list[Change]:
        """Take over the verdicts of groups judged before a restart by the same detectors (see
        :meth:`judged`) whose executions, closing and history reference are the same now; the
        other groups are judged by the next :meth:`run` (which judges every group again if the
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
                or (self._row(g)["program_idx"] in self.closed_runs) != j.closed
                or not np.array_equal(self.outline(g)[0], j.pmi_idx)
                or not np.array_equal(self._reference_key(g), j.reference)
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

    def _reference_key(self, g: int) -> np.ndarray:
        return np.array([e.row["pmi_idx"] for e in self._reference_of(g)], dtype=np.int64)

    @property
    def settle_due(self) -> bool:
        """Runs are waiting to settle (the next :meth:`run` settles them)."""
        return bool(self._to_settle)

    # --- views --------------------------------------------------------------------------------------
    def group(self, g: int) -> PMGroup:
        """The PM group ``g`` with every detector's verdicts attached."""
        group = self._group(g)
        group.results = {name: res[g] for name, res in self.results.items() if g in res}
        return group

    def event_index(self) -> tuple[np.ndarray, np.ndarray]:
        """The times (ms) and PMI_idx (-1: none) of :attr:`events`, in their order, as arrays."""
        times, pmis = self._event_index
        if len(times) != len(self.events):
            new = self.events[len(times) :]
            self._event_index = (
                np.concatenate([times, np.array([e["t_ms"] for e in new], np.int64)]),
                np.concatenate([pmis, np.array([-1 if e.get("pmi_idx") is None else e["pmi_idx"] for e in new], np.int64)]),
            )
        return self._event_index

    def pm_idx_of(self, pmi_idx: int) -> int | None:
        return self._pm_idx_of.get(pmi_idx)

    def _level(self, g: int) -> tuple[int, np.ndarray] | None:
        """The first start (ms) and the median E_PMI per channel of the INFO-only executions of
        group ``g`` (None: it has none)."""
        executions = self.groups[g]
        key = (len(executions), len(self.channels))  # executions are only ever added
        cached = self._levels_cache.get(g)
        if cached is not None and cached[0] == key:
            return cached[1]
        trusted = [e for e in executions if _info_only(e.row)]
        level = None
        if trusted:
            self._fill()
            means = np.full((len(trusted), key[1]), np.nan)
            for i, e in enumerate(trusted):
                means[i, e.channels] = e.mean
            with quiet_nan():
                level = (min(e.row["start_ms"] for e in trusted), nan_median(means))
        self._levels_cache[g] = (key, level)
        return level

    def run_levels(self) -> dict[int, list[tuple[int, int, np.ndarray]]]:
        """Per PM_id, in run order: (program_idx, first INFO-only start in ms, median E_PMI of its
        INFO-only executions per channel) for every program run, settled ones included."""
        c = len(self.channels)
        out = {pm_id: [(r, t, _padded(level, c)) for r, t, level in kept] for pm_id, kept in self.levels.items()}
        for g in self.groups:  # one PM_idx is one PM_id in one run
            level = self._level(g)
            if level is not None:
                row = self._row(g)
                out.setdefault(row["pm_id"], []).append((row["program_idx"], *level))
        return {pm_id: sorted(levels, key=lambda x: x[0]) for pm_id, levels in sorted(out.items())}


class _Rows:
    """Rows appended block by block to a buffer that doubles as it fills: the measures of
    settled groups, which only grow (a block wider than the rows so far widens them, NaN)."""

    def __init__(self) -> None:
        self._buf = np.full((0, 0), np.nan)
        self._n = 0

    def extend(self, block: np.ndarray) -> None:
        n, width = block.shape
        if n == 0:
            return
        need = self._n + n
        if need > len(self._buf) or width > self._buf.shape[1]:
            buf = np.full((max(need, 2 * len(self._buf)), max(width, self._buf.shape[1])), np.nan)
            buf[: self._n, : self._buf.shape[1]] = self._buf[: self._n]
            self._buf = buf
        self._buf[self._n : need, :width] = block
        self._n = need

    def joined(self, more: np.ndarray) -> np.ndarray:
        """These rows followed by ``more`` (the width of the wider; ``more`` as it is if there
        are no rows here, these if it has none)."""
        if self._n == 0:
            return more
        mine = self._buf[: self._n]
        if len(more) == 0:
            return mine.copy()
        out = np.full((self._n + len(more), max(mine.shape[1], more.shape[1])), np.nan)
        out[: self._n, : mine.shape[1]] = mine
        out[self._n :, : more.shape[1]] = more
        return out


def _padded(level: np.ndarray, width: int) -> np.ndarray:
    """``level`` with NaN for channels found after it was kept (np.pad costs 18 µs a call)."""
    if len(level) == width:
        return level
    out = np.full(width, np.nan)
    out[: len(level)] = level
    return out


def _robust(references: list[list[Execution]], c: int, bins: int, profile_window: int) -> list[History]:
    """The :class:`History` of each reference, all of one length, on ``c`` channels and ``bins``
    profile bins (those of the profile computed when first read, over the reference's last
    ``profile_window`` executions)."""
    executions = list({id(e): e for ref in references for e in ref}.values())  # shared by references
    at = {id(e): i for i, e in enumerate(executions)}
    picks = np.array([[at[id(e)] for e in ref] for ref in references], dtype=np.intp)  # (groups, length)
    means, spreads, roughs = (np.full((len(executions), c), np.nan) for _ in range(3))
    rows = np.repeat(np.arange(len(executions)), [len(e.channels) for e in executions])
    cols = np.concatenate([e.channels for e in executions])
    means[rows, cols] = np.concatenate([e.mean for e in executions])
    spreads[rows, cols] = np.concatenate([log_spread(e.std) for e in executions])  # each in its own dtype, as before
    roughs[rows, cols] = np.concatenate([e.rough for e in executions])
    durations = np.array([[e.row["duration_ms"]] for e in executions], dtype=float)
    # one column per channel and statistic: each column is sorted on its own, as one at a time
    stats = np.concatenate([means, spreads, durations, roughs], axis=1)[picks]
    with quiet_nan():  # all-NaN channels stay NaN
        median = nan_median(stats, axis=1)
        mad = nan_median(np.abs(stats[..., : 2 * c + 1] - median[:, None, : 2 * c + 1]), axis=1)  # not of the roughness
    mean, spread, duration, rough = slice(0, c), slice(c, 2 * c), 2 * c, slice(2 * c + 1, 3 * c + 1)
    return [
        History(
            len(ref),
            len({e.row["program_idx"] for e in ref}),
            median[k, mean],
            mad[k, mean],
            median[k, spread],
            mad[k, spread],
            median[k, rough],
            None,
            None,
            float(median[k, duration]),
            float(mad[k, duration]),
            partial(_profile_stats, ref[-profile_window:], c, bins),
        )
        for k, ref in enumerate(references)
    ]


def _profile_stats(reference: list[Execution], c: int, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """The median and MAD of each profile bin over the executions of ``reference``."""
    profiles = np.full((len(reference), c, bins), np.nan)
    for i, e in enumerate(reference):
        if e.profile.size:
            profiles[i, e.channels] = e.profile
    with quiet_nan():
        median = nan_median(profiles)
        return median, nan_median(np.abs(profiles - median))


def _info_only(row: dict[str, Any]) -> bool:
    return row["n_warn"] == 0 and row["n_error"] == 0 and not row["truncated"]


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
