"""The help screen: every key, and every word the tables use (the "why" column's detectors,
severity, the channel of a verdict on a whole execution)."""

from __future__ import annotations

from rich.console import Group
from rich.table import Table
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

KEYS = [
    ("↑ ↓  j k", "move in the focused table"),
    ("g G  Home End", "first / last row"),
    ("tab", "switch between the PM_idx and anomalies tables (the channels, in a traceback)"),
    ("enter", "traceback of the selected anomaly (or the most anomalous execution of a PM_idx)"),
    ("n  N", "next / previous anomaly"),
    ("/", "filter by program, motion, command, joint, parameter or severity (e.g. 'J2 current Front'); esc clears"),
    ("c  C", "next / previous joint × parameter for σ (and for the traceback plot)"),
    ("s", "sort the PM_idx table: by σ, newest, executions"),
    ("+  -", "raise / lower the threshold by 0.05 and judge everything again"),
    ("space", "pause / resume following the logs"),
    ("d", "next device (a robot cell)"),
    ("e", "show / hide problems (skipped records, unreadable files, interrupted executions, plugin errors)"),
    ("w", "show / hide the static window's intervals (the paper's baseline) among the anomalies"),
    ("?  F1", "this help"),
    ("q", "quit (back from a traceback)"),
]

WORDS = [
    (
        "critical",
        "an ERROR event inside the execution or its fault window, or a relative residual of at least "
        "alerts.critical_relative_residual: what makes `pmwatch --once` exit 2",
    ),
    ("warning", "any other anomaly (`--once` exits 1)"),
    ("provisional", "(state) the verdict can still change: its program run is open or has not settled yet"),
    ("final", "(state) the verdict cannot change any more: its run settled (see docs/operations.md)"),
    ("duration", "(channel) the execution as a whole took too long or too short; no one channel is to blame"),
    ("whole execution", "(channel) another verdict on the execution as a whole"),
    ("interrupted", "an execution cut by a power loss or without END: shown with its boot and last sample, not judged"),
]


class HelpScreen(ModalScreen):
    """Every key (see KEYS) and every word (WORDS, and each detector's short name)."""

    BINDINGS = [Binding("escape,q,question_mark,f1", "app.pop_screen", "close")]

    def __init__(self, glossary: list[tuple[str, str]]) -> None:
        """``glossary``: each detector's short name, as the "why" column shows it, and what it measures."""
        super().__init__()
        self.glossary = glossary

    def tables(self) -> Group:
        """The keys and the words, as rich tables."""
        keys = Table(title="pmwatch keys", show_header=False, expand=False, padding=(0, 2))
        keys.add_column(style="bold cyan")
        keys.add_column()
        for key, what in KEYS:
            keys.add_row(key, what)
        words = Table(title="words in the tables", show_header=False, expand=False, padding=(0, 2))
        words.add_column(style="bold cyan")
        words.add_column()
        for word, what in [*((f"{label} (why)", what) for label, what in self.glossary), *WORDS]:
            words.add_row(word, what)
        return Group(keys, "", words)

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help"):
            yield Static(self.tables())
