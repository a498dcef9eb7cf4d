"""Sealed files: written to a temporary name, flushed to disk, then renamed into place.

A reader therefore sees a file complete or not at all. Every sealed file is recorded in the
checkpoint with its size and CRC-32, so that a file cut short afterwards is noticed on load.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import zlib
from pathlib import Path

import pyarrow as pa

WRITE_OPTIONS = pa.ipc.IpcWriteOptions(compression="zstd")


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


def seal_table(path: Path, table: pa.Table) -> dict:
    """Write ``table`` as an Arrow IPC file (zstd) at ``path``, sealed; return its manifest entry."""
    sink = pa.BufferOutputStream()
    with pa.ipc.new_file(sink, table.schema, options=WRITE_OPTIONS) as writer:
        writer.write_table(table, max_chunksize=1 << 20)
    return seal_bytes(path, sink.getvalue())  # an Arrow buffer: written and checksummed without a copy


def read_table(path: Path) -> pa.Table:
    """An Arrow IPC file as a table (memory-mapped)."""
    with pa.memory_map(str(path), "r") as source:
        return pa.ipc.open_file(source).read_all()


def _libc() -> ctypes.CDLL | None:
    """glibc, whose allocator keeps freed memory in its heap (None elsewhere: musl, macOS)."""
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name) if name else None
    except OSError:
        return None
    return libc if libc is not None and hasattr(libc, "malloc_trim") and hasattr(libc, "mallopt") else None


_LIBC = _libc()
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 2 << 20
TRIM_THRESHOLD = 32 << 20


def tune_allocator() -> None:
    """Fix glibc's thresholds: blocks of 2 MiB and more get pages of their own, returned when
    freed, and up to 32 MiB free at the top of the heap is kept for the next arrays.

    glibc raises the mmap threshold up to 32 MiB as large blocks are freed; the decompressed and
    sealed segments of each commit then land in its heap, where long-lived small objects pin them:
    peak RSS of ``--once`` on a 16-day log 481 → 406 MB (docs/performance.md). A fixed threshold
    also fixes the trim threshold at its 128 KiB default, so every freed array at the top of the
    heap was given back and faulted in again by the next: on the frame benchmark 567 k page
    faults and 1.75 s of system time, against 79 k and 0.74 s now (the main thread's CPU 4.3 →
    3.4 s, peak RSS 302 → 308 MB). Below 1 MiB every array of a read's samples is a mapping of
    its own (256 KiB: 9.8 s against 7.7 s). After each commit :func:`release_freed_memory`
    returns what the heap keeps."""
    if _LIBC is not None:
        _LIBC.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)
        _LIBC.mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD)


def release_freed_memory() -> None:
    """Give the free pages of glibc's heap back to the system (after a commit)."""
    if _LIBC is not None:
        _LIBC.malloc_trim(0)
