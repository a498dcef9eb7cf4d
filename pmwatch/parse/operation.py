"""Operation-log records (``DataFrame`` with DateTime, Level, Identifier, Message) as events."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import tzinfo

from pmwatch.parse.xmlstream import Record
from pmwatch.problems import Problem
from pmwatch.timebase import parse_datetime_ms, sane_ms

LEVELS = {"INFO": 1, "WARN": 2, "WARNING": 2, "ERROR": 3, "1": 1, "2": 2, "3": 3}
SECTION_IDENTIFIERS = ("#BOOT", "#PROGRAM", "#MOTION")


@dataclass(slots=True)
class OpEvent:
    """One operation record: when, how severe, under which identifier, and where in which file."""

    t_ms: int
    level: int
    identifier: str
    message: str
    file: str
    offset: int
    doubt: Problem | None = None  # a problem of a record read all the same (a bad Tick beside a good DateTime)


def _time(fields: dict[str, str], file: str, offset: int, tz: tzinfo, tick_ms: int) -> tuple[int | None, Problem | None]:
    """The record's time (its Tick wins over its DateTime) and a problem with either."""
    problem = None
    tick = fields.get("tick", "").strip()
    if tick:
        try:
            t_ms = int(tick) * tick_ms
        except ValueError:
            problem = Problem("bad_time", file, offset, f"expected an integer Tick, got {tick[:40]!r}")
        else:
            if sane_ms(t_ms):
                return t_ms, None
            problem = Problem("bad_time", file, offset, f"Tick {tick[:40]} is outside the times pmwatch accepts (1970 to 2200)")
    stamp = fields.get("datetime")
    if stamp is None:
        return None, problem or Problem("bad_time", file, offset, "record has no DateTime")
    try:
        t_ms = parse_datetime_ms(stamp, tz)
    except ValueError as exc:
        return None, problem or Problem("bad_time", file, offset, str(exc))
    if not sane_ms(t_ms):
        return None, problem or Problem(
            "bad_time", file, offset, f"DateTime {stamp.strip()[:40]!r} is outside the times pmwatch accepts (1970 to 2200)"
        )
    if problem is not None:
        problem = Problem(problem.kind, file, offset, problem.message + "; its DateTime is used")
    return t_ms, problem


def op_event(record: Record, file: str, tz: tzinfo, tick_ms: int) -> OpEvent | Problem:
    """The event a record describes, or the problem that makes it unreadable."""
    fields = {tag.lower(): text for tag, _, text in record.children}
    t_ms, doubt = _time(fields, file, record.start, tz, tick_ms)
    if t_ms is None:
        assert doubt is not None
        return doubt
    level_text = fields.get("level", "").strip().upper()
    level = LEVELS.get(level_text)
    if level is None:
        return Problem("bad_level", file, record.start, f"expected Level INFO, WARN, ERROR (or 1-3), got {level_text[:20]!r}")
    identifier = fields.get("identifier", "").strip().upper()
    if not identifier.startswith("#") or len(identifier) < 2:
        return Problem("bad_identifier", file, record.start, f"expected an Identifier such as #MOTION, got {identifier[:20]!r}")
    message = " ".join(fields.get("message", "").split())
    return OpEvent(t_ms, level, identifier, message, file, record.start, doubt)
