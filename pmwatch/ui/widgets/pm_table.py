"""The PM_idx table: one row per motion within a program run, with σ of its residuals."""

from __future__ import annotations

import math

from rich.text import Text

from pmwatch.snapshot import DeviceView, PMRow
from pmwatch.ui.widgets.row_table import RowTable

SORTS = ("sigma", "newest", "executions")


def clip(text: str, width: int) -> str:
    """``text`` cut to ``width`` characters, with an ellipsis when cut."""
    return text if len(text) <= width else text[: width - 1] + "…"


def matches(row: PMRow, words: list[str]) -> bool:
    hay = f"{row.program} {row.version} {row.motion} {row.command}".lower()
    return all(w in hay for w in words)


class PMTable(RowTable):
    """PM_idx, σ for the chosen channel, candidate mark, executions, PM_id, run, program, motion command."""

    def on_mount(self) -> None:
        super().on_mount()
        self.add_columns("PM_idx", "σ", "cand", "PMIs", "PM_id", "run", "program", "motion command")
        self.border_title = "PM_idx variances"

    def show(self, view: DeviceView | None, channel: int | None, sort: str, words: list[str]) -> None:
        rows = [r for r in (view.pm_rows if view else ()) if matches(r, words)]

        def sigma(r: PMRow) -> float:
            return (
                r.sigma[channel] if channel is not None and channel < len(r.sigma) and not math.isnan(r.sigma[channel]) else -1.0
            )

        if sort == "sigma":
            rows.sort(key=lambda r: (-sigma(r), -r.pm_idx))
        elif sort == "newest":
            rows.sort(key=lambda r: -r.pm_idx)
        else:
            rows.sort(key=lambda r: (-r.n_pmis, -r.pm_idx))
        keep = self.cursor_row
        # a cursor at the top stays there; one the user moved down follows its row
        selected = self.coordinate_to_cell_key(self.cursor_coordinate).row_key.value if self.row_count and keep > 0 else None
        self.clear()
        for r in rows:
            s = sigma(r)
            cand = channel is not None and channel < len(r.candidate) and r.candidate[channel]
            self.add_row(
                r.pm_idx,
                f"{s:.3g}" if s >= 0 else "-",
                Text("●", style="bold red") if cand else "",
                r.n_pmis,
                r.pm_id,
                r.program_idx,
                clip(f"{r.program} {r.version}", 22),
                clip(f"{r.motion} {r.command}", 34),
                key=str(r.pm_idx),
            )
        self.border_subtitle = f"sorted by {sort} (s) · {len(rows)} shown"
        if selected is not None and selected in {str(r.pm_idx) for r in rows}:
            self.move_cursor(row=self.get_row_index(selected))
        elif rows:
            self.move_cursor(row=min(keep, len(rows) - 1))
