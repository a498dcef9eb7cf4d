"""Reading CSV sources: one row per sample, described by a :class:`CsvSource` (data, not code).

A source names its time column and how to read it, the column that says which execution a row
belongs to (a cycle counter), the sensing columns with the (joint, parameter) each one becomes,
and the label columns with the fault kind each one marks. Column names are compared after
stripping white space (UR3 CobotOps writes ``cycle `` with a trailing space).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from pmwatch.errors import PmwatchError
from pmwatch.importers.model import ImportReport, Recording, RecordingBuilder
from pmwatch.timebase import parse_iso_ms

TRUE_TEXTS = frozenset({"true", "1", "yes"})
FALSE_TEXTS = frozenset({"false", "0", "no", ""})


@dataclass(frozen=True)
class Column:
    """A sensing column and the channel it becomes: joints 1..7, or 0 for the pose and the tool
    (parameter ``tool.current`` is written as ``<Tool current=…/>``)."""

    name: str
    joint: int
    parameter: str


@dataclass(frozen=True)
class CsvSource:
    """How one kind of CSV file maps onto a :class:`Recording`."""

    time_column: str
    time: Callable[[str], int]
    segment_column: str
    columns: tuple[Column, ...]
    labels: tuple[tuple[str, str], ...] = ()
    delimiter: str = ","
    decimal: str = "."
    min_fraction: float = 0.0

    @property
    def label_kinds(self) -> tuple[str, ...]:
        """Fault kinds in priority order: an execution with several is named by the first."""
        return tuple(kind for _, kind in self.labels)


def iso_ms(text: str) -> int:
    """Milliseconds since the epoch of an ISO 8601 time (a :attr:`CsvSource.time` reader)."""
    return parse_iso_ms(text)


def seconds_ms(text: str) -> int:
    """Milliseconds of a time in (fractional) seconds since the epoch (a :attr:`CsvSource.time` reader)."""
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"expected seconds, got {text!r}")
    return int(round(value * 1000))


def number(text: str, decimal: str = ".") -> float:
    """The value of a numeric field; NaN (a gap) when empty. Raises ``ValueError`` otherwise."""
    text = text.strip()
    if not text:
        return math.nan
    value = float(text.replace(decimal, ".") if decimal != "." else text)
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {text!r}")
    return value


def _open(path: Path) -> TextIO:
    try:
        return path.open(newline="", encoding="utf-8-sig")
    except OSError as exc:
        raise PmwatchError(f"cannot read {path}: {exc.strerror or exc}") from None


def read_header(path: Path, delimiter: str) -> list[str]:
    """The column names of a CSV file, white space stripped."""
    with _open(path) as handle:
        try:
            return [name.strip() for name in next(csv.reader(handle, delimiter=delimiter), [])]
        except (csv.Error, UnicodeDecodeError) as exc:
            raise PmwatchError(f"{path}:1: not a readable CSV file ({exc})") from None


def read_rows(path: Path, delimiter: str, required: list[str]) -> Iterator[tuple[int, dict[str, str]]]:
    """(line number, {stripped column name: field}) for every data row of a CSV file.

    Raises :class:`PmwatchError` when the file cannot be read or lacks a required column.
    """
    with _open(path) as handle:
        reader = csv.reader(handle, delimiter=delimiter)
        try:
            header = [name.strip() for name in next(reader, [])]
            missing = [name for name in required if name not in header]
            if missing:
                raise PmwatchError(f"{path}: not the expected CSV, missing column(s) {', '.join(repr(m) for m in missing)}")
            for row in reader:
                if not any(field.strip() for field in row):
                    continue
                yield reader.line_num, dict(zip(header, row))
        except (csv.Error, UnicodeDecodeError) as exc:
            raise PmwatchError(f"{path}:{reader.line_num}: not a readable CSV file ({exc})") from None


def _flag(text: str) -> bool:
    low = text.strip().lower()
    if low in TRUE_TEXTS:
        return True
    if low in FALSE_TEXTS:
        return False
    raise ValueError(f"expected True or False, got {text.strip()[:20]!r}")


def _fields(row: dict[str, str], source: CsvSource) -> tuple[list[float], list[bool]]:
    """Values and labels of a row; ``ValueError`` names the first column that cannot be read."""
    values = []
    for c in source.columns:
        text = row.get(c.name, "")
        try:
            values.append(number(text, source.decimal))
        except ValueError:
            raise ValueError(f"column {c.name!r}: expected a number, got {text.strip()[:20]!r}") from None
    labels = []
    for name, _ in source.labels:
        try:
            labels.append(_flag(row.get(name, "")))
        except ValueError as exc:
            raise ValueError(f"column {name!r}: {exc}") from None
    return values, labels


def read_csv(path: Path, source: CsvSource, report: ImportReport) -> Recording:
    """The recording of a long-format CSV file (one row per sample).

    A row is skipped, counted and reported by line when its time, segment, a value or a label
    cannot be read, or when its time is not after the previous row's. Empty values are gaps; a
    row without any value keeps its time and segment (counted as ``empty_row``). A row carrying
    fewer than ``min_fraction`` of the values is *incomplete*: its values are left out too
    (counted and reported), its time and segment kept.
    """
    builder = RecordingBuilder([(c.joint, c.parameter) for c in source.columns], source.label_kinds)
    required = [source.time_column, source.segment_column, *(c.name for c in source.columns), *(col for col, _ in source.labels)]
    for line, row in read_rows(path, source.delimiter, required):
        report.rows += 1
        time_text = row.get(source.time_column, "").strip()
        try:
            t_ms = source.time(time_text)
        except ValueError:
            report.count("bad_time", line, f"column {source.time_column!r}: cannot read the time {time_text[:40]!r}; row skipped")
            continue
        segment = row.get(source.segment_column, "").strip()
        if not segment:
            report.count("no_segment", line, f"column {source.segment_column!r} is empty; row skipped")
            continue
        try:
            values, labels = _fields(row, source)
        except ValueError as exc:
            report.count("bad_value", line, f"{exc}; row skipped")
            continue
        last = builder.last_ms
        if last is not None and t_ms <= last:
            report.count("time_not_increasing", line, f"time {time_text!r} is not after the previous row's; row skipped")
            continue
        present = sum(v == v for v in values)
        if present == 0:
            report.count("empty_row", line, "no values (a gap); time and segment kept")
        elif present < source.min_fraction * len(values):
            report.count(
                "incomplete_row", line, f"only {present} of {len(values)} values; values left out, time and segment kept"
            )
            values = [math.nan] * len(values)
        builder.add(t_ms, values, segment, line, labels)
    return builder.build()
