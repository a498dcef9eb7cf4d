"""Headless ``--once`` runs for cron: what to report, how bad it is, and the versioned JSON envelope.

By default a run reports the anomalies that are new since the previous default run of the same
store (remembered in ``STORE/reported.arrow``), each with its state: ``provisional`` while its
verdict can still change, ``final`` once it cannot; and, under ``cleared``, the anomalies an
earlier run reported that are no longer anomalous. ``final_only`` reports final verdicts alone.
A first run reports the backlog once, or with ``from_end`` reports nothing and only remembers it.
``--all`` and ``--since`` are views for people: they report everything (or a window of log time)
and leave the memory alone.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

from pmwatch import __version__
from pmwatch.config import Config
from pmwatch.errors import PmwatchError
from pmwatch.index.join import NEVER
from pmwatch.lifecycle import FINAL, PROVISIONAL
from pmwatch.pipeline import Ingest
from pmwatch.severity import STATUS_NAMES, exit_status, is_critical
from pmwatch.store.reported import ReportedLog
from pmwatch.timebase import iso_utc

SCHEMA = "pmwatch/2"
_DURATION = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*([smhdw])\s*$")
_UNIT_S = {"s": 1, "m": 60, "h": 3600, "d": 86400, "w": 604800}


def parse_since(text: str, now_ms: int) -> int:
    """``--since``: an ISO date or date-time (UTC unless it has an offset), or a duration back
    from now such as ``90m``, ``6h``, ``2d``; milliseconds since the epoch."""
    match = _DURATION.match(text)
    if match:
        since = now_ms - float(match[1]) * _UNIT_S[match[2]] * 1000
        if not since >= 0:
            raise PmwatchError(f"--since {text!r} reaches back before 1970; give a shorter duration or a date")
        return int(since)
    try:
        moment = datetime.fromisoformat(text.strip().replace("Z", "+00:00"))
    except ValueError:
        raise PmwatchError(
            f"--since {text!r}: expected a date or time such as 2020-05-19 or 2020-05-19T14:00:00+02:00, "
            "or a duration such as 90m, 6h, 2d"
        ) from None
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=UTC)
    return int(moment.timestamp() * 1000)


@dataclass(frozen=True)
class Selection:
    """Which anomalies a run reports: ``new`` (since the last run), ``all``, or ``since`` a time."""

    mode: str = "new"
    since_ms: int | None = None
    from_end: bool = False
    final_only: bool = False


@dataclass
class Outcome:
    """What a run found: the document to print, its exit status, and the memory to save after it."""

    doc: dict[str, Any]
    status: int
    current: list[dict[str, Any]]
    reported: ReportedLog | None
    finished_ms: int

    def remember(self) -> None:
        """Save what this run reported and cleared (call after the output is written)."""
        if self.reported is not None:
            self.reported.add(self.doc.get("anomalies", []), self.finished_ms)
            self.reported.clear(self.doc.get("cleared", []), self.finished_ms)
            self.reported.save()

    def close(self) -> None:
        """Let other runs at the memory of what was reported (whether or not it was saved)."""
        if self.reported is not None:
            self.reported.close()


def now_ms() -> int:
    return int(time.time() * 1000)


def outcome(
    doc: dict[str, Any], ingest: Ingest, config: Config, selection: Selection, argv: list[str], started_ms: int
) -> Outcome:
    """Choose the anomalies of ``doc`` (a :func:`pmwatch.report.summary`) to report, rate them and
    wrap the document in the envelope: schema, version, argv, start and finish, exit status."""
    current = doc.get("anomalies", [])
    for a in current:
        a["severity"] = "critical" if is_critical(a, config) else "warning"
    reportable = [a for a in current if a["state"] == FINAL] if selection.final_only else current
    memory = ReportedLog(ingest.store.path) if selection.mode == "new" else None
    first_run = memory is not None and not memory.exists
    cleared: list[dict[str, Any]] = []
    if memory is None:
        chosen = [a for a in reportable if selection.since_ms is None or a["start_ms"] >= selection.since_ms]
    elif first_run and selection.from_end:
        memory.add(reportable, started_ms)
        chosen = []
    else:
        chosen = memory.new(reportable)
        cleared = memory.cleared(current, set(ingest.pipelines))
        memory.update(current)
    status = exit_status(chosen)
    if doc.get("refused_files"):
        status = max(status, 1)  # a log nobody can read is a log nobody watches: a warning while it is there
    finished = now_ms()
    for d in doc["devices"]:
        mine = [a for a in chosen if a["device"] == d["device"]]
        last = ingest.pipelines[d["device"]].indexer.last_seen()
        d["anomalies"] = {
            "reported": len(mine),
            "critical": sum(a["severity"] == "critical" for a in mine),
            "current": sum(a["device"] == d["device"] for a in current),
            "cleared": sum(a["device"] == d["device"] for a in cleared),
        }
        d["last_record"] = iso_utc(last) if last > NEVER else None
        d["lag_s"] = round((finished - last) / 1000, 3) if last > NEVER else None
    if "anomalies" in doc:
        doc["anomalies"] = chosen
        doc["cleared"] = cleared
    envelope = {
        "schema": SCHEMA,
        "version": __version__,
        "argv": argv,
        "started": iso_utc(started_ms),
        "finished": iso_utc(finished),
        "exit_status": status,
        "status": STATUS_NAMES[status],
        "selection": {
            "mode": selection.mode,
            "since": iso_utc(selection.since_ms) if selection.since_ms is not None else None,
            "first_run": first_run,
            "from_end": selection.from_end and first_run,
            "final_only": selection.final_only,
        },
        "totals": {
            "reported": len(chosen),
            "critical": sum(a["severity"] == "critical" for a in chosen),
            "current": len(current),
            "provisional": sum(a["state"] == PROVISIONAL for a in current),
            "cleared": len(cleared),
        },
    }
    return Outcome({**envelope, **doc}, status, current, memory, finished)


def error_document(message: str, argv: list[str], started_ms: int, exit_status: int = 3) -> dict[str, Any]:
    """The envelope of a run that could not do its job (exit status 3) or was interrupted (130)."""
    return {
        "schema": SCHEMA,
        "version": __version__,
        "argv": argv,
        "started": iso_utc(started_ms),
        "finished": iso_utc(now_ms()),
        "exit_status": exit_status,
        "status": STATUS_NAMES[3],
        "error": message,
    }
