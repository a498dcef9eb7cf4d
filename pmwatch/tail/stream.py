"""The record of a stream (one logical log file, see :mod:`pmwatch.tail.follower`): what it is,
how far it was read and committed, what of it is persisted; and the bytes of its file lent to a reader.
"""

from __future__ import annotations

import base64
import hashlib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Protocol

from pmwatch.tail.archive import Archive


class HasFd(Protocol):
    """An open file, plain or an archive: what is compared through its descriptor."""

    def fileno(self) -> int: ...


TAIL_BYTES = 4096  # bytes hashed before a committed offset (``tail_hash``); twice as many of the last read are kept


def starts_with(fd: int, first_end: int, fingerprint: str) -> bool:
    """Does the file open as ``fd`` start with the record of this length and fingerprint?"""
    prefix = os.pread(fd, first_end, 0)
    return len(prefix) == first_end and hashlib.sha256(prefix).hexdigest() == fingerprint


def holds(s: Stream, fh: HasFd) -> bool:
    """Does the file open as ``fh`` still start with ``s``'s first record?"""
    return starts_with(fh.fileno(), s.first_end, s.fingerprint)


@dataclass(frozen=True, slots=True)
class Lent:
    """Bytes of a stream's plain file lent to a reader, to read itself (:meth:`~pmwatch.tail.follower.Follower.lend`)."""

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
    """One logical log file (see :mod:`pmwatch.tail.follower`)."""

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
