"""The reading process: starting it, and the channel between it and this process.

Nothing here imports numpy or Arrow: :func:`start_for_backlog` starts the process before the
rest of pmwatch is loaded, so that the two load at once (see :mod:`pmwatch.parse.readers` for
what the process does).
"""

from __future__ import annotations

import mmap
import os
import pickle
import site
import socket
import subprocess
import sys
import threading
from dataclasses import dataclass
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from pmwatch.tail.discover import SENSING, scan

READ_BYTES = 1 << 20  # bytes taken off a socket at a time
MAPPED_BYTES = 1 << 16  # arrays received from the reading process in memory of their own from this size
SHARED = hasattr(os, "memfd_create")  # such arrays cross in shared memory (Linux), not through the socket
#: Python's mmap keeps a descriptor of the file it maps, one per array alive, until 3.13 lets it
#: not (the paper-scale log: 73 descriptors open at most, log files included)
_UNTRACKED = {"trackfd": False} if sys.version_info >= (3, 13) else {}


@dataclass(frozen=True, slots=True)
class Started:
    """A reading process and the channels to it (requests out, results in)."""

    process: subprocess.Popen
    requests: Channel
    results: Channel

    def close(self) -> None:
        """End it: it ends when its sockets close (what it still had in flight is dropped), and a
        thread of its own reaps it, so that its exit (0.065 s on the frame benchmark) does not
        hold up this process."""
        self.requests.close()
        self.results.close()
        threading.Thread(target=_reap, args=(self.process,), name="pmwatch-reap", daemon=True).start()


def _reap(process: subprocess.Popen) -> None:
    """Wait for a process told to end; kill it if it has not within 5 s."""
    try:
        process.wait(timeout=5)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def start() -> Started:
    """Start the reading process: a fresh interpreter (``python -m pmwatch.parse.readers``), not
    a fork or a multiprocessing spawn, which imports only what reading needs, whatever this
    process's main module is. Raises ``OSError`` if it cannot be started."""
    requests, inbox = socket.socketpair()
    results, outbox = socket.socketpair()
    try:
        process = subprocess.Popen(
            [sys.executable, "-m", "pmwatch.parse.readers", str(inbox.fileno()), str(outbox.fileno())],
            pass_fds=(inbox.fileno(), outbox.fileno()),
            stdin=subprocess.DEVNULL,
            env=_same_pmwatch(),
            start_new_session=True,
        )  # Ctrl-C is the parent's
    except OSError:
        requests.close()
        results.close()
        raise
    finally:
        inbox.close()
        outbox.close()
    return Started(process, Channel(requests), Channel(results))


def second_core() -> bool:
    """Is there a second core to read on?"""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1  # not on macOS
    return cores > 1


def start_for_backlog(logdir: Path, store: Path, least: int) -> Started | None:
    """For a first run (no store at ``store`` yet) over sensing logs in ``logdir`` of ``least``
    bytes or more, on a machine with a second core: the reading process, started now, before
    the rest of pmwatch is loaded (on the frame benchmark it starts 0.1 s after the command
    instead of 0.3 s). The ingest takes it up, or ends it if its own look finds less to read."""
    if least <= 0 or store.exists() or not second_core():
        return None
    found, _ = scan(logdir)
    total = 0
    for c in found:
        try:
            total += c.path.stat().st_size if c.kind == SENSING and not c.compressed else 0
        except OSError:
            continue
    if total < least:
        return None
    try:
        return start()
    except OSError:
        return None  # the ingest says so when it tries again


class Channel:
    """One end of a Unix socket between the two processes: pickled messages (framed as by
    ``multiprocessing``), raw bytes after a message that gave their size, file descriptors."""

    def __init__(self, sock: socket.socket) -> None:
        self.socket = sock
        self._messages = Connection(os.dup(sock.fileno()))

    def send(self, message: object) -> None:
        self._messages.send(message)

    def recv(self) -> Any:
        return self._messages.recv()

    def poll(self) -> bool:
        return self._messages.poll()

    def write(self, data: bytes | memoryview) -> None:
        """Write ``data`` as it is, with no frame: the message before it gave its size."""
        _write_all(self.socket.fileno(), data)

    def read(self, size: int) -> bytes:
        """The ``size`` bytes :meth:`write` wrote, taken off the socket ``READ_BYTES`` at a time.

        ``Connection.recv_bytes`` asks for all of it at each read: every read allocates (and the
        kernel faults in) the whole size again, and then copies it twice (the reading process's
        page faults on the frame benchmark: 115 k with it, 95 k without)."""
        parts, got = [], 0
        while got < size:
            part = os.read(self.socket.fileno(), min(size - got, READ_BYTES))
            if not part:
                raise EOFError
            parts.append(part)
            got += len(part)
        return b"".join(parts)

    def send_fds(self, fds: list[int]) -> None:
        """Pass ``fds`` (the other process gets descriptors of its own, open on the same files)."""
        socket.send_fds(self.socket, [b"f"], fds)

    def recv_fds(self, n: int) -> list[int]:
        """The ``n`` descriptors :meth:`send_fds` passed."""
        _, fds, _, _ = socket.recv_fds(self.socket, 1, n)
        if len(fds) != n:  # the other process has gone
            for fd in fds:
                os.close(fd)
            raise EOFError
        return fds

    def deliver(self, obj: object) -> None:
        """Send ``obj`` with its arrays' memory out of band (pickle protocol 5), not copied into
        the pickle: each array of ``MAPPED_BYTES`` or more is copied into shared memory whose
        descriptor is passed (where there is none, it is written to the socket as it is)."""
        buffers: list[pickle.PickleBuffer] = []
        head = pickle.dumps(obj, protocol=5, buffer_callback=buffers.append)
        raw = [b.raw() for b in buffers]
        shared = [SHARED and r.nbytes >= MAPPED_BYTES for r in raw]
        fds = [_shared_copy(r) for r, apart in zip(raw, shared) if apart]
        try:
            self.send((head, [r.nbytes for r in raw], shared))
            if fds:
                self.send_fds(fds)
        finally:
            for fd in fds:
                os.close(fd)
        for r, apart in zip(raw, shared):
            if not apart:
                self.write(r)

    def receive(self) -> Any:
        """What :meth:`deliver` sent, its arrays in memory of their own (writable, not copied again).

        Large arrays are memory mapped, not taken from the heap: a chunk's samples live until
        they are indexed and stored, beside long-lived small objects allocated meanwhile, and in
        the heap they left it fragmented (16-day log: the main process's peak 289–313 → 247–250 MB).
        Mapped from shared memory they are not copied at all: on the frame benchmark, 227 MB of
        samples, whose copying out of a pipe cost this process 0.18 s of CPU (now 0.05 s)."""
        head, sizes, shared = self.recv()
        fds = iter(self.recv_fds(sum(shared)) if any(shared) else [])
        buffers: list[mmap.mmap | bytearray] = []
        for size, apart in zip(sizes, shared):
            if apart:
                fd = next(fds)
                try:
                    buffers.append(mmap.mmap(fd, size, flags=mmap.MAP_SHARED | getattr(mmap, "MAP_POPULATE", 0), **_UNTRACKED))
                finally:
                    os.close(fd)
                continue
            buffer = mmap.mmap(-1, size) if size >= MAPPED_BYTES else bytearray(size)
            view, got = memoryview(buffer), 0
            while got < size:  # straight into the array's memory (recv_bytes_into copies it twice)
                n = os.readv(self.socket.fileno(), [view[got:]])
                if not n:
                    raise EOFError
                got += n
            buffers.append(buffer)
        return pickle.loads(head, buffers=buffers)

    def close(self) -> None:
        self._messages.close()
        self.socket.close()


def _shared_copy(data: pickle.PickleBuffer | memoryview) -> int:
    """A descriptor of new shared memory (``memfd``) holding a copy of ``data``."""
    fd = os.memfd_create("pmwatch-samples", os.MFD_CLOEXEC)
    try:
        _write_all(fd, data)
    except BaseException:
        os.close(fd)
        raise
    return fd


def _write_all(fd: int, data: bytes | memoryview | pickle.PickleBuffer) -> None:
    """Write all of ``data`` to ``fd`` (a write may take part of it)."""
    view = memoryview(data).cast("B")
    while view:
        view = view[os.write(fd, view) :]


def _same_pmwatch() -> dict[str, str]:
    """The environment of the worker: it imports this very pmwatch, wherever that came from (a
    checkout is put first on its path; an installed one is found where it is installed, and its
    site-packages is not put before the standard library)."""
    here = Path(__file__).resolve().parents[2]
    installed = {Path(p).resolve() for p in [*site.getsitepackages(), site.getusersitepackages()]}
    if here in installed:
        return dict(os.environ)
    paths = [str(here), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}
