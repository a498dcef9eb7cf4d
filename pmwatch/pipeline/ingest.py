"""Ingest: follow a log directory and keep its PM index and features in the store, one
:class:`~pmwatch.pipeline.device.DevicePipeline` per device."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from pmwatch.config import Config
from pmwatch.detect.configure import DetectorSet
from pmwatch.detect.engine import Change
from pmwatch.errors import PmwatchError
from pmwatch.parse.readers import InlineReaders, ProcessReaders, ReaderLost, SensingReaders
from pmwatch.parse.rules import MessageRules
from pmwatch.parse.second_process import Started, second_core
from pmwatch.pipeline.device import DevicePipeline
from pmwatch.problems import Problem, ProblemLog
from pmwatch.store import Store
from pmwatch.tail.discover import SENSING
from pmwatch.tail.follower import Follower
from pmwatch.tail.watch import Rescans, Wakeup

COMMIT_DEFER_S = 1.0  # a due live commit waits up to this long for ended motions to be judged first


class Ingest:
    """Follows one log directory into one store (see the module docstring)."""

    def __init__(
        self,
        logdir: Path,
        store: Store,
        config: Config,
        detectors: DetectorSet | None = None,
        settle_after_runs: int | None = None,
        reading_process: Started | None = None,
        verdict_changes: bool = False,
        repair: bool = False,
    ) -> None:
        """``reading_process``: one started before pmwatch was loaded, for a backlog (see
        :func:`~pmwatch.parse.second_process.start_for_backlog`); the first look at the backlog takes it
        up or ends it, and :meth:`close` ends it if nothing looked. ``verdict_changes``: keep each
        device's verdict changes for live output, which takes them (:func:`pmwatch.report.live_lines`).
        ``repair``: a damaged device store whose logs are gone is rebuilt from the logs that
        remain, noting what is lost, instead of refused (``pmwatch store repair``)."""
        if not logdir.is_dir():
            raise PmwatchError(f"{logdir}: no such log directory" if not logdir.exists() else f"{logdir}: not a directory")
        try:
            next(logdir.iterdir(), None)
        except PermissionError:
            raise PmwatchError(f"{logdir}: permission denied") from None
        self.logdir, self.store, self.config, self.detectors = logdir, store, config, detectors
        self._wake: Wakeup | None = None
        self.rules = MessageRules(config.get("styles"))
        self.follower = Follower(logdir, float(config.get("ingest.close_inactive_s")))
        self.pipelines: dict[str, DevicePipeline] = {}
        self.problems = ProblemLog()  # problems with no device (unreadable files)
        self.chunk = int(config.get("ingest.chunk_bytes"))
        self.commit_bytes = int(config.get("ingest.commit_bytes"))
        self.raw_days = int(config.get("retention.raw_days"))
        self.settle_after_runs = settle_after_runs
        self.following = False  # follow() runs: its commits stage the detection snapshots
        self.verdict_changes = verdict_changes
        self.repair = repair
        self.sensing: SensingReaders = InlineReaders()  # every device's sensing readers
        self._starting: ProcessReaders | None = None  # a second process, until it has started
        self._early = reading_process
        self.waiting: list[str] = []  # files whose first record was not complete at the last scan
        for name in store.devices():
            self._pipeline(name)

    def _pipeline(self, device: str) -> DevicePipeline:
        p = self.pipelines.get(device)
        if p is None:
            p = self.pipelines[device] = DevicePipeline(
                device,
                self.config,
                self.rules,
                self.store.device(device),
                self.detectors,
                self.settle_after_runs,
                keep_changes=self.verdict_changes,
            )
            p.sensing = self.sensing
            persisted = p.load(partial(self._check_logs, p))
            self.follower.restore(persisted)
            for d in persisted:
                p.add_stream(self.follower.streams[d["key"]])
            if self.following:
                p.start_following()
        return p

    def _check_logs(self, p: DevicePipeline, streams: list[dict[str, Any]], why: str) -> str | None:
        """Before the store of ``p`` goes back to an older checkpoint or is rebuilt (``why``): are
        the logs of ``streams``, read again then, still in LOGDIR (a file that starts with the same
        first record)? If not, raise; or, in a ``repair``, return a note of what is lost."""
        if not streams:
            return None
        probe = Follower(self.logdir)
        probe.scan()
        there = {(s.kind, s.device, s.fingerprint) for s in probe.streams.values()}
        gone = sorted({d["rel"] for d in streams if (d["kind"], d["device"], d["fingerprint"]) not in there})
        if not gone:
            return None
        named = ", ".join(gone[:3]) + (f" and {len(gone) - 3} more" if len(gone) > 3 else "")
        if self.repair:
            return f"{named} no longer in {self.logdir}: what only the store held of them is lost"
        raise PmwatchError(
            f"the store of device {p.device!r} cannot be recovered: {why}, and logs it was read from ({named}) are no "
            f"longer in {self.logdir}; `pmwatch store repair {self.logdir} --store {self.store.path}` rebuilds it "
            "from the logs that remain (what only the store held of those is lost)"
        )

    def scan(self) -> bool:
        """Look for new, renamed, rotated and vanished files; return whether a stream is new."""
        report = self.follower.scan()
        self.waiting = report.waiting
        for s in report.new:
            self._pipeline(s.device).add_stream(s)
        self._unreadable(report.errors)
        for rel, original in report.duplicates:
            device = next((s.device for s in self.follower.streams.values() if s.rel == original), None)
            log = self.pipelines[device].problems if device in self.pipelines else self.problems
            log.add(Problem("duplicate_file", rel, 0, f"a copy of {original}, which is already read; ignored"))
        return bool(report.new)

    def _unreadable(self, errors: list[tuple[str, str]]) -> None:
        for rel, reason in errors:
            self.problems.add(Problem("unreadable_file", rel, 0, f"cannot read: {reason}"))

    def pump(self, budget: int | None = None, on_progress: Callable[[int], None] | None = None) -> int:
        """Read what the files hold (up to ``budget`` bytes), pass after pass until a pass finds
        nothing new; commit after large amounts."""
        total = 0
        limit = budget if budget is not None else 1 << 62
        while total < limit:
            step = self._step_reading(limit - total)
            total += step
            if on_progress is not None and step:
                on_progress(step)
            if not step:
                break
        return total

    def _step_reading(self, budget: int) -> int:
        """:meth:`step`, with the reading process once it has started; if it is lost, read on here."""
        self._take_up_reader_process()
        try:
            return self.step(budget)
        except ReaderLost as exc:
            print(f"pmwatch: {exc}; reading on in this process", file=sys.stderr)
            self._read_sensing_with(InlineReaders())
            return self.step(budget)

    def step(self, budget: int) -> int:
        """One pass over the devices: each reads what its files hold when its turn comes (up to
        ``budget`` bytes and ``4 × chunk`` each); commit after large amounts."""
        read = 0
        for p in list(self.pipelines.values()):
            read += p.pump(self.follower, self.chunk, min(self.chunk * 4, budget))
            if p.bytes_since_commit >= self.commit_bytes:
                p.commit(self.follower, self.raw_days, snapshots=self.following, read_ahead=self.chunk)
        self._unreadable(self.follower.take_errors())  # archives found truncated or damaged
        return read

    def _read_sensing_with(self, readers: SensingReaders) -> None:
        """Read sensing files with ``readers`` from now on. What the old ones had in flight is
        dropped unused: each file is read again from its committed offset."""
        old, self.sensing = self.sensing, readers
        for p in self.pipelines.values():
            p.sensing = readers
        old.close()

    def _take_up_reader_process(self) -> None:
        """Read with the second process once it has started; until then reading goes on here."""
        starting = self._starting
        if starting is None or any(s.damaged for s in self.follower.streams.values() if s.kind == SENSING):
            return  # a reader resuming inside damage would not report it (as after a restart): wait
        try:
            if not starting.ready():
                return
        except ReaderLost as exc:
            print(f"pmwatch: {exc}; reading on in this process", file=sys.stderr)
            starting.close()
        else:
            self._read_sensing_with(starting)
        self._starting = None

    def _start_reader_process(self) -> None:
        """Start a second process to read a large sensing backlog (or take up the one started
        early); it takes over once started."""
        early, self._early = self._early, None
        if not self._reader_process_pays():
            if early is not None:
                early.close()
            return
        try:
            self._starting = ProcessReaders(early)
        except OSError as exc:
            print(f"pmwatch: cannot start a reading process ({exc}); reading in this process", file=sys.stderr)

    def _stop_reader_process(self) -> None:
        """Read here again (the backlog is read): end the second process, started or starting."""
        if self._starting is not None:
            self._starting.close()
            self._starting = None
        if isinstance(self.sensing, ProcessReaders):
            self._read_sensing_with(InlineReaders())

    def _reader_process_pays(self) -> bool:
        """Is the unread sensing backlog large enough for a second process, and is there a
        second core to run it on?"""
        least = int(self.config.get("ingest.reader_process_bytes"))
        backlog = sum(max(0, s.size - s.read_pos) for s in self.follower.streams.values() if s.kind == SENSING and s.readable)
        return least > 0 and backlog >= least and second_core()

    def commit(self) -> None:
        if self.store.read_only:
            return  # another pmwatch writes the store; what this one staged stays in memory
        for p in self.pipelines.values():
            p.commit(self.follower, self.raw_days)

    def run_once(self, on_progress: Callable[[int], None] | None = None) -> None:
        """Ingest everything present now (a large sensing backlog is read by a second process,
        :mod:`pmwatch.parse.readers`), judge, then commit. Beside the pmwatch that writes the
        store (read-only), the logs are listed but not read: that one is current; this one judges."""
        self.scan()
        if self.store.read_only:
            self.judge()
            return
        self._start_reader_process()
        try:
            self.pump(on_progress=on_progress)
        finally:
            self._stop_reader_process()
        self.judge()
        self.commit()

    def judge(self) -> list[tuple[str, Change]]:
        """Run detection on every device; return (device, change) pairs."""
        return [(name, c) for name, p in self.pipelines.items() for c in p.judge()]

    def backlog_bytes(self) -> int:
        """Bytes present in the files but not read yet (for progress display)."""
        total = 0
        for s in self.follower.streams.values():
            if s.readable and not s.compressed and s.attached:
                total += max(0, s.size - s.read_pos)
        return total

    def follow(
        self,
        stop: threading.Event,
        on_step: Callable[[Ingest], None] | None = None,
        step_bytes: int | None = None,
        control: Callable[[Ingest], bool] | None = None,
    ) -> None:
        """Follow the logs until ``stop`` is set: read new bytes when notified (or polled),
        rescan when files appear, move or vanish, or a file that is not read yet is written
        (:class:`~pmwatch.tail.watch.Rescans`: a follower with nothing new does next to
        nothing, whatever LOGDIR holds), judge, and commit each
        device that read something every ``commit_interval_s`` (one device a round, so that the
        commits of many devices do not hold up one round). A large sensing backlog found at the
        start is read by a second process, as by :meth:`run_once`, until a round finds nothing
        new; from then on everything is read here (a live append is a few frames).

        ``on_step`` is called after every round that read something, and after commits.
        ``control`` is called every round; returning False pauses reading for that round (the
        caller's own requests, such as a new threshold, are served there). :meth:`nudge` wakes
        a waiting round at once."""
        self.following = True
        for p in self.pipelines.values():
            p.start_following()
        wake = self._wake = Wakeup(self.logdir, float(self.config.get("ingest.poll_interval_s")))
        interval = float(self.config.get("ingest.commit_interval_s"))
        rescans = Rescans(wake, max(interval, 2.0))
        last_commit: dict[str, float] = {}
        try:
            self._rescan(rescans)
            self._start_reader_process()  # for the backlog; live appends are read here
            while not stop.is_set():
                reading = control(self) if control is not None else True
                now = time.monotonic()
                rescan = any(p.need_scan for p in self.pipelines.values())
                if reading and (rescan or rescans.due(now)):
                    self._rescan(rescans)
                got = self._step_reading(step_bytes or 1 << 62) if reading else 0
                if reading and not got:
                    self._stop_reader_process()  # caught up: nothing is in flight
                got += sum(p.end_sensing_wait(now) for p in self.pipelines.values())
                if got:
                    self.judge()
                    if on_step is not None:
                        on_step(self)  # before any commit: verdicts do not wait for it
                committed = self._commit_oldest(last_commit, interval)
                if committed and on_step is not None:
                    on_step(self)
                if not got and not committed:  # another device may be due too
                    wake.wait(rescans.timeout(time.monotonic()))
        finally:
            wake.close()
            self._wake = None
            try:
                if any(p.bytes_since_commit for p in self.pipelines.values()):
                    self.commit()
            finally:
                self._stop_reader_process()

    def _rescan(self, rescans: Rescans) -> None:
        started = time.monotonic()
        rescans.begin()
        found = self.scan()
        for p in self.pipelines.values():
            p.need_scan = False
        streams = frozenset(str(s.path) for s in self.follower.streams.values() if s.attached)
        rescans.done(started, time.monotonic() - started, self.waiting, streams, found)

    def _commit_oldest(self, last_commit: dict[str, float], interval: float) -> bool:
        """Commit the device that read something and whose last commit (``last_commit``, noted
        here; a device not in it counts from now) is the oldest, if that is ``interval`` ago,
        and no device has an ended motion waiting for its sensing (its verdict is due within
        moments and would wait for the commit) or the commit is ``COMMIT_DEFER_S`` overdue."""
        now = time.monotonic()
        for name in self.pipelines:
            last_commit.setdefault(name, now)
        dirty = [name for name, p in self.pipelines.items() if p.bytes_since_commit]
        oldest = min(dirty, key=last_commit.__getitem__, default=None)
        if oldest is None or now - last_commit[oldest] < interval:
            return False
        if now - last_commit[oldest] < interval + COMMIT_DEFER_S and any(p.indexer.awaiting for p in self.pipelines.values()):
            return False
        self.pipelines[oldest].commit(self.follower, self.raw_days)
        last_commit[oldest] = time.monotonic()
        return True

    def nudge(self) -> None:
        """Wake :meth:`follow` from its wait (thread-safe)."""
        wake = self._wake
        if wake is not None:
            wake.event.set()

    def set_detectors(self, detectors: DetectorSet) -> None:
        """Judge everything again with other detectors (or parameters), e.g. a new threshold."""
        self.detectors = detectors
        for p in self.pipelines.values():
            if p.engine is not None:
                p.engine.replace_detectors(list(detectors.pm))
                p.judge()

    def close(self) -> None:
        if self._early is not None:
            self._early.close()
            self._early = None
        self.sensing.close()
        self.follower.close_all()
