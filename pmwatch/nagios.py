"""``--nagios``: a run's outcome as one Nagios plugin line, ``PMWATCH STATUS - text | perfdata``.

Performance data follow the plugin guidelines (``'label'=value[UOM];warn;crit;min;max``): new
anomalies (warning above 0), critical ones (critical above 0), current anomalies, the anomalies
reported earlier that this run cleared, executions
indexed, input problems and lag (seconds from the newest record to the end of the run), per
device when LOGDIR holds several.
"""

from __future__ import annotations

import re
from typing import Any

from pmwatch.channels import channel_label


def _label(name: str) -> str:
    return name if re.fullmatch(r"[A-Za-z0-9_.-]+", name) else "'" + name.replace("'", "") + "'"


def _perf(name: str, value: float | int | None, uom: str = "", warn: str = "", crit: str = "") -> str:
    shown = "U" if value is None else f"{value:.3f}".rstrip("0").rstrip(".") if isinstance(value, float) else str(value)
    return f"{_label(name)}={shown}{uom if value is not None else ''};{warn};{crit};0"


def _headline(a: dict[str, Any]) -> str:
    where = f"PMI {a['pmi_idx']} ({a['program']} {a['motion']})" if a.get("pmi_idx") is not None else f"interval at {a['start']}"
    channel = f" {channel_label(a['joint'], a['parameter'])}" if a.get("joint") is not None else ""
    return f"{where} on {a['device']}: {a['detector']}{channel}"


def status_line(doc: dict[str, Any]) -> str:
    """The one line for an envelope of :mod:`pmwatch.once`."""
    found, totals, devices = doc.get("anomalies", []), doc["totals"], doc["devices"]
    where = f"{len(devices)} devices" if len(devices) != 1 else f"device {devices[0]['device']}" if devices else "no device yet"
    if found:
        first = next((a for a in found if a["severity"] == "critical"), found[0])
        n = totals["reported"]
        noun = "anomaly" if n == 1 else "anomalies"
        found_text = f"new {noun}" if doc["selection"]["mode"] == "new" else f"{noun} reported"
        text = f"{n} {found_text} ({totals['critical']} critical) on {where}; first: {_headline(first)}"
    else:
        text = f"no new anomalies on {where}, {totals['current']} current"
        if doc["selection"]["mode"] != "new":
            text = text.replace("new anomalies", "anomalies reported", 1)
    if totals.get("cleared"):
        text += f"; {totals['cleared']} cleared"
    if doc.get("refused_files"):
        text += f"; input refused: {doc['refused_files'][0]}" + (
            f" and {len(doc['refused_files']) - 1} more" if len(doc["refused_files"]) > 1 else ""
        )
    problems = sum(sum(d["problems"].values()) for d in devices) + sum(doc["problems"].values())
    perf = [
        _perf("anomalies", totals["reported"], warn="0"),
        _perf("critical", totals["critical"], crit="0"),
        _perf("current", totals["current"]),
        _perf("cleared", totals.get("cleared", 0)),
        _perf("pmis", sum(d["counts"]["pmi_idx"] for d in devices), "c"),
        _perf("problems", problems, "c"),
        _perf("lag", max((d["lag_s"] for d in devices if d["lag_s"] is not None), default=None), "s"),
    ]
    if len(devices) > 1:
        for d in devices:
            perf.append(_perf(f"anomalies_{d['device']}", d["anomalies"]["reported"], warn="0"))
            perf.append(_perf(f"pmis_{d['device']}", d["counts"]["pmi_idx"], "c"))
    return f"PMWATCH {doc['status']} - {text.replace('|', '/')} | {' '.join(perf)}"
