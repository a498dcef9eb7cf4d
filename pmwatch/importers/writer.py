"""Writing an imported recording as a pmwatch log directory (docs/formats.md) and its truth file.

Every boot holds one run of one program whose single motion is executed once per execution:
style A operation messages, frame-shape sensing. Labels go only into ``truth.json``.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import UTC
from pathlib import Path
from typing import Any

import numpy as np

from pmwatch import __version__
from pmwatch.errors import PmwatchError
from pmwatch.importers.model import ImportReport, ImportResult, Recording
from pmwatch.importers.segments import Execution, executions_by_boot
from pmwatch.sim.scenario import OpRecord
from pmwatch.sim.truth import TRUTH_SCHEMA
from pmwatch.sim.xmlwrite import operation_footer, operation_header, operation_record, sensing_footer, sensing_header
from pmwatch.timebase import iso_utc

OPERATION_FILE = "OperationData.xml"
SENSING_FILE = "SensingData.xml"
TRUTH_FILE = "truth.json"
_POSE = frozenset({"x", "y", "z", "roll", "pitch", "yaw"})
_NAME = re.compile(r"[A-Za-z0-9_.-]+")
_COMMAND = re.compile(r"[A-Za-z0-9_.]+\([^()]*\)")


@dataclass(frozen=True)
class Layout:
    """How the executions appear in the logs: the device, its one program and motion, the tick."""

    program: str
    command: str
    version: str = "1.0.0"
    motion: str = "Motion1"
    device: str = "1"
    tick_ms: int = 1

    def __post_init__(self) -> None:
        for what, value, pattern in (
            ("program", self.program, _NAME),
            ("version", self.version, _NAME),
            ("motion", self.motion, _NAME),
            ("command", self.command, _COMMAND),
        ):
            if not pattern.fullmatch(value):
                raise PmwatchError(f"{what} {value!r} cannot be written in style A messages (expected {pattern.pattern})")
        if self.tick_ms not in (1, 10):
            raise PmwatchError(f"tick unit {self.tick_ms} ms: pmwatch reads 1 ms or 10 ms ticks")


def check_outdir(outdir: Path) -> None:
    """Raise :class:`PmwatchError` unless ``outdir`` is absent or an empty directory."""
    if outdir.exists() and (not outdir.is_dir() or any(outdir.iterdir())):
        raise PmwatchError(f"{outdir} is not an empty directory; choose a new one")


def _operation_records(boots: list[list[Execution]], layout: Layout) -> Iterator[OpRecord]:
    p, m = layout.program, layout.motion
    for executions in boots:
        on, off = executions[0].start_ms, executions[-1].end_ms
        yield OpRecord(on, "INFO", "#BOOT", "Boot:ON")
        yield OpRecord(on, "INFO", "#PROGRAM", f"{p}:ON")
        yield OpRecord(on, "INFO", "#PROGRAM", f"{p}:INFO, programName={p}, programVersion={layout.version}")
        for e in executions:
            yield OpRecord(e.start_ms, "INFO", "#MOTION", f"{m}:START")
            yield OpRecord(e.start_ms, "INFO", "#MOTION", f"{m}:INFO, motion={layout.command}")
            yield OpRecord(e.end_ms, "INFO", "#MOTION", f"{m}:END")
        yield OpRecord(off, "INFO", "#PROGRAM", f"{p}:OFF")
        yield OpRecord(off, "INFO", "#BOOT", "Boot:OFF")


def _elements(channels: list[tuple[int, str]]) -> list[tuple[str, list[tuple[int, str]]]]:
    """Per frame child element (``Joint id="1"``, ``Pose``, ``Tool``): (column, attribute) pairs."""
    groups: dict[tuple[int, str], list[tuple[int, str]]] = {}
    for k, (joint, parameter) in enumerate(channels):
        if joint:
            key = (joint, f'Joint id="{joint}"')
        elif parameter in _POSE:
            key = (100, "Pose")
        else:
            prefix, _, parameter = parameter.rpartition(".")
            if not prefix:
                raise ValueError(
                    f"joint 0 parameter {parameter!r}: expected a pose parameter or 'element.name' (e.g. tool.current)"
                )
            key = (101, prefix.capitalize())
        groups.setdefault(key, []).append((k, parameter))
    return [(tag, attrs) for (_, tag), attrs in sorted(groups.items())]


def _frames(recording: Recording, tick_ms: int) -> Iterator[str]:
    elements = _elements(recording.channels)
    ticks = (recording.t_ms // tick_ms).tolist()
    for tick, row in zip(ticks, recording.values.tolist()):
        children = []
        for tag, attrs in elements:
            present = " ".join(f'{name}="{row[k]!r}"' for k, name in attrs if row[k] == row[k])
            if present:
                children.append(f"    <{tag} {present}/>\n")
        if children:
            yield f'  <Frame tick="{tick}">\n{"".join(children)}  </Frame>\n'


def write_logs(outdir: Path, recording: Recording, boots: list[list[Execution]], layout: Layout, truth: dict[str, Any]) -> None:
    """Write OUTDIR/OperationData.xml, OUTDIR/SensingData.xml and OUTDIR/truth.json."""
    if (recording.t_ms % layout.tick_ms).any():
        raise ValueError(f"sample times are not whole ticks of {layout.tick_ms} ms")
    check_outdir(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    with (outdir / OPERATION_FILE).open("w", encoding="utf-8") as f:
        f.write(operation_header(layout.device))
        f.writelines(operation_record(r, UTC) for r in _operation_records(boots, layout))
        f.write(operation_footer())
    with (outdir / SENSING_FILE).open("w", encoding="utf-8") as f:
        f.write(sensing_header(layout.device, layout.tick_ms))
        f.writelines(_frames(recording, layout.tick_ms))
        f.write(sensing_footer())
    (outdir / TRUTH_FILE).write_text(json.dumps(truth, indent=1) + "\n", encoding="utf-8")


def truth_document(
    recording: Recording, boots: list[list[Execution]], layout: Layout, generator: dict[str, Any], report: ImportReport
) -> dict[str, Any]:
    """The truth file (docs/truth.md) of the logs :func:`write_logs` writes.

    Faults come from the recording's labels: an execution with a labelled row is faulty, named by
    the first label kind it has. ``executions`` maps every PMI to its source rows.
    """
    runs, faults, executions = [], [], []
    pmi = 0
    has_values = ~np.isnan(recording.values).all(axis=1)
    for boot_idx, boot in enumerate(boots, start=1):
        faulty = False
        for iteration, e in enumerate(boot, start=1):
            pmi += 1
            info = recording.segment_info.get(e.segment, {})
            place = {"pmi_idx": pmi, "pm_idx": boot_idx, "program_idx": boot_idx, "boot_idx": boot_idx}
            executions.append(
                {
                    **place,
                    "iteration": iteration,
                    "segment": e.segment,
                    "start": iso_utc(e.start_ms),
                    "end": iso_utc(e.end_ms),
                    "samples": int(has_values[e.first : e.stop].sum()),
                    "lines": [int(recording.lines[e.first]), int(recording.lines[e.stop - 1])],
                    **info,
                }
            )
            counts = recording.labels[e.first : e.stop].sum(axis=0).tolist()
            kinds = {k: n for k, n in zip(recording.label_kinds, counts) if n}
            if not kinds:
                continue
            faulty = True
            faults.append(
                {
                    **place,
                    "pm_id": 1,
                    "motion_id": 1,
                    "program_id": 1,
                    "program": layout.program,
                    "version": layout.version,
                    "motion": layout.motion,
                    "command": layout.command,
                    "iteration": iteration,
                    "start": iso_utc(e.start_ms),
                    "end": iso_utc(e.end_ms),
                    "fault": next(iter(kinds)),
                    "joints": None,
                    "params": {"segment": e.segment, "labelled_rows": kinds, **info},
                    "logged": None,
                    "cause": None,
                }
            )
        runs.append(
            {
                "program_idx": boot_idx,
                "boot_idx": boot_idx,
                "program": layout.program,
                "version": layout.version,
                "program_id": 1,
                "pmis": len(boot),
                "faulty": faulty,
                "overloaded": any(f["boot_idx"] == boot_idx and f["fault"] == "overload" for f in faults),
            }
        )
    n_boots, one = len(boots), int(bool(boots))
    device = {
        "device": layout.device,
        "style": "A",
        "shape": "frame",
        "tick_unit_ms": layout.tick_ms,
        "timezone": "UTC",
        "counts": {
            "boot_idx": n_boots,
            "program_id": one,
            "program_idx": n_boots,
            "motion_id": one,
            "motion_idx": pmi,
            "pm_id": one,
            "pm_idx": n_boots,
            "pmi_idx": pmi,
        },
        "problems": {"orphan_end": 0, "truncated_boot": 0, "truncated_program": 0, "truncated_motion": 0},
        "program_runs": runs,
        "faults": faults,
        "executions": executions,
    }
    return {
        "schema": TRUTH_SCHEMA,
        "generator": {**generator, "version": __version__, "import": report.as_dict()},
        "devices": [device],
    }


def _notes(recording: Recording, boots: list[list[Execution]], report: ImportReport) -> None:
    """Note every new boot (a long pause) and every segment value seen again (a counter that went back)."""
    for b, (previous, boot) in enumerate(zip(boots, boots[1:]), start=2):
        pause = boot[0].start_ms - previous[-1].end_ms
        report.notes.append(
            f"line {recording.lines[boot[0].first]}: a pause of {pause / 60000:.1f} min in the recording; boot {b} starts"
        )
    for b, boot in enumerate(boots, start=1):
        seen: set[str] = set()
        repeats = []
        for e in boot:
            if e.segment in seen:
                repeats.append(e)
            seen.add(e.segment)
        if repeats:
            report.notes.append(
                f"boot {b}: {len(repeats)} executions repeat a segment value seen earlier in the boot (the counter went back; "
                f"first at line {recording.lines[repeats[0].first]}, {repeats[0].segment!r}); each is an execution of its own"
            )


def convert(
    recording: Recording,
    report: ImportReport,
    outdir: Path,
    layout: Layout,
    gap_ms: int,
    period_ms: int,
    generator: dict[str, Any],
) -> ImportResult:
    """Cut ``recording`` into boots of executions, write the logs and truth file into ``outdir``."""
    if len(recording) == 0:
        raise PmwatchError(f"{report.source}: no usable rows")
    executions = executions_by_boot(recording, gap_ms, period_ms)
    _notes(recording, executions, report)
    truth = truth_document(recording, executions, layout, generator, report)
    write_logs(outdir, recording, executions, layout, truth)
    return ImportResult(outdir, recording, executions, truth, report)
