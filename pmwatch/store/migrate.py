"""Stores written by an older schema, brought up to this one when they are opened.

Schema 1 kept the anomalies and variance rows of settled PM_idx as JSON documents, one per row
of the ``settled`` table, and did not note which PMI_idx each ``features`` segment holds. Schema 2
keeps those rows columnar (tables ``settled_anomalies`` and ``settled_variance``) and notes the
PMI range of each features segment, so that a restart reads only what it needs. The migration
stages its tables like any other rows: they become part of the store at the next commit (until
then, a crash leaves the store as it was, and the next start migrates again).
"""

from __future__ import annotations

import json
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc

from pmwatch.store.device import DeviceStore
from pmwatch.tables import SCHEMAS, rows_to_table, settled_variance_table


def migrate(store: DeviceStore, schema: int) -> list[str]:
    """Bring a device store of ``schema`` up to the current one; return notes of what was done."""
    if schema >= 2:
        return []
    _features_ranges(store)
    moved = _settled_columnar(store)
    return [f"store schema {schema} migrated to 2: {moved} settled anomaly and variance rows made columnar"]


def _features_ranges(store: DeviceStore) -> None:
    """Note the PMI_idx range of every features segment (read from its ``pmi_idx`` column)."""
    for entry in store.manifest.get("features", []):
        if "min_pmi" not in entry:
            pmi = store.read_segment("features", entry, ["pmi_idx"]).column("pmi_idx")
            bounds = pc.min_max(pmi).as_py()
            entry.update(
                min_pmi=bounds["min"] if bounds["min"] is not None else 0,
                max_pmi=bounds["max"] if bounds["max"] is not None else -1,
            )


def _settled_columnar(store: DeviceStore) -> int:
    """Move the JSON anomaly and variance rows of the ``settled`` table to their own tables."""
    if not store.segments("settled"):
        return 0
    old = store.read("settled")
    kind = old["kind"]
    anomalies, variance = [], []
    for k, doc in zip(kind.to_pylist(), old["doc"].to_pylist()):
        if k == "anomaly":
            entry: dict[str, Any] = json.loads(doc)
            reasons = entry["reasons"]
            anomalies.append(dict(entry["row"], reasons=None if reasons is None else json.dumps(reasons)))
        elif k == "variance":
            variance.append(json.loads(doc))
    numbers = old.filter(pc.invert(pc.is_in(kind, value_set=pa.array(["anomaly", "variance"])))).select(SCHEMAS["settled"].names)
    store.stage("settled", numbers.cast(SCHEMAS["settled"]), replace=True)
    store.stage("settled_anomalies", rows_to_table("settled_anomalies", store.device, anomalies))
    store.stage("settled_variance", settled_variance_table(store.device, variance))
    return len(anomalies) + len(variance)
