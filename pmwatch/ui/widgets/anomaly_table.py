"""The anomalies table, newest first: time, PMI, channel, severity, state, score, why (the detectors
behind it), program, motion. Critical anomalies (``pmwatch.severity``, as ``--once`` marks them)
are red, the others yellow."""

from __future__ import annotations

from collections.abc import Callable

from rich.text import Text

from pmwatch.channels import channel_label
from pmwatch.config import Config
from pmwatch.lifecycle import FINAL, PROVISIONAL
from pmwatch.severity import is_critical
from pmwatch.snapshot import AnomalyRow, DeviceView, Snapshot
from pmwatch.timebase import iso_utc
from pmwatch.ui.widgets.pm_table import clip
from pmwatch.ui.widgets.row_table import RowTable

STYLES = {"critical": "bold red", "warning": "yellow"}


def severity(a: AnomalyRow, config: Config) -> str:
    """ "critical" or "warning", by the rule of ``--once`` (:func:`pmwatch.severity.is_critical`)."""
    record = {
        "pmi_idx": a.pmi_idx,
        "score": a.score,
        "relative_residual": a.relative,
        "reasons": [{"relative_residual": r} for r in a.relatives],
        "events": [{"level": "ERROR"}] if a.error_near else [],
    }
    return "critical" if is_critical(record, config) else "warning"


def channel_text(a: AnomalyRow, labels: dict[str, str]) -> str:
    """The channel an anomaly names; "duration" when its only reasons are durations, "whole
    execution" for another verdict on the execution as a whole."""
    if a.joint is not None and a.parameter is not None:
        return channel_label(a.joint, a.parameter)
    if a.pmi_idx is None:
        return ""
    names = {labels.get(r, r) for r in a.reasons} or {labels.get(a.detector, a.detector)}
    return "duration" if names == {"duration"} else "whole execution"


def matches(a: AnomalyRow, words: list[str], labels: dict[str, str], sev: str) -> bool:
    why = " ".join(labels.get(r, r) for r in a.reasons)
    hay = f"{a.program} {a.motion} {a.command} {a.detector} {' '.join(a.reasons)} {why} {channel_text(a, labels)} {sev}".lower()
    return all(w in hay for w in words)


def row_key(a: AnomalyRow) -> str:
    return f"{a.detector}:{a.pmi_idx}:{a.joint}:{a.parameter}:{a.t_ms}"


class AnomalyTable(RowTable):
    """The anomalies of one device (see the module docstring)."""

    def __init__(self, severity_of: Callable[[AnomalyRow], str], **kwargs: object) -> None:
        """``severity_of(row)`` says "critical" or "warning"."""
        super().__init__(**kwargs)  # type: ignore[arg-type]
        self.severity_of = severity_of
        self.rows_shown: list[AnomalyRow] = []

    def on_mount(self) -> None:
        super().on_mount()
        self.add_columns("time (UTC)", "PMI", "channel", "severity", "state", "score", "why", "program", "motion command")
        self.border_title = "anomalies"

    def show(self, view: DeviceView | None, words: list[str], snap: Snapshot, baseline: bool) -> None:
        """The anomalies of ``view`` that match ``words``: the headline detectors' (and the
        baseline's, if ``baseline``)."""
        detectors = {*snap.headline, *(snap.baseline if baseline else ())}
        rated = [(a, self.severity_of(a)) for a in (view.anomalies if view else ()) if a.detector in detectors]
        rows = [(a, sev) for a, sev in rated if matches(a, words, snap.labels, sev)]
        # a cursor on the newest row stays on the newest; one the user moved follows its row
        selected = (
            self.coordinate_to_cell_key(self.cursor_coordinate).row_key.value if self.row_count and self.cursor_row > 0 else None
        )
        self.clear()
        for a, sev in rows:
            rel = (
                f"{100 * a.relative:.0f}%"
                if a.relative is not None and not a.reasons
                else f"{a.score:.2f}"
                if a.score is not None
                else ""
            )
            why = ", ".join(snap.labels.get(r, r) for r in a.reasons) or snap.labels.get(a.detector, a.detector)
            self.add_row(
                iso_utc(a.t_ms)[5:19].replace("T", " "),
                a.pmi_idx if a.pmi_idx is not None else "",
                channel_text(a, snap.labels),
                Text(sev, style=STYLES[sev]),
                Text(FINAL, style="bold") if a.final else Text(PROVISIONAL, style="dim"),
                Text(rel, style=STYLES[sev]),
                why,
                clip(a.program, 18),
                clip(f"{a.motion} {a.command}".strip(), 30),
                key=row_key(a),
            )
        self.rows_shown = [a for a, _ in rows]
        critical = sum(sev == "critical" for _, sev in rows)
        hidden = "" if baseline or not snap.baseline else f" · w: show {', '.join(snap.labels.get(b, b) for b in snap.baseline)}"
        self.border_subtitle = f"{len(rows)} shown, {critical} critical · n/N · enter: traceback{hidden}"
        if selected is not None and selected in {row_key(a) for a, _ in rows}:
            self.move_cursor(row=self.get_row_index(selected))

    def selected(self) -> AnomalyRow | None:
        if not self.rows_shown or self.cursor_row >= len(self.rows_shown):
            return None
        return self.rows_shown[self.cursor_row]
