"""Where sensing files are read: in this process, or in a second one while this one indexes.

Reading a sensing log (records, numbers, samples) is independent of everything after it, and it
is a third of a backlog's time. :class:`ProcessReaders` runs the :class:`SensingReader` of every
sensing file in a second process (another core) and keeps ``depth`` chunks of each in flight,
so the second chunk is read while the first is indexed. :class:`InlineReaders` reads each chunk
when it is handed over, in this process. Both answer the same chunks with the same
:class:`Parsed` results in the same order; only when the work is done differs.

Requests go to the worker over one Unix socket and results come back over another
(:mod:`pmwatch.parse.second_process` starts the worker and holds the channels); threads in the worker
take requests off the one and put results on the other, so neither side ever waits on a full
socket while the other waits on it, and the worker reads on while a result waits for its turn.
What is large does not go through them (on the frame benchmark the main process spent
0.3 s of its 3.9 s writing chunks and 0.3 s reading results):

- a chunk of a plain file is not sent: its file descriptor is (``SCM_RIGHTS``), with what to read
  (:class:`~pmwatch.tail.stream.Lent`), and the worker reads it itself;
- a result's large arrays are copied into shared memory (``memfd``, on Linux), whose descriptors
  are passed, and mapped here.

The worker ends when its sockets close (this process exited or was killed). If it fails,
:class:`ReaderLost` is raised before anything of the lost chunks was used: the caller reads them
again from its committed offsets, in this process.
"""

from __future__ import annotations

import os
import queue
import socket
import subprocess
import sys
import threading
import traceback
from collections import defaultdict, deque
from typing import Protocol

from pmwatch import arrow_without_pandas
from pmwatch.channels import Channels
from pmwatch.glibc_heap import release_freed_memory, tune_allocator
from pmwatch.parse.second_process import Channel, Started, start
from pmwatch.parse.sensing_reader import Parsed, SensingFile, SensingReader
from pmwatch.tail.stream import Lent


class ReaderLost(Exception):
    """The reading process failed; the chunks still in flight are lost (see the module docstring)."""


class SensingReaders(Protocol):
    """Readers of a set of sensing files, keyed by stream; results come back in order per key."""

    depth: int
    concurrent: bool  # chunks handed over are read meanwhile (elsewhere), not when handed over

    def open(self, key: str, device: str, start: SensingFile) -> None: ...

    def is_open(self, key: str) -> bool: ...

    def submit(self, key: str, data: bytes) -> None: ...

    def lend(self, key: str, fd: int, lent: Lent) -> None:
        """Have the reader of ``key`` read ``lent`` of the file open as ``fd`` itself; if the file
        no longer holds it by then (:meth:`Lent.read`), the result is None and nothing is read."""

    def pending(self, key: str) -> int: ...

    def take(self, key: str) -> Parsed | None: ...

    def release(self, key: str) -> None:
        """Forget the reader of ``key``, which has nothing in flight (its file is complete);
        should the file grow after all, it is opened again from its committed offset."""

    def close(self) -> None: ...


class _Readers:
    """The readers themselves and each device's channel numbering (shared by its files)."""

    def __init__(self) -> None:
        self.readers: dict[str, SensingReader] = {}
        self.channels: dict[str, Channels] = {}

    def open(self, key: str, device: str, start: SensingFile) -> None:
        self.release(key)  # a moved file is read again by a new reader
        self.readers[key] = SensingReader(start, self.channels.setdefault(device, Channels()))

    def feed(self, key: str, data: bytes | None) -> Parsed | None:
        return self.readers[key].feed(data) if data is not None else None

    def release(self, key: str) -> None:
        reader = self.readers.pop(key, None)
        if reader is not None:
            reader.close()


class InlineReaders:
    """Reads each chunk in this process, at once."""

    depth = 1
    concurrent = False

    def __init__(self) -> None:
        self._readers = _Readers()
        self._done: dict[str, deque[Parsed | None]] = defaultdict(deque)

    def open(self, key: str, device: str, start: SensingFile) -> None:
        self._readers.open(key, device, start)

    def is_open(self, key: str) -> bool:
        return key in self._readers.readers

    def submit(self, key: str, data: bytes) -> None:
        self._done[key].append(self._readers.feed(key, data))

    def lend(self, key: str, fd: int, lent: Lent) -> None:
        self._done[key].append(self._readers.feed(key, _read(lent, fd)))

    def pending(self, key: str) -> int:
        return len(self._done[key])

    def take(self, key: str) -> Parsed | None:
        return self._done[key].popleft()

    def release(self, key: str) -> None:
        self._readers.release(key)

    def close(self) -> None:
        self._readers = _Readers()
        self._done.clear()


class ProcessReaders:
    """Reads in a second process, ``depth`` chunks of each file ahead of their use."""

    depth = 4
    concurrent = True

    def __init__(self, started: Started | None = None) -> None:
        """Read with the process ``started`` (:mod:`pmwatch.parse.second_process`), or start one (raises
        ``OSError`` if it cannot be started)."""
        self._started = started if started is not None else start()
        self._process, self._requests, self._results = self._started.process, self._started.requests, self._started.results
        self._ready = False  # the worker said it has started
        self._open: set[str] = set()
        self._sent: deque[str] = deque()  # keys of the chunks sent, oldest first
        self._in_flight: dict[str, int] = defaultdict(int)
        self._done: dict[str, deque[Parsed | None]] = defaultdict(deque)

    @property
    def pid(self) -> int:
        return self._process.pid

    def ready(self) -> bool:
        """Has the worker started (imported what it needs)? Does not wait."""
        while not self._ready and self._results.poll():
            self._receive()
        return self._ready

    def open(self, key: str, device: str, start: SensingFile) -> None:
        self._send(("open", key, device, start))
        self._open.add(key)

    def is_open(self, key: str) -> bool:
        return key in self._open

    def submit(self, key: str, data: bytes) -> None:
        self._send(("feed", key, len(data)))
        try:
            self._requests.write(data)
        except OSError as exc:
            raise self._lost("stopped") from exc
        self._sent.append(key)
        self._in_flight[key] += 1

    def lend(self, key: str, fd: int, lent: Lent) -> None:
        self._send(("read", key, lent))
        try:
            self._requests.send_fds([fd])  # the worker gets a descriptor of its own
        except OSError as exc:
            raise self._lost("stopped") from exc
        self._sent.append(key)
        self._in_flight[key] += 1

    def pending(self, key: str) -> int:
        return self._in_flight[key] + len(self._done[key])

    def take(self, key: str) -> Parsed | None:
        while not self._done[key]:
            self._receive()
        return self._done[key].popleft()

    def release(self, key: str) -> None:
        self._send(("close", key))
        self._open.discard(key)

    def close(self) -> None:
        """End the worker; what it still had in flight is dropped (its sends fail at once)."""
        self._started.close()

    def _send(self, message: tuple) -> None:
        try:
            self._requests.send(message)
        except OSError as exc:
            raise self._lost("stopped") from exc

    def _receive(self) -> None:
        try:
            status, value = self._results.receive()
        except (EOFError, OSError):
            raise self._lost("stopped") from None
        if status == "ready":
            self._ready = True
            return
        key = self._sent.popleft()
        self._in_flight[key] -= 1
        if status != "ok":
            raise ReaderLost(f"the reading process failed (an internal error, please report it):\n{value}")
        self._done[key].append(value)

    def _lost(self, what: str) -> ReaderLost:
        try:
            code: int | None = self._process.wait(timeout=1)
        except subprocess.TimeoutExpired:
            code = None
        return ReaderLost(f"the reading process {what}" + (f" (exit status {code})" if code is not None else ""))


#: chunks the worker reads ahead of the one it parses: one keeps the reading off its path, and
#: each more held 3 MiB (the parent keeps ``depth`` chunks lent, whose bytes wait in the file)
READ_AHEAD = 1


def serve(inbox: Channel, outbox: Channel) -> None:
    """The worker: answer every chunk with its :class:`Parsed` (None: its file no longer held
    what was lent), until ``inbox`` closes.

    A thread takes requests off ``inbox`` and another sends results: a result waits in the socket
    until the parent takes it, and meanwhile the next chunks are read."""
    arrived: queue.SimpleQueue = queue.SimpleQueue()
    answers: queue.SimpleQueue = queue.SimpleQueue()
    room = threading.Semaphore(1 + READ_AHEAD)
    threading.Thread(target=_take_requests, args=(inbox, arrived, room), daemon=True).start()
    sender = threading.Thread(target=_send_answers, args=(outbox, answers), daemon=True)
    sender.start()
    readers = _Readers()
    answers.put(("ready", None))
    while (message := arrived.get()) is not None:
        try:
            if message[0] == "open":
                readers.open(*message[1:])
                continue
            if message[0] == "close":
                readers.release(message[1])
                continue
            try:
                answers.put(("ok", readers.feed(message[1], message[2])))
                release_freed_memory()
            finally:
                if message[3]:  # read here
                    room.release()
        except Exception:  # noqa: BLE001 - the parent raises it as ReaderLost and reads on itself
            answers.put(("error", traceback.format_exc()))
    answers.put(None)
    sender.join()


def _send_answers(outbox: Channel, answers: queue.SimpleQueue) -> None:
    """Send the worker's answers in order, until None (or the parent has gone)."""
    try:
        while (answer := answers.get()) is not None:
            outbox.deliver(answer)
    except OSError:
        return
    outbox.close()


def _read(lent: Lent, fd: int) -> bytes | None:
    """:meth:`Lent.read`; a file that cannot be read no longer holds the bytes either."""
    try:
        return lent.read(fd)
    except OSError:
        return None


def _main(argv: list[str]) -> None:
    arrow_without_pandas.install()
    tune_allocator()
    serve(Channel(socket.socket(fileno=int(argv[0]))), Channel(socket.socket(fileno=int(argv[1]))))


def _take_requests(inbox: Channel, arrived: queue.SimpleQueue, room: threading.Semaphore) -> None:
    """Move requests from the socket to the worker's queue: a feed's bytes follow it, and a
    read's file descriptor, whose bytes are read here while the chunk before is parsed (``room``:
    a file's bytes are read only once fewer than ``1 + READ_AHEAD`` chunks read so wait or are
    being parsed; sent bytes are taken at once, so that the parent never waits on the socket)."""
    try:
        while True:
            message = inbox.recv()
            if message[0] == "feed":
                message = ("feed", message[1], inbox.read(message[2]), False)
            elif message[0] == "read":
                fd = inbox.recv_fds(1)[0]
                room.acquire()
                try:
                    message = ("feed", message[1], _read(message[2], fd), True)
                finally:
                    os.close(fd)
            arrived.put(message)
    except (EOFError, OSError):
        arrived.put(None)


if __name__ == "__main__":
    _main(sys.argv[1:])
