"""The pipeline thread of the live UI: follow, judge and publish, without any Textual.

It runs :meth:`pmwatch.pipeline.Ingest.follow` and hands the UI plain objects through ``publish``
(a snapshot at most every ``interval_s``, so a 100 Hz robot does not flood the screen). Requests
from the UI — a new threshold, a traceback, pause — arrive through a queue and are served between
two rounds of reading.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pmwatch import crash
from pmwatch.config import Config
from pmwatch.detect.configure import build_detectors
from pmwatch.errors import PmwatchError
from pmwatch.pipeline import Ingest
from pmwatch.snapshot import RateMeter, Snapshot, TraceView, build_snapshot, trace_view


@dataclass(frozen=True)
class ThresholdApplied:
    """The verdicts after a threshold change: how many executions are anomalous now and before."""

    threshold: float
    anomalous: int
    before: int


@dataclass(frozen=True)
class TraceUnavailable:
    """A traceback asked for that the pipeline cannot give (the execution is not judged)."""

    message: str


@dataclass(frozen=True)
class PipelineFailed:
    """The pipeline stopped on an error it could not handle: ``message`` is the one line to show
    (it names the crash report, if a bug wrote one)."""

    message: str


class PipelineThread:
    """Owns the ingest and its thread (see the module docstring)."""

    def __init__(
        self,
        ingest: Ingest,
        config: Config,
        publish: Callable[[Any], None],
        interval_s: float = 0.25,
        follow: bool = True,
        selected: list[str] | None = None,
    ) -> None:
        self.ingest, self.config, self.publish = ingest, config, publish
        self.interval_s, self.follow, self.selected = interval_s, follow, selected
        self.requests: queue.SimpleQueue = queue.SimpleQueue()
        self.stop = threading.Event()
        self.paused = False
        self._meter = RateMeter()
        self._last_publish = 0.0
        self._thread: threading.Thread | None = None

    # --- requests from the UI (any thread) --------------------------------------------------------
    def set_threshold(self, value: float) -> None:
        self._request(("threshold", value))

    def want_trace(self, device: str, pmi_idx: int, joint: int, parameter: str) -> None:
        self._request(("trace", device, pmi_idx, joint, parameter))

    def set_paused(self, paused: bool) -> None:
        self._request(("pause", paused))

    def _request(self, item: tuple) -> None:
        self.requests.put(item)
        self.ingest.nudge()

    # --- the thread ---------------------------------------------------------------------------------
    def start(self) -> None:
        self._thread = threading.Thread(target=self.run, name="pmwatch-pipeline", daemon=True)
        self._thread.start()

    def join(self, timeout: float | None = None) -> None:
        self.stop.set()
        self.ingest.nudge()
        if self._thread is not None:
            self._thread.join(timeout)

    def run(self) -> None:
        try:
            if self.follow:
                self.ingest.follow(
                    self.stop,
                    on_step=self._step,
                    step_bytes=int(self.config.get("ingest.chunk_bytes")) * 2,
                    control=self._control,
                )
            else:
                self.ingest.scan()
                while self.ingest.pump(budget=int(self.config.get("ingest.chunk_bytes")) * 4):
                    self._step(self.ingest)
                self.ingest.judge()
                self.ingest.commit()
                self._publish(force=True)
                while not self.stop.wait(0.05):
                    self._control(self.ingest)
        except PmwatchError as exc:
            self.publish(PipelineFailed(str(exc)))
        except Exception as exc:  # a bug: shown in the UI, which stays open to show it, and its exit status
            report = crash.write_report(exc, context="the live UI's pipeline thread")
            self.publish(PipelineFailed(crash.one_line(f"{type(exc).__name__}: {exc}", report)))
        finally:
            self.ingest.close()

    def _step(self, ingest: Ingest) -> None:
        self._publish()

    def _publish(self, force: bool = False) -> None:
        now = time.monotonic()
        if force or now - self._last_publish >= self.interval_s:
            self._last_publish = now
            self.publish(self.snapshot())

    def snapshot(self) -> Snapshot:
        return build_snapshot(self.ingest, self._meter, self.paused)

    def _control(self, ingest: Ingest) -> bool:
        changed = False
        while True:
            try:
                item = self.requests.get_nowait()
            except queue.Empty:
                break
            kind = item[0]
            if kind == "threshold":
                before = sum(v.anomalous_pmis for v in self.snapshot().devices)
                ingest.set_detectors(build_detectors(self.config, self.selected, item[1]))
                after = sum(v.anomalous_pmis for v in self.snapshot().devices)
                self.publish(ThresholdApplied(item[1], after, before))
                changed = True
            elif kind == "trace":
                view: TraceView | None = trace_view(ingest, *item[1:])
                self.publish(
                    view if view is not None else TraceUnavailable(f"no judged execution PMI {item[2]} on device {item[1]}")
                )
            elif kind == "pause":
                self.paused = item[1]
                changed = True
        if changed:
            self._publish(force=True)
        elif self.paused:
            return False
        # publish now and then even when idle, so rates and lags settle on the screen
        self._publish()
        return not self.paused
