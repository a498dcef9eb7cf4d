"""Waking the follower when the log directory changes, and deciding when to look at all of it again.

watchdog's native observer (inotify on Linux) reports writes within a millisecond; where it cannot
run (an unsupported file system, no inotify watches left) the follower polls its files every
``poll_interval_s``. A write to the file of a known stream only needs new bytes read. A file
created, moved, deleted or given other attributes needs a new scan of the directory, and so does
a write to any other file named like a log (one whose first record was not complete, an archive
being written): such a file is watched through these events, never polled in a tight loop.

A scan lists and stats every file, so its cost grows with the directory. :class:`Rescans`
bounds what scanning costs a follower with nothing new: a scan every ``period_s`` as a safety net
(missed events, a network file system whose remote writes raise none), stretched so that scans
take at most 1 % of a core; scans for writes to files that are not streams yet at most 10 %,
however often those files are written. Without notifications, a directory with incomplete files
is rescanned after 0.1 s, then at doubling intervals up to the period.
"""

from __future__ import annotations

import threading
from pathlib import Path

from watchdog.events import FileSystemEvent, FileSystemEventHandler
from watchdog.observers import Observer

from pmwatch.tail.discover import kind_of

QUICK_RESCAN_S = 0.1  # the soonest rescan for a file that is not complete yet
IDLE_SHARE = 0.01  # periodic scans take at most this share of a core
BUSY_SHARE = 0.1  # scans for writes to incomplete files take at most this share
_IGNORED = ("opened", "closed_no_write")
_WRITES = ("modified", "closed")


class _Handler(FileSystemEventHandler):
    def __init__(self, wake: Wakeup) -> None:
        self.wake = wake

    def on_any_event(self, event: FileSystemEvent) -> None:
        kind = event.event_type
        if kind in _IGNORED or (event.is_directory and kind in _WRITES):
            return  # a directory "modified" accompanies the event of the file that changed in it
        src, dest = str(event.src_path), str(getattr(event, "dest_path", "") or "")
        if (
            not event.is_directory
            and kind != "events_lost"
            and kind_of(Path(src).name) is None
            and kind_of(Path(dest).name) is None
        ):
            return
        if kind not in _WRITES:
            self.wake.structural = True
        elif src not in self.wake.streams:
            self.wake.changed = True  # a file named like a log that is not read yet was written
        self.wake.event.set()


class Wakeup:
    """Signals changes in LOGDIR (see the module docstring)."""

    def __init__(self, logdir: Path, poll_interval_s: float) -> None:
        self.poll_interval_s = poll_interval_s
        self.event = threading.Event()
        self.structural = True  # a file was created, moved, deleted, or events were lost
        self.changed = False  # a file named like a log that is no stream's was written
        self.streams: frozenset[str] = frozenset()  # paths of the streams' files (replaced, never mutated)
        self.observer = None
        try:
            observer = Observer()
            observer.schedule(_Handler(self), str(logdir), recursive=True)
            observer.daemon = True
            observer.start()
            self.observer = observer
        except (OSError, RuntimeError):
            self.observer = None  # polling only

    @property
    def notifications(self) -> bool:
        return self.observer is not None

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for a change (or the poll interval); return True if a notification came."""
        got = self.event.wait(self.poll_interval_s if timeout is None else min(timeout, self.poll_interval_s))
        self.event.clear()
        return got

    def close(self) -> None:
        if self.observer is not None:
            self.observer.stop()
            self.observer.join(timeout=2)
            self.observer = None


class Rescans:
    """When the follower scans LOGDIR again (see the module docstring)."""

    def __init__(self, wake: Wakeup, period_s: float) -> None:
        self.wake, self.base_period = wake, period_s
        self.last = float("-inf")  # when the last scan began (monotonic)
        self.cost = 0.0  # what it took (s)
        self.waiting: tuple[str, ...] = ()
        self.backoff = QUICK_RESCAN_S

    @property
    def period(self) -> float:
        return max(self.base_period, self.cost / IDLE_SHARE)

    @property
    def gap(self) -> float:
        return max(QUICK_RESCAN_S, self.cost / BUSY_SHARE)

    def due(self, now: float) -> bool:
        since = now - self.last
        if self.wake.structural or since >= self.period:
            return True
        if self.wake.changed:
            return since >= self.gap
        return bool(self.waiting) and not self.wake.notifications and since >= self.backoff

    def begin(self) -> None:
        """A scan starts: the changes signalled so far are what it looks at."""
        self.wake.structural = self.wake.changed = False

    def done(self, started: float, cost: float, waiting: list[str], streams: frozenset[str], found: bool) -> None:
        """A scan that began at ``started`` took ``cost`` seconds, left ``waiting`` files not
        complete, and ``found`` something new: note when the next one is due. (The first scan
        reads every file's head: what a rescan costs is known from the second.)"""
        first = self.last == float("-inf")
        self.last, self.cost = started, 0.0 if first else cost
        self.wake.streams = streams
        if found or tuple(waiting) != self.waiting:
            self.backoff = QUICK_RESCAN_S
        else:
            self.backoff = min(2 * self.backoff, self.period)
        self.waiting = tuple(waiting)

    def timeout(self, now: float) -> float:
        """How long a round with nothing to do may wait before a scan is due."""
        if self.wake.changed:
            step = self.gap
        elif self.waiting and not self.wake.notifications:
            step = self.backoff
        else:
            step = self.period
        return max(0.0, self.last + step - now)
