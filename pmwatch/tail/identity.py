"""Which stream a new file is, told by its content (see :mod:`pmwatch.tail.follower`): a stream
of its own, or a copy or an archive of a known stream, that continues it, duplicates it or holds
only what it read already."""

from __future__ import annotations

import hashlib
import os
import time
import zlib
from typing import IO

from pmwatch.tail.archive import Archive, settled
from pmwatch.tail.discover import Candidate
from pmwatch.tail.head import MAX_HEAD, not_a_log, read_head
from pmwatch.tail.opening import open_regular, signature
from pmwatch.tail.stream import TAIL_BYTES, HasFd, Stream, holds

COMPARE_WINDOWS = 8  # windows of TAIL_BYTES compared to tell a copy from a file that starts alike


def identify(
    streams: dict[str, Stream],
    inert: dict[str, tuple[tuple[int, ...], bool]],
    reported: set[tuple[int, int, str]],
    c: Candidate,
    st: os.stat_result,
    fh: IO[bytes],
    errors: list,
    duplicates: list,
    waiting: list,
) -> Stream | None:
    """The new stream that the file ``c`` (open as ``fh``) starts, or None: it is no log or cannot
    be read (noted in ``errors``), its first record is not complete yet (``waiting``), or it is a
    copy or an archive of one of ``streams``: a duplicate (``duplicates``), one that carries the
    stream on (it is attached to it), or one that holds only what the stream read. ``inert`` (the
    files that are no stream, as last looked at) and ``reported`` (what was reported of which
    file) are the follower's, kept across scans."""
    sig = signature(st)
    truncated = partial = False  # an archive that ends before its first record; and is being written
    try:
        if c.compressed:
            head_of = Archive(os.dup(fh.fileno()))
            try:
                data = head_of.read(MAX_HEAD)
                truncated = not head_of.complete and len(data) < MAX_HEAD
                partial = truncated and not head_of.settled()
            finally:
                head_of.close()
        else:
            data = os.pread(fh.fileno(), MAX_HEAD, 0)
    except (OSError, zlib.error) as exc:
        if isinstance(exc, zlib.error):
            inert[c.rel] = (sig, False)
        marker = (st.st_dev, st.st_ino, "unreadable")
        if marker not in reported:
            reported.add(marker)
            reason = getattr(exc, "strerror", None) or str(exc)
            errors.append((c.rel, f"not a gzip archive, or a damaged one ({reason})" if isinstance(exc, zlib.error) else reason))
        return None
    head = read_head(data, c.kind)
    if head is None:
        reason = not_a_log(data)
        if reason is None and truncated and not partial:
            reason = "a truncated gzip archive: it ends before its first record"
        if reason is None:
            waiting.append(c.rel)  # empty, or its first record is not complete yet
            if not partial:
                inert[c.rel] = (sig, True)
        else:
            inert[c.rel] = (sig, False)
            if (marker := (st.st_dev, st.st_ino, "not a log")) not in reported:
                reported.add(marker)
                errors.append((c.rel, reason))
        return None
    device = c.folder_device or head.device or "1"
    for s in streams.values():
        if s.fingerprint != head.fingerprint or s.kind != c.kind or s.device != device:
            continue
        verdict, archive = _copy_of(s, c, st, fh, data)
        if verdict == "pending":
            return None  # a copy of a file still there, being made: looked at again later
        if verdict == "read":
            return None  # a rotated copy of what s read, s's own file gone: nothing to read or to say
        if verdict == "duplicate":
            marker = (st.st_dev, st.st_ino, s.key)
            if marker not in reported:
                reported.add(marker)
                duplicates.append((c.rel, s.rel))
            return None
        if verdict == "continues":
            s.close()
            s.rel, s.path, s.dev, s.ino, s.compressed = c.rel, c.path, st.st_dev, st.st_ino, c.compressed
            s.attached, s.size, s.read_pos, s.moved = True, st.st_size, s.committed, True
            s.recent = bytearray()
            if archive is not None and s.readable:
                s.fh = archive  # read on from the committed offset, where the comparison left it
            elif archive is not None:
                archive.close()
            return None
    key = f"{head.fingerprint[:16]}-{st.st_dev:x}-{st.st_ino:x}"
    while key in streams:  # a file that starts alike on a reused inode: another stream all the same
        key += "+"
    s = Stream(
        key,
        c.kind,
        device,
        head.fingerprint,
        head.first_end,
        head.header,
        head.first_stamp,
        head.tick_unit,
        c.rel,
        st.st_dev,
        st.st_ino,
        c.compressed,
        path=c.path,
        size=st.st_size,
        last_growth=time.monotonic(),
    )
    return s


def _copy_of(s: Stream, c: Candidate, st: os.stat_result, fh: IO[bytes], head: bytes) -> tuple[str, Archive | None]:
    """How a new file with stream ``s``'s fingerprint (and its first bytes, ``head``) relates to it.

    ``continues``: it holds ``s``'s bytes up to where ``s`` was read and ``s`` has lost its
    own file (copy-truncate, or an archive of a rotated file) — read on from there (for an
    archive, the :class:`Archive` positioned there is returned with the verdict).
    ``duplicate``: a copy of what ``s`` still has in its own file.
    ``read``: a copy of part of what ``s`` read, whose own file is gone (copy-truncate after
    ``s`` read bytes the copy missed): nothing to read, and no duplicate.
    ``distinct``: another file that merely starts alike.
    ``pending``: a copy of ``s`` beside its file that is still changing: being made (look again later).
    """
    if c.compressed:
        return _archive_of(s, fh, head)
    if st.st_size <= s.committed:
        if not s.attached:
            return ("read" if _holds_read(s, _Plain(fh.fileno()), st.st_size) else "distinct"), None
        if _differs(s, _Plain(fh.fileno()), st.st_size):
            return "distinct", None
        return ("duplicate" if settled(fh.fileno()) else "pending"), None
    if s.tail_at:
        lo = max(0, s.tail_at - TAIL_BYTES)
        try:
            tail = os.pread(fh.fileno(), s.tail_at - lo, lo)
        except OSError:
            return "distinct", None
        if hashlib.sha256(tail).hexdigest() != s.tail_hash:
            return "distinct", None
    if s.attached:
        differs = _differs(s, _Plain(fh.fileno()), st.st_size)
        if differs is None:  # its own file was truncated meanwhile (copy-truncate): this copy carries it on
            return "continues", None
        if differs:
            return "distinct", None
        return ("duplicate" if settled(fh.fileno()) else "pending"), None
    return "continues", None


def _archive_of(s: Stream, fh: IO[bytes], head: bytes) -> tuple[str, Archive | None]:
    """:func:`_copy_of` for an archive, proven by the bytes it holds (see :mod:`pmwatch.tail.follower`)."""
    archive = Archive(os.dup(fh.fileno()))
    keep = False
    try:
        if s.attached:  # s's own file is still in LOGDIR: this archive is a copy of it, or another file
            if not _starts_as_own(s, head):
                return "distinct", None
            if not archive.settled():
                return "pending", None  # logrotate deletes the file once the archive is complete
            differs = _differs(s, archive, _uncompressed_length(fh))
            if differs is None:
                return "continues", None
            return ("distinct" if differs else "duplicate"), None
        held = _holds_read(s, archive, s.committed)
        if held is False:
            return "distinct", None
        if held:
            archive.skip(s.committed - archive.pos)
        if held is None or archive.pos < s.committed:  # it ends before s's committed offset
            return ("pending" if not archive.complete and not archive.settled() else "read"), None
        keep = True
        return "continues", archive
    except (OSError, zlib.error):
        return "distinct", None
    finally:
        if not keep:
            archive.close()


def _starts_as_own(s: Stream, head: bytes) -> bool:
    """Does ``s``'s own file start with ``head`` (as far as both go)? True when it cannot be
    read, or its name is another file's now (rotated again since the listing)."""
    try:
        with open_regular(s.path) as own:
            st = os.fstat(own.fileno())
            if (st.st_dev, st.st_ino) != (s.dev, s.ino):
                return True
            if s.compressed:
                prefix = Archive(os.dup(own.fileno()))
                try:
                    mine = prefix.read(len(head))
                finally:
                    prefix.close()
            else:
                mine = os.pread(own.fileno(), len(head), 0)
    except (OSError, zlib.error):
        return True
    n = min(len(head), len(mine))
    return head[:n] == mine[:n]


def _holds_read(s: Stream, theirs: _Plain | Archive, end: int) -> bool | None:
    """Does a file hold what ``s`` read before ``end`` (at most its committed offset)?
    Compared where ``s`` has bytes to compare with: the hash sealed at its last commit and
    the bytes read last (its first record, the fingerprint, was compared already). None if
    the file ends before. An archive is read forward, to the last bytes compared."""
    start = s.read_pos - len(s.recent)  # file offset of s.recent[0]
    windows: list[tuple[int, int, str | None]] = []  # (from, to, the hash they must have; None: s.recent)
    if s.tail_at and s.tail_at <= end:
        windows.append((max(0, s.tail_at - TAIL_BYTES), s.tail_at, s.tail_hash))
    if (lo := max(start, end - TAIL_BYTES, 0)) < end:
        windows.append((lo, end, None))
    lowest = min((w[0] for w in windows), default=end)
    spans = [(lowest, end)] if end - lowest <= 4 * TAIL_BYTES else sorted((a, b) for a, b, _ in windows)
    held: list[tuple[int, bytes]] = []
    for a, b in spans:
        data = theirs.read_at(a, b - a) if b > a else b""
        if len(data) != b - a:
            return None
        held.append((a, data))
    for lo, hi, digest in windows:
        data = next(d[lo - a : hi - a] for a, d in held if a <= lo and hi <= a + len(d))
        if digest is not None and hashlib.sha256(data).hexdigest() != digest:
            return False
        if digest is None and data != bytes(s.recent[lo - start : hi - start]):
            return False
    return True


def _differs(s: Stream, theirs: _Plain | Archive, size: int) -> bool | None:
    """Do a file (``theirs``, ``size`` bytes) and ``s``'s own file differ after their
    common first record? Compared at a few windows spread over the bytes both have, so a
    file that merely starts with the same record is not taken for a copy. False when
    ``s``'s file is no longer at hand (nothing to compare with); None when it no longer
    holds ``s`` after the comparison (truncated and rewritten while we compared: a
    difference then says nothing)."""
    try:
        own_fh = s.fh if s.fh is not None and not s.compressed else open_regular(s.path)
    except OSError:
        return False
    own: _Plain | Archive | None = None
    try:
        st = os.fstat(own_fh.fileno())
        if (st.st_dev, st.st_ino) != (s.dev, s.ino):
            return False
        own = Archive(os.dup(own_fh.fileno())) if s.compressed else _Plain(own_fh.fileno())
        end = min(size, _uncompressed_length(own_fh) if s.compressed else st.st_size)
        span = end - s.first_end
        if span <= 0:
            return False
        for i in range(COMPARE_WINDOWS + 1):
            at = s.first_end + max(0, span - TAIL_BYTES) * i // COMPARE_WINDOWS
            n = min(TAIL_BYTES, end - at)
            if theirs.read_at(at, n) != own.read_at(at, n):
                if s.compressed:
                    return True  # an archive does not change
                return True if os.fstat(own_fh.fileno()).st_size >= end and holds(s, own_fh) else None
        return False
    except (OSError, zlib.error):
        return False
    finally:
        if isinstance(own, Archive):
            own.close()
        if own_fh is not s.fh:
            own_fh.close()


class _Plain:
    """A plain file open as ``fd``, read at offsets (beside :class:`Archive`, for comparisons)."""

    def __init__(self, fd: int) -> None:
        self.fd = fd

    def read_at(self, at: int, n: int) -> bytes:
        return os.pread(self.fd, n, at)


def _uncompressed_length(fh: HasFd) -> int:
    """The size of what the archive open as ``fh`` holds, uncompressed."""
    archive = Archive(os.dup(fh.fileno()))
    try:
        return archive.length()
    finally:
        archive.close()
