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
"""

from __future__ import annotations

import base64
import errno
import hashlib
import os
import stat
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Protocol

from pmwatch.tail.archive import Archive, settled
from pmwatch.tail.discover import Candidate, scan
from pmwatch.tail.head import MAX_HEAD, not_a_log, read_head


class HasFd(Protocol):
    """An open file, plain or an archive: what is compared through its descriptor."""

    def fileno(self) -> int: ...


TAIL_BYTES = 4096
SNAPSHOT_TRIES = 8  # listings of LOGDIR tried for one consistent view (see Follower._open_snapshot)
COMPARE_WINDOWS = 8  # windows of TAIL_BYTES compared to tell a copy from a file that starts alike


def starts_with(fd: int, first_end: int, fingerprint: str) -> bool:
    """Does the file open as ``fd`` start with the record of this length and fingerprint?"""
    prefix = os.pread(fd, first_end, 0)
    return len(prefix) == first_end and hashlib.sha256(prefix).hexdigest() == fingerprint


@dataclass(frozen=True, slots=True)
class Lent:
    """Bytes of a stream's plain file lent to a reader, to read itself (:meth:`Follower.lend`)."""

    offset: int
    size: int
    first_end: int  # the stream's first record, which the file must still start with
    fingerprint: str

    def read(self, fd: int) -> bytes | None:
        """The bytes, read through ``fd`` (the file lent or a duplicate of its descriptor), or
        None if the file no longer held them: it is shorter, or it no longer starts with the
        stream's first record after reading (truncated and written again: they are another
        file's). Raises ``OSError`` if the file cannot be read."""
        data = os.pread(fd, self.size, self.offset)
        while 0 < len(data) < self.size:  # a regular file gives them in one read, unless interrupted
            more = os.pread(fd, self.size - len(data), self.offset + len(data))
            if not more:
                break
            data += more
        if len(data) != self.size or not starts_with(fd, self.first_end, self.fingerprint):
            return None
        return data


@dataclass
class Stream:
    """One logical log file (see the module docstring)."""

    key: str
    kind: str
    device: str
    fingerprint: str
    first_end: int
    header: bytes
    first_stamp: str
    tick_unit: str | None
    rel: str  # path relative to LOGDIR, as last seen
    dev: int
    ino: int
    compressed: bool
    committed: int = 0  # file offset after the last record handed downstream
    damaged: bool = False  # the committed offset lies in damaged data
    finished: bool = False  # the document is complete (its root closed)
    refused: str = ""  # why the parser refused this file, if it did
    tail_hash: str = ""  # hash of the bytes just before ``tail_at`` (to recognise copies)
    tail_at: int = 0
    drained: bool = False  # an archive read to its end (persisted as ``finished``: nothing more to read)
    # Runtime only:
    path: Path = field(default=Path(), repr=False)
    read_pos: int = 0
    size: int = 0
    attached: bool = True  # a file in LOGDIR still carries this stream
    fh: IO[bytes] | Archive | None = field(default=None, repr=False)
    last_growth: float = 0.0
    moved: bool = False  # it now continues in another file: reading restarts at ``committed``
    recent: bytearray = field(default_factory=bytearray, repr=False)  # the last bytes read, up to read_pos
    searching: int = 0  # scans since it lost its file (0: not lost); its copy may still turn up

    def persisted(self) -> dict[str, Any]:
        return {
            "key": self.key,
            "kind": self.kind,
            "device": self.device,
            "fingerprint": self.fingerprint,
            "first_end": self.first_end,
            "header": base64.b64encode(self.header).decode(),
            "first_stamp": self.first_stamp,
            "tick_unit": self.tick_unit,
            "rel": self.rel,
            "dev": self.dev,
            "ino": self.ino,
            "compressed": self.compressed,
            "committed": self.committed,
            "damaged": self.damaged,
            "finished": self.finished or self.drained,
            "refused": self.refused,
            "tail_hash": self.tail_hash,
            "tail_at": self.tail_at,
            "size": self.size,
        }

    @classmethod
    def from_persisted(cls, d: dict[str, Any], logdir: Path) -> Stream:
        d = dict(d)
        d["header"] = base64.b64decode(d["header"])
        s = cls(**d)
        s.drained = s.compressed and s.finished
        s.path = logdir / s.rel
        s.read_pos = s.committed
        s.attached = False  # until a scan finds its file
        return s

    def rewind(self) -> None:
        """Read again from the committed offset (a new reader starts there)."""
        back = self.read_pos - self.committed
        if back > 0:
            del self.recent[max(0, len(self.recent) - back) :]
        self.read_pos = self.committed

    @property
    def readable(self) -> bool:
        """Could it still have bytes to read? (A closed document may still be appended to.)"""
        return not self.refused and not (self.compressed and self.drained)

    def close(self) -> None:
        if self.fh is not None:
            self.fh.close()
            self.fh = None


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
        opened, errors, inert = self._open_snapshot()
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
                stream = self._identify(c, st, fh, errors, duplicates, waiting)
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

    def _open_snapshot(
        self,
    ) -> tuple[list[tuple[Candidate, IO[bytes], os.stat_result]], list[tuple[str, str]], list[tuple[str, bool]]]:
        """Open every log file in LOGDIR, as one consistent view of it; files that are no stream
        and have not changed since they were last looked at are not opened, but listed apart
        (name, and whether it is waiting for its first record).

        A file is opened once and looked at through that handle only, since its name may be
        rotated under us. But a rotation *during* the listing and opening (logrotate renaming
        ``x.1`` to ``x.2`` while we open ``x.1``) would show one file twice and another not at
        all; that file's stream would be found a scan later, after newer streams had been read
        past it. So the directory is listed again after opening, and the whole is retried
        until both listings agree name by name and inode by inode (a few times at most: a
        directory that never settles is taken as it was last seen).
        """
        for attempt in range(SNAPSHOT_TRIES):
            candidates, errors = scan(self.logdir)
            opened: list[tuple[Candidate, IO[bytes], os.stat_result]] = []
            inert: list[tuple[str, bool]] = []
            failed: list[tuple[str, str]] = []
            missing: list[Path] = []  # listed, but not there when opened (renamed away, or a dangling link)
            for c in candidates:
                known = self._inert.get(c.rel)
                if known is not None:
                    try:
                        if _signature(os.stat(c.path)) == known[0]:
                            inert.append((c.rel, known[1]))
                            continue
                    except OSError:
                        pass
                try:
                    fh = open_regular(c.path)
                except OSError as exc:
                    failed.append((c.rel, exc.strerror or str(exc)))
                    if exc.errno == errno.ENOENT:
                        missing.append(c.path)
                    continue
                opened.append((c, fh, os.fstat(fh.fileno())))
            if attempt + 1 == SNAPSHOT_TRIES or _unchanged(self.logdir, candidates, opened, missing):
                break
            for _, fh, _ in opened:
                fh.close()
        for rel, reason in failed:
            if (rel, reason) not in self._reported_errors:  # once per file and reason, not every scan
                self._reported_errors.add((rel, reason))
                errors.append((rel, reason))
        return opened, errors, inert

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
        return bool(s.refused) or self._holds(s, fh)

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

    def _identify(
        self, c: Candidate, st: os.stat_result, fh: IO[bytes], errors: list, duplicates: list, waiting: list
    ) -> Stream | None:
        sig = _signature(st)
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
                self._inert[c.rel] = (sig, False)
            marker = (st.st_dev, st.st_ino, "unreadable")
            if marker not in self._reported:
                self._reported.add(marker)
                reason = getattr(exc, "strerror", None) or str(exc)
                errors.append(
                    (c.rel, f"not a gzip archive, or a damaged one ({reason})" if isinstance(exc, zlib.error) else reason)
                )
            return None
        head = read_head(data, c.kind)
        if head is None:
            reason = not_a_log(data)
            if reason is None and truncated and not partial:
                reason = "a truncated gzip archive: it ends before its first record"
            if reason is None:
                waiting.append(c.rel)  # empty, or its first record is not complete yet
                if not partial:
                    self._inert[c.rel] = (sig, True)
            else:
                self._inert[c.rel] = (sig, False)
                if (marker := (st.st_dev, st.st_ino, "not a log")) not in self._reported:
                    self._reported.add(marker)
                    errors.append((c.rel, reason))
            return None
        device = c.folder_device or head.device or "1"
        for s in self.streams.values():
            if s.fingerprint != head.fingerprint or s.kind != c.kind or s.device != device:
                continue
            verdict, archive = self._copy_of(s, c, st, fh, data)
            if verdict == "pending":
                return None  # a copy of a file still there, being made: looked at again later
            if verdict == "read":
                return None  # a rotated copy of what s read, s's own file gone: nothing to read or to say
            if verdict == "duplicate":
                marker = (st.st_dev, st.st_ino, s.key)
                if marker not in self._reported:
                    self._reported.add(marker)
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
        while key in self.streams:  # a file that starts alike on a reused inode: another stream all the same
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

    def _copy_of(self, s: Stream, c: Candidate, st: os.stat_result, fh: IO[bytes], head: bytes) -> tuple[str, Archive | None]:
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
            return self._archive_of(s, fh, head)
        if st.st_size <= s.committed:
            if not s.attached:
                return ("read" if self._holds_read(s, _Plain(fh.fileno()), st.st_size) else "distinct"), None
            if self._differs(s, _Plain(fh.fileno()), st.st_size):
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
            differs = self._differs(s, _Plain(fh.fileno()), st.st_size)
            if differs is None:  # its own file was truncated meanwhile (copy-truncate): this copy carries it on
                return "continues", None
            if differs:
                return "distinct", None
            return ("duplicate" if settled(fh.fileno()) else "pending"), None
        return "continues", None

    def _archive_of(self, s: Stream, fh: IO[bytes], head: bytes) -> tuple[str, Archive | None]:
        """:meth:`_copy_of` for an archive, proven by the bytes it holds (see the module docstring)."""
        archive = Archive(os.dup(fh.fileno()))
        keep = False
        try:
            if s.attached:  # s's own file is still in LOGDIR: this archive is a copy of it, or another file
                if not self._starts_as_own(s, head):
                    return "distinct", None
                if not archive.settled():
                    return "pending", None  # logrotate deletes the file once the archive is complete
                differs = self._differs(s, archive, _uncompressed_length(fh))
                if differs is None:
                    return "continues", None
                return ("distinct" if differs else "duplicate"), None
            held = self._holds_read(s, archive, s.committed)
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

    @staticmethod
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

    @staticmethod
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

    def _differs(self, s: Stream, theirs: _Plain | Archive, size: int) -> bool | None:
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
                    return True if os.fstat(own_fh.fileno()).st_size >= end and self._holds(s, own_fh) else None
            return False
        except (OSError, zlib.error):
            return False
        finally:
            if isinstance(own, Archive):
                own.close()
            if own_fh is not s.fh:
                own_fh.close()

    @staticmethod
    def _holds(s: Stream, fh: HasFd) -> bool:
        """Does the file open as ``fh`` still start with ``s``'s first record?"""
        return starts_with(fh.fileno(), s.first_end, s.fingerprint)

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
        if s.refused or self._holds(s, fh):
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
        """Record the hash of the bytes before the committed offset (see :meth:`_copy_of`).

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


def _unchanged(
    logdir: Path, candidates: list[Candidate], opened: list[tuple[Candidate, IO[bytes], os.stat_result]], missing: list[Path]
) -> bool:
    """Does LOGDIR still list the same log files, each name still on the inode opened for it,
    and each name that could not be found still without a file?"""
    again, _ = scan(logdir)
    if [c.rel for c in again] != [c.rel for c in candidates] or any(p.exists() for p in missing):
        return False
    for c, _, st in opened:
        try:
            now = os.stat(c.path)
        except OSError:
            return False
        if (now.st_dev, now.st_ino) != (st.st_dev, st.st_ino):
            return False
    return True


def open_regular(path: Path) -> IO[bytes]:
    """Open a log file for reading, refusing anything but a regular file: opening a named pipe
    would block pmwatch for good, and a device such as /dev/zero never ends."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise OSError(errno.EINVAL, "not a regular file (a pipe, socket or device); ignored")
    return os.fdopen(fd, "rb")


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


def _signature(st: os.stat_result) -> tuple[int, ...]:
    """What changes when a file is replaced, written or touched."""
    return st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns
