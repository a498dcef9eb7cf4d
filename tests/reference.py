"""An independent reading of pmwatch's log formats with ElementTree, for tests only.

It shares no code with pmwatch's parser or indexer: it is the slow, obvious implementation that
the fast one is checked against.
"""

from __future__ import annotations

import gzip
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np


def open_xml(path: Path) -> ET.Element:
    data = gzip.decompress(path.read_bytes()) if path.suffix == ".gz" else path.read_bytes()
    return ET.fromstring(data)


def _text(record: ET.Element, tag: str) -> str:
    for child in record:
        if child.tag.lower() == tag.lower():
            return (child.text or "").strip()
    raise KeyError(tag)


def _ms(text: str) -> int:
    moment = datetime.strptime(text, "%Y-%m-%d %H:%M:%S.%f").replace(tzinfo=UTC)
    return int(round(moment.timestamp() * 1000))


@dataclass
class Op:
    t_ms: int
    level: str
    identifier: str
    message: str


def operation_records(paths: list[Path]) -> list[Op]:
    out = []
    for path in paths:
        for rec in open_xml(path):
            out.append(
                Op(_ms(_text(rec, "DateTime")), _text(rec, "Level"), _text(rec, "Identifier").upper(), _text(rec, "Message"))
            )
    return out


def sensing_samples(paths: list[Path]) -> dict[tuple[int, str], tuple[np.ndarray, np.ndarray]]:
    """(joint, parameter) → (times in ms, values); joint 0 is the pose."""
    columns: dict[tuple[int, str], tuple[list, list]] = {}
    for path in paths:
        root = open_xml(path)
        unit = {"10ms": 10, "1ms": 1}[root.get("tickUnit", "10ms")]
        for rec in root:
            if rec.tag == "Frame":
                t = int(rec.get("tick")) * unit
                for child in rec:
                    joint = int(child.get("id")) if child.tag == "Joint" else 0
                    for key, value in child.attrib.items():
                        if key == "id":
                            continue
                        ts, vs = columns.setdefault((joint, key), ([], []))
                        ts.append(t)
                        vs.append(float(value))
            else:
                t = int(_text(rec, "tickCount")) * unit
                ts, vs = columns.setdefault((int(_text(rec, "jointId")), _text(rec, "sensorId")), ([], []))
                ts.append(t)
                vs.append(float(_text(rec, "sensingValue")))
    return {k: (np.array(ts, dtype=np.int64), np.array(vs)) for k, (ts, vs) in columns.items()}


@dataclass
class Section:
    """A motion execution found by a plain reading of START/END records."""

    start_ms: int
    end_ms: int | None
    program: str
    version: str
    name: str
    command: str
    levels: set[str]


_A_PROGRAM_ON = re.compile(r"(\w+):ON")
_A_INFO = re.compile(r"programName=(\w+).*programVersion=([\w.]+)", re.S)
_A_MOTION = re.compile(r"(Motion\d+):(START|END|INFO)(?:, motion=(.*?\)))?", re.S)


def motion_sections(ops: list[Op], style: str) -> tuple[list[Section], int]:
    """Every motion START with its END (None when the power was lost), and the orphan ENDs."""
    sections: list[Section] = []
    orphans = 0
    program, version = "", ""
    open_motion: Section | None = None
    for op in ops:
        msg = op.message
        if op.identifier == "#BOOT" and msg.upper().endswith("ON"):
            open_motion = None
        elif op.identifier == "#PROGRAM":
            if style == "A":
                info = _A_INFO.search(msg)
                if info:
                    program, version = info.groups()
            elif msg.startswith("ON:"):
                body = msg[3:].strip()
                program, version = body.split("(")[0], body.split("ver_")[1]
        elif op.identifier == "#MOTION":
            if style == "A":
                name, what, command = _A_MOTION.match(msg).groups()
            else:
                what, _, command = msg.partition(":")
                command = command.strip()
                name = command.split("(")[0]
            if what == "START":
                open_motion = Section(op.t_ms, None, program, version, name, command or "", set())
                sections.append(open_motion)
            elif what == "INFO" and open_motion is not None:
                open_motion.command = command
            elif what == "END":
                if open_motion is None:
                    orphans += 1
                else:
                    open_motion.end_ms = op.t_ms
                    open_motion = None
        if open_motion is not None:
            open_motion.levels.add(op.level)
    return sections, orphans
