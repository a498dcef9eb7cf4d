"""One writer per store: an advisory lock on ``STORE/pmwatch-store.lock``.

Two processes that read the same logs into the same store (a cron run that overlaps the previous
one, or the UI left open) would interleave their commits. The lock (``flock``) is held for as long
as the process writes the store and is released by the kernel when it exits, however it exits;
the file names the holder's pid and role (``once`` or ``live``), so that a reporting command
beside a live writer reads what it committed instead (docs/operations.md, "One writer, many
readers"), and the one that has to wait can say for whom.
"""

from __future__ import annotations

import fcntl
import os
import time
from pathlib import Path

from pmwatch.errors import PmwatchError

FILE = "pmwatch-store.lock"


class StoreLock:
    """The lock of the store at ``store_path``; :meth:`acquire` it, :meth:`release` it (or exit)."""

    def __init__(self, store_path: Path, name: str = FILE) -> None:
        self.path = store_path / name
        self._fd: int | None = None

    def acquire(self, wait_s: float, role: str = "once") -> None:
        """Take the lock, waiting up to ``wait_s`` seconds for another pmwatch to let it go."""
        if not self.try_acquire(wait_s, role):
            pid, _ = self.holder()
            raise PmwatchError(
                f"the store {self.path.parent} is in use by another pmwatch (pid {pid}); "
                "wait for it to finish, or give this one another --store"
            )

    def try_acquire(self, wait_s: float, role: str = "once") -> bool:
        """Take the lock within ``wait_s`` seconds (True), or find it still held (False). The
        file then names this process and its ``role`` (``once`` or ``live``)."""
        try:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise PmwatchError(f"cannot open {self.path}: {exc.strerror or exc}") from None
        deadline = time.monotonic() + wait_s
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() >= deadline:
                    os.close(fd)
                    return False
                time.sleep(0.1)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} {role}\n".encode(), 0)
        self._fd = fd
        return True

    @property
    def held(self) -> bool:
        """Does this process hold the lock?"""
        return self._fd is not None

    def holder(self) -> tuple[str, str]:
        """The pid and role the lock file names ("?" where it names none)."""
        try:
            words = self.path.read_text(errors="replace").split()
        except OSError:
            words = []
        return (words[0] if words else "?"), (words[1] if len(words) > 1 else "?")

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor drops the lock
            self._fd = None
