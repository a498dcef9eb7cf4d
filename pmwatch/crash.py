"""Crash reports: a bug's full traceback goes to a file, the user gets one line that names it.

A report is written under ``$XDG_STATE_HOME/pmwatch/crash/`` (beside the stores, never in a log
directory); when that cannot be written, under the system's temporary directory."""

from __future__ import annotations

import os
import platform
import sys
import tempfile
import time
import traceback
from collections.abc import Sequence
from pathlib import Path

from pmwatch import __version__
from pmwatch.paths import state_home


def write_report(
    error: BaseException | str, argv: Sequence[str] | None = None, context: str = "", appendix: str = ""
) -> Path | None:
    """Write a crash report for ``error`` (an exception, or what is known when there is none) and
    return its path; None when no directory would take it.

    ``argv``: the command's arguments (default: this process's); ``context``: what was running
    (e.g. "the live UI's pipeline"); ``appendix``: more text to keep (e.g. Textual's rendering)."""
    argv = sys.argv[1:] if argv is None else argv
    details = error if isinstance(error, str) else "".join(traceback.format_exception(error))
    if appendix.strip():
        details = details.rstrip("\n") + "\n\n" + appendix
    now = time.time()
    stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime(now)) + f".{int(now * 1e6) % 1_000_000:06d}Z"
    text = (
        f"pmwatch {__version__} crash report, {stamp}\n"
        f"python {platform.python_version()} ({sys.executable}) on {platform.platform()}\n"
        f"argv: {' '.join(argv)}\n"
        + (f"while: {context}\n" if context else "")
        + "\n"
        + details
        + ("" if details.endswith("\n") else "\n")
    )
    for folder in (state_home() / "crash", Path(tempfile.gettempdir())):
        path = folder / f"pmwatch-crash-{stamp}-{os.getpid()}.txt"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            with open(path, "x", encoding="utf-8") as out:
                out.write(text)
        except OSError:
            continue
        return path
    return None


def one_line(summary: str, report: Path | None) -> str:
    """The line a user sees: what failed, and where its traceback is."""
    where = f"the traceback is in {report}" if report is not None else "no crash report could be written"
    return f"internal error, please report it: {summary} ({where})"
