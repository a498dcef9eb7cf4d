"""A follower with nothing new does next to nothing: no rescans in a tight loop for a file that
never completes, incomplete files watched through events, polling that backs off, and scans that
do not open unchanged junk again. (CPU itself is measured by benchmarks/idle_follower.py.)"""

from __future__ import annotations

import shutil
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace

import pytest
from helpers import make_ingest

from pmwatch.pipeline import Ingest
from pmwatch.tail import identity as identity_module
from pmwatch.tail import opening as opening_module
from pmwatch.tail import watch as watch_module
from pmwatch.tail.follower import Follower
from pmwatch.tail.watch import QUICK_RESCAN_S, Rescans

EMPTY = "OperationData-empty.xml"


@pytest.fixture
def logs(simulated, tmp_path) -> Path:
    """A log pair read to its end, an empty ``OperationData-empty.xml`` that never completes, and
    300 junk files named like sensing logs (empty, a root element without a record, not XML)."""
    day = simulated(seed=41)[0]
    logs = tmp_path / "logs"
    logs.mkdir()
    for kind in ("Operation", "Sensing"):
        shutil.copy(next(day.glob(f"{kind}Data*.xml")), logs / f"{kind}Data.xml")
    (logs / EMPTY).write_bytes(b"")
    kinds = (b"", b'<?xml version="1.0"?>\n<SensingData device="1">\n', b"junk\n")
    for i in range(300):
        (logs / f"SensingData-{i}.xml").write_bytes(kinds[i % 3])
    return logs


@contextmanager
def following(ingest: Ingest, monkeypatch) -> Iterator[list[float]]:
    """Run ``ingest.follow`` in a thread; yield the times of its scans (a list that grows)."""
    scans: list[float] = []
    scan = Follower.scan

    def counted(self):
        scans.append(time.monotonic())
        return scan(self)

    monkeypatch.setattr(Follower, "scan", counted)
    stop = threading.Event()
    thread = threading.Thread(target=ingest.follow, args=(stop,))
    thread.start()
    try:
        yield scans
    finally:
        stop.set()
        ingest.nudge()
        thread.join()
        ingest.close()


def _settle(ingest: Ingest, scans: list[float], waiting: int) -> None:
    """Until the first scan has found the files that wait and the backlog is read."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (scans and len(ingest.waiting) == waiting and ingest.backlog_bytes() == 0):
        time.sleep(0.05)
    assert len(ingest.waiting) == waiting


def test_a_file_that_never_completes_is_watched_through_events_not_rescanned(logs, tmp_path, monkeypatch):
    """Before, one empty log-named file made the follower rescan every 0.1 s for ever (all of
    LOGDIR, 300 junk files with it). Now nothing is rescanned while nothing changes (the hour's
    poll and commit interval here leave only events), and a write to the file is one event away."""
    ingest = make_ingest(logs, tmp_path / "store", ingest__commit_interval_s=3600.0, ingest__poll_interval_s=3600.0)
    with following(ingest, monkeypatch) as scans:
        _settle(ingest, scans, waiting=201)
        quiet = len(scans)
        time.sleep(2.0)
        assert len(scans) == quiet, f"{len(scans) - quiet} rescans in 2 s with nothing new"
        op = (logs / "OperationData.xml").read_bytes()
        root_end = op.index(b">", op.index(b"<OperationData")) + 1
        first, second = (op.index(b"</DataFrame>", op.index(b"</DataFrame>") * k + k) + len(b"</DataFrame>") for k in (0, 1))
        with open(logs / EMPTY, "ab") as fh:  # kept open, as a writer does: a write, no "closed" event
            fh.write(op[:root_end] + op[first:second])  # a first record of its own: a new log, no copy
            fh.flush()
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and EMPTY in ingest.waiting:
                time.sleep(0.02)
        assert EMPTY not in ingest.waiting and len(scans) <= quiet + 3


def test_writes_to_the_files_being_read_need_no_rescan(tmp_path, monkeypatch, simulated):
    """Appends to a stream's file are read on their notification; only other files' writes rescan."""
    day = simulated(seed=41)[0]
    logs = tmp_path / "logs"
    logs.mkdir()
    data = {f"{kind}Data.xml": next(day.glob(f"{kind}Data*.xml")).read_bytes() for kind in ("Operation", "Sensing")}
    for name, content in data.items():
        (logs / name).write_bytes(content[: len(content) // 4])
    ingest = make_ingest(logs, tmp_path / "store", ingest__commit_interval_s=3600.0, ingest__poll_interval_s=3600.0)
    with following(ingest, monkeypatch) as scans:
        _settle(ingest, scans, waiting=0)
        quiet = len(scans)
        for step in (2, 3, 4):
            for name, content in data.items():
                with open(logs / name, "ab") as fh:
                    fh.write(content[len(content) * (step - 1) // 4 : len(content) * step // 4])
            time.sleep(0.3)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and sum(s.read_pos for s in ingest.follower.streams.values()) < sum(
            map(len, data.values())
        ):
            time.sleep(0.05)
        assert sum(s.read_pos for s in ingest.follower.streams.values()) == sum(map(len, data.values()))
        assert len(scans) == quiet


def test_without_notifications_rescans_for_an_incomplete_file_back_off(logs, tmp_path, monkeypatch):
    """Where the file system raises no events, an incomplete file is polled for, at doubling
    intervals (0.1, 0.2, 0.4 … s) rather than every 0.1 s."""

    def no_inotify():
        raise OSError("no inotify watches left")

    monkeypatch.setattr(watch_module, "Observer", no_inotify)
    ingest = make_ingest(logs, tmp_path / "store", ingest__commit_interval_s=3600.0, ingest__poll_interval_s=0.05)
    with following(ingest, monkeypatch) as scans:
        _settle(ingest, scans, waiting=201)
        time.sleep(4.0)
        gaps = [b - a for a, b in zip(scans, scans[1:])]
    assert len(scans) <= 10, f"{len(scans)} scans in about 4 s (0.1 s polling makes 40)"
    assert gaps[-1] >= 0.8 and all(b >= a * 1.5 for a, b in zip(gaps[-3:], gaps[-2:])), gaps


def _wake(notifications: bool = True) -> SimpleNamespace:
    return SimpleNamespace(structural=False, changed=False, notifications=notifications, streams=frozenset())


def test_the_periodic_rescan_takes_at_most_a_hundredth_of_a_core():
    rescans = Rescans(_wake(), period_s=5.0)
    rescans.done(100.0, 0.002, [], frozenset(), found=False)
    assert not rescans.due(104.9) and rescans.due(105.0)
    rescans.done(100.0, 0.3, [], frozenset(), found=False)  # a directory of many thousand files
    assert rescans.period == pytest.approx(30.0) and not rescans.due(129.0) and rescans.due(130.1)


def test_a_write_to_a_file_that_is_no_stream_rescans_soon_but_within_a_tenth_of_a_core():
    wake = _wake()
    rescans = Rescans(wake, period_s=5.0)
    rescans.done(100.0, 0.002, ["x"], frozenset(), found=False)
    assert not rescans.due(100.05)  # nothing signalled: the file is not polled
    wake.changed = True
    assert not rescans.due(100.05) and rescans.due(100.0 + QUICK_RESCAN_S + 1e-9)
    assert rescans.timeout(100.05) == pytest.approx(QUICK_RESCAN_S - 0.05)
    rescans.begin()
    assert not wake.changed
    rescans.done(100.1, 0.05, ["x"], frozenset(), found=False)
    wake.changed = True
    assert not rescans.due(100.5) and rescans.due(100.6 + 1e-9)  # 0.05 s a scan: at most one in 0.5 s
    wake.structural = True
    assert rescans.due(100.2)  # a file created, moved or deleted: at once


def test_polling_for_incomplete_files_doubles_its_interval_until_something_changes():
    rescans = Rescans(_wake(notifications=False), period_s=5.0)
    t, gaps = 0.0, []
    for _ in range(8):
        rescans.done(t, 0.001, ["x"], frozenset(), found=False)
        step = rescans.timeout(t)
        assert not rescans.due(t + step - 1e-6) and rescans.due(t + step + 1e-9)
        gaps.append(round(step, 3))
        t += step
    assert gaps == [0.1, 0.2, 0.4, 0.8, 1.6, 3.2, 5.0, 5.0]  # the first scan saw the file: no doubling yet
    rescans.done(t, 0.001, ["x", "y"], frozenset(), found=False)
    assert rescans.timeout(t) == pytest.approx(QUICK_RESCAN_S)


def test_a_scan_does_not_open_unchanged_junk_again(logs, monkeypatch):
    follower = Follower(logs)
    first = follower.scan()
    opened: list[str] = []
    real_open = opening_module.open_regular

    def spy(path):
        opened.append(path.name)
        return real_open(path)

    for module in (opening_module, identity_module):  # every open of a scan: the listing's, and the comparisons'
        monkeypatch.setattr(module, "open_regular", spy)
    again = follower.scan()
    assert sorted(opened) == sorted(p.name for p in logs.glob("*Data.xml*")) and again.waiting == first.waiting
    (logs / EMPTY).write_bytes(b"<?xml")
    (logs / "SensingData-2.xml").write_bytes(b"still junk\n")
    opened.clear()
    follower.scan()
    assert sorted(opened) == sorted([EMPTY, "SensingData-2.xml", *(p.name for p in logs.glob("*Data.xml*"))])
    follower.close_all()
