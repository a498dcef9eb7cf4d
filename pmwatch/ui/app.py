"""The live terminal UI: what the robot does now, which PM_idx drift, which executions were
anomalous and, one key away, why."""

from __future__ import annotations

import io
from functools import lru_cache
from typing import Any

from rich.console import Console
from rich.text import Text
from textual import events
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Container
from textual.css.query import NoMatches
from textual.widgets import DataTable, Footer, Input, ProgressBar, Static

from pmwatch import package_files
from pmwatch.config import Config
from pmwatch.snapshot import DeviceView, Snapshot, TraceView
from pmwatch.ui.messages import PipelineNews
from pmwatch.ui.pipeline import PipelineFailed, PipelineThread, ThresholdApplied, TraceUnavailable
from pmwatch.ui.screens.help import HelpScreen
from pmwatch.ui.screens.trace import TraceScreen
from pmwatch.ui.widgets.anomaly_table import AnomalyTable, channel_text, row_key, severity
from pmwatch.ui.widgets.pm_table import SORTS, PMTable
from pmwatch.ui.widgets.status import StatusBar
from pmwatch.ui.widgets.timeline import Timeline

THRESHOLD_STEP = 0.05
WIDE = 150  # columns from which the two tables stand side by side


class PmwatchApp(App):
    """The app; build it with :func:`pmwatch.ui.make_app` (the CLI and the tests do)."""

    CSS = package_files.read_text("ui/pmwatch.tcss")
    TITLE = "pmwatch"
    BINDINGS = [
        Binding("q", "quit", "quit"),
        Binding("question_mark,f1", "help", "help"),
        Binding("j", "cursor(1)", show=False),
        Binding("k", "cursor(-1)", show=False),
        Binding("g", "edge(False)", show=False),
        Binding("G", "edge(True)", show=False),
        Binding("n", "anomaly(1)", show=False),
        Binding("N", "anomaly(-1)", show=False),
        Binding("slash", "filter", "filter"),
        Binding("c", "channel(1)", "channel"),
        Binding("C", "channel(-1)", show=False),
        Binding("s", "sort", show=False),
        Binding("plus,equals_sign", "threshold(1)", "+/- threshold"),
        Binding("minus", "threshold(-1)", show=False),
        Binding("space", "pause", "pause"),
        Binding("d", "device", show=False),
        Binding("e", "problems", show=False),
        Binding("w", "baseline", show=False),
        Binding("escape", "clear_filter", show=False),
    ]

    def __init__(
        self, pipeline_factory: Any, config: Config, glossary: list[tuple[str, str]] | None = None, live: bool = True
    ) -> None:
        """``glossary``: each detector's short name (a "why" word) and what it measures, for the help."""
        super().__init__()
        self._factory = pipeline_factory
        self.config = config
        self.glossary = glossary or []
        self.live = live
        self.severity_of = lru_cache(maxsize=8192)(lambda a: severity(a, config))
        # the critical anomalies on screen; None: take the next caught-up snapshot's as known (at
        # start, and after a threshold change judged everything again), not as news
        self._critical: set[tuple[str, str]] | None = None
        self._caught_up = False  # the backlog was read once: the progress bar is gone for good
        self.pipeline: PipelineThread | None = None
        self.snapshot: Snapshot | None = None
        self._fresh = False
        self.device_no = 0
        self.channel_no: int | None = None
        self.sort = SORTS[0]
        self.words: list[str] = []
        self.show_baseline = False  # the baseline detectors' intervals among the anomalies (b)
        self.threshold: float | None = None
        self.failed: str | None = None  # why the pipeline stopped: the app stays open to show it, then exits 3
        self.crashed: BaseException | None = None  # an exception that stopped the app itself
        # Textual prints an unhandled exception's traceback (with locals) when it exits; the command
        # line writes it to a crash report and prints one line instead (pmwatch.ui.outcome)
        self.error_console = Console(file=io.StringIO(), width=120, markup=False, highlight=False)

    # --- layout --------------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        yield StatusBar(id="status")
        yield ProgressBar(id="progress", show_eta=True)
        with Container(id="tables"):
            yield PMTable(id="pm")
            yield AnomalyTable(self.severity_of, id="anomalies")
        yield Timeline(id="timeline")
        yield Static(id="problems")
        yield Input(placeholder="filter: program, motion, command, J2, current … (enter: keep, esc: clear)", id="filter")
        yield Footer()

    def on_mount(self) -> None:
        self.pipeline = self._factory(self._publish)
        self.pipeline.start()
        self.set_interval(0.2, self._render_snapshot)
        self.query_one("#anomalies", AnomalyTable).focus()

    def on_resize(self, event: events.Resize) -> None:
        # the event's size is the new one (the app's own may still be the old one here)
        self.query_one("#tables").set_class(event.size.width >= WIDE, "wide")

    def on_unmount(self) -> None:
        if self.pipeline is not None:
            self.pipeline.join(timeout=10)

    # --- news from the pipeline thread ----------------------------------------------------------------
    def _publish(self, payload: Any) -> None:
        """Called in the pipeline thread: hand over through the message queue (thread-safe)."""
        self.post_message(PipelineNews(payload))

    def on_pipeline_news(self, message: PipelineNews) -> None:
        p = message.payload
        if isinstance(p, Snapshot):
            self.snapshot, self._fresh = p, True  # coalesced: only the newest is drawn
            if self.threshold is None:
                self.threshold = p.threshold
            self._note_critical(p)
        elif isinstance(p, TraceView):
            if not self.screen_stack:
                return  # a traceback asked for just before the app closed
            screen = self.screen
            if isinstance(screen, TraceScreen):
                screen.show(p)
            else:
                self.push_screen(TraceScreen(p, self.request_trace))
        elif isinstance(p, ThresholdApplied):
            self.threshold = p.threshold
            self._critical = None  # everything was judged again: what is critical now is no news
            self.notify(f"threshold {p.threshold:.2f}: {p.anomalous} anomalous executions (was {p.before})", title="judged again")
        elif isinstance(p, TraceUnavailable):
            self.notify(p.message, severity="warning", timeout=5)
        elif isinstance(p, PipelineFailed):
            self.failed = p.message
            self.notify(f"{p.message}\nmonitoring has stopped; q quits", title="pipeline error", severity="error", timeout=30)
            self._show_problems(True)

    def _note_critical(self, snap: Snapshot) -> None:
        """A notice (and the bell, with ``alerts.bell``) for critical anomalies that were not on
        screen before, while following; those of the backlog read at start are not news."""
        if not self.live:
            return  # the logs are read once: nothing arrives
        now = {
            (v.device, row_key(a)): a
            for v in snap.devices
            for a in v.anomalies
            if a.detector in snap.headline and self.severity_of(a) == "critical"
        }
        if self._critical is None:
            if snap.backlog_bytes == 0:  # every record present at start is read and judged
                self._critical = set(now)
            return
        new = [a for key, a in now.items() if key not in self._critical]
        self._critical = set(now)
        if not new:
            return
        newest = max(new, key=lambda a: a.t_ms)
        more = f" (and {len(new) - 1} more)" if len(new) > 1 else ""
        self.notify(
            f"PMI {newest.pmi_idx} {channel_text(newest, snap.labels)} · {newest.program} {newest.motion}{more}",
            title="new critical anomaly",
            severity="error",
            timeout=10,
        )
        if self.config.get("alerts.bell"):
            self.bell()

    def _is_caught_up(self, snap: Snapshot) -> bool:
        """Is the reading no more behind the logs than the pipeline reads in one step?"""
        return snap.backlog_bytes <= 2 * int(self.config.get("ingest.chunk_bytes"))

    def _handle_exception(self, error: Exception) -> None:
        """Keep the exception that stops the app for the crash report (Textual's hook)."""
        if self.crashed is None:
            self.crashed = error
        super()._handle_exception(error)

    def _view(self) -> DeviceView | None:
        if not self.snapshot or not self.snapshot.devices:
            return None
        self.device_no %= len(self.snapshot.devices)
        return self.snapshot.devices[self.device_no]

    def _channel(self, view: DeviceView | None) -> tuple[int | None, tuple[int, str] | None]:
        if view is None or not view.channels:
            return None, None
        if self.channel_no is None:
            self.channel_no = view.channels.index((2, "current")) if (2, "current") in view.channels else 0
        self.channel_no %= len(view.channels)
        return self.channel_no, view.channels[self.channel_no]

    def _render_snapshot(self, force: bool = False) -> None:
        if not (self._fresh or force) or self.snapshot is None:
            return
        if len(self.screen_stack) != 1:
            # closing (the timer can fire once more after the last screen is gone), or the help
            # or a traceback is on top: the main screen is drawn when it is back
            return
        try:
            status, progress = self.query_one(StatusBar), self.query_one(ProgressBar)
        except NoMatches:
            return  # the app is closing: the timer can fire once more after its widgets are gone
        self._fresh = False
        snap, view = self.snapshot, self._view()
        index, channel = self._channel(view)
        status.show(snap, view, self.device_no, channel, self.live)
        # the bar shows the first catch-up only: while following, a backlog comes and goes with
        # every write, and the status line says how far behind the reading is
        if not self._caught_up and not self._is_caught_up(snap):
            progress.update(total=snap.read_bytes + snap.backlog_bytes, progress=snap.read_bytes)
        elif not self._caught_up:
            self._caught_up = True
            progress.display = False
        self.query_one(PMTable).show(view, index, self.sort, self.words)
        self.query_one(AnomalyTable).show(view, self.words, snap, self.show_baseline)
        self.query_one(Timeline).show(view)
        if self.query_one("#problems").display:
            self._show_problems(True)

    # --- actions ---------------------------------------------------------------------------------
    def _table(self) -> DataTable:
        focused = self.focused
        return focused if isinstance(focused, DataTable) else self.query_one(AnomalyTable)

    def action_cursor(self, step: int) -> None:
        table = self._table()
        (table.action_cursor_down if step > 0 else table.action_cursor_up)()

    def action_edge(self, bottom: bool) -> None:
        table = self._table()
        if table.row_count:
            table.move_cursor(row=table.row_count - 1 if bottom else 0, scroll=True)

    def action_anomaly(self, step: int) -> None:
        table = self.query_one(AnomalyTable)
        table.focus()
        if table.row_count:
            table.move_cursor(row=max(0, min(table.row_count - 1, table.cursor_row + step)))

    def action_filter(self) -> None:
        box = self.query_one("#filter", Input)
        box.display = True
        box.focus()

    def on_input_changed(self, event: Input.Changed) -> None:
        self.words = [w for w in event.value.lower().split() if w]
        self._render_snapshot(force=True)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.input.display = bool(event.value)
        self.query_one(AnomalyTable).focus()

    def action_clear_filter(self) -> None:
        box = self.query_one("#filter", Input)
        box.value = ""
        box.display = False
        self.words = []
        self.query_one(AnomalyTable).focus()
        self._render_snapshot(force=True)

    def action_channel(self, step: int) -> None:
        if self.channel_no is not None:
            self.channel_no += step
        self._render_snapshot(force=True)

    def action_sort(self) -> None:
        self.sort = SORTS[(SORTS.index(self.sort) + 1) % len(SORTS)]
        self._render_snapshot(force=True)

    def action_threshold(self, step: int) -> None:
        if self.threshold is None or self.pipeline is None:
            return
        value = round(max(0.01, self.threshold + step * THRESHOLD_STEP), 2)
        self.threshold = value
        self.notify(f"judging again with threshold {value:.2f} …", timeout=2)
        self.pipeline.set_threshold(value)

    def action_pause(self) -> None:
        if self.pipeline is not None and self.snapshot is not None:
            self.pipeline.set_paused(not self.snapshot.paused)

    def action_device(self) -> None:
        self.device_no += 1
        self.channel_no = None
        self._render_snapshot(force=True)

    def action_baseline(self) -> None:
        """Show or hide the baseline detectors' intervals (the paper's static window) among the anomalies."""
        self.show_baseline = not self.show_baseline
        self._render_snapshot(force=True)

    def action_problems(self) -> None:
        self._show_problems(not self.query_one("#problems").display)

    def _show_problems(self, visible: bool) -> None:
        pane = self.query_one("#problems", Static)
        pane.display = visible
        if not visible:
            return
        view = self._view()
        lines = []
        if self.failed:
            lines.append(Text(self.failed, style="bold red"))
        if view is not None:
            counts = ", ".join(f"{k} {v}" for k, v in sorted(view.problems.items())) or "no problems"
            lines.append(Text(counts, style="magenta"))
            lines.extend(Text(m) for m in view.messages[-8:])
        pane.update(Text("\n").join(lines) if lines else "no problems")

    def action_help(self) -> None:
        self.push_screen(HelpScreen(self.glossary))

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        self.open_trace(event.data_table)

    def open_trace(self, table: DataTable | None = None) -> None:
        """Ask the pipeline for the traceback of what the table's cursor is on."""
        view = self._view()
        if view is None:
            return
        table = table or self._table()
        _, channel = self._channel(view)
        if isinstance(table, AnomalyTable):
            a = table.selected()
            if a is None or a.pmi_idx is None:
                if a is not None:
                    self.notify("a static-window interval has no execution to trace", timeout=3)
                return
            # a verdict on the whole execution (e.g. its duration) plots the channel chosen for σ
            joint, parameter = (
                (a.joint, a.parameter) if a.joint is not None and a.parameter is not None else (channel or (2, "current"))
            )
            self.request_trace(view.device, a.pmi_idx, joint, parameter)
        elif isinstance(table, PMTable) and table.row_count:
            key = table.coordinate_to_cell_key(table.cursor_coordinate).row_key.value
            if key is None:  # a row added without its PM_idx as key: nothing to trace
                return
            pm_idx = int(key)
            worst = [a.pmi_idx for a in view.anomalies if a.pmi_idx is not None and any(r.pm_idx == pm_idx for r in view.pm_rows)]
            pmi = next((p for p in worst if self._pm_of(view, p) == pm_idx), None)
            if pmi is None:
                self.notify("no anomalous execution in this PM_idx", timeout=3)
                return
            joint, parameter = channel if channel else (2, "current")
            self.request_trace(view.device, pmi, joint, parameter)

    @staticmethod
    def _pm_of(view: DeviceView, pmi_idx: int) -> int | None:
        for a in view.anomalies:
            if a.pmi_idx == pmi_idx:
                return next(
                    (
                        r.pm_idx
                        for r in view.pm_rows
                        if r.program_idx == a.program_idx and r.command == a.command and r.motion == a.motion
                    ),
                    None,
                )
        return None

    def request_trace(self, device: str, pmi_idx: int, joint: int, parameter: str) -> None:
        if self.pipeline is not None:
            self.pipeline.want_trace(device, pmi_idx, joint, parameter)
