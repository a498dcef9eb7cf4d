"""Restarts read what settled runs left as columnar tables, only the feature segments they need,
and a store of schema 1 (settled rows as JSON) is migrated: the documents stay the same."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
from faultkit import differences, store_content
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmwatch.arrow_json import TableRows, row_texts
from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.pipeline import Ingest, restoring
from pmwatch.report import summary, to_json
from pmwatch.sim import SimOptions, simulate
from pmwatch.store import Store
from pmwatch.store.device import DeviceStore
from pmwatch.store.integrity import signed_json
from pmwatch.store.segments import seal_table
from pmwatch.tables import SCHEMAS, RowLog, rows_to_table, table_rows

AFTER = 2
_V1_SETTLED = pa.schema([*SCHEMAS["settled"], pa.field("doc", pa.string())])


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("runs")
    simulate(
        out,
        SimOptions(seed=23, boots_per_day=(4, 4), runs_per_boot=(3, 3), iterations=(3, 3), fault_rate=0.08, power_loss_rate=0.0),
    )
    return out


def _ingest(logdir: Path, store: Path) -> Ingest:
    config = load_config(
        Path("/dev/null"), {"detection.settle_after_runs": AFTER, "ingest.commit_bytes": 1 << 20, "ingest.chunk_bytes": 1 << 18}
    )
    return Ingest(logdir, Store(store, logdir), config, build_detectors(config, None, None))


def _document(ingest: Ingest) -> dict:
    """What ``--once --json --all`` reports (every detector), without what a restart does not repeat."""
    doc = summary(ingest, all_anomalies=True)
    doc.pop("store")
    for d in doc["devices"]:
        d.pop("read_bytes"), d.pop("recovery"), d.pop("messages")  # problem messages are not kept across a restart
    return json.loads(to_json(doc))


def _once(logdir: Path, store: Path) -> dict:
    ingest = _ingest(logdir, store)
    try:
        ingest.run_once()
        return _document(ingest)
    finally:
        ingest.close()


@pytest.fixture(scope="module")
def first(logs, tmp_path_factory) -> tuple[Path, dict]:
    """The first run; its features segments are not compacted, so that a restart has several to
    choose from (how many compaction leaves depends on the number of commits)."""
    store = tmp_path_factory.mktemp("first") / "store"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("pmwatch.store.device.COMPACT_AFTER", 1 << 30)
        return store, _once(logs, store)


def test_a_restart_reports_what_the_first_run_did(logs, first, tmp_path):
    store, doc = first
    assert doc["anomalies"] and doc["pm_variance"] and any(a["detector"] == "static_window" for a in doc["anomalies"])
    again = _ingest(logs, store)
    try:
        again.run_once()
        assert again.pipelines["1"].read_bytes == 0 and _document(again) == doc
    finally:
        again.close()


def test_features_segments_know_their_executions_and_a_restart_reads_only_those_it_needs_when_it_needs_them(
    logs, first, monkeypatch
):
    store, _ = first
    entries = DeviceStore(store, "1")
    entries.load()
    features = entries.manifest["features"]
    assert len(features) > 1 and all(e["min_pmi"] <= e["max_pmi"] for e in features)
    read: list[str] = []
    real = DeviceStore.read

    def spy(self, table, schema=None, where=None, **options):
        if table == "features":
            read.extend(e["name"] for e in self.segments(table) if where is None or where(e))
        return real(self, table, schema, where, **options)

    monkeypatch.setattr(DeviceStore, "read", spy)
    again = _ingest(logs, store)
    try:
        engine = again.pipelines["1"].engine
        assert read == []  # the verdicts saved at the last commit need none
        engine._fill()
        held = {e.row["pmi_idx"] for executions, _ in engine.references.by_pm_id.values() for e in executions}
        needed = {e["name"] for e in features if any(e["min_pmi"] <= p <= e["max_pmi"] for p in held)}
        assert set(read) == needed
        read.clear()
        newest = features[-1]
        got = restoring.features_of(again.pipelines["1"], np.array([newest["max_pmi"]]))
        assert read == [newest["name"]] and set(got["pmi_idx"].to_pylist()) == {newest["max_pmi"]}
    finally:
        again.close()


def test_a_restart_writes_the_variance_rows_of_settled_pm_idx_from_their_kept_text(logs, first, tmp_path):
    """Settled PM_idx keep each variance row's report text in the store; a report writes them as
    they are, the same text as formatting every row again, and formats only the rest."""
    again = _ingest(logs, first[0])
    try:
        again.run_once()
        rows = summary(again)["pm_variance"]
    finally:
        again.close()
    known = rows.texts.combine_chunks()
    settled = len(again.pipelines["1"].engine.settled["variance"])
    assert 0 < known.null_count < len(rows) and len(rows) - known.null_count == settled
    assert known.drop_null().equals(row_texts(rows.table.filter(known.is_valid())))
    assert rows.json_text(",\n") == TableRows(rows.table).json_text(",\n")


def _downgrade(store: Path) -> None:
    """Rewrite a device store as schema 1 wrote it: settled anomalies and variances as JSON
    documents in the ``settled`` table, features segments without their PMI range."""
    device = DeviceStore(store, "1")
    device.load()
    newest = sorted((device.dir / "checkpoints").glob("*.json"))[-1]
    checkpoint = json.loads(newest.read_text())
    docs = []
    for kind, name in (("anomaly", "settled_anomalies"), ("variance", "settled_variance")):
        for row in table_rows(
            device.read(name, SCHEMAS[name]).select(SCHEMAS["pm_variance" if kind == "variance" else name].names)
        ):
            if kind == "anomaly":
                reasons = row.pop("reasons")
                row = {"row": row, "reasons": None if reasons is None else json.loads(reasons)}
            docs.append(
                {
                    "kind": kind,
                    "pm_idx": row.get("pm_idx", row.get("row", {}).get("pm_idx")),
                    "pm_id": row.get("pm_id", row.get("row", {}).get("pm_id")),
                    "program_idx": row.get("program_idx", row.get("row", {}).get("program_idx")),
                    "doc": json.dumps(row),
                }
            )
    numbers = device.read("settled", SCHEMAS["settled"])
    numbers = numbers.append_column("doc", pa.array([""] * numbers.num_rows, pa.string()))
    extra = pa.table(
        {
            f.name: pa.array(
                [d.get(f.name, 0 if f.name in ("time_ms", "width") else [] if f.name == "values" else "1") for d in docs], f.type
            )
            for f in _V1_SETTLED
        }
    ).cast(_V1_SETTLED)
    name = f"{checkpoint['seq']:08d}-9999.arrow"
    entry = seal_table(device.dir / "settled" / name, pa.concat_tables([numbers.cast(_V1_SETTLED), extra]), "zstd")
    entry.update(name=name, seq=checkpoint["seq"], rows=numbers.num_rows + extra.num_rows)
    segments = checkpoint["segments"]
    segments["settled"] = [entry]
    for table in ("settled_anomalies", "settled_variance"):
        segments.pop(table, None)
    for e in segments["features"]:
        e.pop("min_pmi"), e.pop("max_pmi")
    checkpoint["store_schema"] = 1
    checkpoint.pop("checksum")  # as an earlier pmwatch wrote it: without one
    newest.write_text(json.dumps(checkpoint))


def test_a_schema_1_store_is_migrated_and_reports_the_same(logs, first, tmp_path):
    import shutil

    store = tmp_path / "store"
    shutil.copytree(first[0], store)
    _downgrade(store)
    opened = _ingest(logs, store)
    try:
        assert any("migrated to 2" in n for n in opened.pipelines["1"].notes)
        opened.run_once()
        assert _document(opened) == first[1]
    finally:
        opened.close()
    device = DeviceStore(store, "1")
    checkpoint, _, _ = device.load()
    assert checkpoint["store_schema"] == 2 and "doc" not in device.read("settled").column_names
    assert all("min_pmi" in e for e in device.manifest["features"]) and device.manifest["settled_anomalies"]
    assert _once(logs, store) == first[1]


def test_row_log_keeps_rows_in_order_whatever_way_they_came():
    rows = [
        {"detector": "d", "joint": j % 7, "parameter": "angle", "start_ms": j, "end_ms": j + 5, "score": j / 3} for j in range(10)
    ]
    log = RowLog("intervals", "1", rows_to_table("intervals", "1", rows[:3]))
    log.extend(rows[3:5])
    log.add_table(rows_to_table("intervals", "1", rows[5:8]))
    log.extend(rows[8:])
    assert len(log) == 10 and log.rows() == rows and log.rows(9) == rows[9:] and log.rows(4) == rows[4:]
    assert table_rows(log.table()) == rows and log.rows(10) == []


def test_a_row_log_lets_stored_rows_go_and_reads_them_back_only_when_asked():
    rows = [
        {"detector": "d", "joint": j % 7, "parameter": "angle", "start_ms": j, "end_ms": j + 5, "score": j / 3} for j in range(12)
    ]
    stored: list[dict] = []
    reads = []

    def store() -> pa.Table:
        reads.append(len(stored))
        return rows_to_table("intervals", "1", stored)

    log = RowLog("intervals", "1")
    log.extend(rows[:4])
    stored.extend(rows[:4])  # a commit
    log.leave(store)
    log.extend(rows[4:7])
    assert len(log) == 7 and log.rows(4) == rows[4:7] and reads == []
    stored.extend(rows[4:7])  # the next commit, without letting go: the store holds more than was let go
    log.add_table(rows_to_table("intervals", "1", rows[7:9]))
    assert log.rows() == rows[:9] and reads == [7] and len(log) == 9
    assert log.rows(2) == rows[2:9] and reads == [7, 7]  # read for the call, not kept
    assert table_rows(log.in_memory()) == rows[4:9] and reads == [7, 7]
    stored.extend(rows[7:9])
    log.leave(store)
    log.leave(store)  # nothing in memory: nothing read
    log.extend(rows[9:])
    assert reads == [7, 7] and table_rows(log.table()) == rows and reads == [7, 7, 9]
    assert log.rows(1) == rows[1:] and reads == [7, 7, 9]  # kept by table()
    log.leave(store)
    stored.clear()  # a store that lost rows: said, not read as fewer
    with pytest.raises(ValueError, match="holds 0 rows of intervals, not the 12"):
        log.table()


def test_a_row_log_left_with_rows_to_keep_keeps_the_newest_as_a_copy():
    rows = [
        {"detector": "d", "joint": j % 7, "parameter": "angle", "start_ms": j, "end_ms": j + 5, "score": j / 3} for j in range(20)
    ]
    stored: list[dict] = []
    log = RowLog("intervals", "1", rows_to_table("intervals", "1", rows[:12]))
    log.extend(rows[12:15])
    stored.extend(rows[:15])
    log.leave(lambda: rows_to_table("intervals", "1", stored), keep=4)
    held = log.in_memory()
    assert table_rows(held) == rows[11:15] and len(log) == 15
    assert held["score"].chunks[0].buffers()[1].size < 12 * 8  # not a view of the table it was cut from
    log.extend(rows[15:])
    assert log.rows(13) == rows[13:] and table_rows(log.since(2)) == rows[2:] and table_rows(log.in_memory()) == rows[11:]
    stored.extend(rows[15:])
    log.leave(lambda: rows_to_table("intervals", "1", stored), keep=100)  # more than memory holds: all of it
    assert table_rows(log.in_memory()) == rows[11:] and table_rows(log.table()) == rows


def test_a_backlog_reads_back_the_rows_its_commits_let_go_as_they_were(logs, first, tmp_path, monkeypatch):
    """Each commit inside a --once backlog lets what settled runs left and the intervals go from
    memory; its last commit and the report read them back from the store, and report the same."""
    let_go: list[tuple[str, int, int]] = []  # (table, rows, rows still in memory after)
    leave = RowLog.leave

    def spy(self, stored, keep=0):
        rows = len(self)
        leave(self, stored, keep)
        let_go.append((self.name, rows, self._rows + len(self._pending)))

    monkeypatch.setattr(RowLog, "leave", spy)
    assert _once(logs, tmp_path / "store") == first[1]
    assert {name for name, rows, _ in let_go if rows} == {"settled_anomalies", "pm_variance", "intervals"}
    assert len(let_go) > 3 * 10 and all(kept == 0 for _, _, kept in let_go)  # at each of the backlog's commits
    monkeypatch.setattr(RowLog, "leave", lambda self, stored, keep=0: None)
    assert _once(logs, tmp_path / "kept") == first[1]


def test_fault_samples_sealed_as_they_gather_make_the_same_store(logs, first, tmp_path, monkeypatch):
    """Fault samples are sealed once enough of them wait, not only at a commit: the store holds
    the same rows, in more segments."""
    monkeypatch.setattr("pmwatch.pipeline.device.FAULT_FLUSH_SAMPLES", 0)
    store = tmp_path / "store"
    _once(logs, store)
    got, want = store_content(store), store_content(first[0])
    assert got == want, differences(got, want)
    device = DeviceStore(store, "1")
    device.load()
    segments = {e["seq"] for e in device.segments("fault_samples")}
    assert got["fault_samples"][0] > 0 and len(device.segments("fault_samples")) > len(segments)  # several in one commit


def test_a_row_log_of_many_small_tables_keeps_few_parts():
    """A part per settled run, with nothing asking for the table in between (a --once backlog),
    must not pile up thousands of small tables."""
    rows = [
        {"detector": "d", "joint": 1, "parameter": "angle", "start_ms": j, "end_ms": j + 5, "score": j / 3} for j in range(500)
    ]
    log = RowLog("intervals", "1")
    for j in range(0, 500, 2):
        log.add_table(rows_to_table("intervals", "1", rows[j : j + 2]))
        assert len(log._parts) <= RowLog.MAX_PARTS
    assert table_rows(log.table()) == rows


def test_the_json_document_reads_back_as_it_was(first):
    doc = {"a": [1, {"b": None, "c": [1.5, "x"]}], "d": {}, "e": [], "f": "é"}
    assert json.loads(to_json(doc)) == doc
    assert json.loads(to_json(first[1])) == first[1]


def test_rows_kept_as_a_table_are_written_as_json_writes_their_dictionaries():
    table = pa.table(
        {
            "device": pa.array(["1", 'é"', None]),
            "n": pa.array([1, None, -3], pa.int32()),
            "x": pa.array([0.1, float("nan"), float("-inf")]),
            "y": pa.array([1e-7, 2.5, None], pa.float32()),
            "ok": pa.array([True, False, None]),
            "k": pa.array(["a", "b", "a"]).dictionary_encode(),
        }
    )
    rows = TableRows(table)
    assert (
        rows.json_text(",\n") == ",\n".join(json.dumps(r) for r in table.to_pylist())
        and len(rows) == 3
        and rows[-1] == table.to_pylist()[2]
    )
    assert to_json({"a": rows, "b": TableRows(table.slice(0, 0))}) == to_json({"a": table.to_pylist(), "b": []})
    texts = [json.dumps(r) for r in table.to_pylist()]
    for known in ([texts[0], None, texts[2]], [None, None, None], texts):  # kept texts are written as they are
        for chunks in ([known], [known[:1], known[1:]]):
            kept = TableRows(table, pa.chunked_array([pa.array(c, pa.string()) for c in chunks], pa.string()))
            assert kept.json_text(",\n") == rows.json_text(",\n")


def test_once_json_on_a_restart_prints_the_same_document(logs, first):
    store, _ = first

    def run() -> subprocess.CompletedProcess:
        argv = [sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--all", "--store", str(store)]
        return subprocess.run(argv, capture_output=True, text=True, check=False)

    a, b = (json.loads(run().stdout) for _ in range(2))
    for doc in (a, b):
        for key in ("started", "finished"):
            doc.pop(key)
        for d in doc["devices"]:
            d.pop("lag_s")
    assert a == b and a["totals"]["current"] > 0


@pytest.fixture(scope="module")
def edited(tmp_path_factory) -> Path:
    """Programs edited often: many versions, so many PM_ids whose program has a newer version."""
    out = tmp_path_factory.mktemp("edited")
    simulate(
        out,
        SimOptions(
            seed=29,
            boots_per_day=(4, 4),
            runs_per_boot=(3, 3),
            iterations=(3, 3),
            fault_rate=0.05,
            power_loss_rate=0.0,
            revision_rate=0.6,
        ),
    )
    return out


def test_older_versions_keep_no_history_once_a_newer_one_settled(edited, tmp_path):
    ingest = _ingest(edited, tmp_path / "once")
    try:
        ingest.run_once()
        engine = ingest.pipelines["1"].engine
        whole = _document(ingest)
        assert engine.superseded
        for executions, runs in engine.references.by_pm_id.values():
            if executions and executions[0].row["program_id"] in engine.superseded:
                assert not set(runs) & engine.settled_runs
    finally:
        ingest.close()
    # in small steps with restarts in between, the same
    store = tmp_path / "steps"
    for _ in range(6):
        step = _ingest(edited, store)
        try:
            step.scan()
            step.pump(budget=8 << 20)
            step.commit()
        finally:
            step.close()
    assert _once(edited, store) == whole


# --- the verdicts a commit saves (the ``judged`` table) -------------------------------------------


@pytest.fixture(scope="module")
def saved(logs, tmp_path_factory) -> Path:
    """A store as one run left it (other tests' runs change the store of ``first``)."""
    store = tmp_path_factory.mktemp("saved") / "store"
    _once(logs, store)
    return store


def _copy(store: Path, to: Path) -> Path:
    import shutil

    shutil.copytree(store, to)
    return to


def _count_judging(monkeypatch) -> list[int]:
    """The PM_idx each call of the engine's judging got (settling included)."""
    from pmwatch.detect.engine import DetectionEngine

    judged: list[int] = []
    real = DetectionEngine._judge

    def spy(self, dirty, runs):
        judged.extend(dirty)
        return real(self, dirty, runs)

    monkeypatch.setattr(DetectionEngine, "_judge", spy)
    return judged


def _newest_checkpoint(store: Path) -> str:
    return sorted((store / "devices" / "1" / "checkpoints").glob("*.json"))[-1].name


def test_a_restart_with_nothing_new_takes_the_saved_verdicts_and_writes_nothing(logs, first, saved, tmp_path, monkeypatch):
    store = _copy(saved, tmp_path / "store")
    before = _newest_checkpoint(store)
    judged = _count_judging(monkeypatch)
    again = _ingest(logs, store)
    try:
        engine = again.pipelines["1"].engine
        assert engine.groups and not engine._dirty  # every group in memory taken over
        again.run_once()
        assert judged == [] and _document(again) == first[1]
    finally:
        again.close()
    assert _newest_checkpoint(store) == before


def test_saved_verdicts_of_other_detectors_or_damaged_ones_are_judged_again(logs, first, saved, tmp_path, monkeypatch):
    store = _copy(saved, tmp_path / "store")
    judged = _count_judging(monkeypatch)
    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": AFTER})
    other = Ingest(logs, Store(store, logs), config, build_detectors(config, None, 0.3))  # another threshold
    try:
        groups = set(other.pipelines["1"].engine.groups)
        assert groups <= other.pipelines["1"].engine._dirty
        other.run_once()
        assert groups <= set(judged)
    finally:
        other.close()
    judged.clear()
    assert _once(logs, store) == first[1] and judged  # saved with the other threshold: the default judges again
    # damaged as a table saved by an earlier commit (not checked when the store loads) may be
    damaged = _copy(saved, tmp_path / "damaged")
    checkpoint = damaged / "devices" / "1" / "checkpoints" / _newest_checkpoint(damaged)
    state = json.loads(checkpoint.read_text())
    for entry in state["segments"]["judged"]:
        entry["seq"] -= 1
        file = damaged / "devices" / "1" / "judged" / entry["name"]
        data = bytearray(file.read_bytes())
        data[len(data) // 2] ^= 0xFF
        file.write_bytes(bytes(data))
    checkpoint.write_bytes(signed_json(state))
    judged.clear()
    opened = _ingest(logs, damaged)
    try:
        assert any("cannot be used" in n for n in opened.pipelines["1"].notes)
        opened.run_once()
        assert judged and _document(opened) == first[1]
    finally:
        opened.close()


def test_saved_verdicts_are_taken_only_for_groups_made_of_the_same_executions(logs, first, saved, tmp_path):
    from dataclasses import replace

    store = _copy(saved, tmp_path / "store")
    saved = _ingest(logs, store)
    summaries, judged = saved.pipelines["1"].engine.judged()
    saved.close()
    checkpoint = sorted((store / "devices" / "1" / "checkpoints").glob("*.json"))[-1]
    state = json.loads(checkpoint.read_text())
    state["detection"]["judged"] = None  # as a store written before verdicts were saved
    checkpoint.write_bytes(signed_json(state))
    fresh = _ingest(logs, store)
    try:
        engine = fresh.pipelines["1"].engine
        assert set(engine.groups) <= engine._dirty
        grown, opened, other = sorted(judged)[:3]
        judged[grown] = replace(judged[grown], pmi_idx=judged[grown].pmi_idx[:-1])  # an execution more since
        judged[opened] = replace(judged[opened], closed=not judged[opened].closed)
        judged[other] = replace(judged[other], reference=judged[other].reference[1:])  # another history reference
        changes = engine.take_judged(summaries, judged)
        assert engine._dirty == {grown, opened, other} and {c.pm_idx for c in changes} == set(engine.groups) - engine._dirty
        fresh.run_once()
        assert _document(fresh) == first[1]
    finally:
        fresh.close()


@settings(max_examples=5, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(
        st.tuples(st.integers(100_000, 2_000_000), st.sampled_from(["go", "judge", "restart", "judge_restart", "crash"])),
        min_size=1,
        max_size=8,
    )
)
def test_restarts_anywhere_with_saved_verdicts_report_what_one_run_does(logs, first, tmp_path_factory, steps):
    store = tmp_path_factory.mktemp("steps") / "store"
    ingest = _ingest(logs, store)
    ingest.scan()
    try:
        for budget, then in steps:
            ingest.pump(budget=budget)
            if then in ("judge", "judge_restart"):
                ingest.judge()
            if then in ("restart", "judge_restart"):
                ingest.commit()
            if then in ("restart", "judge_restart", "crash"):
                ingest.close()
                ingest = _ingest(logs, store)
                ingest.scan()
        ingest.run_once()
        assert _document(ingest) == first[1]
    finally:
        ingest.close()
