"""Arrow schemas of the store's tables (documented in docs/store.md) and row → table conversion."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyarrow as pa

from pmwatch.arrow_json import row_texts

TS = pa.timestamp("ms", tz="UTC")
#: the operation log's levels by number, as the events table names them
LEVEL_NAMES = {1: "INFO", 2: "WARN", 3: "ERROR"}
DEVICE = pa.dictionary(pa.int8(), pa.string())
PARAMETER = pa.dictionary(pa.int16(), pa.string())

#: Bump when a table changes incompatibly; a store written by a newer schema is refused, one
#: written by an older schema is migrated when it is opened (``pmwatch/store/migrate.py``).
SCHEMA_VERSION = 2

SCHEMAS: dict[str, pa.Schema] = {
    "boots": pa.schema(
        [
            ("device", DEVICE),
            ("boot_idx", pa.int32()),
            ("start_time", TS),
            ("end_time", TS),
            ("truncated", pa.bool_()),
            ("implicit", pa.bool_()),
            ("file", pa.string()),
            ("offset", pa.int64()),
        ]
    ),
    "programs": pa.schema(
        [
            ("device", DEVICE),
            ("program_id", pa.int32()),
            ("name", pa.string()),
            ("version", pa.string()),
            ("first_program_idx", pa.int32()),
            ("first_seen", TS),
        ]
    ),
    "program_runs": pa.schema(
        [
            ("device", DEVICE),
            ("program_idx", pa.int32()),
            ("program_id", pa.int32()),
            ("boot_idx", pa.int32()),
            ("start_time", TS),
            ("end_time", TS),
            ("truncated", pa.bool_()),
            ("run_tag", pa.string()),
            ("pm_idx_count", pa.int32()),
            ("file", pa.string()),
            ("offset", pa.int64()),
        ]
    ),
    "motions": pa.schema(
        [
            ("device", DEVICE),
            ("motion_id", pa.int32()),
            ("pm_id", pa.int32()),
            ("program_id", pa.int32()),
            ("name", pa.string()),
            ("command", pa.string()),
            ("first_seen", TS),
        ]
    ),
    "pm_idx": pa.schema(
        [
            ("device", DEVICE),
            ("pm_idx", pa.int32()),
            ("program_idx", pa.int32()),
            ("motion_id", pa.int32()),
            ("pm_id", pa.int32()),
            ("program_id", pa.int32()),
            ("boot_idx", pa.int32()),
            ("first_pmi_idx", pa.int32()),
        ]
    ),
    "pmis": pa.schema(
        [
            ("device", DEVICE),
            ("pmi_idx", pa.int32()),
            ("motion_idx", pa.int32()),
            ("pm_idx", pa.int32()),
            ("pm_id", pa.int32()),
            ("motion_id", pa.int32()),
            ("program_id", pa.int32()),
            ("program_idx", pa.int32()),
            ("boot_idx", pa.int32()),
            ("iteration", pa.int32()),
            ("start_time", TS),
            ("end_time", TS),
            ("duration_ms", pa.int64()),
            ("truncated", pa.bool_()),
            ("n_warn", pa.int32()),
            ("n_error", pa.int32()),
            ("n_samples", pa.int64()),
            ("file", pa.string()),
            ("offset", pa.int64()),
            ("start_pos", pa.string()),
            ("target_pos", pa.string()),
        ]
    ),
    "features": pa.schema(
        [
            ("device", DEVICE),
            ("pmi_idx", pa.int32()),
            ("joint", pa.int8()),
            ("parameter", PARAMETER),
            ("count", pa.int64()),
            ("sum", pa.float64()),
            ("sumsq", pa.float64()),
            ("min", pa.float64()),
            ("max", pa.float64()),
            ("mean", pa.float64()),
            ("rough", pa.float64()),
            ("profile", pa.list_(pa.float32())),
        ]
    ),
    "events": pa.schema(
        [
            ("device", DEVICE),
            ("event_idx", pa.int64()),
            ("time", TS),
            ("level", pa.int8()),
            ("level_name", pa.string()),
            ("identifier", pa.string()),
            ("message", pa.string()),
            ("boot_idx", pa.int32()),
            ("program_idx", pa.int32()),
            ("pmi_idx", pa.int32()),
            ("file", pa.string()),
            ("offset", pa.int64()),
        ]
    ),
    "problems": pa.schema(
        [
            ("device", DEVICE),
            ("kind", pa.string()),
            ("file", pa.string()),
            ("offset", pa.int64()),
            ("message", pa.string()),
        ]
    ),
    "anomalies": pa.schema(
        [
            ("device", DEVICE),
            ("detector", pa.string()),
            ("pmi_idx", pa.int32()),
            ("pm_idx", pa.int32()),
            ("pm_id", pa.int32()),
            ("motion_id", pa.int32()),
            ("program_id", pa.int32()),
            ("program_idx", pa.int32()),
            ("boot_idx", pa.int32()),
            ("joint", pa.int8()),
            ("parameter", pa.string()),
            ("score", pa.float64()),
            ("e_pmi", pa.float64()),
            ("e_rep", pa.float64()),
            ("rep_pmi_idx", pa.int32()),
            ("residual", pa.float64()),
            ("relative_residual", pa.float64()),
            ("start_time", TS),
            ("end_time", TS),
        ]
    ),
    "intervals": pa.schema(
        [
            ("device", DEVICE),
            ("detector", pa.string()),
            ("joint", pa.int8()),
            ("parameter", pa.string()),
            ("start_time", TS),
            ("end_time", TS),
            ("score", pa.float64()),
        ]
    ),
    "pm_variance": pa.schema(
        [
            ("device", DEVICE),
            ("pm_idx", pa.int32()),
            ("pm_id", pa.int32()),
            ("program_idx", pa.int32()),
            ("joint", pa.int8()),
            ("parameter", pa.string()),
            ("sigma", pa.float64()),
            ("candidate", pa.bool_()),
            ("n_pmis", pa.int32()),
        ]
    ),
    # what settled PM_idx leave (docs/store.md): a detector's population measure ("measure:NAME",
    # ``values`` reshaped to rows of ``width``) and the run's E_PMI level per channel ("level")
    "settled": pa.schema(
        [
            ("device", DEVICE),
            ("kind", pa.string()),
            ("pm_idx", pa.int32()),
            ("pm_id", pa.int32()),
            ("program_idx", pa.int32()),
            ("time_ms", pa.int64()),
            ("width", pa.int32()),
            ("values", pa.list_(pa.float64())),
        ]
    ),
    "faults": pa.schema(
        [
            ("device", DEVICE),
            ("fault_id", pa.int64()),
            ("time", TS),
            ("level", pa.int8()),
            ("identifier", pa.string()),
            ("message", pa.string()),
            ("pmi_idx", pa.int32()),
            ("window_start", TS),
            ("window_end", TS),
        ]
    ),
    "fault_records": pa.schema(
        [
            ("device", DEVICE),
            ("fault_id", pa.int64()),
            ("time", TS),
            ("level", pa.int8()),
            ("identifier", pa.string()),
            ("message", pa.string()),
        ]
    ),
    "fault_samples": pa.schema(
        [
            ("device", DEVICE),
            ("fault_id", pa.int64()),
            ("time", TS),
            ("joint", pa.int8()),
            ("parameter", PARAMETER),
            ("value", pa.float64()),
        ]
    ),
    "raw": pa.schema(
        [
            ("device", DEVICE),
            ("time", TS),
            ("joint", pa.int8()),
            ("parameter", PARAMETER),
            ("value", pa.float64()),
        ]
    ),
}

# the final anomalies (with a combined verdict's reasons, JSON) and variance rows of settled PM_idx
SCHEMAS["settled_anomalies"] = SCHEMAS["anomalies"].append(pa.field("reasons", pa.string()))
# (with each row's text in the JSON report, not formatted again at every report; see TableRows)
SCHEMAS["settled_variance"] = SCHEMAS["pm_variance"].append(pa.field("json", pa.string()))

# the verdicts of the PM_idx in memory at a commit, one row per array (pmwatch/pipeline/judged.py)
SCHEMAS["judged"] = pa.schema(
    [
        ("device", DEVICE),
        ("pm_idx", pa.int32()),
        ("detector", pa.string()),
        ("array", pa.string()),
        ("dtype", pa.string()),
        ("shape", pa.list_(pa.int32())),
        ("values", pa.large_binary()),
        ("cut", pa.float64()),
    ]
)

# Columns that hold times in milliseconds in the indexer's rows (renamed on the way in).
_TIME_COLUMNS = {
    "start_ms": "start_time",
    "end_ms": "end_time",
    "first_seen_ms": "first_seen",
    "t_ms": "time",
    "window_start": "window_start",
    "window_end": "window_end",
}


def rows_to_table(name: str, device: str, rows: list[dict]) -> pa.Table:
    """A table of ``name``'s schema from the indexer's row dictionaries."""
    schema = SCHEMAS[name]
    columns: dict[str, list] = {f.name: [] for f in schema}
    for row in rows:
        for key, value in row.items():
            columns[_TIME_COLUMNS.get(key, key)].append(value)
    n = len(rows)
    columns["device"] = [device] * n
    if name == "events":
        columns["level_name"] = [LEVEL_NAMES.get(v, str(v)) for v in columns["level"]]
    arrays = []
    for f in schema:
        values = columns[f.name]
        if pa.types.is_dictionary(f.type):
            arrays.append(pa.array(values, pa.string()).dictionary_encode().cast(f.type))
        else:
            arrays.append(pa.array(values, f.type))
    return pa.Table.from_arrays(arrays, schema=schema)


def settled_variance_table(device: str, rows: list[dict]) -> pa.Table:
    """What the variance ``rows`` of settling PM_idx leave in the store: the rows, each with
    its text in the JSON report (written as it is by every later report)."""
    table = rows_to_table("pm_variance", device, rows)
    return table.append_column("json", row_texts(table))


def dictionary(values: list[str], indices, type_: pa.DataType) -> pa.Array:
    """A dictionary array of ``type_`` from a list of distinct strings and integer indices."""
    return pa.DictionaryArray.from_arrays(pa.array(indices, type_.index_type), pa.array(values, pa.string()))


_MS_COLUMNS = {stored: ms for ms, stored in _TIME_COLUMNS.items()}


def table_rows(table: pa.Table) -> list[dict]:
    """Rows of a stored table as the indexer writes them (times in ms, no ``device``)."""
    columns = {}
    for name in table.column_names:
        if name == "device":
            continue
        column = table[name]
        if pa.types.is_timestamp(column.type):
            column = column.cast(pa.int64())
        elif pa.types.is_dictionary(column.type):
            column = column.cast(pa.string())
        columns[_MS_COLUMNS.get(name, name)] = column
    return pa.table(columns).to_pylist() if columns else []


class RowLog:
    """Rows of one table's schema kept columnar (a few bytes a row), appended in order: rows
    given as the indexer's dictionaries are converted a batch at a time.

    The first rows may be in the store only: those a restart found there (``first``), or those a
    commit stored and :meth:`leave` let go. :meth:`table` reads them back and keeps them (a
    report reads every row, often more than once); :meth:`since` and :meth:`rows` read them for
    the call only, and :meth:`in_memory` never."""

    BATCH = 4096
    MAX_PARTS = 64  # then the parts are copied into one table (a table of many tiny chunks is slow to use)

    def __init__(
        self,
        name: str,
        device: str,
        table: pa.Table | None = None,
        first: Callable[[], pa.Table] | None = None,
        first_rows: int | None = None,
    ) -> None:
        """``table``: rows in memory; ``first``, which gives the rows before them (only the store
        holds those) when they are first needed, the first ``first_rows`` of what it reads if
        given (else all)."""
        self.name, self.device = name, device
        self._parts: list[pa.Table] = [table] if table is not None and table.num_rows else []
        self._pending: list[dict] = []
        self._rows = sum(t.num_rows for t in self._parts)
        self._first = first if first_rows != 0 else None
        self._first_rows = first_rows if first_rows else None  # how many ``first`` gives, if known

    @property
    def unread(self) -> bool:
        """Every row is in the store only, and how many there are is not known yet (a restart's)."""
        return self._first is not None and self._first_rows is None and not self._parts and not self._pending

    def _stored(self) -> pa.Table:
        """The rows only the store holds, read now."""
        assert self._first is not None
        table = self._first()
        if self._first_rows is not None:
            if table.num_rows < self._first_rows:
                raise ValueError(f"the store holds {table.num_rows} rows of {self.name}, not the {self._first_rows} it was given")
            table = table.slice(0, self._first_rows)  # rows stored since are in memory too
        return table

    def _load(self) -> None:
        if self._first is not None:
            table = self._stored()
            self._first, self._first_rows = None, None
            if table.num_rows:
                self._parts.insert(0, table)
                self._rows += table.num_rows

    def _count_first(self) -> None:
        """Load the first rows if their number is not known (rows added before them could not be
        told from rows the store holds twice)."""
        if self._first is not None and self._first_rows is None:
            self._load()

    def _in_store_only(self) -> int:
        """How many first rows are not loaded (once :meth:`_count_first` has run)."""
        return (self._first_rows or 0) if self._first is not None else 0

    def __len__(self) -> int:
        self._count_first()
        return self._in_store_only() + self._rows + len(self._pending)

    def leave(self, stored: Callable[[], pa.Table], keep: int = 0) -> None:
        """Let the rows go from memory but the newest ``keep`` (of those in memory): the store
        holds them all, in order, at the head of what ``stored`` gives, which reads them back
        when they are next needed (a ``--once`` backlog asks for them only at its end: 40 MB at
        paper scale; a live run keeps what its views show)."""
        n = len(self)
        self._flush()
        kept = min(keep, self._rows)
        if kept < self._rows:
            tail = pa.concat_tables(self._parts).slice(self._rows - kept)
            # a copy: a slice would hold on to every buffer it was cut from
            self._parts = [tail.take(pa.array(np.arange(kept)))] if kept else []
            self._rows = kept
        self._first, self._first_rows = (stored, n - kept) if n - kept else (None, None)

    def extend(self, rows: list[dict]) -> None:
        self._count_first()
        self._pending.extend(rows)
        if len(self._pending) >= self.BATCH:
            self._flush()

    def add_table(self, table: pa.Table) -> None:
        """Append the rows of a table of the schema."""
        self._flush()
        if table.num_rows:
            self._parts.append(table)
            self._rows += table.num_rows
            self._bound()

    def _flush(self) -> None:
        self._count_first()
        if self._pending:
            self._parts.append(rows_to_table(self.name, self.device, self._pending))
            self._rows += len(self._pending)
            self._pending = []
            self._bound()

    def _bound(self) -> None:
        """Copy the parts into one table once there are more than ``MAX_PARTS``: each small table
        has buffers and dictionaries of its own (a part per settled run grew a paper-scale run's
        memory by some 45 MB when nothing asked for the table between commits)."""
        if len(self._parts) > self.MAX_PARTS:
            self._parts = [pa.concat_tables(self._parts).combine_chunks()]

    def _in_memory_table(self) -> pa.Table:
        if not self._parts:
            return SCHEMAS[self.name].empty_table()
        return pa.concat_tables(self._parts) if len(self._parts) > 1 else self._parts[0]

    def table(self) -> pa.Table:
        """Every row, as one table of the schema, kept in memory from now on (its parts as
        chunks: not copied into one at every call, which at paper scale copied 23 MB of settled
        anomalies at every commit)."""
        self._load()
        self._flush()
        return self._in_memory_table()

    def since(self, start: int) -> pa.Table:
        """The rows from ``start`` on, as one table; those only the store holds are read for this
        call and not kept."""
        self._flush()
        stored = self._in_store_only()
        mine = self._in_memory_table()
        if start >= stored:
            return mine.slice(start - stored)
        return pa.concat_tables([self._stored().slice(start), mine])

    def in_memory(self) -> pa.Table:
        """The rows memory holds (the newest; all of them, unless :meth:`leave` let some go)."""
        self._count_first()
        return self.since(self._in_store_only())

    def rows(self, start: int = 0) -> list[dict]:
        """Rows from ``start`` on (see :func:`table_rows`), read as :meth:`since` reads them."""
        n = len(self)
        if start >= n:
            return []
        before = self._in_store_only() + self._rows
        if start >= before:
            return [dict(r) for r in self._pending[start - before :]]
        return table_rows(self.since(start))
