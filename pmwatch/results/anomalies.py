"""What detection found, settled and in memory together: anomalies, variances, scores, intervals.

Settled groups left their rows (``DetectionEngine.settled``); the groups in memory have their
verdicts. These functions put the two together, settled first, as every output shows them.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.records import anomaly_records, anomaly_rows, finite, variance_rows, why
from pmwatch.lifecycle import FINAL, PROVISIONAL
from pmwatch.tables import rows_to_table, table_rows
from pmwatch.timebase import iso_utc

#: a row of the ``anomalies`` table and, for a combined verdict's, its reasons
Found = tuple[dict[str, Any], list[dict[str, Any]] | None]


@dataclass(frozen=True)
class Anomaly:
    """One anomaly record (see :func:`pmwatch.detect.records.anomaly_records`) and whether its
    verdict is final: ``settled`` (its group settled, or a stream detector's interval, which is
    never judged again) or still open to change, and ``run_open`` (its program run has not
    ended: more executions may join its PM group)."""

    record: dict[str, Any]
    settled: bool
    run_open: bool

    @property
    def provisional(self) -> bool:
        """Its verdict can still change (its group has not settled)."""
        return not self.settled


def settled_anomalies(engine: DetectionEngine, detectors: set[str] | None = None) -> list[Found]:
    """The anomalies settled groups left (of ``detectors`` only, if given), with their reasons."""
    table = engine.settled["anomalies"].table()
    if detectors is not None:
        table = table.filter(pc.is_in(table["detector"], value_set=pa.array(sorted(detectors), pa.string())))
    return settled_anomalies_of(table)


def settled_anomalies_of(table: pa.Table) -> list[Found]:
    """Rows of a ``settled_anomalies`` table: (the anomalies row, its reasons or None)."""
    out: list[Found] = []
    for row in table_rows(table):
        reasons = row.pop("reasons")
        out.append((row, None if reasons is None else json.loads(reasons)))
    return out


def anomalies_now(engine: DetectionEngine, before_ms: int, after_ms: int, detectors: set[str] | None = None) -> list[Anomaly]:
    """Every anomaly of ``detectors`` (all when None), settled groups' first, then those of the
    groups in memory, then the stream detectors' intervals in time order, each with whether its
    verdict can still change."""
    settled = settled_anomalies(engine, detectors)
    live = [(row, why(engine, row)) for row in anomaly_rows(engine, sorted(engine.groups), detectors)]
    records = anomaly_records(engine, settled + live, before_ms, after_ms)
    out = [Anomaly(dict(r, state=FINAL), True, False) for r in records[: len(settled)]]
    out += [
        Anomaly(dict(r, state=PROVISIONAL), False, r["program_idx"] not in engine.closed_runs) for r in records[len(settled) :]
    ]
    tick = engine.tick_ms
    for i in intervals(engine, detectors):
        record = {
            "device": engine.device,
            "detector": i["detector"],
            "joint": i["joint"],
            "parameter": i["parameter"],
            "score": i["score"],
            "start": iso_utc(i["start_ms"]),
            "end": iso_utc(i["end_ms"]),
            "start_ms": i["start_ms"],
            "end_ms": i["end_ms"],
            "start_tick": i["start_ms"] // tick,
            "end_tick": i["end_ms"] // tick,
            "state": FINAL,
        }
        out.append(Anomaly(record, True, False))
    return out


def intervals(engine: DetectionEngine, detectors: set[str] | None = None) -> list[dict[str, Any]]:
    """The stream detectors' intervals (of ``detectors`` only, if given) as rows, times in ms, in
    time order: the order they were found in depends on where the reads of the logs ended."""
    if detectors is not None and not detectors & engine.stream_state.keys():
        return []  # (without reading them)
    if detectors is None:
        rows = engine.intervals.rows()
    else:
        table = engine.intervals.table()
        rows = table_rows(table.filter(pc.is_in(table["detector"], value_set=pa.array(sorted(detectors), pa.string()))))
    return sorted(rows, key=lambda r: (r["start_ms"], r["end_ms"], r["detector"], r["joint"], r["parameter"]))


def anomaly_table(engine: DetectionEngine) -> pa.Table:
    """The ``anomalies`` table: the rows settled groups left, then those of the groups in memory."""
    settled = engine.settled["anomalies"].table().drop_columns(["reasons"])
    live = rows_to_table("anomalies", engine.device, anomaly_rows(engine, sorted(engine.groups)))
    return pa.concat_tables([settled, live])


def variance_table(engine: DetectionEngine) -> pa.Table:
    """The ``pm_variance`` table: settled PM_idx first, then those in memory."""
    live = rows_to_table("pm_variance", engine.device, variance_rows(engine, sorted(engine.groups)))
    return pa.concat_tables([engine.settled["variance"].table(), live])


def variance_texts(engine: DetectionEngine, stored: pa.Table, table: pa.Table) -> pa.ChunkedArray:
    """The report texts of ``table``'s rows (a :func:`variance_table`) that ``stored``, the
    store's ``settled_variance`` table, holds; null for the rest (the groups in memory, rows
    settled since the last commit), and for all if the store does not hold them in this order."""
    unknown = pa.chunked_array([pa.nulls(table.num_rows, pa.string())])
    if "json" not in stored.column_names:
        return unknown  # written before texts were kept
    ours = pc.is_in(stored["program_idx"], value_set=pa.array(sorted(engine.settled_runs), pa.int32()))
    if pc.all(ours).as_py() is False:
        stored = stored.filter(ours)  # as the engine took them at its load (all, but after a crash)
    n = stored.num_rows
    if n > table.num_rows or any(not stored[k].equals(table[k].slice(0, n)) for k in ("pm_idx", "joint", "parameter")):
        return unknown
    return pa.chunked_array([*stored["json"].chunks, pa.nulls(table.num_rows - n, pa.string())], pa.string())


def score_records(engine: DetectionEngine) -> list[dict[str, Any]]:
    """Every judged PMI's score and verdict per detector (higher score: more anomalous)."""
    out = []
    for (detector, pmi), (anomalous, score) in sorted(engine.verdicts.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        out.append(
            {
                "device": engine.device,
                "pmi_idx": pmi,
                "detector": detector,
                "score": None if score is None else finite(score),
                "anomalous": anomalous,
            }
        )
    return out
