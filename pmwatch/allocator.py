"""glibc's allocator, tuned for flat memory in the main process (nothing elsewhere: musl, macOS).

Freed memory stays in glibc's heap unless it is returned; long-lived small objects pin what lies
around them, so a long backlog's peak memory grows with fragmentation (docs/performance.md)."""

from __future__ import annotations

import ctypes
import ctypes.util


def _libc() -> ctypes.CDLL | None:
    """glibc, whose allocator keeps freed memory in its heap (None elsewhere)."""
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name) if name else None
    except OSError:
        return None
    return libc if libc is not None and hasattr(libc, "malloc_trim") and hasattr(libc, "mallopt") else None


_LIBC = _libc()
_M_MMAP_THRESHOLD = -3
_M_ARENA_MAX = -8
MMAP_THRESHOLD = 1 << 20


def tune_allocator() -> None:
    """Serve blocks of 1 MiB and more from their own pages, returned when freed. glibc raises
    this threshold up to 32 MiB as large blocks are freed; the decompressed and sealed segments
    of each commit then land in its heap, where long-lived small objects pin them: peak RSS of
    ``--once`` on a 16-day log 481 → 406 MB (docs/performance.md). Not lower: at 256 KiB every
    array of a read's samples is a fresh mapping, and the page faults cost a quarter of the
    frame benchmark's time (9.8 s against 7.7 s; 276 against 310 MB).

    Every thread allocates from one heap: glibc gives Arrow's worker threads (compression,
    casts) heaps of their own, each with its own fragments (on a 4-day log two of them held 55
    MB, half of it free)."""
    if _LIBC is not None:
        _LIBC.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)
        _LIBC.mallopt(_M_ARENA_MAX, 1)


def release_freed_memory() -> None:
    """Give the free pages of glibc's heap back to the system (after a commit)."""
    if _LIBC is not None:
        _LIBC.malloc_trim(0)
