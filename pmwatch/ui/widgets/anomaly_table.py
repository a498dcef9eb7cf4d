"""The anomalies table, newest first: time, PMI, channel, score, why (the detectors behind it), program, motion."""

from __future__ import annotations

from rich.text import Text
from textual.widgets import DataTable

from pmwatch.channels import channel_label
from pmwatch.snapshot import AnomalyRow, DeviceView, Snapshot
from pmwatch.timebase import iso_utc
from pmwatch.ui.widgets.pm_table import clip


def matches(a: AnomalyRow, words: list[str]) -> bool:
    hay = f"{a.program} {a.motion} {a.command} {a.detector} {' '.join(a.reasons)} {channel_label(a.joint, a.parameter) if a.joint is not None and a.parameter is not None else ''}".lower()
    return all(w in hay for w in words)


def row_key(a: AnomalyRow) -> str:
    return f"{a.detector}:{a.pmi_idx}:{a.joint}:{a.parameter}:{a.t_ms}"


class AnomalyTable(DataTable):
    """The anomalies of one device (see the module docstring)."""

    def on_mount(self) -> None:
        self.cursor_type = "row"
        self.zebra_stripes = True
        self.add_columns("time (UTC)", "PMI", "channel", "score", "why", "program", "motion command")
        self.border_title = "anomalies"
        self.rows_shown: list[AnomalyRow] = []

    def show(self, view: DeviceView | None, words: list[str], snap: Snapshot, baseline: bool) -> None:
        """The anomalies of ``view`` that match ``words``: the headline detectors' (and the
        baseline's, if ``baseline``)."""
        detectors = {*snap.headline, *(snap.baseline if baseline else ())}
        rows = [a for a in (view.anomalies if view else ()) if a.detector in detectors and matches(a, words)]
        # a cursor on the newest row stays on the newest; one the user moved follows its row
        selected = (
            self.coordinate_to_cell_key(self.cursor_coordinate).row_key.value if self.row_count and self.cursor_row > 0 else None
        )
        self.clear()
        for a in rows:
            rel = (
                f"{100 * a.relative:.0f}%"
                if a.relative is not None and not a.reasons
                else f"{a.score:.2f}"
                if a.score is not None
                else ""
            )
            why = ", ".join(snap.labels.get(r, r) for r in a.reasons) or a.detector
            self.add_row(
                iso_utc(a.t_ms)[5:19].replace("T", " "),
                a.pmi_idx if a.pmi_idx is not None else "",
                channel_label(a.joint, a.parameter) if a.joint is not None and a.parameter is not None else "",
                Text(rel, style="bold red" if a.pmi_idx else ""),
                why,
                clip(a.program, 18),
                clip(f"{a.motion} {a.command}".strip(), 30),
                key=row_key(a),
            )
        self.rows_shown = rows
        hidden = "" if baseline or not snap.baseline else f" · w: show {', '.join(snap.labels.get(b, b) for b in snap.baseline)}"
        self.border_subtitle = f"{len(rows)} shown · n/N · enter: traceback{hidden}"
        if selected is not None and selected in {row_key(a) for a in rows}:
            self.move_cursor(row=self.get_row_index(selected))

    def selected(self) -> AnomalyRow | None:
        if not self.rows_shown or self.cursor_row >= len(self.rows_shown):
            return None
        return self.rows_shown[self.cursor_row]
