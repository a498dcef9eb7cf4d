"""glibc's allocator, tuned for flat memory in pmwatch's processes, the reading one included
(nothing elsewhere: musl, macOS).

Freed memory stays in glibc's heap unless it is returned; long-lived small objects pin what lies
around them, so a long backlog's peak memory would grow with fragmentation."""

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
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
_M_ARENA_MAX = -8
MMAP_THRESHOLD = 2 << 20
TRIM_THRESHOLD = 32 << 20


def tune_allocator() -> None:
    """Fix glibc's thresholds: blocks of 2 MiB and more get pages of their own, returned when
    freed, and up to 32 MiB free at the top of the heap is kept for the next arrays.

    glibc raises the mmap threshold up to 32 MiB as large blocks are freed; the decompressed and
    sealed segments of each commit would then land in its heap, where long-lived small objects pin
    them. Not below 1 MiB: every array of a read's samples would be a mapping of its own, which is
    slower. A fixed mmap threshold also fixes the trim threshold at its 128 KiB default, so every
    array freed at the top of the heap would go back and the next one fault its pages in again:
    hence 32 MiB. After each commit, and after each read of a backlog,
    :func:`release_freed_memory` returns what the heap keeps.

    Every thread allocates from one heap: glibc would give Arrow's worker threads (compression,
    casts) heaps of their own, each with its own fragments."""
    if _LIBC is not None:
        _LIBC.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)
        _LIBC.mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD)
        _LIBC.mallopt(_M_ARENA_MAX, 1)


def release_freed_memory() -> None:
    """Give the free pages of glibc's heap back to the system (after a commit, and after each
    full chunk of a backlog, in the main process and in the reading one)."""
    if _LIBC is not None:
        _LIBC.malloc_trim(0)
