"""What the detection engine holds of a device: its channels, the index's identities, the
executions of the PM groups in memory, which runs closed and settled, the WARN/ERROR events, and
the PM groups built from them (see ``pmwatch.detect.engine`` for what judges and settles them)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from pmwatch.detect.base import nan_median, quiet_nan
from pmwatch.detect.execution import Execution, info_only
from pmwatch.detect.group import Context, History, PMGroup
from pmwatch.detect.pmrows import PMRows
from pmwatch.detect.references import HistoryReferences


class GroupMemory:
    """The executions and identities detection was given, and the PM groups built of them.

    ``revision`` counts changes of what the verdicts are made of or say: while it stays, what was
    saved of them (the store's snapshots) is still what they are. ``_dirty`` holds the groups
    whose executions, channels or closing changed since they were last judged."""

    device: str
    curve_source: Any
    history_window: int
    profile_window: int
    features_source: Callable[[list[Execution]], None] | None

    def __post_init__(self) -> None:
        self.channels: list[tuple[int, str]] = []
        self.groups: dict[int, list[Execution]] = {}
        self.pm_rows = PMRows()  # of every PM_idx seen, settled ones included
        self.programs: dict[int, tuple[str, str]] = {}
        self.motions: dict[int, tuple[str, str]] = {}
        self.closed_runs: set[int] = set()
        self.settled_runs: set[int] = set()
        self.events: list[dict[str, Any]] = []  # WARN and ERROR records
        self.references = HistoryReferences(self.history_window, self.profile_window)
        self.revision = 0
        self._dirty: set[int] = set()
        self._event_index: tuple[np.ndarray, np.ndarray] = (np.empty(0, np.int64), np.empty(0, np.int64))
        self._built: dict[int, PMGroup] = {}
        self._pm_idx_of: dict[int, int] = {}  # PMI_idx -> PM_idx
        self._run_groups: dict[int, list[int]] = {}  # program_idx -> its PM_idx
        self._outlines: dict[int, tuple[int, np.ndarray, np.ndarray, np.ndarray]] = {}  # per group: (executions, its outline)
        self._unfilled: list[Execution] = []  # given without their features (see features_source)
        self._levels_cache: dict[
            int, tuple[tuple[int, int], tuple[int, np.ndarray] | None]
        ] = {}  # per group: ((executions, channels), level)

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

    def add_history(self, executions: list[Execution], filled: bool = True) -> None:
        """Executions of settled runs that still serve as their PM_id's history reference."""
        if not filled:
            self._unfilled.extend(executions)
        for e in executions:
            self.references.file(e)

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
            self.references.file(e)

    def _fill(self) -> None:
        """Have the features of every execution at hand."""
        if self._unfilled:
            assert self.features_source is not None, "executions were given without their features, and no features_source"
            unfilled, self._unfilled = self._unfilled, []
            self.features_source(unfilled)
            self.references.slim(
                {e.row["pm_id"] for e in unfilled if e.row["program_idx"] in self.settled_runs}, self.settled_runs
            )

    # --- the groups --------------------------------------------------------------------------------
    def row(self, g: int) -> dict[str, Any]:
        """The ``pm_idx`` row of group ``g`` (its PM_id, run, boot, motion and program)."""
        return self.pm_rows.get(g) or self.groups[g][0].row

    def context(self, g: int) -> Context:
        """Where the PM group ``g`` sits in the index, and the names of its program and motion."""
        row = self.row(g)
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
        of its PM group, without building its features)."""
        executions = self.groups[g]
        cached = self._outlines.get(g)
        if cached is None or cached[0] != len(executions):  # executions are only ever added
            rows = sorted((e.row for e in executions), key=lambda r: r["pmi_idx"])
            pmi_idx, start, end = (np.array([r[k] for r in rows], dtype=np.int64) for k in ("pmi_idx", "start_ms", "end_ms"))
            cached = self._outlines[g] = (len(rows), pmi_idx, start, end)
        return cached[1], cached[2], cached[3]

    def pm_idx_of(self, pmi_idx: int) -> int | None:
        """The PM group in memory of execution ``pmi_idx`` (None: none)."""
        return self._pm_idx_of.get(pmi_idx)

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

    def level(self, g: int) -> tuple[int, np.ndarray] | None:
        """The first start (ms) and the median E_PMI per channel of the INFO-only executions of
        group ``g`` (None: it has none)."""
        executions = self.groups[g]
        key = (len(executions), len(self.channels))  # executions are only ever added
        cached = self._levels_cache.get(g)
        if cached is not None and cached[0] == key:
            return cached[1]
        trusted = [e for e in executions if info_only(e.row)]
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

    def _group(self, g: int) -> PMGroup:
        return self._groups([g])[0]

    def _groups(self, gs: Iterable[int]) -> list[PMGroup]:
        """The PM groups ``gs``; those not built yet are built, their histories together."""
        gs = list(gs)
        missing = [g for g in gs if g not in self._built]
        if missing:
            histories = self.references.histories({g: self.row(g) for g in missing}, len(self.channels), self._fill)
            for g in missing:
                self._built[g] = self._build(g, histories[g])
        return [self._built[g] for g in gs]

    def _forget(self, g: int) -> None:
        """Forget the built group ``g`` and its reference (to be built again, or settled)."""
        self._built.pop(g, None)
        self.references.forget(g)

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
        row = self.row(g)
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
