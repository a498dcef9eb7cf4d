"""`pmwatch export`: Hive-partitioned Parquet and CSV that DuckDB, polars, pandas and pyarrow read as
they are, and the DuckDB queries of docs/querying.md run on them."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import duckdb
import pandas as pd
import polars as pl
import pyarrow.dataset as ds
import pytest
from helpers import make_ingest

from pmwatch.errors import PmwatchError
from pmwatch.export import export
from pmwatch.sim import SimOptions, simulate

QUERIES = re.findall(r"```sql\n(.*?)```", (Path(__file__).parents[1] / "docs" / "querying.md").read_text(), re.S)


def _pmwatch(*args: object) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pmwatch", *map(str, args)], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    work = tmp_path_factory.mktemp("export")
    logs = work / "logs"
    common = dict(boots_per_day=(2, 2), runs_per_boot=(2, 2), iterations=(4, 5), fault_rate=0.08, power_loss_rate=0.0)
    simulate(logs / "r1", SimOptions(seed=41, device="r1", style="A", **common))
    simulate(logs / "r2", SimOptions(seed=42, device="r2", style="B", days=2, **common))
    store = work / "store"
    run = _pmwatch("export", logs, work / "export", "--store", store)
    assert run.returncode == 0, run.stderr
    once = _pmwatch(logs, "--once", "--json", "--all", "--all-detectors", "--store", store)
    rates = _pmwatch("rates", logs, "--json", "--store", store)
    return work, logs, store, json.loads(once.stdout), json.loads(rates.stdout)


def _sql(work: Path, query: str, monkeypatch) -> list[dict]:
    monkeypatch.chdir(work)
    rel = duckdb.sql(query)
    return [dict(zip(rel.columns, row)) for row in rel.fetchall()]


def test_export_is_partitioned_by_device_and_date(exported):
    work, _, _, doc, _ = exported
    out = work / "export"
    marker = json.loads((out / "pmwatch-export.json").read_text())
    assert marker["format"] == "parquet" and marker["rows"]["pmis"] == sum(d["counts"]["pmi_idx"] for d in doc["devices"])
    folders = {p.relative_to(out / "pmis").parts[:2] for p in (out / "pmis").glob("*/*/*.parquet")}
    assert folders == {("device=r1", "date=2020-05-19"), ("device=r2", "date=2020-05-19"), ("device=r2", "date=2020-05-20")}
    for name in (
        "pmis",
        "features",
        "anomalies",
        "pm_variance",
        "events",
        "faults",
        "fault_records",
        "fault_samples",
        "program_runs",
    ):
        assert list((out / name).glob("device=*/date=*/part-0.parquet")), name
    # the same files in the tools users have
    pmis = pl.read_parquet(out / "pmis" / "**" / "*.parquet", hive_partitioning=True)
    assert pmis.height == marker["rows"]["pmis"] and {"device", "date", "program", "command", "pmi_idx"} <= set(pmis.columns)
    frame = pd.read_parquet(out / "anomalies")
    assert len(frame) == marker["rows"]["anomalies"] and set(frame["device"].astype(str)) <= {"r1", "r2"}
    table = ds.dataset(out / "features", format="parquet", partitioning="hive").to_table()
    assert table.num_rows == marker["rows"]["features"] and "profile" in table.column_names
    verdicts = {(a["device"], a["pmi_idx"]) for a in doc["anomalies"] if a["detector"] == "verdict"}
    stored = duckdb.sql(
        f"select distinct device, pmi_idx from read_parquet('{out}/anomalies/*/*/*.parquet', hive_partitioning = true) "
        "where detector = 'verdict'"
    ).fetchall()
    assert set(stored) == verdicts


def test_csv_export_replaces_the_earlier_one_and_reads_back(exported):
    work, logs, store, doc, _ = exported
    out = work / "export-csv"
    for _ in range(2):  # the second export replaces the first
        run = _pmwatch("export", logs, out, "--format", "csv", "--store", store)
        assert run.returncode == 0, run.stderr
    assert not (out / ".pmwatch-export.partial").exists() and not list(work.glob(".export-csv*"))
    pmis = duckdb.sql(
        f"select device, count(*) from read_csv('{out}/pmis/*/*/*.csv', hive_partitioning = true) group by 1 order by 1"
    ).fetchall()
    assert pmis == [(d["device"], d["counts"]["pmi_idx"]) for d in doc["devices"]]
    features = pl.read_csv(next((out / "features").glob("*/*/*.csv")))
    assert "profile" not in features.columns and "mean" in features.columns
    (work / "other").mkdir()
    (work / "other" / "notes.txt").write_text("mine")
    inside = _pmwatch("export", logs, logs / "x", "--store", store)
    assert inside.returncode == 3 and "never writes there" in inside.stderr and not (logs / "x").exists()
    bad = _pmwatch("export", logs, out, "--format", "xlsx", "--store", store)
    assert bad.returncode == 3 and "Traceback" not in bad.stderr


def test_querying_docs_table_2_matches_pmwatch_rates(exported, monkeypatch):
    work, _, _, _, rates = exported
    assert len(QUERIES) == 3
    rows = _sql(work, QUERIES[0], monkeypatch)
    mine = {(r["device"], r["program"], r["joint"], r["parameter"]): (r["anomalous"], r["pmis"]) for r in rows}
    theirs = {
        (t["device"], f"{t['program']} {t['version']}", t["joint"], t["parameter"]): (t["anomalous"], t["pmis"])
        for t in rates["rates"]
    }
    assert mine == theirs
    assert any(a for a, _ in mine.values())


def test_querying_docs_anomalies_per_day_and_events_inside(exported, monkeypatch):
    work, _, _, doc, _ = exported
    per_day = _sql(work, QUERIES[1], monkeypatch)
    assert [(r["device"], str(r["date"])) for r in per_day] == [("r1", "2020-05-19"), ("r2", "2020-05-19"), ("r2", "2020-05-20")]
    assert sum(r["executions"] for r in per_day) == sum(d["counts"]["pmi_idx"] for d in doc["devices"])
    verdicts = [a for a in doc["anomalies"] if a["detector"] == "verdict"]
    assert sum(r["anomalous"] for r in per_day) == len(verdicts)
    inside = _sql(work, QUERIES[2], monkeypatch)
    expected = {
        (a["device"], a["pmi_idx"], e["message"])
        for a in verdicts
        for e in a["events"]
        if e["inside"] and e["level"] in ("WARN", "ERROR")
    }
    assert expected and {(r["device"], r["pmi_idx"], r["message"]) for r in inside} == expected


def _tree(root: Path) -> dict[str, bytes | None]:
    """Every path under ``root`` and its bytes (None for a folder)."""
    return {p.relative_to(root).as_posix(): None if p.is_dir() else p.read_bytes() for p in sorted(root.rglob("*"))}


def _manifest(out: Path) -> dict:
    return json.loads((out / "pmwatch-export.json").read_text())


def _exported_files(out: Path, mine: set[str]) -> set[str]:
    """The files under ``out`` that are not the user's (``mine``) nor the manifest."""
    return {n for n, data in _tree(out).items() if data is not None} - mine - {"pmwatch-export.json"}


def test_an_export_over_an_earlier_one_keeps_the_users_files_and_removes_its_stale_ones(exported, tmp_path):
    _, logs, store, _, _ = exported
    out = tmp_path / "out"
    assert _pmwatch("export", logs, out, "--store", store).returncode == 0
    mine = {"notes.txt": b"mine", "q/query.sql": b"select 1;", "pmis/README.txt": b"my notes on pmis"}
    for name, data in mine.items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_bytes(data)
    parquet = set(_manifest(out)["files"])
    assert parquet and all(n.endswith(".parquet") for n in parquet) and _exported_files(out, set(mine)) == parquet
    for fmt in ("csv", "parquet"):  # each export's files replace the other's: those left would be stale
        run = _pmwatch("export", logs, out, "--format", fmt, "--store", store)
        assert run.returncode == 0, run.stderr
        manifest = _manifest(out)
        assert manifest["complete"] and manifest["format"] == fmt and manifest["manifest"] == 1
        assert all(n.endswith(f".{fmt}") for n in manifest["files"]) and _exported_files(out, set(mine)) == set(manifest["files"])
        assert {n: (out / n).read_bytes() for n in mine} == mine
    assert set(_manifest(out)["files"]) == parquet and not (out / ".pmwatch-export.partial").exists()


def test_an_out_that_is_not_an_earlier_export_is_refused_and_left_as_it_was(exported, tmp_path):
    _, logs, store, _, _ = exported
    foreign = tmp_path / "foreign"
    (foreign / "sub").mkdir(parents=True)
    (foreign / "notes.txt").write_text("mine")
    (foreign / "sub" / "x.csv").write_text("1,2")
    earlier = tmp_path / "earlier"
    assert _pmwatch("export", logs, earlier, "--store", store).returncode == 0
    (tmp_path / "outside.txt").write_text("not the export's")
    damaged = {
        "{": "damaged",
        json.dumps({"manifest": 1, "files": ["../outside.txt"]}): "damaged",
        json.dumps({"manifest": 1, "files": ["/etc/hostname"]}): "damaged",
        json.dumps({"format": "parquet", "rows": {}}): "damaged",
        json.dumps({"manifest": 99, "files": []}): "written by a newer pmwatch",
    }
    cases = [(foreign, "is not an earlier pmwatch export")]
    for n, (text, reason) in enumerate(damaged.items()):
        out = tmp_path / f"damaged-{n}"
        shutil.copytree(earlier, out)
        (out / "pmwatch-export.json").write_text(text)
        cases.append((out, reason))
    a_file = tmp_path / "a-file"
    a_file.write_text("mine")
    cases.append((a_file, "is not a directory"))
    in_the_way = tmp_path / "in-the-way"  # a file of the user's where the new export would write one
    shutil.copytree(earlier, in_the_way)
    (in_the_way / "pmis" / "device=r1" / "date=2020-05-19" / "part-0.csv").write_text("mine")
    cases.append((in_the_way, "is in the way of the export"))
    for out, reason in cases:
        before = _tree(out) if out.is_dir() else out.read_bytes()
        run = _pmwatch("export", logs, out, "--format", "csv", "--store", store)
        assert run.returncode == 3 and reason in run.stderr and len(run.stderr.splitlines()) == 1, (out, run.stderr)
        assert (_tree(out) if out.is_dir() else out.read_bytes()) == before, out
    assert (tmp_path / "outside.txt").read_text() == "not the export's"


def test_a_failed_export_leaves_no_half_file_and_the_next_one_cleans_up(exported, tmp_path, monkeypatch):
    _, logs, store, _, _ = exported
    out = tmp_path / "out"
    assert _pmwatch("export", logs, out, "--store", store).returncode == 0
    (out / "notes.txt").write_text("mine")
    earlier = _tree(out)
    moved, replace = [], os.replace

    def replace_then_fail(source, target):  # the disk fills up after three of the new files are in place
        if Path(source).parent == out or out not in Path(target).parents:  # the manifest, and the rest of the world
            return replace(source, target)
        if len(moved) == 3:
            raise OSError(28, "No space left on device")
        replace(source, target)
        moved.append(Path(target).relative_to(out).as_posix())

    ingest = make_ingest(logs, store)
    try:
        ingest.run_once()
        monkeypatch.setattr(os, "replace", replace_then_fail)
        with pytest.raises(PmwatchError, match="cannot write the export .*No space left on device"):
            export(ingest, out, "csv")
    finally:
        ingest.close()
    monkeypatch.undo()
    now = _tree(out)
    assert not (out / ".pmwatch-export.partial").exists()
    # every file is the earlier export's as it was, or a new one whole; the manifest names them all
    assert {n: d for n, d in now.items() if n not in moved and n != "pmwatch-export.json"} == {
        n: d for n, d in earlier.items() if n != "pmwatch-export.json"
    }
    for name in moved:
        assert pd.read_csv(out / name).shape[0] > 0
    manifest = _manifest(out)
    assert not manifest["complete"] and _exported_files(out, {"notes.txt"}) <= set(manifest["files"])
    run = _pmwatch("export", logs, out, "--store", store)
    assert run.returncode == 0, run.stderr
    assert (
        _exported_files(out, {"notes.txt"})
        == set(_manifest(out)["files"])
        == set(json.loads(earlier["pmwatch-export.json"])["files"])
    )
    assert (out / "notes.txt").read_text() == "mine"
