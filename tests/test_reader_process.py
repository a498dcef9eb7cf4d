"""Sensing logs read in a second process give the store and verdicts of reading them here."""

from __future__ import annotations

import gc
import gzip
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import weakref
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from faultkit import differences, store_content, verdict_view
from helpers import make_ingest, run_once
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmwatch.cli import main
from pmwatch.parse import second_process
from pmwatch.parse.readers import InlineReaders, ProcessReaders
from pmwatch.parse.second_process import Channel, start_for_backlog
from pmwatch.parse.sensing_reader import SensingFile
from pmwatch.pipeline import Ingest
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate
from pmwatch.tail.head import read_head
from pmwatch.tail.stream import Lent

HEAD = b'<?xml version="1.0" encoding="UTF-8"?>\n'


@pytest.fixture(autouse=True)
def _a_second_core(monkeypatch):
    """The second process is started on a machine of one core too: these tests are about what
    it reads, not about when it pays."""
    monkeypatch.setattr(second_process, "second_core", lambda: True)
    monkeypatch.setattr("pmwatch.pipeline.ingest.second_core", lambda: True)


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> Path:
    """Two days of a robot in both sensing shapes' worth of trouble: several sensing files,
    power losses, faults, a damaged stretch of frames and a file that must be refused."""
    out = tmp_path_factory.mktemp("logs")
    simulate(
        out,
        SimOptions(
            seed=29, days=2, boots_per_day=(2, 2), runs_per_boot=(1, 2), iterations=(2, 3), power_loss_rate=0.5, fault_rate=0.1
        ),
    )
    sensing = sorted(out.glob("SensingData-*.xml"))
    assert len(sensing) >= 2
    data = bytearray(sensing[0].read_bytes())
    at = data.index(b"<Frame ", len(data) // 3)
    data[at + 1 : at + 40] = b"#" * 39  # not well-formed: skipped to the next record
    sensing[0].write_bytes(bytes(data))
    (out / "SensingData-2020-05-21.xml").write_bytes(
        HEAD
        + b'<!DOCTYPE s [<!ENTITY a "1">]><SensingData device="1" tickUnit="10ms">\n'
        + b'  <Frame tick="159004800000"><Pose x="&a;"/></Frame>\n' * 20
    )
    return out


def _read_here(logs: Path, store: Path) -> tuple[dict, dict]:
    """Store content and verdicts of reading everything in this process."""
    doc = run_once(logs, store, ingest__reader_process_bytes=0)
    return store_content(store), verdict_view(doc)


@pytest.fixture(scope="module")
def here(logs, tmp_path_factory) -> tuple[dict, dict]:
    return _read_here(logs, tmp_path_factory.mktemp("here") / "store")


def _process_run(logs: Path, store: Path, chunk: int, steps: list[tuple[int, str]]) -> Ingest:
    """An ingest reading sensing in a second process in ``chunk``-byte chunks, pumped and
    committed as ``steps`` say, then to the end."""
    ingest = make_ingest(logs, store)
    ingest.scan()
    ingest._read_sensing_with(ProcessReaders())
    ingest.chunk = chunk
    for budget, then in steps:
        ingest.pump(budget=budget)
        if then == "commit":
            ingest.commit()
    ingest.pump()
    ingest.judge()
    ingest.commit()
    return ingest


def test_once_reads_a_large_backlog_in_a_second_process_with_the_same_result(logs, here, tmp_path, monkeypatch):
    started = []
    original = ProcessReaders.__init__

    def spy(self, early=None):
        original(self, early)
        started.append(self.pid)

    monkeypatch.setattr(ProcessReaders, "__init__", spy)
    store = tmp_path / "store"
    doc = run_once(logs, store, ingest__reader_process_bytes=1)
    assert len(started) == 1
    assert differences(store_content(store), here[0]) == []
    assert verdict_view(doc) == here[1]
    problems = doc["devices"][0]["problems"]
    assert problems["skipped_record"] >= 1 and problems["refused_file"] == 1


def test_a_small_backlog_is_read_here(logs, tmp_path, monkeypatch):
    monkeypatch.setattr(ProcessReaders, "__init__", lambda self: pytest.fail("a second process was started"))
    run_once(logs, tmp_path / "store", ingest__reader_process_bytes=1 << 40)


@settings(max_examples=5, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.integers(4096, 400_000), st.lists(st.tuples(st.integers(1, 3_000_000), st.sampled_from(["go", "commit"])), max_size=6))
def test_chunks_in_flight_across_commits_change_nothing(logs, here, tmp_path_factory, chunk, steps):
    store = tmp_path_factory.mktemp("chunked") / "store"
    ingest = _process_run(logs, store, chunk, steps)
    try:
        assert differences(store_content(store), here[0]) == []
        assert verdict_view(summary(ingest)) == here[1]
    finally:
        ingest.close()


@pytest.fixture(scope="module")
def gz_logs(logs, tmp_path_factory) -> Path:
    """The same logs with every sensing file but the newest rotated to gzip: reading an archive
    to its end marks it finished, which a checkpoint must record only once it was used."""
    out = tmp_path_factory.mktemp("gz") / "logs"
    shutil.copytree(logs, out)
    for f in sorted(out.glob("SensingData-*.xml"))[:-2]:  # the refused file stays plain, and the newest
        with open(f, "rb") as src, gzip.open(f"{f}.gz", "wb") as dst:
            shutil.copyfileobj(src, dst)
        f.unlink()
    assert list(out.glob("SensingData-*.xml.gz"))
    return out


@pytest.fixture(scope="module")
def gz_here(gz_logs, tmp_path_factory) -> tuple[dict, dict]:
    return _read_here(gz_logs, tmp_path_factory.mktemp("gz-here") / "store")


class _Crash(Exception):
    pass


def _crash_after_commits(
    logs: Path,
    store: Path,
    chunk: int,
    commit_bytes: int,
    crash_after: int,
    until: Callable[[dict], bool] = lambda checkpoint: False,
) -> list[int]:
    """Read ``crash_after`` bytes of the backlog in a second process (or until a checkpoint
    satisfies ``until``), committing every ``commit_bytes`` as a backlog does, then stop as a
    crash would: what was read since the last commit is lost. Returns, per commit, the chunks it
    left in flight."""
    ingest = make_ingest(logs, store)
    ingest.scan()
    ingest._read_sensing_with(ProcessReaders())
    ingest.chunk, ingest.commit_bytes = chunk, commit_bytes
    p = next(iter(ingest.pipelines.values()))
    in_flight: list[int] = []
    commit = p.commit

    def spy(*args, **kwargs):
        commit(*args, **kwargs)
        in_flight.append(sum(ingest.sensing.pending(s.key) for s in p.streams))
        recorded = {s["key"]: s["committed"] for s in p.store.extra["streams"]}
        assert recorded == {s.key: s.committed for s in p.streams}  # as used: nothing read ahead
        if until(p.store.extra):
            raise _Crash

    p.commit = spy
    try:
        ingest.pump(budget=crash_after)
    except _Crash:
        pass
    finally:
        ingest.close()
    return in_flight


@settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.integers(4096, 400_000), st.integers(50_000, 2_000_000), st.integers(1, 6_000_000))
def test_commits_with_chunks_read_ahead_checkpoint_what_was_used(logs, here, tmp_path_factory, chunk, commit_bytes, crash_after):
    """A backlog's commit hands the reading process its next chunks before it seals (read
    meanwhile); the checkpoint records the streams as far as they were used, and a restart after
    a crash comes to the result of one run."""
    store = tmp_path_factory.mktemp("ahead") / "store"
    _crash_after_commits(logs, store, chunk, commit_bytes, crash_after)
    doc = run_once(logs, store, ingest__reader_process_bytes=1)
    assert differences(store_content(store), here[0]) == []
    assert verdict_view(doc) == here[1]


@pytest.mark.parametrize("chunk", [190_000, 250_000])
def test_an_archive_read_to_its_end_ahead_of_a_commit_is_not_checkpointed_finished(gz_logs, gz_here, tmp_path, chunk):
    """Reading ahead can reach an archive's end before its last chunks are used; a crash after
    the first checkpoint that calls an archive finished must still lose none of it."""

    def finished(checkpoint: dict) -> bool:
        return any(s["compressed"] and s["finished"] for s in checkpoint["streams"])

    store = tmp_path / "store"
    in_flight = _crash_after_commits(gz_logs, store, chunk, 200_000, 1 << 40, until=finished)
    assert max(in_flight) > 0
    doc = run_once(gz_logs, store, ingest__reader_process_bytes=1)
    assert differences(store_content(store), gz_here[0]) == []
    assert verdict_view(doc) == gz_here[1]


def test_a_killed_reader_process_is_replaced_by_reading_here(logs, here, tmp_path, capfd):
    store = tmp_path / "store"
    ingest = make_ingest(logs, store)
    ingest.scan()
    readers = ProcessReaders()
    ingest._read_sensing_with(readers)
    ingest.chunk = 65536
    ingest.pump(budget=2_000_000)
    os.kill(readers.pid, signal.SIGKILL)
    ingest.pump()
    ingest.judge()
    ingest.commit()
    try:
        assert "the reading process stopped (exit status -9); reading on in this process" in capfd.readouterr().err
        assert differences(store_content(store), here[0]) == []
        assert verdict_view(summary(ingest)) == here[1]
    finally:
        ingest.close()


def _read_bytes(ingest: Ingest) -> int:
    return sum(p.read_bytes for p in ingest.pipelines.values())


@pytest.mark.parametrize("readers", [InlineReaders, ProcessReaders])
def test_bytes_a_new_reader_reads_again_are_counted_once(logs, tmp_path, readers):
    """A new reader (the reading process taking over from this one, or this one from a lost
    process) starts at the committed offset, and reads again what the old one had read past it,
    the start of a record: the bytes read count as once, as when one reader reads everything."""
    whole = make_ingest(logs, tmp_path / "whole")
    switched = make_ingest(logs, tmp_path / "switched")
    try:
        whole.scan()
        whole.pump()
        switched.scan()
        switched.chunk = 65536  # chunks end inside records
        for budget in (100_000, 300_000, 700_000):
            switched.pump(budget=budget)
            switched._read_sensing_with(readers())  # what the old reader held is dropped
        switched.pump()
        assert sum(s.committed > 0 for p in switched.pipelines.values() for s in p.streams) >= 2
        assert _read_bytes(switched) == _read_bytes(whole) > 1_000_000
    finally:
        whole.close()
        switched.close()


def test_the_reader_process_ends_when_its_parent_is_killed():
    code = "import time; from pmwatch.parse.readers import InlineReaders, ProcessReaders; print(ProcessReaders().pid, flush=True); time.sleep(60)"
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    pid = int(parent.stdout.readline())
    parent.kill()
    parent.wait()
    deadline = time.monotonic() + 20
    while _alive(pid):
        assert time.monotonic() < deadline, "the reader process outlived its parent"
        time.sleep(0.05)


def _ended(process: subprocess.Popen, within: float = 10.0) -> bool:
    """Has ``process`` ended (it is reaped in the background) within ``within`` seconds?"""
    deadline = time.monotonic() + within
    while process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    return process.poll() is not None


def _alive(pid: int) -> bool:
    """Running (a zombie waiting to be reaped has ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"


def test_a_chunk_lent_is_read_by_the_reader_process_itself_unless_its_file_no_longer_holds_it(logs, tmp_path):
    """The reading process reads a lent chunk through a descriptor of its own: what it reads is
    what the bytes handed over give; a file shorter than lent, or truncated and written again
    (its first record another), gives None and the reader reads nothing of it."""
    data = sorted(logs.glob("SensingData-*.xml"))[0].read_bytes()
    head = read_head(data, "sensing")
    path = tmp_path / "SensingData.xml"
    path.write_bytes(data)
    start = SensingFile(path.name, "1", None, 0, False, 10, 1 << 20, ())
    cut = len(data) // 2

    def lent(offset: int, size: int) -> Lent:
        return Lent(offset, size, head.first_end, head.fingerprint)

    here, there = InlineReaders(), ProcessReaders()
    try:
        for readers in (here, there):
            readers.open("a", "1", start)
            readers.open("b", "1", start)
        here.submit("a", data[:cut])
        here.submit("a", data[cut:])
        with open(path, "rb") as fh:
            there.lend("a", fh.fileno(), lent(0, cut))
            there.lend("a", fh.fileno(), lent(cut, len(data) - cut))
            there.lend("b", fh.fileno(), lent(cut, len(data)))  # beyond its end
        for _ in range(2):
            want, got = here.take("a"), there.take("a")
            assert (got.size, got.records, got.committed, got.problems) == (
                want.size,
                want.records,
                want.committed,
                want.problems,
            )
            assert got.samples.t.tolist() == want.samples.t.tolist() and got.samples.val.tolist() == want.samples.val.tolist()
        assert there.take("b") is None
        with open(path, "r+b") as fh:
            fh.write(data[: head.first_end - 3] + b"999")  # another first record, as a new file's
            fh.flush()
            there.lend("b", fh.fileno(), lent(0, cut))
            assert there.take("b") is None
        assert there.pending("a") == there.pending("b") == 0
    finally:
        there.close()


def test_the_reading_process_reads_one_chunk_ahead_of_the_one_it_parses():
    """Of the chunks lent, the request thread reads only one ahead of the one being parsed; the
    rest wait in the file (their descriptors held) until a parse ends."""
    from pmwatch.parse import readers

    class Requests:  # the socket's side the request thread sees: four lent chunks, then closed
        def __init__(self) -> None:
            self.messages = [("read", f"k{i}", Lending(i)) for i in range(4)]

        def recv(self):
            if not self.messages:
                raise EOFError
            return self.messages.pop(0)

        def recv_fds(self, n: int) -> list[int]:
            return [os.open(os.devnull, os.O_RDONLY)]

    read: list[int] = []

    class Lending:
        def __init__(self, i: int) -> None:
            self.i = i

        def read(self, fd: int) -> bytes:
            read.append(self.i)
            return b"x"

    arrived: readers.queue.SimpleQueue = readers.queue.SimpleQueue()
    room = threading.Semaphore(1 + readers.READ_AHEAD)
    threading.Thread(target=readers._take_requests, args=(Requests(), arrived, room), daemon=True).start()

    def reads_once_settled(n: int) -> list[int]:
        deadline = time.monotonic() + 10
        while len(read) < n and time.monotonic() < deadline:
            time.sleep(0.005)
        time.sleep(0.05)  # the time to read more, were it allowed to
        return read

    for parsed in range(3):
        message = arrived.get(timeout=5)  # the worker takes the next chunk and parses it
        ahead = parsed + 1 + readers.READ_AHEAD
        assert message[2] == b"x" and message[3] and reads_once_settled(ahead) == list(range(ahead))
        room.release()  # the parse has ended
    assert arrived.get(timeout=5)[1] == "k3" and arrived.get(timeout=5) is None


@pytest.mark.parametrize("shared", [True, False] if second_process.SHARED else [False])
def test_results_cross_with_their_large_arrays_in_memory_of_their_own(monkeypatch, shared):
    """In shared memory (Linux) or through the socket: the same arrays, writable, and no
    descriptor left open once they are gone."""
    monkeypatch.setattr(second_process, "SHARED", shared)
    fds = len(os.listdir("/proc/self/fd")) if os.path.isdir("/proc/self/fd") else None
    a, b = socket.socketpair()
    sender, receiver = Channel(a), Channel(b)
    big, small = np.arange(100_000, dtype=np.float64), np.arange(10, dtype=np.int32)
    thread = threading.Thread(target=sender.deliver, args=(("ok", {"big": big, "small": small, "text": "x"}),))
    thread.start()
    status, got = receiver.receive()
    thread.join()
    sender.close()
    receiver.close()
    assert status == "ok" and got["text"] == "x"
    assert np.array_equal(got["big"], big) and np.array_equal(got["small"], small)
    assert got["big"].flags.writeable and got["small"].flags.writeable
    got["big"][0] = -1.0
    del got
    if fds is not None:
        assert len(os.listdir("/proc/self/fd")) == fds


def test_a_process_started_before_pmwatch_is_loaded_is_taken_up_or_ended(logs, here, tmp_path, monkeypatch):
    """Started only for a first run over a backlog worth it; the ingest reads with it, or ends
    it when its own look finds less to read."""
    backlog = sum(p.stat().st_size for p in logs.glob("SensingData-*.xml"))
    (tmp_path / "old").mkdir()
    assert start_for_backlog(logs, tmp_path / "old", 1) is None  # a store is there: not a first run
    assert start_for_backlog(logs, tmp_path / "new", backlog + 1) is None
    assert start_for_backlog(logs, tmp_path / "new", 0) is None  # no second process wanted
    taken: list = []
    original = ProcessReaders.__init__

    def spy(self, started=None):
        taken.append(started)
        original(self, started)

    monkeypatch.setattr(ProcessReaders, "__init__", spy)
    early = start_for_backlog(logs, tmp_path / "store", backlog)
    assert early is not None
    ingest = make_ingest(logs, tmp_path / "store", reading_process=early, ingest__reader_process_bytes=1)
    try:
        ingest.run_once()
        assert taken == [early] and _ended(early.process)
        assert differences(store_content(tmp_path / "store"), here[0]) == []
        assert verdict_view(summary(ingest)) == here[1]
    finally:
        ingest.close()
    unwanted = start_for_backlog(logs, tmp_path / "small", 1)
    ingest = make_ingest(logs, tmp_path / "small", reading_process=unwanted, ingest__reader_process_bytes=backlog + 1)
    try:
        ingest.run_once()
        assert _ended(unwanted.process) and len(taken) == 1
    finally:
        ingest.close()
    never = start_for_backlog(logs, tmp_path / "unread", 1)
    make_ingest(logs, tmp_path / "unread", reading_process=never).close()
    assert _ended(never.process)


def test_once_on_a_new_store_reads_with_the_process_started_first(logs, tmp_path, monkeypatch, capsys):
    """``pmwatch --once`` on a first run starts the reading process before it loads the rest,
    and gives the store of reading everything in this process."""
    started: list = []
    real = second_process.start

    def spy():
        started.append(real())
        return started[-1]

    monkeypatch.setattr(second_process, "start", spy)
    config = tmp_path / "config.toml"
    for name, least in (("early", 1), ("here", 0)):
        config.write_text(f"[ingest]\nreader_process_bytes = {least}\n")
        main([str(logs), "--once", "--json", "--store", str(tmp_path / name), "--config", str(config)])
        capsys.readouterr()
    assert len(started) == 1 and _ended(started[0].process)
    got, want = store_content(tmp_path / "early"), store_content(tmp_path / "here")
    assert differences(got, want) == []


def test_a_released_reader_goes_at_once(logs):
    """A file's reader goes when released, or when its file moved and a new reader takes it up,
    without waiting for the garbage collector: the reading process reads a file a day for
    weeks, and held each day's parser until a full collection (about 6 MB more over 16 files)."""
    readers = InlineReaders()
    path = sorted(logs.glob("SensingData-*.xml"))[0]
    start = SensingFile(path.name, "1", None, 0, False, 10, 1 << 20, ())
    readers.open("k", "1", start)
    readers.submit("k", path.read_bytes())
    assert readers.take("k").finished
    gc.disable()
    try:
        gone = weakref.ref(readers._readers.readers["k"].stream)
        readers.open("k", "1", start)
        assert gone() is None
        gone = weakref.ref(readers._readers.readers["k"].stream)
        readers.release("k")
        assert gone() is None
    finally:
        gc.enable()


def test_closing_with_chunks_in_flight_ends_the_reader_process_at_once(logs):
    readers = ProcessReaders()
    path = sorted(logs.glob("SensingData-*.xml"))[0]
    readers.open("k", "1", SensingFile(path.name, "1", None, 0, False, 10, 1 << 20, ()))
    data = path.read_bytes()
    for at in range(0, 4 << 20, 1 << 20):
        readers.submit("k", data[at : at + (1 << 20)])
    started = time.monotonic()
    readers.close()
    assert time.monotonic() - started < 1
    assert _ended(readers._process, 3)


def test_following_a_large_backlog_reads_it_in_a_second_process_then_goes_on_here(logs, here, tmp_path, monkeypatch):
    started: list[ProcessReaders] = []
    original = ProcessReaders.__init__

    def spy(self, early=None):
        original(self, early)
        started.append(self)
        # the fixture's backlog is small: on a slow machine it would all be read here before
        # the second process had started, and nothing would be left for it to read
        deadline = time.monotonic() + 60
        while not self.ready() and time.monotonic() < deadline:
            time.sleep(0.01)

    monkeypatch.setattr(ProcessReaders, "__init__", spy)
    store = tmp_path / "store"
    ingest = make_ingest(logs, store, ingest__reader_process_bytes=1, ingest__commit_interval_s=0.2, ingest__poll_interval_s=0.1)
    stop = threading.Event()
    used: list[str] = []

    def on_step(i: Ingest) -> None:
        used.append(type(i.sensing).__name__)

    follower = threading.Thread(target=ingest.follow, args=(stop,), kwargs={"on_step": on_step})
    follower.start()
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (
            used and isinstance(ingest.sensing, InlineReaders) and ingest.backlog_bytes() == 0
        ):
            time.sleep(0.05)
    finally:
        stop.set()
        follower.join()
    try:
        assert len(started) == 1 and "ProcessReaders" in used, "the backlog was not read by a second process"
        assert isinstance(ingest.sensing, InlineReaders), "the second process was kept after the backlog was read"
        assert _ended(started[0]._process), "the second process is still running"
        ingest.judge()
        ingest.commit()
        assert differences(store_content(store), here[0]) == []
        assert verdict_view(summary(ingest)) == here[1]
    finally:
        ingest.close()
