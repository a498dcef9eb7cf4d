"""The paper's Table 2 from the store: the anomaly rate per program (name and version) × joint ×
parameter, zeros included, and the overall rate (formatted by :mod:`pmwatch.rates`).

A cell's rate is the share of the program's executions (PMIs) with a sample on that channel that
the detector flags on it. The overall rate is the share of all executions with a sample flagged
on any channel (the paper's 5.01 %). The pose channels are not in the table: the paper's table is
per joint.
"""

from __future__ import annotations

from collections import defaultdict
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.channels import POSE_JOINT
from pmwatch.store.device import DeviceStore
from pmwatch.tables import SCHEMAS


def _program_of_pmi(store: DeviceStore) -> tuple[dict[int, int], dict[int, tuple[str, str]]]:
    pmis = store.read("pmis", SCHEMAS["pmis"], columns=["pmi_idx", "program_id"])
    programs = store.read("programs", SCHEMAS["programs"], columns=["program_id", "name", "version"])
    names = {r["program_id"]: (r["name"], r["version"]) for r in programs.to_pylist()}
    return dict(zip(pmis["pmi_idx"].to_pylist(), pmis["program_id"].to_pylist())), names


def device_rates(device: str, store: DeviceStore, anomalies: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], dict[str, Any]]:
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
