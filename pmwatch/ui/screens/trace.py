"""The traceback screen: the chain behind one execution, the reasons with their figures, its curve
against a reference, and every channel in a table that scrolls (opened at the plotted channel)."""

from __future__ import annotations

from collections.abc import Callable

from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.css.query import NoMatches
from textual.screen import Screen
from textual.widgets import DataTable, Footer, Static
from textual_plotext import PlotextPlot

from pmwatch.channels import channel_label
from pmwatch.report import interruption, reason_lines, trace_text
from pmwatch.snapshot import TraceView
from pmwatch.ui.widgets.row_table import RowTable


def chain_table(t: dict) -> Table:
    """The paper's Fig. 27 chain as a table: PMI → PM_idx → PM_id → command → program → boot,
    then the verdicts and the reasons behind them (the lines ``--once`` prints)."""
    table = Table(show_header=False, box=None, padding=(0, 1), expand=True)
    table.add_column(style="bold")
    table.add_column()
    table.add_row("PMI_idx", f"{t['pmi_idx']}  (execution {t['iteration']} of {t['executions_in_pm_idx']})")
    table.add_row("PM_idx", str(t["pm_idx"]))
    table.add_row("PM_id · motion_id", f"{t['pm_id']} · {t['motion_id']}")
    table.add_row("motion command", f"{t['motion']}  {t['command']}")
    table.add_row("program", f"{t['program']} {t['version']}  (program_id {t['program_id']}, program_idx {t['program_idx']})")
    table.add_row("boot_idx", f"{t['boot_idx']}   device {t['device']}")
    table.add_row("time", f"{t['start']} → {t['end']}  ({t['duration_ms']} ms)")
    if t["truncated"]:
        table.add_row("interrupted", Text(interruption(t), style="yellow"))
    verdicts = "  ".join(f"{k}: {'ANOMALOUS' if v['anomalous'] else 'normal'}" for k, v in t["verdicts"].items())
    table.add_row("verdicts", verdicts)
    for line in reason_lines(t):
        table.add_row("why", Text(line, style="red"))
    return table


def _fmt(x: float | None) -> str:
    return f"{x:.5g}" if x is not None else "-"


class ChannelTable(RowTable):
    """Every channel of the execution: E_PMI, E_rep, rep PMI, residual, relative; flagged ones in red."""

    def on_mount(self) -> None:
        super().on_mount()
        self.add_columns("channel", "E_PMI", "E_rep", "rep PMI", "residual", "relative", "flagged by")
        self.border_title = "channels"

    def show(self, t: dict, joint: int, parameter: str) -> None:
        """The channels of traceback ``t``, the cursor on (``joint``, ``parameter``)."""
        self.clear()
        for c in t["channels"]:
            rel = c.get("relative_residual")
            by = " ".join(name for name, v in c.items() if isinstance(v, dict) and v.get("anomalous"))
            style = "bold red" if c["flagged"] else ""
            cells = (
                channel_label(c["joint"], c["parameter"]),
                _fmt(c["e_pmi"]),
                _fmt(c.get("e_rep")),
                str(c.get("rep_pmi_idx") or "-"),
                _fmt(c.get("residual")),
                f"{100 * rel:.1f}%" if rel is not None else "-",
                by,
            )
            self.add_row(*(Text(x, style=style) for x in cells), key=f"{c['joint']}:{c['parameter']}")
        flagged = sum(c["flagged"] for c in t["channels"])
        self.border_subtitle = f"{len(t['channels'])} channels, {flagged} flagged · ↑↓ Home End · enter: plot it"
        key = f"{joint}:{parameter}"
        if any(f"{c['joint']}:{c['parameter']}" == key for c in t["channels"]):
            self.move_cursor(row=self.get_row_index(key), scroll=True)


class TraceScreen(Screen):
    """One execution's traceback (see the module docstring)."""

    BINDINGS = [
        Binding("escape,q", "app.pop_screen", "back"),
        Binding("c", "channel(1)", "next channel"),
        Binding("C", "channel(-1)", "previous channel"),
        Binding("g", "edge(False)", show=False),
        Binding("G", "edge(True)", show=False),
    ]

    def __init__(self, view: TraceView, request_trace: Callable[[str, int, int, str], None]) -> None:
        """``request_trace(device, pmi_idx, joint, parameter)`` asks for another channel's traceback."""
        super().__init__()
        self.view = view
        self._request_trace = request_trace

    def compose(self) -> ComposeResult:
        with Vertical(id="trace"):
            yield Static(id="chain")
            yield Static(id="events")
            yield PlotextPlot(id="plot")
            yield ChannelTable(id="channels")
        yield Footer()

    def on_mount(self) -> None:
        if not self.show(self.view):
            return
        self.query_one(ChannelTable).focus()
        # a verdict on the whole execution (its duration) was asked for σ's channel: plot a flagged one instead
        flagged = [(c["joint"], c["parameter"]) for c in self.view.chain["channels"] if c["flagged"]]
        if flagged and (self.view.joint, self.view.parameter) not in flagged:
            self._request_trace(self.view.chain["device"], self.view.chain["pmi_idx"], *flagged[0])

    def show(self, view: TraceView) -> bool:
        """Show ``view``; False when the screen is closing (the app quit as the traceback arrived)."""
        self.view = view
        t = view.chain
        try:
            self.query_one("#chain", Static).update(chain_table(t))
        except NoMatches:
            return False
        events = [
            f"{e['time']} {e['level']} {e['identifier']} {e['message']}" + ("  (inside)" if e["inside"] else "")
            for e in t["events"]
        ]
        self.query_one("#events", Static).update(
            Text("\n".join(events) if events else "no WARN/ERROR events near it", style="yellow" if events else "dim")
        )
        self.query_one(ChannelTable).show(t, view.joint, view.parameter)
        plot = self.query_one("#plot", PlotextPlot)
        plt = plot.plt
        plt.clear_data()
        plt.clear_figure()
        if len(view.curve[0]):
            t0 = view.curve[0][0]
            plt.plot(
                ((view.curve[0] - t0) / 1000).tolist(), view.curve[1].tolist(), label=f"PMI {t['pmi_idx']}", marker="braille"
            )
        if view.rep_curve is not None and len(view.rep_curve[0]):
            r0 = view.rep_curve[0][0]
            plt.plot(
                ((view.rep_curve[0] - r0) / 1000).tolist(), view.rep_curve[1].tolist(), label=view.reference, marker="braille"
            )
        plt.title(f"{channel_label(view.joint, view.parameter)} during the execution (s since START)")
        plot.refresh()
        return True

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        event.stop()
        self._plot_row(event.cursor_row)

    def _plot_row(self, row: int) -> None:
        channels = self.view.chain["channels"]
        if 0 <= row < len(channels):
            c = channels[row]
            self._request_trace(self.view.chain["device"], self.view.chain["pmi_idx"], c["joint"], c["parameter"])

    def action_channel(self, step: int) -> None:
        channels = [(c["joint"], c["parameter"]) for c in self.view.chain["channels"]]
        if not channels:
            return
        here = channels.index((self.view.joint, self.view.parameter)) if (self.view.joint, self.view.parameter) in channels else 0
        self._plot_row((here + step) % len(channels))

    def action_edge(self, last: bool) -> None:
        self.query_one(ChannelTable).action_edge(last)

    def text(self) -> str:
        return trace_text(self.view.chain)
