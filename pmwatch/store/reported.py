"""What ``--once`` has reported: one Arrow file per store, so that each run reports what changed.

The file ``STORE/reported.arrow`` lists every anomaly a new-only run has printed, by its key (see
:func:`anomaly_key`), with the time of that run, the anomaly's state when it was last seen
(``provisional`` while its verdict can still change, ``final`` once it cannot), the record as
printed, and ``cleared_at`` once a later run found it no longer anomalous (and listed it under
``cleared``). An anomaly that turns anomalous again after it was cleared is reported again.

The file is rewritten whole (sealed: temporary name, flush, rename) after the run's output is
written, so a crash in between reports the anomalies again rather than losing them. Its footer
holds its CRC-32 (pmwatch/store/integrity.py): a damaged file is moved to the quarantine, and the
run stops with a line that says so. A file written before states were kept reads as every anomaly
open and final; those anomalies are never listed as cleared (their records were not kept).
"""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pyarrow as pa

from pmwatch.errors import PmwatchError
from pmwatch.lifecycle import CLEARED, FINAL
from pmwatch.store.integrity import checked_table_bytes, quarantine, read_checked_table
from pmwatch.store.lock import StoreLock
from pmwatch.store.segments import Damaged, seal_bytes, write_options
from pmwatch.tables import TS

FILE = "reported.arrow"
LOCK = "reported.lock"  # held from reading the file to writing it: runs beside a live writer may overlap
LOCK_WAIT_S = 60.0
SCHEMA = pa.schema(
    [
        ("device", pa.string()),
        ("detector", pa.string()),
        ("pmi_idx", pa.int32()),
        ("joint", pa.int8()),
        ("parameter", pa.string()),
        ("start_time", TS),
        ("reported_at", TS),
        ("state", pa.string()),
        ("cleared_at", TS),
        ("record", pa.string()),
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


def _ms(moment: datetime) -> int:
    return int(moment.timestamp() * 1000)


def _ts(ms: int) -> datetime:
    return datetime.fromtimestamp(ms / 1000, UTC)


class ReportedLog:
    """Every anomaly reported so far in one store, open or cleared, by key."""

    def __init__(self, store_path: Path) -> None:
        self._lock = StoreLock(store_path, LOCK)
        if not self._lock.try_acquire(LOCK_WAIT_S):
            pid, _ = self._lock.holder()
            raise PmwatchError(f"another pmwatch (pid {pid}) is reporting from the store {store_path}; run again when it is done")
        self.path = store_path / FILE
        self.exists = self.path.is_file()
        self._rows: dict[Key, dict[str, Any]] = {}
        self._changed = False
        try:
            for row in self._read(store_path) if self.exists else ():
                row.setdefault("state", FINAL)
                self._rows[self._key(row)] = row
        except BaseException:
            self.close()
            raise

    def _read(self, store_path: Path) -> list[dict[str, Any]]:
        try:
            return read_checked_table(self.path).to_pylist()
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

    @staticmethod
    def _key(row: dict[str, Any]) -> Key:
        start = row["start_time"]
        start_ms = None if start is None or row["pmi_idx"] is not None else _ms(start)
        return (row["device"], row["detector"], row["pmi_idx"], row["joint"], row["parameter"], start_ms)

    @property
    def keys(self) -> set[Key]:
        """The keys of the anomalies reported and not cleared since."""
        return {k for k, r in self._rows.items() if r.get("cleared_at") is None}

    def new(self, anomalies: list[dict[str, Any]]) -> list[dict[str, Any]]:
        """The anomalies not open in the log (never reported, or cleared since), in their order."""
        open_keys = self.keys
        return [a for a in anomalies if anomaly_key(a) not in open_keys]

    def cleared(self, anomalies: list[dict[str, Any]], devices: set[str] | None = None) -> list[dict[str, Any]]:
        """The open anomalies that are not among ``anomalies`` any more, as the records last
        reported (``state`` "cleared"), in the order they were reported. ``devices``: only those
        of these devices (a device the run did not see is not judged absent)."""
        now = {anomaly_key(a) for a in anomalies}
        gone = [
            r
            for k, r in self._rows.items()
            if r.get("cleared_at") is None and r.get("record") and k not in now and (devices is None or r["device"] in devices)
        ]
        gone.sort(key=lambda r: (r["reported_at"], r["device"], r["pmi_idx"] or 0))
        return [{**json.loads(r["record"]), "state": CLEARED} for r in gone]

    def add(self, anomalies: list[dict[str, Any]], now_ms: int) -> int:
        """Remember ``anomalies`` as reported at ``now_ms`` with their state and record (written
        by :meth:`save`); return how many were not open yet."""
        added = 0
        for a in anomalies:
            key = anomaly_key(a)
            row = self._rows.get(key)
            if row is not None and row.get("cleared_at") is None:
                continue
            added += 1
            device, detector, pmi_idx, joint, parameter, _ = key
            self._rows[key] = {
                "device": device,
                "detector": detector,
                "pmi_idx": pmi_idx,
                "joint": joint,
                "parameter": parameter,
                "start_time": _ts(a["start_ms"]),
                "reported_at": _ts(now_ms),
                "state": a.get("state", FINAL),
                "cleared_at": None,
                "record": json.dumps(a, separators=(",", ":"), default=str),
            }
        self._changed |= added > 0
        return added

    def update(self, anomalies: list[dict[str, Any]]) -> None:
        """Take the current state of the open anomalies among ``anomalies`` (provisional → final)."""
        for a in anomalies:
            row = self._rows.get(anomaly_key(a))
            if row is not None and row.get("cleared_at") is None and row.get("state") != a.get("state", FINAL):
                row["state"] = a.get("state", FINAL)
                self._changed = True

    def clear(self, records: list[dict[str, Any]], now_ms: int) -> None:
        """Mark the anomalies of ``records`` (from :meth:`cleared`) as cleared at ``now_ms``."""
        for r in records:
            row = self._rows.get(anomaly_key(r))
            if row is not None and row.get("cleared_at") is None:
                row["cleared_at"] = _ts(now_ms)
                self._changed = True

    def save(self) -> None:
        """Write the log when it changed, or when it does not exist yet (a first run is remembered).
        The lock stays until :meth:`close`."""
        if not self._changed and self.exists:
            return
        table = pa.Table.from_pylist(list(self._rows.values()), schema=SCHEMA)
        try:
            seal_bytes(self.path, checked_table_bytes(table, write_options("reported")))
        except OSError as exc:
            raise PmwatchError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self.exists, self._changed = True, False

    def close(self) -> None:
        """Release the lock on the file (taken when it was read); it ends with the process too."""
        self._lock.release()
