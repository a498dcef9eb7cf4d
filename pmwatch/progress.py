"""A progress bar on stderr for long ``--once`` runs: bytes read, throughput and time left (rich).

It appears only once reading has taken longer than ``progress.after_s`` and only when stderr is a
terminal (the caller decides that); it is transient, so nothing stays behind on the terminal.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from rich.console import Console
from rich.progress import BarColumn, DownloadColumn, Progress, TaskID, TextColumn, TimeRemainingColumn, TransferSpeedColumn

from pmwatch.pipeline import Ingest


class ReadProgress:
    """An ``on_progress`` callback for :meth:`Ingest.run_once`; call :meth:`close` afterwards."""

    def __init__(self, ingest: Ingest, after_s: float, stream: TextIO = sys.stderr) -> None:
        self.ingest = ingest
        self.after_s = after_s
        self.stream = stream
        self.done = 0
        self.started = time.monotonic()
        self._bar: Progress | None = None
        self._task: TaskID | None = None

    def __call__(self, step: int) -> None:
        self.done += step
        if self._bar is None:
            if time.monotonic() - self.started < self.after_s:
                return
            self._bar = Progress(
                TextColumn("reading logs"),
                BarColumn(),
                DownloadColumn(),
                TransferSpeedColumn(),
                TimeRemainingColumn(),
                console=Console(file=self.stream),
                transient=True,
            )
            self._bar.start()
            self._task = self._bar.add_task("read", total=None)
        assert self._task is not None
        # the files may grow while they are read: the total is what is read plus what is left now
        self._bar.update(self._task, completed=self.done, total=self.done + self.ingest.backlog_bytes())

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None
