"""The paper's Table 2: the anomaly rate per program (name and version) × joint × parameter.

A cell's rate is the share of the program's executions (PMIs) with a sample on that channel that
the detector flags on it; every cell with executions is listed, zeros included. The overall rate
is the share of all executions with a sample flagged on any channel (the paper's 5.01 %). The
pose channels are not in the table: the paper's table is per joint. It needs no truth file.
"""

from __future__ import annotations

import csv
import io
from collections import defaultdict
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.channels import POSE_JOINT
from pmwatch.tables import SCHEMAS

#: the columns of a table row, in order (CSV header)
COLUMNS = ("device", "program", "version", "joint", "parameter", "pmis", "anomalous", "rate")


def _program_of_pmi(store: Any) -> tuple[dict[int, int], dict[int, tuple[str, str]]]:
    pmis = store.read("pmis", SCHEMAS["pmis"], columns=["pmi_idx", "program_id"])
    programs = store.read("programs", SCHEMAS["programs"], columns=["program_id", "name", "version"])
    names = {r["program_id"]: (r["name"], r["version"]) for r in programs.to_pylist()}
    return dict(zip(pmis["pmi_idx"].to_pylist(), pmis["program_id"].to_pylist())), names


def device_rates(device: str, store: Any, anomalies: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The table's rows for one device and its overall figures, from the store's index and
    features and the detector's current ``anomalies`` (one record per PMI and channel)."""
    program_of, names = _program_of_pmi(store)
    features = store.read("features", SCHEMAS["features"], columns=["pmi_idx", "joint", "parameter", "count"])
    seen = np.asarray(features["count"].to_numpy(zero_copy_only=False)) > 0
    sampled = features.filter(pa.array(seen))
    judged: dict[tuple[int, int, str], set[int]] = defaultdict(set)
    with_samples: set[int] = set()
    for pmi, joint, parameter in zip(
        sampled["pmi_idx"].to_pylist(), sampled["joint"].to_pylist(), sampled["parameter"].to_pylist()
    ):
        with_samples.add(pmi)
        if joint != POSE_JOINT and pmi in program_of:
            judged[(program_of[pmi], joint, parameter)].add(pmi)
    flagged: dict[tuple[int, int, str], set[int]] = defaultdict(set)
    anomalous_pmis: set[int] = set()
    for a in anomalies:
        pmi, joint = a.get("pmi_idx"), a.get("joint")
        if pmi is None or joint is None or pmi not in with_samples:
            continue
        anomalous_pmis.add(pmi)
        if joint != POSE_JOINT:
            flagged[(program_of[pmi], joint, a["parameter"])].add(pmi)
    rows = []
    for (program_id, joint, parameter), pmis in sorted(judged.items(), key=lambda kv: (names.get(kv[0][0], ("", "")), kv[0])):
        name, version = names.get(program_id, ("", ""))
        n = len(flagged[(program_id, joint, parameter)] & pmis)
        rows.append(
            {
                "device": device,
                "program": name,
                "version": version,
                "joint": joint,
                "parameter": parameter,
                "pmis": len(pmis),
                "anomalous": n,
                "rate": n / len(pmis),
            }
        )
    overall = {
        "device": device,
        "pmis": len(with_samples),
        "anomalous": len(anomalous_pmis),
        "rate": len(anomalous_pmis) / len(with_samples) if with_samples else None,
    }
    return rows, overall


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
