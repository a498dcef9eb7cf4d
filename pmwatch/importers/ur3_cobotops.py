"""UR3 CobotOps (UCI ML Repository 963, DOI 10.24432/C5J891; CC BY 4.0).

A UR3 running one pick-and-place program in a loop, sampled at about 1 Hz: ``;``-separated,
decimal comma. Mapping: one device, program ``PickAndPlace`` 1.0.0 with one motion, each run of
rows with the same ``cycle `` value one execution; ``Current_Jk``, ``Temperature_Jk`` (``_T0``
for joint 0) and ``Speed_Jk`` become joint k+1's ``current``, ``temperature`` and ``speed``;
``Tool_current`` the tool's ``current`` (``<Tool current=…/>``, channel pose/``tool.current``).
``Robot_ProtectiveStop`` and ``grip_lost`` are labels, written only to truth.json. Rows that
carry less than half of the values (the data set has 54 without values, 8 of them with a lone
``Current_J0`` of exactly ``1``) keep their time and cycle but not their values.
"""

from __future__ import annotations

from pathlib import Path

from pmwatch.importers.csvsource import Column, CsvSource, iso_ms, read_csv
from pmwatch.importers.model import ImportReport, ImportResult
from pmwatch.importers.writer import Layout, check_outdir, convert

GAP_MS = 10 * 60 * 1000
DATASET = {
    "name": "UR3 CobotOps",
    "repository": "UCI Machine Learning Repository, dataset 963",
    "doi": "10.24432/C5J891",
    "authors": "M. Tyrovolas, K. Aliev, D. Antonelli, C. Stylios",
    "license": "CC BY 4.0",
}


def _columns() -> tuple[Column, ...]:
    cols = []
    for j in range(6):
        cols.append(Column(f"Current_J{j}", j + 1, "current"))
        cols.append(Column("Temperature_T0" if j == 0 else f"Temperature_J{j}", j + 1, "temperature"))
        cols.append(Column(f"Speed_J{j}", j + 1, "speed"))
    cols.append(Column("Tool_current", 0, "tool.current"))
    return tuple(cols)


SOURCE = CsvSource(
    time_column="Timestamp",
    time=iso_ms,
    segment_column="cycle",
    columns=_columns(),
    labels=(("Robot_ProtectiveStop", "protective_stop"), ("grip_lost", "grip_lost")),
    delimiter=";",
    decimal=",",
    min_fraction=0.5,
)


def import_ur3_cobotops(csv_path: Path, outdir: Path, device: str = "1", gap_ms: int = GAP_MS) -> ImportResult:
    """Convert the UR3 CobotOps CSV into a pmwatch log directory with truth.json.

    A pause of more than ``gap_ms`` between rows starts a new boot (and program run). Raises
    :class:`~pmwatch.errors.PmwatchError` for a missing or foreign file and a non-empty ``outdir``.
    """
    check_outdir(outdir)
    report = ImportReport(str(csv_path))
    recording = read_csv(csv_path, SOURCE, report)
    layout = Layout(program="PickAndPlace", version="1.0.0", command="pickAndPlace()", device=device, tick_ms=1)
    generator = {
        "name": "pmwatch import ur3-cobotops",
        "options": {"source": Path(csv_path).name, "gap_ms": gap_ms, "device": device},
        "dataset": DATASET,
    }
    return convert(recording, report, outdir, layout, gap_ms, recording.sample_period_ms(), generator)
