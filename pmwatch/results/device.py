"""The query objects: :class:`DeviceResults` answers for one device what detection found,
:class:`Results` for every device of an ingest."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.detect import roles
from pmwatch.detect.base import Verdicts
from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.group import PMGroup
from pmwatch.detect.isolation import Isolation
from pmwatch.detect.records import group_anomaly_records
from pmwatch.detect.roles import headline
from pmwatch.detect.takeover import Change
from pmwatch.lifecycle import PROVISIONAL
from pmwatch.pipeline import DevicePipeline, Ingest
from pmwatch.results import anomalies, drift, rates, trace, views
from pmwatch.tables import SCHEMAS


class DeviceResults:
    """What detection found on one device: its anomalies (each with whether its verdict can
    still change), variances, scores, intervals, drift, the trace of one execution and the rows
    the live views show. Settled groups' results and those of the groups in memory come
    together, settled first; the fault window and drift settings are the device's config."""

    def __init__(self, pipeline: DevicePipeline, engine: DetectionEngine) -> None:
        self._p = pipeline
        self._engine = engine
        self.device = pipeline.device
        self._selected = pipeline.detectors.selected if pipeline.detectors is not None else ()
        self.before_ms = int(pipeline.config.get("faults.before_ms"))
        self.after_ms = int(pipeline.config.get("faults.after_ms"))

    @property
    def channels(self) -> list[tuple[int, str]]:
        """The device's channels, (joint, parameter), in column order."""
        return self._engine.channels

    def detectors(self) -> list[str]:
        """The names of the PM detectors, in dependency order, then of the stream detectors."""
        return [d.name for d in self._engine.detectors] + [d.name for d in self._engine.stream_detectors]

    def headline(self) -> list[str]:
        """The PM detectors whose anomalies the views show (see :mod:`pmwatch.detect.roles`)."""
        return headline(self._engine.detectors, self._selected)

    def reported(self, every: bool = False) -> set[str]:
        """Whose anomalies a report lists: those asked for by name (``--detector``), else the
        combined verdict's; with ``every`` (``--all-detectors``) every detector's but a filter's."""
        return roles.reported([*self._engine.detectors, *self._engine.stream_detectors], self._selected, every)

    # --- anomalies --------------------------------------------------------------------------------
    def anomalies_now(self, detectors: set[str] | None = None) -> list[anomalies.Anomaly]:
        """Every anomaly of ``detectors`` (all when None) as a record with whether its verdict is
        final: settled groups' first, then those in memory, then the intervals in time order."""
        return anomalies.anomalies_now(self._engine, self.before_ms, self.after_ms, detectors)

    def anomalies(self, detectors: set[str] | None = None) -> list[dict[str, Any]]:
        """The records of :meth:`anomalies_now`."""
        return [a.record for a in self.anomalies_now(detectors)]

    def take_changes(self) -> tuple[list[Change], list[dict[str, Any]]]:
        """The verdicts first made or changed since the last call, and the anomaly records of
        the groups that settled (and left memory) meanwhile: a live run's (``keep_changes``),
        taken as they are printed."""
        changes, self._p.changes = self._p.changes, []
        settled, self._p.settled_records = self._p.settled_records, []
        return changes, settled

    def group_anomalies(self, groups: set[int]) -> list[dict[str, Any]]:
        """The anomaly records of those of the PM groups ``groups`` still in memory (provisional)."""
        return [dict(r, state=PROVISIONAL) for r in group_anomaly_records(self._engine, groups, self.before_ms, self.after_ms)]

    def anomaly_table(self) -> pa.Table:
        """The ``anomalies`` table (settled rows, then those in memory)."""
        return anomalies.anomaly_table(self._engine)

    def scores(self) -> list[dict[str, Any]]:
        """Every judged PMI's score and verdict per detector, in PMI order."""
        return anomalies.score_records(self._engine)

    def verdicts(self) -> dict[tuple[str, int], tuple[bool, float | None]]:
        """Per (detector, PMI_idx) of the executions in memory: anomalous, and the score (None: not judged)."""
        return dict(self._engine.verdicts)

    def judged_groups(self, detector: str | None = None) -> Iterator[tuple[str, PMGroup, Verdicts]]:
        """Every (detector, PM group, its verdicts) of the groups in memory (of ``detector`` only,
        if given), by detector in dependency order, then in the order the groups were judged."""
        for name, results in self._engine.results.items():
            if detector is not None and name != detector:
                continue
            for g, verdict in results.items():
                yield name, self._engine.group(g), verdict

    def executions(self, pm_idx: int | None = None) -> dict[int, dict[str, Any]]:
        """The ``pmis`` rows (times in ms) of the executions in memory (of PM_idx ``pm_idx`` only,
        if given), by PMI_idx."""
        groups = self._engine.groups
        chosen = groups.values() if pm_idx is None else [groups.get(pm_idx, [])]
        return {e.row["pmi_idx"]: e.row for executions in chosen for e in executions}

    # --- intervals --------------------------------------------------------------------------------
    def intervals(self) -> list[dict[str, Any]]:
        """The stream detectors' intervals as rows (times in ms), in time order."""
        return anomalies.intervals(self._engine)

    def intervals_since(self, n: int) -> tuple[list[dict[str, Any]], int]:
        """The intervals found after the first ``n``, in the order found, and how many there are now."""
        log = self._engine.intervals
        return log.rows(n), len(log)

    # --- variances, drift, trace ---------------------------------------------------------------
    def variance_table(self) -> pa.Table:
        """The ``pm_variance`` table: settled PM_idx first, then those in memory."""
        return anomalies.variance_table(self._engine)

    def variance_texts(self, table: pa.Table) -> pa.ChunkedArray:
        """The report texts of ``table``'s rows (a :meth:`variance_table`) that the store holds;
        null for the rest."""
        stored = self._p.store.read(
            "settled_variance", SCHEMAS["settled_variance"], columns=["program_idx", "pm_idx", "joint", "parameter", "json"]
        )
        return anomalies.variance_texts(self._engine, stored, table)

    def drift(self) -> list[dict[str, Any]]:
        """Every (PM_id, channel) whose E_PMI drifted, as the config's ``drift`` settings and
        ``floors`` say (see :mod:`pmwatch.results.drift`), largest change first."""
        config = self._p.config
        return drift.drift_rows(
            self._engine,
            config.data.get("floors", {}),
            int(config.get("drift.min_runs")),
            float(config.get("drift.min_change")),
            int(config.get("drift.window")),
        )

    def trace(self, pmi_idx: int) -> dict[str, Any] | None:
        """The traceback of one execution in memory (None: no judged execution has that PMI_idx)."""
        return trace.trace(self._engine, pmi_idx, self.before_ms, self.after_ms)

    # --- the live views ---------------------------------------------------------------------------
    def pm_rows(self) -> list[views.PMRow]:
        """The variance table's rows the views show: the newest settled PM_idx, then those in memory."""
        return views.pm_rows(self._engine)

    def shown_anomalies(self, detector: str, limit: int) -> tuple[list[views.AnomalyRow], int]:
        """The anomalies of ``detector`` the views show (the newest ``limit`` settled ones and
        those in memory) and how many executions it flags in all."""
        return views.shown_anomalies(self._engine, self._p.settled_view, detector, limit)

    def rates(self, detector: str) -> tuple[list[dict[str, Any]], dict[str, Any]]:
        """The paper's Table 2 of this device for ``detector`` (see :mod:`pmwatch.results.rates`):
        its rows, zeros included, and the overall rate."""
        return rates.device_rates(self.device, self._p.store, self.anomalies({detector}))

    def failures(self) -> Isolation:
        """The detectors' failures on this device (read it; see :mod:`pmwatch.detect.isolation`)."""
        return self._engine.isolation

    def mark_errors(self, rows: list[views.AnomalyRow]) -> list[views.AnomalyRow]:
        """``rows`` with ``error_near`` set where an ERROR event is inside or in the fault window."""
        return views.mark_errors(self._engine, rows, self.before_ms, self.after_ms)

    def reference_curve(self, pm_idx: int, pmi_idx: int) -> tuple[int | None, Any]:
        """What a traceback draws an execution that is its own representative against: the nearest
        other INFO-only execution of its PM_idx (its PMI_idx, None), or else its PM_id history
        (None, the history: ``n``, ``duration_median``, ``profile_median``), or (None, None)."""
        group = self._engine.group(pm_idx)
        others = [int(x) for x in group.pmi_idx[group.info_only] if int(x) != pmi_idx]
        if others:
            return min(others, key=lambda x: abs(x - pmi_idx)), None
        h = group.history
        return None, (h if h is not None and h.n and np.isfinite(h.duration_median) else None)

    def newest_intervals(self, limit: int) -> list[views.AnomalyRow]:
        """The stream detectors' newest ``limit`` intervals as rows of the views."""
        return views.newest_intervals(self._engine, limit)


class Results:
    """What detection found on every device of ``ingest`` (those that judge: an ingest without
    detectors has none)."""

    def __init__(self, ingest: Ingest) -> None:
        self._ingest = ingest

    def device(self, name: str) -> DeviceResults | None:
        """The results of device ``name`` (None: no such device, or it judges nothing)."""
        p = self._ingest.pipelines.get(name)
        if p is None or p.engine is None:
            return None
        return DeviceResults(p, p.engine)

    def devices(self) -> list[DeviceResults]:
        """The results of every device that judges, by name."""
        found = (self.device(name) for name in sorted(self._ingest.pipelines))
        return [r for r in found if r is not None]
