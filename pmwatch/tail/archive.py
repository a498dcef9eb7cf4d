"""Gzip archives read as the bytes they hold, including one that is still being written.

logrotate's ``compress`` writes ``x.1.gz`` under its final name while ``x.1`` is still there, and
deletes ``x.1`` once the archive is complete; a look at the directory in between finds an archive
that ends in the middle of its data. :class:`Archive` tells the two apart: it reads what can be
decompressed now and says whether that is all (:attr:`Archive.complete`), so a reader waits for the
rest instead of taking a half-written archive for a whole one. Concatenated members and trailing
zero padding are read as gzip reads them.
"""

from __future__ import annotations

import os
import time
import zlib

GZIP_WBITS = 31  # zlib's gzip container: header and trailer (CRC-32, length) checked
RAW_CHUNK = 1 << 16
#: A file that changed less than this long ago may still be being written — an archive that ends
#: before its data does, a copy beside its original (logrotate's copytruncate truncates the
#: original only once it is copied) — and one unchanged for longer is what it will stay. Told by
#: the ctime: logrotate sets an archive's mtime back to the original's.
SETTLE_S = 60.0


def settled(fd: int) -> bool:
    """Has the file open as ``fd`` stopped changing (deleted, or unchanged for ``SETTLE_S``)?"""
    st = os.fstat(fd)
    return st.st_nlink == 0 or time.time() - st.st_ctime > SETTLE_S


class Archive:
    """The uncompressed bytes of the gzip file open as ``fd`` (owned: :meth:`close` closes it),
    read forward from the start."""

    def __init__(self, fd: int) -> None:
        self.fd = fd
        self.pos = 0  # uncompressed bytes read so far
        self.complete = False  # the last read reached the end of the last member, and of the file
        self._raw_at = 0
        self._in = b""  # raw bytes fetched and not yet decompressed
        self._z = zlib.decompressobj(GZIP_WBITS)
        self._member = True  # inside a member (between members: zero padding, or the next header)

    def fileno(self) -> int:
        return self.fd

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1

    def read(self, n: int) -> bytes:
        """Up to ``n`` bytes; fewer at the end of what the file holds now (see :attr:`complete`).
        Raises ``zlib.error`` for data that is no gzip archive or is damaged, ``OSError`` if the
        file cannot be read."""
        out = bytearray()
        self.complete = False
        while len(out) < n:
            if not self._in:
                chunk = os.pread(self.fd, RAW_CHUNK, self._raw_at)
                if not chunk:
                    self.complete = not self._member
                    break
                self._raw_at += len(chunk)
                self._in = chunk
            if not self._member:
                self._in = self._in.lstrip(b"\0")
                if not self._in:
                    continue
                self._z, self._member = zlib.decompressobj(GZIP_WBITS), True
            out += self._z.decompress(self._in, n - len(out))
            if self._z.eof:
                self._in, self._member = self._z.unused_data, False
            else:
                self._in = self._z.unconsumed_tail
        self.pos += len(out)
        return bytes(out)

    def skip(self, n: int) -> int:
        """Read and drop up to ``n`` bytes; return how many were there."""
        done = 0
        while done < n:
            got = len(self.read(min(n - done, 1 << 20)))
            if not got:
                break
            done += got
        return done

    def read_at(self, at: int, n: int) -> bytes:
        """``n`` bytes from offset ``at`` (at or after :attr:`pos`: an archive is read forward)."""
        if at < self.pos:
            raise ValueError(f"archive read back from {self.pos} to {at}")
        if self.skip(at - self.pos) < at - self.pos:
            return b""
        return self.read(n)

    def length(self) -> int:
        """The uncompressed size of what the file holds now (reads it to its end)."""
        self.skip(1 << 62)
        return self.pos

    def settled(self) -> bool:
        """Has the file stopped changing (:func:`settled`)?"""
        return settled(self.fd)
