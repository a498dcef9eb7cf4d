"""One pmwatch at a time per store: an advisory lock on ``STORE/pmwatch-store.lock``.

Two processes that read the same logs into the same store (a cron run that overlaps the previous
one, or the UI left open) would interleave their commits. The lock (``flock``) is held for as long
as the process uses the store and is released by the kernel when it exits, however it exits; the
file names the holder's pid for the message of the one that has to wait.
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

    def __init__(self, store_path: Path) -> None:
        self.path = store_path / FILE
        self._fd: int | None = None

    def acquire(self, wait_s: float) -> None:
        """Take the lock, waiting up to ``wait_s`` seconds for another pmwatch to let it go."""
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
                    holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
                    os.close(fd)
                    raise PmwatchError(
                        f"the store {self.path.parent} is in use by another pmwatch (pid {holder}); "
                        "wait for it to finish, or give this one another --store"
                    ) from None
                time.sleep(0.1)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor drops the lock
            self._fd = None
