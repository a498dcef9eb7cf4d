"""The live terminal UI (Textual). Only this package imports Textual."""

from __future__ import annotations

import io
from pathlib import Path

from pmwatch import crash
from pmwatch.config import Config
from pmwatch.detect.configure import DetectorSet
from pmwatch.pipeline import Ingest
from pmwatch.store import Store
from pmwatch.ui.app import PmwatchApp
from pmwatch.ui.pipeline import PipelineThread

__all__ = ["PmwatchApp", "make_app", "outcome", "run"]


def make_app(
    logdir: Path,
    store: Store,
    config: Config,
    detectors: DetectorSet,
    follow: bool = True,
    selected: list[str] | None = None,
    interval_s: float = 0.25,
) -> PmwatchApp:
    """The app over ``logdir``; ``follow`` False reads what is there once (tests, screenshots)."""

    def pipeline(publish):
        ingest = Ingest(logdir, store, config, detectors)
        return PipelineThread(ingest, config, publish, interval_s=interval_s, follow=follow, selected=selected)

    glossary = [(d.short_name(), d.description) for d in [*detectors.pm, *detectors.stream]]
    return PmwatchApp(pipeline, config, glossary, live=follow)


def run(app: PmwatchApp) -> tuple[int, str | None]:
    """Run ``app`` in this terminal until it quits; then :func:`outcome`."""
    app.run()
    return outcome(app)


def outcome(app: PmwatchApp) -> tuple[int, str | None]:
    """How an app that has stopped ended: the exit status (0, or 3 when the app or its pipeline
    stopped on an error) and, on an error, the one line to tell the user. A bug's traceback goes
    to a crash report, which that line names."""
    code = app.return_code or 0
    if app.crashed is not None or code != 0:
        summary = (
            f"{type(app.crashed).__name__}: {app.crashed}"
            if app.crashed is not None
            else f"the live UI stopped with status {code}"
        )
        rendered = app.error_console.file.getvalue() if isinstance(app.error_console.file, io.StringIO) else ""
        report = crash.write_report(
            app.crashed or summary,
            context="the live UI",
            appendix=f"As Textual rendered it:\n{rendered}" if rendered.strip() else "",
        )
        return 3, crash.one_line(summary, report)
    if app.failed is not None:
        return 3, app.failed
    return 0, None
