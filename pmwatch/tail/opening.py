"""Opening the log files of LOGDIR: each one safely, and all of them as one consistent view."""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import IO

from pmwatch.tail.discover import Candidate, scan

SNAPSHOT_TRIES = 8  # listings of LOGDIR tried for one consistent view (see open_snapshot)


def open_snapshot(
    logdir: Path, known_inert: dict[str, tuple[tuple[int, ...], bool]], reported_errors: set[tuple[str, str]]
) -> tuple[list[tuple[Candidate, IO[bytes], os.stat_result]], list[tuple[str, str]], list[tuple[str, bool]]]:
    """Open every log file in LOGDIR, as one consistent view of it; files that are no stream
    and have not changed since they were last looked at are not opened, but listed apart
    (name, and whether it is waiting for its first record). ``known_inert`` holds those files as
    they were last looked at (rel -> (signature, waiting)); ``reported_errors``, the files that
    could not be opened and were reported already.

    A file is opened once and looked at through that handle only, since its name may be
    rotated under us. But a rotation *during* the listing and opening (logrotate renaming
    ``x.1`` to ``x.2`` while we open ``x.1``) would show one file twice and another not at
    all; that file's stream would be found a scan later, after newer streams had been read
    past it. So the directory is listed again after opening, and the whole is retried
    until both listings agree name by name and inode by inode (a few times at most: a
    directory that never settles is taken as it was last seen).
    """
    for attempt in range(SNAPSHOT_TRIES):
        candidates, errors = scan(logdir)
        opened: list[tuple[Candidate, IO[bytes], os.stat_result]] = []
        inert: list[tuple[str, bool]] = []
        failed: list[tuple[str, str]] = []
        missing: list[Path] = []  # listed, but not there when opened (renamed away, or a dangling link)
        for c in candidates:
            known = known_inert.get(c.rel)
            if known is not None:
                try:
                    if signature(os.stat(c.path)) == known[0]:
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
        if attempt + 1 == SNAPSHOT_TRIES or _unchanged(logdir, candidates, opened, missing):
            break
        for _, fh, _ in opened:
            fh.close()
    for rel, reason in failed:
        if (rel, reason) not in reported_errors:  # once per file and reason, not every scan
            reported_errors.add((rel, reason))
            errors.append((rel, reason))
    return opened, errors, inert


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


def signature(st: os.stat_result) -> tuple[int, ...]:
    """What changes when a file is replaced, written or touched."""
    return st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns
