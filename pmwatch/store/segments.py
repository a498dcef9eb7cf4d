"""Sealed files: written to a temporary name, flushed to disk, then renamed into place.

A reader therefore sees a file complete or not at all. Every sealed segment is recorded in the
checkpoint with its size and CRC-32, which every read checks before the file is parsed, so that
a file cut short or changed afterwards is noticed (pmwatch/store/integrity.py for the rest).
"""

from __future__ import annotations

import os
import zlib
from pathlib import Path

import pyarrow as pa

#: The bulk tables (samples and features: 95 % of a store) are zstd-compressed for their size on
#: disk; the others, read whole at every start, with lz4, which reads 3-5 times faster (the
#: settled anomalies of a paper-scale store: 51 ms with zstd, 10 ms with lz4, 1.6 times the bytes).
BULK_TABLES = frozenset({"raw", "features", "fault_samples"})
_WRITE_OPTIONS = {"zstd": pa.ipc.IpcWriteOptions(compression="zstd"), "lz4": pa.ipc.IpcWriteOptions(compression="lz4")}
#: Arrow decodes a file's columns on its thread pool by default; on two cores, beside the reading
#: process, one thread reads the same files 1.1-2.5 times faster.
_READ_OPTIONS = pa.ipc.IpcReadOptions(use_threads=False)


class Damaged(ValueError):
    """A file's bytes are not those written (its size or checksum differs, or it does not parse)."""


def compression_of(table: str) -> str:
    """The codec segments of ``table`` are written with."""
    return "zstd" if table in BULK_TABLES else "lz4"


def write_options(table: str) -> pa.ipc.IpcWriteOptions:
    """How segments of ``table`` are written (their codec: :func:`compression_of`)."""
    return _WRITE_OPTIONS[compression_of(table)]


def fsync_dir(path: Path) -> None:
    """Make a rename in ``path`` durable."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def crc32_file(path: Path) -> int:
    crc = 0
    with open(path, "rb") as fh:
        while chunk := fh.read(1 << 20):
            crc = zlib.crc32(chunk, crc)
    return crc


def seal_bytes(path: Path, data: bytes | pa.Buffer) -> dict:
    """Write ``data`` to ``path`` atomically and durably; return its manifest entry."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError:
        tmp.unlink(missing_ok=True)  # do not leave half a file on a full disk
        raise
    fsync_dir(path.parent)
    return {"size": len(data), "crc32": zlib.crc32(data)}


def seal_table(path: Path, table: pa.Table, compression: str) -> dict:
    """Write ``table`` as an Arrow IPC file (``compression``: zstd or lz4) at ``path``, sealed;
    return its manifest entry."""
    table = table.unify_dictionaries()  # an IPC file has one dictionary per column; chunks may each have theirs
    sink = pa.BufferOutputStream()
    with pa.ipc.new_file(sink, table.schema, options=_WRITE_OPTIONS[compression]) as writer:
        writer.write_table(table, max_chunksize=1 << 20)
    return seal_bytes(path, sink.getvalue())  # an Arrow buffer: written and checksummed without a copy


def read_table(path: str | Path, columns: list[str] | None = None, sealed: dict | None = None) -> pa.Table:
    """An Arrow IPC file as a table (memory-mapped); only ``columns``, of those it has, if
    given (the others are not decompressed). With ``sealed`` (its manifest entry), the file's
    size and CRC-32 are checked first: :class:`Damaged` if they differ."""
    with pa.memory_map(str(path), "r") as source:
        if sealed is not None:
            if source.size() != sealed["size"]:
                raise Damaged(f"{source.size()} bytes, not the {sealed['size']} written")
            if zlib.crc32(source.read_buffer()) != sealed["crc32"]:
                raise Damaged("its CRC-32 is not the one written")
            source.seek(0)
        options = _READ_OPTIONS
        if columns is not None:
            names = pa.ipc.open_file(source).schema.names  # the footer only
            options = pa.ipc.IpcReadOptions(use_threads=False, included_fields=[names.index(c) for c in columns if c in names])
        return pa.ipc.open_file(source, options=options).read_all()
