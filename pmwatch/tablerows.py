"""Rows of a document kept as an Arrow table: a sequence of dictionaries for readers, and JSON
written column by column (the 148 k PM_idx variance rows of a paper-scale store take 0.85 s as
Python dictionaries through ``json.dumps``, about 0.05 s this way)."""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc


class TableRows(Sequence):
    """The rows of ``table`` as dictionaries (its column names as keys, in order)."""

    def __init__(self, table: pa.Table) -> None:
        self.table = table

    def __len__(self) -> int:
        return self.table.num_rows

    def __getitem__(self, index: Any) -> Any:
        if isinstance(index, slice):
            return list(self)[index]
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(index)
        return self.table.slice(index, 1).to_pylist()[0]

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return iter(self.table.to_pylist())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, TableRows):
            other = list(other)
        return isinstance(other, list) and list(self) == other

    def __repr__(self) -> str:
        return f"TableRows({len(self)} rows: {', '.join(self.table.column_names)})"

    def json_text(self, separator: str) -> str:
        """The rows as ``json.dumps`` writes their dictionaries (the same text, keys in column
        order), joined by ``separator``."""
        if not len(self):
            return ""
        parts: list[Any] = []
        for i, name in enumerate(self.table.column_names):
            parts.append(("{" if i == 0 else ", ") + json.dumps(name) + ": ")
            parts.append(_json_column(self.table.column(i)))
        parts.append("}")
        rows = pc.binary_join_element_wise(*parts, "").cast(pa.large_string())
        whole = pa.LargeListArray.from_arrays(pa.array([0, len(rows)], pa.int64()), rows)
        return pc.binary_join(whole, pa.scalar(separator, pa.large_string()))[0].as_py()


#: how ``json.dumps`` writes the floats ``repr`` writes as these
_NOT_FINITE = {"nan": "NaN", "inf": "Infinity", "-inf": "-Infinity"}


def _json_column(chunked: pa.ChunkedArray) -> pa.Array:
    """Every value of a column as ``json.dumps`` writes it (null as ``null``)."""
    column = chunked.combine_chunks()
    kind = column.type
    if pa.types.is_dictionary(kind):
        column = column.cast(kind.value_type)
        kind = kind.value_type
    if pa.types.is_integer(kind):
        text = column.cast(pa.string())
    elif pa.types.is_boolean(kind):
        text = pc.if_else(column, "true", "false")
    elif pa.types.is_floating(kind):
        floats = column.cast(pa.float64()).fill_null(0.0).to_numpy()
        words = list(map(float.__repr__, floats.tolist()))
        for at in np.flatnonzero(~np.isfinite(floats)).tolist():
            words[at] = _NOT_FINITE[words[at]]
        text = pc.if_else(column.is_null(), None, pa.array(words, pa.string()))
    elif pa.types.is_string(kind) or pa.types.is_large_string(kind):
        encoded = column.dictionary_encode()
        text = pc.take(pa.array([json.dumps(v) for v in encoded.dictionary.to_pylist()], pa.string()), encoded.indices)
    else:
        text = pa.array([json.dumps(v) for v in column.to_pylist()], pa.string())
    return text.fill_null("null")
