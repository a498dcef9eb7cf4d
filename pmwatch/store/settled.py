"""The ``settled`` table: what each program run leaves detection when it settles, so that a
restart goes on without its executions (docs/store.md).

A row per group and population detector (``kind`` ``measure:NAME``: the group's measure, its
rows of ``width`` values, or one row of them all for width -1) and per PM_id whose level the run
set (``kind`` ``level``, ``pm_idx`` -1: the E_PMI level at ``time_ms``). A run settled again after
a crash writes its rows again: the newest of each (kind, PM_idx, PM_id, run) holds.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from pmwatch.tables import SCHEMAS

#: per PM_id, its levels as (program_idx, time_ms, E_PMI per channel)
Levels = dict[int, list[tuple[int, int, np.ndarray]]]


def settled_table(device: str, rows: list[dict[str, Any]]) -> pa.Table:
    """Rows of the ``settled`` table (see the store schema)."""
    schema = SCHEMAS["settled"]
    columns = {f.name: [r[f.name] for r in rows] for f in schema if f.name != "device"}
    columns["device"] = [device] * len(rows)
    return pa.Table.from_pydict(
        {f.name: pa.array(columns[f.name], pa.string() if f.name == "device" else f.type) for f in schema}
    ).cast(schema)


def read_settled(table: pa.Table, level_runs: int) -> tuple[dict[str, np.ndarray], Levels]:
    """The newest row of each (kind, PM_idx, PM_id, program_idx) of a ``settled`` table: per
    population detector its groups' measures as rows, in the order they first settled (NaN where
    a row is narrower than the widest), and per PM_id the levels of its last ``level_runs`` runs.

    Decoded with numpy, not row by row: a 15-day store has 15 k rows, a Python loop over them
    took 30 ms of a restart's 0.8 s."""
    if table.num_rows == 0:
        return {}, {}
    kinds = pc.dictionary_encode(table["kind"]).combine_chunks()
    code = kinds.indices.to_numpy().astype(np.int64)
    pm_idx, pm_id, run, width = (table[n].to_numpy().astype(np.int64) for n in ("pm_idx", "pm_id", "program_idx", "width"))
    order = np.lexsort((run, pm_id, pm_idx, code))  # stable: a key's rows stay in stored order
    keys = np.stack([code, pm_idx, pm_id, run], axis=1)[order]
    starts = np.flatnonzero(np.r_[True, (keys[1:] != keys[:-1]).any(axis=1)])
    ends = np.r_[starts[1:], len(keys)] - 1
    newest = order[ends][np.argsort(order[starts], kind="stable")]
    values = table["values"].combine_chunks()
    flat, offsets = values.values.to_numpy(zero_copy_only=False).astype(np.float64), values.offsets.to_numpy()
    measures: dict[str, np.ndarray] = {}
    levels: Levels = {}
    for c, kind in enumerate(kinds.dictionary.to_pylist()):
        rows = newest[code[newest] == c]
        if kind.startswith("measure:"):
            measures[kind[8:]] = _measure_rows(flat, offsets[rows], offsets[rows + 1], width[rows])
        elif kind == "level":
            rows = rows[np.lexsort((run[rows], pm_id[rows]))]  # per PM_id, by run
            rows = rows[np.searchsorted(pm_id[rows], pm_id[rows], side="right") - np.arange(len(rows)) <= level_runs]
            times = table["time_ms"].to_numpy()
            for i in rows.tolist():
                levels.setdefault(int(pm_id[i]), []).append(
                    (int(run[i]), int(times[i]), flat[offsets[i] : offsets[i + 1]].copy())
                )
    return measures, levels


def _measure_rows(flat: np.ndarray, start: np.ndarray, end: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Groups' measures, stored as ``flat[start:end]`` each, as rows: a measure of width -1 is
    one row, of width k its values k at a time; a row narrower than the widest ends in NaN."""
    length = end - start
    one_row = width < 0
    width = np.where(one_row, length, width)
    count = np.where(one_row, 1, length // np.maximum(width, 1))  # a (C,) measure of no channels is a row of NaN
    if not count.any():
        return np.empty((0, 0))
    out = np.full((int(count.sum()), int(width[count > 0].max())), np.nan)
    owner = np.repeat(np.arange(len(length)), length)
    at = np.arange(int(length.sum())) - np.repeat(np.cumsum(length) - length, length)
    w = width[owner]
    out[(np.cumsum(count) - count)[owner] + at // w, at % w] = flat[start[owner] + at]
    return out
