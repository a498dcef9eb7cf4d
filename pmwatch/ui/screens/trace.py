"""The traceback screen: the chain behind one execution, and its curve against the representative's."""

from __future__ import annotations

from collections.abc import Callable

from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import Screen
from textual.widgets import Footer, Static
from textual_plotext import PlotextPlot

from pmwatch.channels import channel_label
from pmwatch.report import trace_text
from pmwatch.snapshot import TraceView


def chain_table(t: dict) -> Table:
    """The paper's Fig. 27 chain as a table: PMI → PM_idx → PM_id → command → program → boot."""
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
    verdicts = "  ".join(f"{k}: {'ANOMALOUS' if v['anomalous'] else 'normal'}" for k, v in t["verdicts"].items())
    table.add_row("verdicts", verdicts)
    return table


def channel_table(t: dict, joint: int, parameter: str) -> Table:
    table = Table(expand=True, box=None, header_style="bold", padding=(0, 1))
    for col in ("channel", "E_PMI", "E_rep", "rep PMI", "residual", "relative"):
        table.add_column(col, justify="right" if col != "channel" else "left")
    for c in t["channels"]:
        style = "bold red" if c["flagged"] else ("reverse" if (c["joint"], c["parameter"]) == (joint, parameter) else "")
        fmt = lambda x: f"{x:.5g}" if x is not None else "-"  # noqa: E731
        rel = c.get("relative_residual")
        table.add_row(
            channel_label(c["joint"], c["parameter"]),
            fmt(c["e_pmi"]),
            fmt(c.get("e_rep")),
            str(c.get("rep_pmi_idx") or "-"),
            fmt(c.get("residual")),
            f"{100 * rel:.1f}%" if rel is not None else "-",
            style=style,
        )
    return table


class TraceScreen(Screen):
    """One execution's traceback (see the module docstring)."""

    BINDINGS = [
        Binding("escape,q", "app.pop_screen", "back"),
        Binding("c", "channel(1)", "next channel"),
        Binding("C", "channel(-1)", "previous channel"),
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
            yield Static(id="channels")
        yield Footer()

    def on_mount(self) -> None:
        self.show(self.view)

    def show(self, view: TraceView) -> None:
        self.view = view
        t = view.chain
        self.query_one("#chain", Static).update(chain_table(t))
        events = [
            f"{e['time']} {e['level']} {e['identifier']} {e['message']}" + ("  (inside)" if e["inside"] else "")
            for e in t["events"]
        ]
        self.query_one("#events", Static).update(
            Text("\n".join(events) if events else "no WARN/ERROR events near it", style="yellow" if events else "dim")
        )
        self.query_one("#channels", Static).update(channel_table(t, view.joint, view.parameter))
        plot = self.query_one("#plot", PlotextPlot)
        plt = plot.plt
        plt.clear_data()
        plt.clear_figure()
        t0 = view.curve[0][0] if len(view.curve[0]) else 0
        if len(view.curve[0]):
            own = " (the representative)" if view.rep_pmi_idx == t["pmi_idx"] else ""
            plt.plot(
                ((view.curve[0] - t0) / 1000).tolist(), view.curve[1].tolist(), label=f"PMI {t['pmi_idx']}{own}", marker="braille"
            )
        if view.rep_curve is not None and len(view.rep_curve[0]):
            r0 = view.rep_curve[0][0]
            plt.plot(
                ((view.rep_curve[0] - r0) / 1000).tolist(),
                view.rep_curve[1].tolist(),
                label=f"representative PMI {view.rep_pmi_idx}",
                marker="braille",
            )
        plt.title(f"{channel_label(view.joint, view.parameter)} during the execution (s since START)")
        plot.refresh()

    def action_channel(self, step: int) -> None:
        channels = [(c["joint"], c["parameter"]) for c in self.view.chain["channels"]]
        if not channels:
            return
        here = channels.index((self.view.joint, self.view.parameter)) if (self.view.joint, self.view.parameter) in channels else 0
        joint, parameter = channels[(here + step) % len(channels)]
        self._request_trace(self.view.chain["device"], self.view.chain["pmi_idx"], joint, parameter)

    def text(self) -> str:
        return trace_text(self.view.chain)
