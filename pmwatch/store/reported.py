"""What ``--once`` has already reported: one Arrow file per store, so that each run reports only new anomalies.

The file ``STORE/reported.arrow`` lists every anomaly a new-only run has printed, by its key (see
:func:`anomaly_key`), with the time of that run. It is rewritten whole (sealed: temporary name,
flush, rename) after the run's output is written, so a crash in between reports the anomalies
again rather than losing them. Its footer holds its CRC-32 (pmwatch/store/integrity.py): a
damaged file is moved to the quarantine, and the run stops with a line that says so.
"""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pyarrow as pa

from pmwatch.errors import PmwatchError
from pmwatch.store.integrity import checked_table_bytes, quarantine, read_checked_table
from pmwatch.store.segments import Damaged, seal_bytes, write_options
from pmwatch.tables import TS

FILE = "reported.arrow"
SCHEMA = pa.schema(
    [
        ("device", pa.string()),
        ("detector", pa.string()),
        ("pmi_idx", pa.int32()),
        ("joint", pa.int8()),
        ("parameter", pa.string()),
        ("start_time", TS),
        ("reported_at", TS),
    ]
)

Key = tuple[str, str, int | None, int | None, str | None, int | None]


def anomaly_key(a: dict[str, Any]) -> Key:
    """What identifies an anomaly across runs. An execution's anomaly is its device, detector,
    PMI_idx and (for a per-channel detector) channel; a combined verdict's channel is only its
    strongest reason's, which may change, so it is left out. A stream interval is identified by
    its channel and start."""
    if a.get("pmi_idx") is None:
        return (a["device"], a["detector"], None, a.get("joint"), a.get("parameter"), a["start_ms"])
    if "reasons" in a:
        return (a["device"], a["detector"], a["pmi_idx"], None, None, None)
    return (a["device"], a["detector"], a["pmi_idx"], a.get("joint"), a.get("parameter"), None)


class ReportedLog:
    """The keys of every anomaly reported so far in one store."""

    def __init__(self, store_path: Path) -> None:
        self.path = store_path / FILE
        self.exists = self.path.is_file()
        self._rows: list[dict[str, Any]] = []
        if self.exists:
            try:
                self._rows = read_checked_table(self.path).to_pylist()
            except OSError as exc:
                raise PmwatchError(
                    f"{self.path}: unreadable ({exc.strerror or exc}); delete it to report every anomaly again"
                ) from None
            except Damaged as exc:
                try:
                    away = f"moved to {quarantine(store_path, self.path).relative_to(store_path)}"
                except OSError as err:
                    away = f"delete it ({err.strerror or err} when moving it to the quarantine)"
                raise PmwatchError(
                    f"{self.path} is damaged ({exc}): {away}; the next run reports every current anomaly as new"
                ) from None
        self.keys: set[Key] = {self._key(r) for r in self._rows}

    @staticmethod
    def _key(row: dict[str, Any]) -> Key:
        start = row["start_time"]
        start_ms = None if start is None or row["pmi_idx"] is not None else int(start.timestamp() * 1000)
        return (row["device"], row["detector"], row["pmi_idx"], row["joint"], row["parameter"], start_ms)

    def new(self, anomalies: list[dict[str, Any]]) -> list[dict[str, Any]]:
        """The anomalies not reported before, in their order."""
        return [a for a in anomalies if anomaly_key(a) not in self.keys]

    def add(self, anomalies: list[dict[str, Any]], now_ms: int) -> int:
        """Remember ``anomalies`` as reported at ``now_ms`` (written by :meth:`save`); return how
        many were not known yet."""
        before = len(self.keys)
        for a in anomalies:
            key = anomaly_key(a)
            if key in self.keys:
                continue
            self.keys.add(key)
            device, detector, pmi_idx, joint, parameter, _ = key
            self._rows.append(
                {
                    "device": device,
                    "detector": detector,
                    "pmi_idx": pmi_idx,
                    "joint": joint,
                    "parameter": parameter,
                    "start_time": datetime.fromtimestamp(a["start_ms"] / 1000, UTC),
                    "reported_at": datetime.fromtimestamp(now_ms / 1000, UTC),
                }
            )
        return len(self.keys) - before

    def save(self) -> None:
        try:
            seal_bytes(self.path, checked_table_bytes(pa.Table.from_pylist(self._rows, schema=SCHEMA), write_options("reported")))
        except OSError as exc:
            raise PmwatchError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self.exists = True
