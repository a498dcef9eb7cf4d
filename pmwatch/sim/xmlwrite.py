"""Formatting of operation and sensing records as the controller writes them (see docs/formats.md)."""

from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

import numpy as np

from pmwatch.sim.scenario import OpRecord
from pmwatch.sim.sensing import JOINT_PARAMETERS, POSE_PARAMETERS
from pmwatch.timebase import format_datetime_ms

XML_DECLARATION = '<?xml version="1.0" encoding="UTF-8"?>\n'
_OP_TAGS = ("DataFrame", "DateTime", "Level", "Identifier", "Message")
_UNITS = {"angle": "rad", "current": "A", "voltage": "V", "temperature": "degC"}
_JOINT_FORMATS = ("%.5f", "%.4f", "%.3f", "%.4f")
_POSE_FORMATS = ("%.6f", "%.6f", "%.6f", "%.5f", "%.5f", "%.5f")


def operation_header(device: str) -> str:
    return f"{XML_DECLARATION}<OperationData device={quoteattr(device)}>\n"


def operation_footer() -> str:
    return "</OperationData>\n"


def sensing_header(device: str, tick_unit_ms: int) -> str:
    return f'{XML_DECLARATION}<SensingData device={quoteattr(device)} tickUnit="{tick_unit_ms}ms">\n'


def sensing_footer() -> str:
    return "</SensingData>\n"


def operation_record(record: OpRecord, tz, odd_case: int = -1) -> str:
    """One ``DataFrame`` record; ``odd_case`` >= 0 writes that tag in lower case (a quirk)."""
    tags = [t.lower() if i == odd_case else t for i, t in enumerate(_OP_TAGS)]
    return (
        f"  <{tags[0]}>\n"
        f"    <{tags[1]}>{format_datetime_ms(record.t_ms, tz)}</{tags[1]}>\n"
        f"    <{tags[2]}>{record.level}</{tags[2]}>\n"
        f"    <{tags[3]}>{escape(record.identifier)}</{tags[3]}>\n"
        f"    <{tags[4]}>{escape(record.message)}</{tags[4]}>\n"
        f"  </{tags[0]}>\n"
    )


def _frame_template() -> str:
    parts = ['  <Frame tick="%d">\n']
    for j in range(1, 7):
        attrs = " ".join(f'{p}="{f}"' for p, f in zip(JOINT_PARAMETERS, _JOINT_FORMATS))
        parts.append(f'    <Joint id="{j}" {attrs}/>\n')
    attrs = " ".join(f'{p}="{f}"' for p, f in zip(POSE_PARAMETERS, _POSE_FORMATS))
    parts.append(f"    <Pose {attrs}/>\n  </Frame>\n")
    return "".join(parts)


_FRAME = _frame_template()


def _frame_with_gaps(tick: int, row: list[float]) -> str:
    out = [f'  <Frame tick="{tick}">\n']
    for j in range(6):
        attrs = [f'id="{j + 1}"']
        for k, (p, f) in enumerate(zip(JOINT_PARAMETERS, _JOINT_FORMATS)):
            v = row[4 * j + k]
            if v == v:
                attrs.append(f'{p}="{f % v}"')
        out.append(f"    <Joint {' '.join(attrs)}/>\n")
    attrs = [
        f'{p}="{f % row[24 + k]}"' for k, (p, f) in enumerate(zip(POSE_PARAMETERS, _POSE_FORMATS)) if row[24 + k] == row[24 + k]
    ]
    out.append(f"    <Pose {' '.join(attrs)}/>\n  </Frame>\n")
    return "".join(out)


def frames(ticks: np.ndarray, values: np.ndarray) -> str:
    """Frame-shape records for ``ticks`` (n,) and ``values`` (n, 30); NaN values are left out."""
    gaps = np.isnan(values).any(axis=1)
    rows = values.tolist()
    tick_list = ticks.tolist()
    out = []
    for tick, row, gap in zip(tick_list, rows, gaps.tolist()):
        out.append(_frame_with_gaps(tick, row) if gap else _FRAME % (tick, *row))
    return "".join(out)


def _value_templates(device: str) -> list[str]:
    dev = escape(device)
    out = []
    for j in range(1, 7):
        for p, f in zip(JOINT_PARAMETERS, _JOINT_FORMATS):
            out.append(
                f"  <DataFrame><tickCount>%d</tickCount><deviceId>{dev}</deviceId><jointId>{j}</jointId>"
                f"<sensorId>{p}</sensorId><unit>{_UNITS[p]}</unit><sensingValue>{f}</sensingValue></DataFrame>\n"
            )
    for p, f in zip(POSE_PARAMETERS, _POSE_FORMATS):
        unit = "m" if p in ("x", "y", "z") else "rad"
        out.append(
            f"  <DataFrame><tickCount>%d</tickCount><deviceId>{dev}</deviceId><jointId>0</jointId>"
            f"<sensorId>{p}</sensorId><unit>{unit}</unit><sensingValue>{f}</sensingValue></DataFrame>\n"
        )
    return out


def value_records(device: str, ticks: np.ndarray, values: np.ndarray) -> str:
    """Value-shape records (one value each, the paper's Table 1); NaN values are left out."""
    templates = _value_templates(device)
    out = []
    for tick, row in zip(ticks.tolist(), values.tolist()):
        for template, v in zip(templates, row):
            if v == v:
                out.append(template % (tick, v))
    return "".join(out)
