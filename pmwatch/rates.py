"""``pmwatch rates``: the paper's Table 2 as text, CSV or JSON (computed by :mod:`pmwatch.results.rates`).

Every cell with executions is listed, zeros included, and each device's overall rate. It needs
no truth file.
"""

from __future__ import annotations

import csv
import io
from typing import Any

#: the columns of a table row, in order (CSV header)
COLUMNS = ("device", "program", "version", "joint", "parameter", "pmis", "anomalous", "rate")


def text(detector: str, rows: list[dict[str, Any]], overall: list[dict[str, Any]]) -> str:
    """The table as the paper prints it: one line per program × channel, the overall rate last."""
    lines = [f"anomaly rate per program x joint x parameter ({detector}; the paper's Table 2)"]
    lines.append(
        f"{'device':8} {'program':24} {'version':10} {'joint':>5} {'parameter':12} {'PMIs':>7} {'anomalous':>9} {'rate':>8}"
    )
    for r in rows:
        lines.append(
            f"{r['device']:8} {r['program'][:24]:24} {r['version'][:10]:10} {r['joint']:>5} {r['parameter'][:12]:12} "
            f"{r['pmis']:>7} {r['anomalous']:>9} {100 * r['rate']:>7.2f}%"
        )
    for o in overall:
        rate = "-" if o["rate"] is None else f"{100 * o['rate']:.2f} %"
        lines.append(f"overall, device {o['device']}: {o['anomalous']} of {o['pmis']} executions anomalous, {rate}")
    return "\n".join(lines)


def to_csv(rows: list[dict[str, Any]], overall: list[dict[str, Any]]) -> str:
    """The rows as CSV with a header, then each device's overall rate as a row of program ``*``."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    writer.writerows({**o, "program": "*", "version": "", "joint": "", "parameter": ""} for o in overall)
    return out.getvalue()
