"""Log files as *streams*: a stream is one logical file, whatever it is called now.

A stream is created when a file's first record is complete. It keeps its identity (the
fingerprint of its first record and its inode) while the file is renamed (rename rotation); when
its file is truncated or replaced (copy-truncate, inode reuse), the old stream continues in the
copy that holds its bytes, if there is one, and the file starts a new stream. A copy of a stream
whose original is still there is a duplicate and is not read (once it has stopped changing,
:data:`~pmwatch.tail.archive.SETTLE_S`: until then it may be a copy being made, as logrotate's
copytruncate makes one before it truncates the original, and is looked at again later).

A gzip archive of a stream (logrotate's ``compress``, ``delaycompress``) is recognised by what
it holds, not by its name: its first record, then the bytes before the stream's committed offset
(the hash kept at the last commit, and the last bytes read). While the stream's own file is still
there, its archive is being written or is a copy (as a plain copy is); once the file is gone,
the archive carries the stream on from its committed offset. An archive is read as it is
written (:mod:`pmwatch.tail.archive`): one that ends mid-data holds back the newer files of its
device until it is complete, or is reported as truncated once it has stopped changing.

Open file handles follow a file across renames and deletion, so a stream is read to its end even
when logrotate moves it away; handles of files that stopped growing are closed after a while.

The record of a stream is :mod:`pmwatch.tail.stream`; the opening of LOGDIR's files,
:mod:`pmwatch.tail.opening`; the telling of what a new file is by its content,
:mod:`pmwatch.tail.identity`.
"""

from __future__ import annotations

import hashlib
import os
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from pmwatch.tail.archive import Archive
from pmwatch.tail.discover import Candidate
from pmwatch.tail.identity import identify
from pmwatch.tail.opening import open_regular, open_snapshot
from pmwatch.tail.stream import TAIL_BYTES, HasFd, Lent, Stream, holds


@dataclass(slots=True)
class ScanReport:
    """What one scan found: new streams, files that could not be used (with reasons), and
    files whose first record is not complete yet (``waiting``: they start a stream later)."""

    new: list[Stream]
    errors: list[tuple[str, str]]
    duplicates: list[tuple[str, str]]
    waiting: list[str] = field(default_factory=list)


class Follower:
    """The streams of one log directory, and the reading of their new bytes."""

    def __init__(self, logdir: Path, close_inactive_s: float = 300.0) -> None:
        self.logdir = logdir
        self.close_inactive_s = close_inactive_s
        self.streams: dict[str, Stream] = {}
        self._reported: set[tuple[int, int, str]] = set()
        self._reported_errors: set[tuple[str, str]] = set()
        # files that are no stream (incomplete, not a log), as they were when last looked at:
        # rel -> (signature, waiting); one unchanged since is not opened again
        self._inert: dict[str, tuple[tuple[int, ...], bool]] = {}
        self._errors: list[tuple[str, str]] = []  # archives found truncated or damaged while read

    def restore(self, persisted: list[dict[str, Any]]) -> None:
        for d in persisted:
            s = Stream.from_persisted(d, self.logdir)
            self.streams[s.key] = s

    def take_errors(self) -> list[tuple[str, str]]:
        """The (file, reason) of archives that reading found truncated or damaged since the last call."""
        errors, self._errors = self._errors, []
        return errors

    # --- scanning -------------------------------------------------------------------------------
    def scan(self) -> ScanReport:
        """Look at every log file in LOGDIR; attach files to streams, create new streams.

        Files in a sub-directory belong to the device it names; files directly in LOGDIR to the
        device their root element names (default "1"). The files of known streams are looked at
        first, then streams whose file has vanished are let go, then the new files, plain ones
        before archives (so that an archive is compared with the file it was made of).
        """
        opened, errors, inert = open_snapshot(self.logdir, self._inert, self._reported_errors)
        errors.extend(self.take_errors())
        by_inode = {(s.dev, s.ino): s for s in self.streams.values()}
        seen: set[str] = set()
        new: list[Stream] = []
        duplicates: list[tuple[str, str]] = []
        waiting = [rel for rel, is_waiting in inert if is_waiting]
        self._inert = {rel: self._inert[rel] for rel, _ in inert}
        looked_at: set[tuple[int, int]] = set()  # a file under two names (a directory that never settled) counts once
        try:
            unknown = []
            for c, fh, st in opened:  # first the files of known streams (renamed, grown, truncated)
                tracked = by_inode.get((st.st_dev, st.st_ino))
                if tracked is not None and tracked.kind == c.kind:
                    seen.add(tracked.key)
                    if self._still_same(tracked, c, st, fh):
                        tracked.rel, tracked.path, tracked.attached, tracked.size = c.rel, c.path, True, st.st_size
                        looked_at.add((st.st_dev, st.st_ino))
                        continue
                    self._detach(tracked)  # truncated or replaced in place
                unknown.append((c, fh, st))
            for s in self.streams.values():
                if s.key not in seen:
                    self._detach(s, vanished=True)
            unknown.sort(key=lambda u: u[0].compressed)
            for c, fh, st in unknown:  # then new files: new streams, or copies of known ones
                if (st.st_dev, st.st_ino) in looked_at:
                    continue
                looked_at.add((st.st_dev, st.st_ino))
                stream = identify(self.streams, self._inert, self._reported, c, st, fh, errors, duplicates, waiting)
                if stream is not None:
                    self.streams[stream.key] = stream
                    by_inode[(stream.dev, stream.ino)] = stream
                    new.append(stream)
        finally:
            for _, fh, _ in opened:
                fh.close()
        for s in self.streams.values():
            self._close_if_idle(s)
            if s.attached:
                s.searching = 0
            elif s.searching:
                s.searching = s.searching + 1 if s.searching < 3 else 0  # given up: it is gone
        return ScanReport(new, errors, duplicates, sorted(waiting))

    def _close_if_idle(self, s: Stream) -> None:
        """Close the handle of a stream read to its end that has not grown for
        ``close_inactive_s`` (a rotated file): otherwise every rotation would keep a descriptor
        open for good. A file still in LOGDIR is reopened by name if it grows again."""
        if s.fh is None or s.compressed or time.monotonic() - s.last_growth <= self.close_inactive_s:
            return
        try:
            size = os.fstat(s.fh.fileno()).st_size
        except OSError:
            size = s.read_pos
        if size <= s.read_pos:
            s.close()

    def _still_same(self, s: Stream, c: Candidate, st: os.stat_result, fh: IO[bytes]) -> bool:
        """Does the file on this inode still hold the stream's bytes (not truncated, not replaced)?"""
        if s.compressed:  # an archive does not change once written; one being written only grows
            return c.compressed and (st.st_size == s.size or (not s.drained and st.st_size > s.size))
        if st.st_size < s.committed:
            return False
        return bool(s.refused) or holds(s, fh)

    def _detach(self, s: Stream, vanished: bool = False) -> None:
        """The stream's file is gone from LOGDIR, truncated or replaced.

        A vanished file that is still open is read to its end through the open handle; a
        truncated one cannot be (its bytes are gone from that inode), so the handle is closed.
        Until two more scans have passed, the stream may turn up again (renamed, or in a copy
        that holds its unread bytes): meanwhile newer streams of its device wait.
        """
        if vanished and s.fh is not None:
            s.attached = False
            return
        s.close()
        if s.attached and not (s.finished or s.drained):
            s.searching = 1
        s.attached = False

    # --- reading ------------------------------------------------------------------------------
    def _open(self, s: Stream) -> IO[bytes] | Archive | None:
        if s.compressed and isinstance(s.fh, Archive) and s.fh.pos != s.read_pos:
            s.close()  # read again from an earlier offset (a new reader): an archive reads forward only
        if s.fh is None:
            try:
                fh = open_regular(s.path)
            except OSError:
                return None
            if not s.compressed:
                s.fh = fh
                return fh
            try:
                st = os.fstat(fh.fileno())
                archive = Archive(os.dup(fh.fileno()))
            except OSError:
                return None
            finally:
                fh.close()
            if (st.st_dev, st.st_ino) != (s.dev, s.ino):
                archive.close()
                return None  # the name is another file's now: a scan finds where the archive went
            try:
                skipped = archive.skip(s.read_pos)
            except (OSError, zlib.error) as exc:
                archive.close()
                self._give_up(s, exc)
                return None
            if skipped < s.read_pos:
                archive.close()
                return None  # it holds less than was read from it: being written again
            s.fh = archive
        return s.fh

    def read(self, s: Stream, max_bytes: int) -> bytes:
        """Up to ``max_bytes`` new bytes of ``s`` from its read position (b"" when none).

        A plain file is checked before and after reading to still start with the stream's first
        record: a file truncated and rewritten (copy-truncate) is never read from the middle.
        An archive that ends mid-data gives nothing until more of it is written; once it has
        stopped changing (:meth:`Archive.settled`), it is read to where it ends and reported.
        """
        fh = self._readable(s)
        if fh is None:
            return b""
        if isinstance(fh, Archive):
            return self._read_archive(s, fh, max_bytes)
        try:
            if not self._intact(s, fh):
                return b""
            data = os.pread(fh.fileno(), max_bytes, s.read_pos)
            if data and not self._intact(s, fh):
                return b""
        except OSError:
            data = b""
        if data:
            self._advance(s, len(data), data)
        else:
            self._nothing_new(s)
        return data

    def _read_archive(self, s: Stream, archive: Archive, max_bytes: int) -> bytes:
        try:
            data = archive.read(max_bytes)
            if data:
                self._advance(s, len(data), data)
                return data
            if archive.complete:
                s.close()
                s.drained = True  # an archive does not grow
            elif archive.settled():
                self._give_up(s, None)
        except (OSError, zlib.error) as exc:
            self._give_up(s, exc)
        return b""

    def _give_up(self, s: Stream, exc: Exception | None) -> None:
        """An archive that cannot be read on (truncated for good, damaged): what was read of it
        is kept, the rest is reported."""
        s.close()
        s.drained = True
        if exc is None:
            self._errors.append((s.rel, f"a truncated gzip archive: its data ends after byte {s.read_pos}"))
        else:
            reason = getattr(exc, "strerror", None) or str(exc)
            self._errors.append((s.rel, f"a damaged gzip archive: its data cannot be read after byte {s.read_pos} ({reason})"))

    def lend(self, s: Stream, max_bytes: int) -> tuple[int, Lent] | None:
        """Up to ``max_bytes`` new bytes of the plain file of ``s``, for a reader to read itself
        (in another process, later): the file's descriptor and what to read, or None when there
        are none. They count as read from now on: the file is checked to hold the stream before,
        and :meth:`Lent.read` checks it after, as :meth:`read` does; whoever reads a lent chunk
        that was None reads the stream again from its committed offset."""
        fh = self._readable(s)
        if fh is None:
            return None
        at = s.read_pos
        try:
            if not self._intact(s, fh):
                return None
            size = min(max_bytes, os.fstat(fh.fileno()).st_size - at)
            keep = min(size, 2 * TAIL_BYTES)
            tail = os.pread(fh.fileno(), keep, at + size - keep) if size > 0 else b""
        except OSError:
            size, keep, tail = 0, 0, b""
        if size <= 0 or len(tail) != keep:  # nothing new, or it shrank meanwhile
            self._nothing_new(s)
            return None
        self._advance(s, size, tail)
        return fh.fileno(), Lent(at, size, s.first_end, s.fingerprint)

    def _readable(self, s: Stream) -> IO[bytes] | Archive | None:
        """The open file of ``s``, if it may have bytes to read."""
        if not s.readable or (not s.attached and s.fh is None):
            return None
        return self._open(s)

    def _advance(self, s: Stream, size: int, tail: bytes) -> None:
        """``size`` bytes were read from the read position; ``tail`` holds (at least) their last
        ``2 × TAIL_BYTES``, kept to hash the bytes before a committed offset (:meth:`seal`)."""
        s.read_pos += size
        s.last_growth = time.monotonic()
        s.recent += tail[-2 * TAIL_BYTES :]
        del s.recent[: max(0, len(s.recent) - 2 * TAIL_BYTES)]

    def _nothing_new(self, s: Stream) -> None:
        """A read of a plain file found nothing: a vanished file is at its end, an idle file closes."""
        if not s.attached:
            s.close()  # vanished and read to its end
        elif time.monotonic() - s.last_growth > self.close_inactive_s:
            s.close()

    def _intact(self, s: Stream, fh: HasFd) -> bool:
        """Does the file still hold this stream? If not, let it go (a scan finds where it went)."""
        if s.refused or holds(s, fh):
            return True
        self._detach(s)  # newer streams wait until a scan has looked for the copy that holds its tail
        return False

    def has_unread(self, s: Stream) -> bool | None:
        """Might ``s`` have bytes beyond its read position? None: cannot tell until the next
        scan (its file was renamed again since the last one)."""
        if not s.readable:
            return False
        if s.searching:
            return None
        if s.compressed:
            return s.attached or s.fh is not None
        if s.fh is not None:  # the handle follows the inode, whatever its name is now
            try:
                st = os.fstat(s.fh.fileno())
            except OSError:
                return False
        elif s.attached:
            try:
                st = os.stat(s.path)
            except OSError:
                return None  # its name is being rotated; the next scan finds it
            if (st.st_dev, st.st_ino) != (s.dev, s.ino):
                return None  # renamed again since the last scan
        else:
            return False
        s.size = st.st_size
        return st.st_size > s.read_pos

    def seal(self, s: Stream) -> None:
        """Record the hash of the bytes before the committed offset (see :func:`pmwatch.tail.identity._copy_of`).

        The hash is taken from the bytes as they were read, not from the file now: after a
        copy-truncate the file may already hold something else.
        """
        if s.compressed or s.committed == 0 or s.committed == s.tail_at:
            return
        start = s.read_pos - len(s.recent)  # file offset of s.recent[0]
        lo = max(0, s.committed - TAIL_BYTES)
        if lo < start or s.committed > s.read_pos:
            return  # the bytes are no longer at hand (a record longer than the buffer)
        s.tail_hash = hashlib.sha256(bytes(s.recent[lo - start : s.committed - start])).hexdigest()
        s.tail_at = s.committed

    def close_all(self) -> None:
        for s in self.streams.values():
            s.close()

    def open_handles(self) -> int:
        return sum(1 for s in self.streams.values() if s.fh is not None)
