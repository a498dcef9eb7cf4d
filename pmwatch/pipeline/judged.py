"""The ``judged`` table: the verdicts of the PM groups in memory at a commit, so that a restart
takes them over instead of judging those groups again (docs/store.md).

One row per array: of a group (``pm_idx``; ``detector`` empty) what its verdicts were made
from — ``executions`` and ``reference`` (PMI_idx), ``closed`` — and its E_PMI ``level`` (with
``level_ms``, for drift; see ``DetectionEngine._level``), and per detector its
``score``, ``anomalous``, each ``detail:NAME`` in order and, for a population detector, its
``measure``; rows with ``pm_idx`` -1 hold the population ``summary`` of a detector. Arrays are
kept as their bytes with their numpy dtype and shape: what is read back is exactly what was
judged. The checkpoint names the detectors and settings the table was made with; a restart with
others, or a table it cannot read, judges every group as before.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.detect.base import Verdicts
from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.takeover import Judged
from pmwatch.tables import SCHEMAS

SCHEMA = SCHEMAS["judged"]


class Unreadable(Exception):
    """The table does not hold what :func:`judged_table` writes."""


def judged_table(engine: DetectionEngine) -> pa.Table:
    """What :meth:`DetectionEngine.judged` returns, as rows of the ``judged`` table (a group with
    an array numpy cannot give as bytes, such as objects, is left out: it is judged again)."""
    summaries, judged = engine.judged()
    columns: dict[str, list[Any]] = {f.name: [] for f in SCHEMA}

    def add(rows: list[tuple[int, str, str, np.ndarray, float | None]]) -> None:
        for pm_idx, detector, array, values, cut in rows:
            columns["pm_idx"].append(pm_idx)
            columns["detector"].append(detector)
            columns["array"].append(array)
            columns["dtype"].append(values.dtype.str)
            columns["shape"].append(list(values.shape))
            columns["values"].append(values.tobytes())
            columns["cut"].append(cut)

    add([(-1, name, "summary", np.asarray(s), None) for name, s in summaries.items() if not np.asarray(s).dtype.hasobject])
    for g, j in judged.items():
        rows: list[tuple[int, str, str, np.ndarray, float | None]] = [
            (g, "", "executions", j.pmi_idx, None),
            (g, "", "reference", j.reference, None),
            (g, "", "closed", np.array(j.closed), None),
        ]
        if j.level is not None:
            rows += [(g, "", "level_ms", np.array(j.level[0], np.int64), None), (g, "", "level", np.asarray(j.level[1]), None)]
        for name, v in j.verdicts.items():
            rows.append((g, name, "score", np.asarray(v.score), None if v.cut is None else float(v.cut)))
            rows.append((g, name, "anomalous", np.asarray(v.anomalous), None))
            rows += [(g, name, f"detail:{k}", np.asarray(a), None) for k, a in v.details.items()]
        rows += [(g, name, "measure", np.asarray(m), None) for name, m in j.measures.items()]
        if not any(r[3].dtype.hasobject for r in rows):
            add(rows)
    n = len(columns["pm_idx"])
    columns["device"] = pa.DictionaryArray.from_arrays(pa.array(np.zeros(n, np.int8)), pa.array([engine.device]))
    return pa.Table.from_pydict(columns, schema=SCHEMA)


def read_judged(table: pa.Table) -> tuple[dict[str, np.ndarray], dict[int, Judged]]:
    """The summaries and groups of a ``judged`` table (see :meth:`DetectionEngine.take_judged`).

    Raises :class:`Unreadable` when the table is not what :func:`judged_table` wrote."""
    if not table.schema.equals(SCHEMA):
        raise Unreadable("another schema")
    values = table["values"].combine_chunks()
    _, starts, data = values.buffers()  # the bytes of every array, without a copy of each
    offsets = (
        np.frombuffer(starts, np.int64)[values.offset : values.offset + len(values) + 1].tolist() if starts is not None else [0]
    )
    data = np.frombuffer(data, np.uint8) if data is not None else np.empty(0, np.uint8)
    columns = table.select(["pm_idx", "detector", "array", "dtype", "shape", "cut"]).to_pydict()
    summaries: dict[str, np.ndarray] = {}
    parts: dict[int, dict[str, dict[str, Any]]] = {}  # per group, per detector ("" its own): arrays
    cuts: dict[tuple[int, str], float | None] = {}
    try:
        for at, (g, detector, array, dtype, shape, cut) in enumerate(zip(*columns.values())):
            a = data[offsets[at] : offsets[at + 1]].view(np.dtype(dtype)).reshape(shape).copy()
            if g == -1:
                summaries[detector] = a
            else:
                parts.setdefault(g, {}).setdefault(detector, {})[array] = a
                if array == "score":
                    cuts[g, detector] = cut
        groups = {}
        for g, part in parts.items():
            own = part.pop("")
            verdicts = {
                name: Verdicts(
                    a.pop("score"), a.pop("anomalous"), {k[7:]: v for k, v in a.items() if k.startswith("detail:")}, cuts[g, name]
                )
                for name, a in part.items()
            }
            groups[g] = Judged(
                bool(own["closed"]),
                own["executions"],
                own["reference"],
                verdicts,
                {name: a["measure"] for name, a in part.items() if "measure" in a},
                (int(own["level_ms"]), own["level"]) if "level" in own else None,
            )
    except (KeyError, TypeError, ValueError) as exc:
        raise Unreadable(f"{type(exc).__name__}: {exc}") from None
    return summaries, groups
