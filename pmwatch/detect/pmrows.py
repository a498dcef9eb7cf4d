"""The rows of a device's ``pm_idx`` table as the detection engine keeps them: columns of
integers, not a dictionary per PM_idx.

The engine keeps the row of every PM_idx it has seen, settled ones included (reports, drift and
the UI name a settled PM_idx by it), so they grow with the log for as long as pmwatch runs: as
a dictionary per PM_idx (the indexer's row of seven integers) each took 430 bytes, as a row of
these columns 48."""

from __future__ import annotations

import bisect
from array import array
from collections.abc import Iterable, Iterator
from typing import Any

#: the columns of the ``pm_idx`` table the engine and its readers use (the rest stay in the store)
FIELDS = ("pm_idx", "program_idx", "motion_id", "pm_id", "program_id", "boot_idx")


class PMRows:
    """PM_idx rows by PM_idx, read as dictionaries of :data:`FIELDS` (made on each read: a
    change to one is not kept)."""

    def __init__(self, rows: Iterable[dict[str, Any]] = ()) -> None:
        self._columns = {name: array("q") for name in FIELDS}
        self._keys = self._columns["pm_idx"]  # ascending: PM_idx are numbered in log order
        for row in rows:
            self.add(row)

    def add(self, row: dict[str, Any]) -> None:
        """Keep ``row`` (the one of its PM_idx kept before, if any, is replaced)."""
        g = row["pm_idx"]
        at = len(self._keys)
        if at and self._keys[-1] >= g:  # given again, or out of order: its place among the others
            at = bisect.bisect_left(self._keys, g)
            if self._keys[at] == g:
                for name, column in self._columns.items():
                    column[at] = row[name]
                return
        for name, column in self._columns.items():
            column.insert(at, row[name])

    def _at(self, g: int) -> int | None:
        at = bisect.bisect_left(self._keys, g)
        return at if at < len(self._keys) and self._keys[at] == g else None

    def _row(self, at: int) -> dict[str, Any]:
        return {name: column[at] for name, column in self._columns.items()}

    def get(self, g: int, default: Any = None) -> Any:
        at = self._at(g)
        return default if at is None else self._row(at)

    def __getitem__(self, g: int) -> dict[str, Any]:
        at = self._at(g)
        if at is None:
            raise KeyError(g)
        return self._row(at)

    def __contains__(self, g: object) -> bool:
        return isinstance(g, int) and self._at(g) is not None

    def __len__(self) -> int:
        return len(self._keys)

    def __iter__(self) -> Iterator[int]:
        return iter(self._keys)

    def values(self) -> Iterator[dict[str, Any]]:
        return (self._row(at) for at in range(len(self._keys)))
