"""RAD, the Robotic Arm Dataset ("Arming IDS Researchers with a Robotic Arm Dataset", DSN 2022,
University of British Columbia; MIT license): joint currents of a UR3e repeating one motion.

Each file is wide: ``TimeStamp`` (a sample number) and one column per (group, joint), e.g.
``W2_3`` for payload W2, joint 3. Every column group is one execution of the same motion:
columns ``G_0 .. G_5`` become joints 1..6's ``current``. Other columns (``W01..W03``, copies of
``W1_0..W3_0``) are ignored. The sample rate is not stated: ``period_ms`` (default 10 ms,
100 Hz) spaces the samples, on a time axis from ``start`` with a ``pause_ms`` between
executions, all in one boot and one program run.

The nominal group (W1 for weights, V100 for velocity, none for iterations) is executed first,
``nominal_copies`` times (default: one more than the other groups, so that the median
execution is a nominal one; the copies replay the same samples and say so in truth.json), then
the other groups in file order, labelled ``overload`` or ``speed`` in truth.json.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from pmwatch.errors import PmwatchError
from pmwatch.importers.csvsource import number, read_header, read_rows
from pmwatch.importers.model import ImportReport, ImportResult, Recording, RecordingBuilder
from pmwatch.importers.writer import Layout, check_outdir, convert
from pmwatch.timebase import parse_iso_ms

START = "2022-06-27T08:00:00Z"
PERIOD_MS = 10
PAUSE_MS = 1000
GAP_MS = 10 * 60 * 1000
SAMPLE_COLUMN = "TimeStamp"
DATASET = {
    "name": "RAD: Robotic Arm Dataset (UR3e power traces)",
    "paper": "Arming IDS Researchers with a Robotic Arm Dataset, DSN 2022",
    "origin": "University of British Columbia",
    "license": "MIT",
}
_GROUP_COLUMN = re.compile(r"(?P<group>[A-Za-z]+\d+)_(?P<joint>\d)")


@dataclass(frozen=True)
class RadKind:
    """One of the RAD files: its usual name, column-group prefix, program, nominal group and fault."""

    file: str
    prefix: str
    program: str
    nominal: str | None
    fault: str | None


KINDS = {
    "iterations": RadKind("ITERATION-PLOTS.csv", "itr", "RadIterations", None, None),
    "weights": RadKind("WEIGHTS-PLOT.csv", "W", "RadWeights", "W1", "overload"),
    "velocity": RadKind("VELOCITY-PLOT.csv", "V", "RadVelocity", "V100", "speed"),
}

Rows = list[tuple[int, int, list[float]]]  # (sample number, line, values of joints 1..6)


def _groups(header: list[str], kind: RadKind, path: Path, report: ImportReport) -> dict[str, dict[int, str]]:
    """{group: {joint 1..6: column}} in header order."""
    groups: dict[str, dict[int, str]] = {}
    ignored = []
    for name in header:
        m = _GROUP_COLUMN.fullmatch(name)
        if m and m["group"].startswith(kind.prefix) and int(m["joint"]) < 6:
            groups.setdefault(m["group"], {})[int(m["joint"]) + 1] = name
        elif name != SAMPLE_COLUMN:
            ignored.append(name)
    if not groups:
        raise PmwatchError(f"{path}: no column like {kind.prefix}1_0; not a RAD {kind.file} file")
    if ignored:
        report.notes.append(f"columns ignored: {', '.join(ignored)}")
    return groups


def read_groups(path: Path, kind: RadKind, report: ImportReport) -> dict[str, Rows]:
    """Per column group, its rows that carry a value: (sample number, line, values by joint).

    A row without a sample number takes the previous one plus one (counted); a row whose sample
    number or values cannot be read, or whose number does not increase, is skipped (counted).
    """
    groups = _groups(read_header(path, ","), kind, path, report)
    out: dict[str, Rows] = {g: [] for g in groups}
    previous: int | None = None
    for line, row in read_rows(path, ",", [SAMPLE_COLUMN]):
        report.rows += 1
        text = row.get(SAMPLE_COLUMN, "").strip()
        if not text and previous is not None:
            report.count("no_sample_number", line, f"no {SAMPLE_COLUMN}; numbered {previous + 1} after the row before")
            text = str(previous + 1)
        if not text.isdigit():
            report.count("bad_time", line, f"column {SAMPLE_COLUMN!r}: expected a sample number, got {text[:20]!r}; row skipped")
            continue
        sample = int(text)
        if previous is not None and sample <= previous:
            report.count("time_not_increasing", line, f"sample number {sample} is not after {previous}; row skipped")
            continue
        try:
            parsed = {g: [_value(row, columns.get(j)) for j in range(1, 7)] for g, columns in groups.items()}
        except ValueError as exc:
            report.count("bad_value", line, f"{exc}; row skipped")
            continue
        previous = sample
        for g, values in parsed.items():
            if any(v == v for v in values):
                out[g].append((sample, line, values))
    return out


def _value(row: dict[str, str], column: str | None) -> float:
    if column is None:
        return math.nan
    text = row.get(column, "")
    try:
        return number(text)
    except ValueError:
        raise ValueError(f"column {column!r}: expected a number, got {text.strip()[:20]!r}") from None


def _lay_out(
    groups: dict[str, Rows],
    plan: list[tuple[str, int]],
    nominal: str | None,
    fault: str | None,
    t: int,
    period_ms: int,
    pause_ms: int,
    report: ImportReport,
) -> Recording:
    """The executions of ``plan`` ((group, copy) pairs) one after the other from ``t``: samples
    ``period_ms`` apart by sample number, ``pause_ms`` between executions; every group but the
    nominal one labelled ``fault`` (none when there is no nominal group or no fault)."""
    fault = fault if nominal else None
    builder = RecordingBuilder([(j, "current") for j in range(1, 7)], (fault,) if fault else ())
    for group, copy in plan:
        rows = groups[group]
        if not rows:
            report.notes.append(f"column group {group} has no values; no execution")
            continue
        segment = group if copy == 1 else f"{group}#{copy}"
        builder.segment_info[segment] = {"group": group, "copy": copy}
        labels = [group != nominal] if fault else []
        first = rows[0][0]
        for sample, line, values in rows:
            builder.add(t + (sample - first) * period_ms, values, segment, line, labels)
        t += (rows[-1][0] - first + 1) * period_ms + pause_ms
    return builder.build()


def import_rad(
    kind_name: str,
    csv_path: Path,
    outdir: Path,
    *,
    nominal: str | None = None,
    nominal_copies: int | None = None,
    period_ms: int = PERIOD_MS,
    pause_ms: int = PAUSE_MS,
    start: str = START,
    device: str = "1",
) -> ImportResult:
    """Convert one RAD file (``iterations``, ``weights`` or ``velocity``) into a pmwatch log
    directory with truth.json. Raises :class:`~pmwatch.errors.PmwatchError` for user errors."""
    kind = KINDS.get(kind_name.lower())
    if kind is None:
        raise PmwatchError(f"unknown RAD file kind {kind_name!r} (expected {', '.join(KINDS)})")
    if period_ms < 1 or not 0 <= pause_ms < GAP_MS:
        raise PmwatchError(f"the sample period must be at least 1 ms, the pause between 0 and {GAP_MS - 1} ms (one boot)")
    try:
        t = parse_iso_ms(start)
    except ValueError as exc:
        raise PmwatchError(f"--start: {exc}") from None
    check_outdir(outdir)
    report = ImportReport(str(csv_path))
    groups = read_groups(csv_path, kind, report)
    nominal = kind.nominal if nominal is None else nominal
    if nominal is not None and nominal not in groups:
        raise PmwatchError(f"{csv_path}: no column group {nominal!r} (groups: {', '.join(groups)})")
    others = [g for g in groups if g != nominal]
    copies = (len(others) + 1 if nominal_copies is None else nominal_copies) if nominal else 0
    if nominal and copies < 1:
        raise PmwatchError("--nominal-copies must be at least 1")
    if copies > 1:
        report.notes.append(f"the nominal group {nominal} is executed {copies} times: copies 2..{copies} replay its samples")
    plan = ([(nominal, c) for c in range(1, copies + 1)] if nominal else []) + [(g, 1) for g in others]
    recording = _lay_out(groups, plan, nominal, kind.fault, t, period_ms, pause_ms, report)
    tick = 10 if period_ms % 10 == 0 and pause_ms % 10 == 0 and t % 10 == 0 else 1
    layout = Layout(program=kind.program, version="1.0.0", command="repeatMotion()", device=device, tick_ms=tick)
    options = {
        "source": Path(csv_path).name,
        "kind": kind_name.lower(),
        "nominal": nominal,
        "nominal_copies": copies,
        "period_ms": period_ms,
        "pause_ms": pause_ms,
        "start": start,
        "device": device,
    }
    generator = {"name": f"pmwatch import rad {kind_name.lower()}", "options": options, "dataset": DATASET}
    return convert(recording, report, outdir, layout, GAP_MS, period_ms, generator)
