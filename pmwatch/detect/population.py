"""The population measures of the groups of settled runs, kept as rows for ever (a settled
group's measure is one row of every later population), and groups' measures stacked as rows."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np


def stack(measures: Iterable[np.ndarray], width: int) -> np.ndarray:
    """Groups' measures as rows: a (C,) measure is one row, an (m, k) one m rows (``width``
    columns when there are none)."""
    rows = [np.atleast_2d(v) for v in measures if np.size(v) or np.ndim(v) == 1]
    width = max((r.shape[1] for r in rows), default=width)
    out = np.full((sum(len(r) for r in rows), width), np.nan)
    at = 0
    for r in rows:
        out[at : at + len(r), : r.shape[1]] = r
        at += len(r)
    return out


class SettledRows:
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
