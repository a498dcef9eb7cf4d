"""Rows of a document kept as an Arrow table: a sequence of dictionaries for readers, and JSON
written column by column (the 148 k PM_idx variance rows of a paper-scale store take 0.85 s as
Python dictionaries through ``json.dumps``, about 0.2 s this way, most of it formatting floats;
rows whose text is kept, as settled PM_idx keep theirs in the store, are not formatted again)."""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc


class TableRows(Sequence):
    """The rows of ``table`` as dictionaries (its column names as keys, in order).

    ``texts``, if given, holds for each row its JSON text as :meth:`json_text` would write it
    (null where it is not known): such a row is written as it is, not formatted again."""

    def __init__(self, table: pa.Table, texts: pa.ChunkedArray | pa.Array | None = None) -> None:
        self.table = table
        self.texts = texts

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
        return b"".join(self.json_parts(separator)).decode()

    def json_parts(self, separator: str) -> Iterator[memoryview]:
        """:meth:`json_text`, UTF-8, in parts (Arrow's buffers, not copied again)."""
        glue = memoryview(separator.encode())
        first = True
        for texts in self._text_chunks():
            if len(texts):
                if not first:
                    yield glue
                yield _joined(texts, separator)
                first = False

    def _text_chunks(self) -> Iterator[pa.Array]:
        """Each row as ``json.dumps`` writes its dictionary, in order, a chunk at a time (kept
        texts as they are; the rows without one formatted)."""
        if self.texts is None:
            yield row_texts(self.table)
            return
        at = 0
        chunks = self.texts.chunks if isinstance(self.texts, pa.ChunkedArray) else [self.texts]
        for known in chunks:
            n = len(known)
            if known.null_count == 0:
                yield known
            elif known.null_count == n:
                yield row_texts(self.table.slice(at, n))
            else:
                missing = known.is_null()
                yield pc.replace_with_mask(known, missing, row_texts(self.table.slice(at, n).filter(missing)))
            at += n


def _joined(texts: pa.Array, separator: str) -> memoryview:
    """``texts`` joined by ``separator``: the bytes of one Arrow string, without a copy."""
    texts = texts.cast(pa.large_string())
    whole = pa.LargeListArray.from_arrays(pa.array([0, len(texts)], pa.int64()), texts)
    joined = pc.binary_join(whole, pa.scalar(separator, pa.large_string()))
    _, offsets, data = joined.buffers()
    start, end = np.frombuffer(offsets, np.int64)[joined.offset : joined.offset + 2].tolist()
    return memoryview(data)[start:end]


def row_texts(table: pa.Table) -> pa.Array:
    """Each row of ``table`` as ``json.dumps`` writes its dictionary (keys in column order)."""
    parts: list[Any] = []
    for i, name in enumerate(table.column_names):
        parts.append(("{" if i == 0 else ", ") + json.dumps(name) + ": ")
        parts.append(_json_column(table.column(i)))
    parts.append("}")
    return pc.binary_join_element_wise(*parts, "")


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
