"""What a live run keeps in memory of the anomalies settled groups left: per detector the newest
few, for the views, and how many executions each flagged in all.

Everything else settled groups left is in the store only (``settled_anomalies``), so that a run
of months holds no more than a run of hours (docs/reliability.md).
"""

from __future__ import annotations

import pyarrow as pa
import pyarrow.compute as pc


class SettledAnomalies:
    """Per detector: its newest ``keep`` settled anomalies (by start, then PMI_idx) and the
    number of distinct executions its settled anomalies flag."""

    def __init__(self, keep: int) -> None:
        self.keep = keep
        self.flagged: dict[str, int] = {}
        self._newest: dict[str, pa.Table] = {}

    def add(self, table: pa.Table) -> None:
        """Take the anomalies of newly settled groups (rows of ``settled_anomalies``; an
        execution settles once, so its rows come in one call)."""
        for detector in pc.unique(table["detector"]).to_pylist():
            mine = table.filter(pc.equal(table["detector"], detector))
            self.flagged[detector] = self.flagged.get(detector, 0) + pc.count_distinct(mine["pmi_idx"]).as_py()
            both = pa.concat_tables([self._newest[detector], mine]) if detector in self._newest else mine
            order = pc.sort_indices(both, [("start_time", "descending"), ("pmi_idx", "descending")])
            self._newest[detector] = both.take(order[: self.keep])  # a copy: what it was cut from can go

    def newest(self, detector: str) -> pa.Table | None:
        """The detector's newest settled anomalies, newest first (None: it has none)."""
        return self._newest.get(detector)
