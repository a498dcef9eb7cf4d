"""History references: per PM_id, the INFO-only executions of earlier runs that a PM group of a
later run is compared with (the history residual, and the profile of runs with too few
executions of their own), and their robust statistics.

A group's reference is fixed when first computed: earlier runs are complete when a group first
appears, so live and batch runs agree. Executions of settled runs stay only as long as they may
serve a reference (the last ``history_window`` INFO-only ones of their PM_id), and keep only what
a reference reads of them.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Iterable
from functools import partial
from typing import Any

import numpy as np

from pmwatch.detect.base import nan_median, quiet_nan
from pmwatch.detect.execution import HISTORY_KEYS, NO_FEATURES, Execution, info_only
from pmwatch.detect.group import History, log_spread


class HistoryReferences:
    """Per PM_id, its executions in log order with their runs, and per PM group its reference
    and that reference's :class:`History` (cached with the channel count it was computed on)."""

    def __init__(self, history_window: int, profile_window: int) -> None:
        self.history_window = history_window
        #: the profile's median and MAD are over the last this many executions of a reference
        self.profile_window = profile_window
        self.by_pm_id: dict[int, tuple[list[Execution], list[int]]] = {}  # executions and their runs
        self._reference: dict[int, list[Execution]] = {}  # per group: the history executions
        self._cache: dict[int, tuple[int, History]] = {}  # per group: (channels, its history)

    def file(self, e: Execution) -> None:
        """Keep ``e`` as a possible reference of later runs of its PM_id."""
        same, runs = self.by_pm_id.setdefault(e.row["pm_id"], ([], []))
        at = bisect.bisect_right(runs, e.row["program_idx"])  # they come in log order; keep it so
        same.insert(at, e)
        runs.insert(at, e.row["program_idx"])

    def of(self, g: int, row: dict[str, Any]) -> list[Execution]:
        """The executions of the reference of group ``g`` (whose ``pm_idx`` row is ``row``): the
        last ``history_window`` INFO-only ones of its PM_id from runs before its own."""
        reference = self._reference.get(g)
        if reference is None:
            executions, runs = self.by_pm_id.get(row["pm_id"], ([], []))
            stop = bisect.bisect_left(runs, row["program_idx"])  # executions of earlier runs
            reference = []
            for e in reversed(executions[:stop]):
                if info_only(e.row):
                    reference.append(e)
                    if len(reference) == self.history_window:
                        break
            reference.reverse()
            self._reference[g] = reference
        return reference

    def key(self, g: int, row: dict[str, Any]) -> np.ndarray:
        """The PMI_idx of the reference of group ``g`` (what a restart compares)."""
        return np.array([e.row["pmi_idx"] for e in self.of(g, row)], dtype=np.int64)

    def histories(self, rows: dict[int, dict[str, Any]], c: int, fill: Callable[[], None]) -> dict[int, History | None]:
        """The :class:`History` of the reference of each group of ``rows`` (group -> its
        ``pm_idx`` row) on ``c`` channels (None for a PM_id's first run). Those not cached are
        computed together, one median per statistic for all the references of a length (the
        same sorts, row by row, as one at a time); ``fill`` first gives every execution its
        features."""
        out: dict[int, History | None] = {}
        due: dict[tuple[int, int], list[int]] = {}  # (bins, length) -> groups
        for g, row in rows.items():
            reference = self.of(g, row)
            if not reference:
                out[g] = None
                continue
            fill()
            cached = self._cache.get(g)
            if cached is not None and cached[0] == c:
                out[g] = cached[1]
                continue
            bins = next((e.profile.shape[1] for e in reference[-self.profile_window :] if e.profile.size), 1)
            due.setdefault((bins, len(reference)), []).append(g)
        for (bins, _), members in due.items():
            for g, history in zip(members, _robust([self.of(g, rows[g]) for g in members], c, bins, self.profile_window)):
                self._cache[g] = (c, history)
                out[g] = history
        return out

    def forget(self, g: int) -> None:
        """Forget the reference of group ``g`` (it settled, or its history changed)."""
        self._reference.pop(g, None)
        self._cache.pop(g, None)

    def settle(self, pm_ids: Iterable[int], settled_runs: set[int]) -> None:
        """Keep of the executions of settled runs of these PM_ids the last ``history_window``
        INFO-only ones (those a later reference may read), slimmed (see :meth:`slim`)."""
        pm_ids = set(pm_ids)
        for pm_id in pm_ids:
            executions, runs = self.by_pm_id[pm_id]
            old = [i for i, r in enumerate(runs) if r in settled_runs]
            keep = set([i for i in old if info_only(executions[i].row)][-self.history_window :])
            drop = set(old) - keep
            self.by_pm_id[pm_id] = (
                [e for i, e in enumerate(executions) if i not in drop],
                [r for i, r in enumerate(runs) if i not in drop],
            )
        self.slim(pm_ids, settled_runs)

    def slim(self, pm_ids: Iterable[int], settled_runs: set[int]) -> None:
        """Keep of the settled history executions of these PM_ids only what a reference reads:
        their row's :data:`HISTORY_KEYS`, and their channels, means, spreads and roughness; the
        profile only of the last ``profile_window`` of each PM_id. A reference is the last
        executions before its group's run, and a device's runs follow each other (they settle in
        the order they ran), so the settled part of a reference's last ``profile_window`` is among
        these. A history execution keeps about half of what it held, and no profile but for those
        last ones (the rest is in the store)."""
        for pm_id in pm_ids:
            executions, runs = self.by_pm_id.get(pm_id, ([], []))
            settled = [e for e, r in zip(executions, runs) if r in settled_runs]
            for e in settled:
                if len(e.row) > len(HISTORY_KEYS):
                    e.row = {k: e.row[k] for k in HISTORY_KEYS}  # a new row: the indexer's may be shared
                e.count = e.minimum = e.maximum = NO_FEATURES
            for e in settled[: -self.profile_window]:
                e.profile = NO_FEATURES

    def drop_settled(self, program_ids: set[int], settled_runs: set[int]) -> None:
        """Forget the executions of settled runs of the PM_ids of these programs (superseded
        versions: see ``DetectionEngine``)."""
        for pm_id, (executions, runs) in list(self.by_pm_id.items()):
            if executions and executions[0].row["program_id"] in program_ids:
                kept = [(e, r) for e, r in zip(executions, runs) if r not in settled_runs]
                self.by_pm_id[pm_id] = ([e for e, _ in kept], [r for _, r in kept])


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
