"""The time axis: integer milliseconds since the Unix epoch (UTC).

Sensing ticks (``tickUnit`` 1 ms or 10 ms) and operation ``DateTime`` strings (device local
time) are both mapped onto this axis, so that a sample at tick ``k`` and a motion START can be
compared exactly, as integers.
"""

from __future__ import annotations

import re
from datetime import UTC, datetime, timedelta, timezone, tzinfo
from functools import lru_cache
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

import numpy as np

from pmwatch.errors import PmwatchError

_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)
#: Times pmwatch accepts from a log: from the epoch (a controller without a clock battery starts
#: there) to 2200-01-01 UTC. A record stamped outside is a ``bad_time`` problem at its place.
LATEST_MS = 7_258_118_400_000


#: The span of one time segment. After a clock set back (docs/reliability.md) pmwatch keys every
#: time as ``segment × SEGMENT_MS + t``, so that time still only grows; 2^43 ms (278 years) is
#: past :data:`LATEST_MS`, so the first segment's keys are the times themselves.
SEGMENT_MS = 1 << 43


def clock_ms(key: int) -> int:
    """The time the log's clock showed for a time key (see :data:`SEGMENT_MS`)."""
    return key % SEGMENT_MS if key >= SEGMENT_MS else key


def sane_ms(ms: int) -> bool:
    """Is ``ms`` a time pmwatch accepts from a log (see :data:`LATEST_MS`)?"""
    return 0 <= ms < LATEST_MS


def latest_tick(tick_ms: int) -> int:
    """The largest tick of ``tick_ms`` milliseconds that is a time pmwatch accepts."""
    return (LATEST_MS - 1) // tick_ms


_DATETIME = re.compile(r"\s*(\d{4})-(\d{2})-(\d{2})[ T](\d{2}):(\d{2}):(\d{2})(?:[.,](\d{1,9}))?\s*\Z")
_TICK_UNITS = {"1ms": 1, "10ms": 10, "100ms": 100, "1s": 1000}


def tick_unit_ms(text: str | None) -> int:
    """Milliseconds per tick for a ``tickUnit`` attribute (``1ms`` or ``10ms``; default 10 ms)."""
    if text is None or not text.strip():
        return 10
    key = text.strip().lower().replace(" ", "")
    if key not in _TICK_UNITS:
        raise ValueError(f"unknown tickUnit {text!r} (expected one of {', '.join(_TICK_UNITS)})")
    return _TICK_UNITS[key]


@lru_cache(maxsize=64)
def zone(name: str | None) -> tzinfo:
    """The time zone called ``name`` (IANA name, ``UTC`` or ``+09:00``); ``None`` means UTC."""
    if name is None or name.upper() in ("", "UTC", "Z"):
        return UTC
    offset = re.fullmatch(r"([+-])(\d{2}):?(\d{2})", name)
    if offset:
        sign = 1 if offset.group(1) == "+" else -1
        return timezone(sign * timedelta(hours=int(offset.group(2)), minutes=int(offset.group(3))))
    try:
        return ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError) as exc:
        raise PmwatchError(f"unknown time zone {name!r}") from exc


def parse_datetime_ms(text: str, tz: tzinfo = UTC) -> int:
    """Milliseconds since the epoch for ``YYYY-MM-DD HH:MM:SS.SSS`` in ``tz``.

    Raises ``ValueError`` naming what was expected. Digits beyond milliseconds are truncated.
    """
    m = _DATETIME.match(text)
    if m is None:
        raise ValueError(f"expected a DateTime 'YYYY-MM-DD HH:MM:SS.SSS', got {text[:40]!r}")
    year, month, day, hour, minute, second = (int(g) for g in m.groups()[:6])
    frac = m.group(7) or "0"
    millis = int((frac + "00")[:3])
    local = datetime(year, month, day, hour, minute, second, tzinfo=tz)
    delta = local - _EPOCH
    return (delta.days * 86_400 + delta.seconds) * 1000 + millis


def format_datetime_ms(ms: int, tz: tzinfo = UTC) -> str:
    """The operation-log form ``YYYY-MM-DD HH:MM:SS.SSS`` of ``ms`` in ``tz``."""
    moment = (_EPOCH + timedelta(milliseconds=ms)).astimezone(tz)
    return moment.strftime("%Y-%m-%d %H:%M:%S.") + f"{moment.microsecond // 1000:03d}"


def iso_utc(ms: int) -> str:
    """ISO 8601 UTC with milliseconds, e.g. ``2020-09-18T05:53:07.700Z`` (of the clock's time,
    :func:`clock_ms`, for a time key of a later segment)."""
    moment = _EPOCH + timedelta(milliseconds=clock_ms(ms))
    return moment.strftime("%Y-%m-%dT%H:%M:%S.") + f"{moment.microsecond // 1000:03d}Z"


def iso_utc_many(ms: np.ndarray | list[int]) -> list[str]:
    """:func:`iso_utc` of many times at once (numpy's conversion: a report's thousands of times
    cost a few ms instead of tens)."""
    keys = np.asarray(ms, dtype=np.int64)
    moments = np.where(keys >= SEGMENT_MS, keys % SEGMENT_MS, keys).astype("datetime64[ms]")
    return np.datetime_as_string(moments, unit="ms", timezone="UTC").tolist()


def parse_iso_ms(text: str) -> int:
    """Milliseconds since the epoch for an ISO 8601 time (``Z`` or offset; naive means UTC)."""
    value = text.strip()
    if value.endswith(("Z", "z")):
        value = value[:-1] + "+00:00"
    try:
        moment = datetime.fromisoformat(value)
    except ValueError as exc:
        raise ValueError(f"expected an ISO 8601 time, got {text!r}") from exc
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=UTC)
    delta = moment - _EPOCH
    return (delta.days * 86_400 + delta.seconds) * 1000 + delta.microseconds // 1000
