"""Following growing files: restarts, chunking, rotation, half-written records, the store on disk."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pyarrow as pa
import pytest
from helpers import (
    T0,
    device_doc,
    fig8_records,
    follow_a_live_writer,
    frames,
    make_ingest,
    op_log,
    run_once,
    table,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmwatch.pipeline import Ingest
from pmwatch.pipeline.ingest import COMMIT_DEFER_S
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate

TABLES = ("boots", "programs", "program_runs", "motions", "pm_idx", "pmis", "features", "events", "raw")
KEYS = {
    "boots": ["boot_idx"],
    "programs": ["program_id"],
    "program_runs": ["program_idx"],
    "motions": ["motion_id"],
    "pm_idx": ["pm_idx"],
    "pmis": ["pmi_idx"],
    "features": ["pmi_idx", "joint", "parameter"],
    "events": ["event_idx"],
    "raw": ["time", "joint", "parameter", "value"],
}


def content(store: Path, device: str = "1") -> dict[str, str]:
    """The store's tables as sorted rows, serialised (so that NaN equals NaN): what must not
    depend on how the input was read."""
    out = {}
    for name in TABLES:
        t = table(store, name, device)
        t = t.cast(
            pa.schema([pa.field(f.name, f.type.value_type if pa.types.is_dictionary(f.type) else f.type) for f in t.schema])
        )
        out[name] = json.dumps(t.sort_by([(k, "ascending") for k in KEYS[name]]).to_pylist(), default=str, sort_keys=True)
    return out


@pytest.fixture(scope="module")
def small_log(tmp_path_factory):
    out = tmp_path_factory.mktemp("small")
    simulate(
        out,
        SimOptions(seed=17, boots_per_day=(2, 2), runs_per_boot=(1, 1), iterations=(2, 2), power_loss_rate=1.0, fault_rate=0.1),
    )
    return out


@pytest.fixture(scope="module")
def one_pass(small_log, tmp_path_factory):
    store = tmp_path_factory.mktemp("one") / "store"
    run_once(small_log, store)
    return content(store)


#: reads of random sizes and budgets, each followed by going on, a commit, a restart or a crash
CHUNKINGS = st.lists(
    st.tuples(st.integers(4096, 300_000), st.integers(1, 2_000_000), st.sampled_from(["go", "commit", "restart", "crash"])),
    min_size=1,
    max_size=12,
)


def _read_in_steps(small_log: Path, store: Path, steps: list[tuple[int, int, str]]) -> None:
    ingest = make_ingest(small_log, store)
    ingest.scan()
    for chunk, budget, then in steps:
        ingest.chunk = chunk
        ingest.pump(budget=budget)
        if then in ("commit", "restart"):
            ingest.commit()
        if then in ("restart", "crash"):  # a crash loses what was not committed
            ingest.close()
            ingest = make_ingest(small_log, store)
            ingest.scan()
    ingest.pump()
    ingest.commit()
    ingest.close()


@settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(CHUNKINGS)
def test_chunking_stops_and_restarts_give_the_same_store(small_log, one_pass, tmp_path_factory, steps):
    store = tmp_path_factory.mktemp("chunked") / "store"
    _read_in_steps(small_log, store, steps)
    assert content(store) == one_pass


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(CHUNKINGS)
def test_many_chunkings_stops_and_restarts_give_the_same_store(small_log, one_pass, tmp_path_factory, steps):
    """The search above, ten times as long and not derandomized (``-m slow``)."""
    store = tmp_path_factory.mktemp("chunked") / "store"
    _read_in_steps(small_log, store, steps)
    assert content(store) == one_pass


def test_a_backlog_writes_its_detection_snapshots_at_its_last_commit_only(small_log, tmp_path, monkeypatch):
    """The commits inside a --once backlog leave the snapshots (current anomalies, variances,
    saved verdicts) to the last one: nobody reads them before. It writes each once: what settled
    (appended), then the current part."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.pipeline import Ingest
    from pmwatch.store import Store
    from pmwatch.store.device import DeviceStore

    staged: list[tuple[str, int]] = []
    stage = DeviceStore.stage
    monkeypatch.setattr(
        DeviceStore, "stage", lambda self, table, *a, **k: (staged.append((table, self.seq)), stage(self, table, *a, **k))[1]
    )
    config = load_config(Path("/dev/null"))
    ingest = Ingest(small_log, Store(tmp_path / "store", small_log), config, build_detectors(config, None, None))
    ingest.chunk, ingest.commit_bytes = 65536, 100_000  # below what the configuration allows: many commits
    try:
        ingest.run_once()
    finally:
        ingest.close()
    commits = {seq for name, seq in staged if name == "pmis"}
    assert len(commits) > 3
    assert [name for name, _ in staged if name in ("anomalies", "pm_variance", "judged")] == ["anomalies"] * 2 + [
        "pm_variance"
    ] * 2 + ["judged"]
    assert {seq for name, seq in staged if name == "anomalies"} == {max(seq for _, seq in staged)}


def test_store_tables_open_in_pyarrow_pandas_polars_and_duckdb(small_log, tmp_path):
    import duckdb
    import pandas as pd
    import polars as pl
    import pyarrow.dataset as ds

    store = tmp_path / "store"
    run_once(small_log, store)
    pmis_dir = store / "devices" / "1" / "pmis"
    files = sorted(pmis_dir.glob("*.arrow"))
    by_pyarrow = ds.dataset(pmis_dir, format="ipc").to_table()
    by_pandas = pd.concat(pd.read_feather(f) for f in files)
    by_polars = pl.read_ipc(pmis_dir / "*.arrow")
    assert by_pyarrow.num_rows == len(by_pandas) == by_polars.height > 0
    raw = ds.dataset(store / "devices" / "1" / "raw", format="ipc", partitioning="hive").to_table()
    assert {"time", "joint", "parameter", "value", "date"} <= set(raw.column_names)
    features = ds.dataset(store / "devices" / "1" / "features", format="ipc").to_table()  # noqa: F841 (used by DuckDB below)
    per_joint = duckdb.sql(
        "select joint, count(*) as n from features where parameter = 'current' group by joint order by joint"
    ).fetchall()
    assert [j for j, _ in per_joint] == [1, 2, 3, 4, 5, 6]


def test_a_second_run_reads_only_what_the_logs_gained(tmp_path):
    full = tmp_path / "full"
    simulate(full, SimOptions(seed=23, boots_per_day=(2, 2), runs_per_boot=(1, 2), iterations=(2, 3), power_loss_rate=0.0))
    logs = tmp_path / "logs"
    logs.mkdir()
    names = [p.name for p in full.iterdir() if p.suffix == ".xml"]
    # the first run sees the first 60 % of every file (cut anywhere, even inside a record)
    for name in names:
        data = (full / name).read_bytes()
        (logs / name).write_bytes(data[: int(len(data) * 0.6)])
    store = tmp_path / "store"
    first = device_doc(run_once(logs, store))
    before = sum(f["committed_bytes"] for f in first["files"])
    for name in names:
        (logs / name).write_bytes((full / name).read_bytes())
    second = device_doc(run_once(logs, store))
    growth = sum((full / n).stat().st_size for n in names) - before
    assert second["read_bytes"] == growth  # nothing committed is read again
    whole = device_doc(run_once(full, tmp_path / "whole"))
    assert second["counts"] == whole["counts"]
    assert content(store) == content(tmp_path / "whole")


def test_a_half_written_record_is_indexed_once_when_complete(tmp_path):
    full = tmp_path / "full"
    simulate(
        full, SimOptions(seed=5, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(1, 1), power_loss_rate=0.0, quirks=False)
    )
    logs = tmp_path / "logs"
    logs.mkdir()
    op = (full / "OperationData-2020-05-19.xml").read_bytes()
    (logs / "SensingData.xml").write_bytes((full / "SensingData-2020-05-19.xml").read_bytes())
    end_marker = b"Motion1:END</Message>"
    cut = op.index(end_marker) + 8  # inside the first END record
    (logs / "OperationData.xml").write_bytes(op[:cut])
    store = tmp_path / "store"
    d1 = device_doc(run_once(logs, store))
    assert d1["counts"]["pmi_idx"] == 1 and table(store, "pmis").num_rows == 0  # START seen, END not complete yet
    assert any(f["pending_bytes"] > 0 for f in d1["files"] if f["kind"] == "operation")
    (logs / "OperationData.xml").write_bytes(op)
    d2 = device_doc(run_once(logs, store))
    pmis = table(store, "pmis").to_pylist()
    assert [p["pmi_idx"] for p in pmis] == list(range(1, d2["counts"]["pmi_idx"] + 1))
    assert not any(p["truncated"] for p in pmis)


def _grown_after_its_end_reads_on_as_after_a_restart(
    tmp_path: Path, grown: Path, tail: str, kept: Callable[[Ingest], bool], **options: Any
) -> None:
    """Read the logs in ``tmp_path / "logs"`` into two stores; the one read on must keep no reader
    of a complete file (``kept``); then append ``tail`` to ``grown`` and read on, into the other
    after a restart: both stores and their problems must be the same."""
    logs = tmp_path / "logs"
    going, restarted = make_ingest(logs, tmp_path / "going", **options), make_ingest(logs, tmp_path / "restarted", **options)
    for ingest in (going, restarted):
        ingest.scan()
        ingest.pump()
        ingest.commit()
    assert not kept(going)
    restarted.close()
    restarted = make_ingest(logs, tmp_path / "restarted", **options)
    with open(grown, "a") as fh:
        fh.write(tail)
    for ingest in (going, restarted):
        ingest.scan()
        ingest.pump()
        ingest.commit()
        ingest.close()
    problems = [table(tmp_path / name, "problems").drop_columns(["device"]).to_pylist() for name in ("going", "restarted")]
    assert content(tmp_path / "going") == content(tmp_path / "restarted")
    assert problems[0] == problems[1]


@pytest.mark.parametrize("tail", ["\n", "  <DataFrame>late</DataFrame>\n", "junk"])
def test_a_complete_operation_file_lets_its_parser_go_and_if_it_grows_after_all_reads_on_as_after_a_restart(tmp_path, tail):
    """A finished operation document keeps no parser (memory grew with every day's file);
    bytes written after its end are then read as a restart would read them."""
    (tmp_path / "logs").mkdir()
    op = tmp_path / "logs" / "OperationData.xml"
    op.write_text(op_log(fig8_records("A")))
    _grown_after_its_end_reads_on_as_after_a_restart(tmp_path, op, tail, lambda ingest: bool(ingest.pipelines["1"]._readers))


@pytest.mark.parametrize("process", [False, True])
@pytest.mark.parametrize("tail", ["\n", '  <Frame tick="1">junk</Frame>\n'])
def test_a_complete_sensing_file_lets_its_reader_go_and_if_it_grows_after_all_reads_on_as_after_a_restart(
    tmp_path, tail, process
):
    """A finished sensing document keeps no reader, here or in the reading process (it kept
    every day's file's until it ended); bytes written after its end are read as after a restart."""
    simulate(tmp_path / "logs", SimOptions(seed=5, days=2, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(2, 2)))
    first = sorted((tmp_path / "logs").glob("SensingData-*.xml"))[0]

    def kept(ingest: Ingest) -> bool:
        return any(ingest.sensing.is_open(s.key) for s in ingest.pipelines["1"].streams if s.kind == "sensing")

    _grown_after_its_end_reads_on_as_after_a_restart(
        tmp_path, first, tail, kept, ingest__reader_process_bytes=1 if process else 0
    )


def test_a_round_reads_what_the_files_held_when_it_began(tmp_path):
    """A writer as fast as the reader must not keep one round going (its verdicts wait for the
    round's end): a step reads what each file held when the device's turn came (at most the
    last chunk runs past it); what was written meanwhile is left for the next step."""
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "OperationData.xml").write_text(op_log(fig8_records("A")[:8], closed=False))
    sensing = logs / "SensingData.xml"
    tick = T0 // 10

    def some_frames(n: int) -> str:
        nonlocal tick
        text = frames(list(range(tick, tick + n)), {(1, "current"): [1.0] * n}, closed=False)
        tick += n
        return text[text.index("  <Frame") :]

    sensing.write_text(frames([tick], {(1, "current"): [1.0]}, closed=False))
    tick += 1
    ingest = make_ingest(logs, tmp_path / "store", ingest__chunk_bytes=4096)
    ingest.scan()
    held = sum(p.stat().st_size for p in logs.iterdir())
    read = ingest.follower.read

    def read_while_writing(s, max_bytes):
        with open(sensing, "a") as fh:
            fh.write(some_frames(200))  # more than a chunk for every chunk read
        return read(s, max_bytes)

    ingest.follower.read = read_while_writing
    try:
        assert held <= ingest.step(1 << 62) < held + 4096
        assert ingest.step(1 << 62) > 0  # the rest
    finally:
        ingest.close()


def test_following_commits_one_device_a_round_the_longest_waiting_first(tmp_path):
    """Commits of many devices are spread over rounds rather than holding one round up, and
    a due commit waits (a little) while a device has an ended motion whose verdict is due."""
    logs = tmp_path / "logs"
    for name, n in (("a", 50), ("b", 50), ("c", 10)):  # c's sensing stops before its first END
        (logs / name).mkdir(parents=True)
        (logs / name / "OperationData.xml").write_text(op_log(fig8_records("A")[:8], closed=False))
        (logs / name / "SensingData.xml").write_text(
            frames(list(range(T0 // 10, T0 // 10 + n)), {(1, "current"): [1.0] * n}, closed=False)
        )
    ingest = make_ingest(logs, tmp_path / "store")
    try:
        ingest.scan()
        ingest.pump()
        assert ingest.pipelines["c"].indexer.awaiting and not ingest.pipelines["a"].indexer.awaiting
        committed = lambda: [name for name, p in sorted(ingest.pipelines.items()) if not p.bytes_since_commit]  # noqa: E731
        now = time.monotonic()
        last_commit = {"a": now - 30, "b": now - 10.05, "c": now}  # b: due, and overdue only after COMMIT_DEFER_S more
        order = []
        while ingest._commit_oldest(last_commit, 10.0):
            order.append(committed())
        assert order == [["a"]]  # b is due, but c's verdict is about to come: b waits
        last_commit["b"] = now - 10 - COMMIT_DEFER_S
        assert ingest._commit_oldest(last_commit, 10.0) and committed() == ["a", "b"]  # waited long enough
        assert not ingest._commit_oldest(last_commit, 10.0)  # c was committed 0 s ago
    finally:
        ingest.close()


@pytest.mark.parametrize("rotation", ["rename", "copytruncate"])
def test_rotation_while_writing_loses_and_repeats_nothing(tmp_path, rotation):
    logs, store = tmp_path / "logs", tmp_path / "store"
    options = SimOptions(seed=9, boots_per_day=(2, 2), runs_per_boot=(1, 1), iterations=(2, 2), power_loss_rate=0.0)
    ingest = follow_a_live_writer(logs, store, options, speed=60.0, rotate_bytes=400_000, rotation=rotation)
    doc = device_doc(summary(ingest))
    ingest.close()
    rotated = [p.name for p in logs.iterdir() if p.name.endswith((".1", ".2", ".3"))]
    assert rotated, "the writer did not rotate"
    truth = __import__("json").loads((logs / "truth.json").read_text())["devices"][0]
    assert doc["counts"] == truth["counts"]
    assert not doc["problems"], doc["messages"]  # a copy being made beside its original is no duplicate
    # every frame written was indexed exactly once
    written = sum(p.read_bytes().count(b"<Frame ") for p in logs.glob("SensingData*"))
    raw = table(store, "raw")
    assert raw.num_rows == written * 30 - _gaps(logs)


def _gaps(logs: Path) -> int:
    """Values the simulator left out of its frames (attributes missing from a Joint or Pose)."""
    missing = 0
    for p in logs.glob("SensingData*"):
        for line in p.read_bytes().splitlines():
            if line.lstrip().startswith(b"<Joint "):
                missing += 4 - line.count(b'="') + 1
            elif line.lstrip().startswith(b"<Pose "):
                missing += 6 - line.count(b'="')
    return missing


def test_files_appearing_later_are_followed(tmp_path, small_log):
    logs, store = tmp_path / "logs", tmp_path / "store"
    logs.mkdir()
    ingest = make_ingest(logs, store, ingest__commit_interval_s=0.1, ingest__poll_interval_s=5.0)
    stop = threading.Event()
    follower = threading.Thread(target=ingest.follow, args=(stop,))
    follower.start()
    time.sleep(0.3)
    for p in small_log.glob("*.xml"):
        tmp = logs / f".{p.name}.part"
        shutil.copy(p, tmp)
        os.replace(tmp, logs / p.name)  # appears at once, complete
    deadline = time.monotonic() + 30
    want = __import__("json").loads((small_log / "truth.json").read_text())["devices"][0]["counts"]
    while time.monotonic() < deadline:
        d = summary(ingest)["devices"]
        if d and d[0]["counts"] == want:
            break
        time.sleep(0.05)
    stop.set()
    follower.join()
    ingest.close()
    assert summary(ingest)["devices"][0]["counts"] == want  # found by notification, not the 5 s poll


def test_a_file_whose_first_record_comes_after_its_creation_is_followed(tmp_path, small_log):
    """Writes to a file that has no stream yet are no structural change, but following rescans
    when such a file is written (its notification), instead of leaving it to the periodic
    rescan (here an hour)."""
    logs, store = tmp_path / "logs", tmp_path / "store"
    logs.mkdir()
    files = {p.name: p.read_bytes() for p in small_log.glob("*.xml")}
    for name, data in files.items():
        root = data.index(b"<", data.index(b"?>"))
        (logs / name).write_bytes(data[: data.index(b">", root) + 1])  # the header only, as a writer opens its file
    ingest = make_ingest(logs, store, ingest__commit_interval_s=3600.0, ingest__poll_interval_s=3600.0)
    stop = threading.Event()
    follower = threading.Thread(target=ingest.follow, args=(stop,))
    follower.start()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and len(ingest.waiting) < len(files):
        time.sleep(0.02)
    assert sorted(ingest.waiting) == sorted(files)
    handles = [open(logs / name, "ab") for name in files]  # kept open, as a live writer does: no "closed" event
    for fh, data in zip(handles, files.values()):
        fh.write(data[fh.tell() :])
        fh.flush()
    want = __import__("json").loads((small_log / "truth.json").read_text())["devices"][0]["counts"]
    while time.monotonic() < deadline and not ((d := summary(ingest)["devices"]) and d[0]["counts"] == want):
        time.sleep(0.05)
    stop.set()
    ingest.nudge()
    follower.join()
    ingest.close()
    for fh in handles:
        fh.close()
    assert summary(ingest)["devices"][0]["counts"] == want and not ingest.waiting


def test_cli_reports_a_missing_logdir_in_one_line(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(tmp_path / "nope"), "--once", "--store", str(tmp_path / "s")],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 3
    assert result.stderr.strip().count("\n") == 0 and "no such log directory" in result.stderr
    assert "Traceback" not in result.stderr


def test_cli_refuses_a_store_inside_the_logdir(tmp_path, small_log):
    logs = tmp_path / "logs"
    shutil.copytree(small_log, logs)
    result = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(logs), "--once", "--store", str(logs / "store")], capture_output=True, text=True
    )
    assert result.returncode == 3 and "never writes there" in result.stderr
    assert not (logs / "store").exists()


def test_cli_once_json(tmp_path, small_log):
    import json

    result = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(small_log), "--once", "--json", "--store", str(tmp_path / "s")],
        capture_output=True,
        text=True,
    )
    doc = json.loads(result.stdout)
    assert result.returncode == doc["exit_status"] in (0, 1, 2)
    assert doc["schema"] == "pmwatch/2" and doc["devices"][0]["device"] == "1"
    assert set(doc["devices"][0]["counts"]) == {
        "boot_idx",
        "program_id",
        "program_idx",
        "motion_id",
        "motion_idx",
        "pm_id",
        "pm_idx",
        "pmi_idx",
    }
    readable = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(small_log), "--once", "--store", str(tmp_path / "s")],
        capture_output=True,
        text=True,
    )
    assert readable.returncode == 0 and "motion executions" in readable.stdout  # 0: nothing new since the first run


def test_a_backlog_keeps_no_verdict_changes_between_its_reads(small_log, tmp_path, monkeypatch):
    """Runs settle while a --once backlog is read, and each settling makes verdict changes that
    only live output reads: a run without it keeps none (thousands on a 128 MB commit)."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.detect.engine import DetectionEngine
    from pmwatch.store import Store

    made: list[int] = []
    run = DetectionEngine.run
    monkeypatch.setattr(DetectionEngine, "run", lambda self, *a, **k: (made.append(len(out := run(self, *a, **k))), out)[1])
    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": 1})
    ingest = Ingest(small_log, Store(tmp_path / "store", small_log), config, build_detectors(config, None, None))
    ingest.chunk = 65536  # many reads, one commit at the end
    kept: list[int] = []
    step = ingest.step
    monkeypatch.setattr(
        ingest,
        "step",
        lambda budget: (n := step(budget), kept.append(sum(len(p.changes) for p in ingest.pipelines.values())), n)[0],
    )
    try:
        ingest.run_once()
    finally:
        ingest.close()
    assert len(kept) > 3 and sum(made[:-1]) > 0  # runs settled, with verdicts, before the final judging
    assert kept == [0] * len(kept)


def _follow_to_the_end(ingest: Ingest, each_round: Callable[[Ingest], Any] | None = None) -> None:
    """Follow the logs as the live modes do until they are read, judged and committed (a few
    rounds and no backlog left), calling ``each_round`` at every round."""
    stop, rounds = threading.Event(), []

    def control(ing: Ingest) -> bool:
        if each_round is not None:
            each_round(ing)
        rounds.append(1)
        if len(rounds) > 3 and not ing.backlog_bytes():
            stop.set()
        return True

    follower = threading.Thread(target=ingest.follow, args=(stop,), kwargs={"control": control})
    follower.start()
    follower.join(timeout=60)
    stop.set()


@pytest.mark.parametrize("live_output", [False, True])
def test_following_keeps_verdict_changes_only_for_live_output_which_takes_them(small_log, tmp_path, live_output):
    """The live UI follows the logs but reads verdicts from the engine: the changes of every
    round piled up for as long as it ran (1,766 after three rounds of the sample logs). Only
    ``--jsonl`` keeps them, and printing takes them; a restart makes none for the verdicts it
    takes over unless they are printed."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.report import live_lines
    from pmwatch.store import Store

    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": 1})
    for attempt in ("first", "restart"):  # the restart takes over the verdicts the first run saved
        ingest = Ingest(
            small_log,
            Store(tmp_path / "store", small_log),
            config,
            build_detectors(config, None, None),
            verdict_changes=live_output,
        )
        kept: list[int] = []
        _follow_to_the_end(ingest, lambda ing, kept=kept: kept.append(sum(len(p.changes) for p in ing.pipelines.values())))
        try:
            engine = ingest.pipelines["1"].engine
            assert engine is not None and engine.verdicts  # judged either way
            if live_output:
                waiting = [c for p in ingest.pipelines.values() for c in p.changes]
                lines = live_lines(ingest, {})
                # every change printed, but the variance filter's: its candidates are no anomalies
                printed = [c for c in waiting if c.detector != "variance_filter"]
                assert max(kept) > 0 and len(waiting) >= max(kept) and printed
                assert sum(line["type"] == "verdict" for line in lines) == len(printed)
                assert all(not p.changes for p in ingest.pipelines.values())  # printed, so taken
            else:
                assert kept and kept == [0] * len(kept), attempt
        finally:
            ingest.close()


def test_a_live_run_keeps_only_the_newest_settled_rows_and_writes_the_snapshots_a_backlog_does(tmp_path, monkeypatch):
    """Following the logs for months must not keep every settled run's rows (0.9-2.9 MB a day of
    a robot), nor rewrite them at every commit: a live run keeps the newest, as the views show
    them, and appends what settles to the snapshots, whose current part alone is rewritten. The
    snapshots, the report and the UI's count of flagged executions stay those of a backlog."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.pipeline import DevicePipeline, restoring
    from pmwatch.snapshot import RateMeter, build_snapshot
    from pmwatch.store import Store
    from pmwatch.store.device import DeviceStore

    logs = tmp_path / "logs"  # runs of 6 iterations and some faults: settled runs with verdicts
    simulate(
        logs,
        SimOptions(seed=23, boots_per_day=(3, 3), runs_per_boot=(2, 2), iterations=(6, 6), fault_rate=0.15, power_loss_rate=0.0),
    )
    for name, rows in (("LIVE_ANOMALIES", 3), ("LIVE_VARIANCE_ROWS", 40), ("LIVE_INTERVALS", 5)):
        monkeypatch.setattr(restoring, name, rows)
    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": 1, "ingest.commit_interval_s": 0.05})

    def stores_snapshots(store: Path) -> dict[str, list]:
        device = DeviceStore(store, "1")
        device.load()
        return {name: device.read(name).to_pylist() for name in ("anomalies", "pm_variance")}

    backlog = Ingest(logs, Store(tmp_path / "backlog", logs), config, build_detectors(config, None, None))
    backlog.run_once()
    want, want_doc = stores_snapshots(tmp_path / "backlog"), summary(backlog)
    flagged = len({a["pmi_idx"] for a in want_doc["anomalies"]})  # the combined verdict's, one per execution
    assert want["anomalies"] and want["pm_variance"] and flagged and len(backlog.pipelines["1"].engine.settled_runs) > 3
    backlog.close()

    # what the start of following reads of the store: a restart's settled rows and intervals, a
    # segment at a time (a store of months holds millions of them)
    reads: list[tuple[str, int]] = []
    read, start_following = DeviceStore.read, DevicePipeline.start_following

    def recorded_read(self, table, *args, **kwargs):
        got = read(self, table, *args, **kwargs)
        reads.append((table, got.num_rows))
        return got

    def recorded_start(self):
        monkeypatch.setattr(DeviceStore, "read", recorded_read)
        try:
            start_following(self)
        finally:
            monkeypatch.setattr(DeviceStore, "read", read)

    monkeypatch.setattr(DevicePipeline, "start_following", recorded_start)
    for attempt in ("first", "restart"):
        ingest = Ingest(logs, Store(tmp_path / "live", logs), config, build_detectors(config, None, None))
        ingest.chunk = 65536  # below what the configuration allows: many rounds, and commits between them
        reads.clear()
        _follow_to_the_end(ingest)
        try:
            ingest.commit()
            p = ingest.pipelines["1"]
            settled = p.engine.settled
            if attempt == "restart":
                for stored, log in (
                    ("settled_anomalies", settled["anomalies"]),
                    ("settled_variance", settled["variance"]),
                    ("intervals", p.engine.intervals),
                ):
                    mine = [rows for name, rows in reads if name == stored]
                    assert sum(mine) == len(log) and len(mine) == len(p.store.segments(stored)) > 1 and max(mine) < len(log), (
                        stored
                    )
            assert len(settled["anomalies"]) > 3 and settled["anomalies"].in_memory().num_rows == 0, attempt
            assert settled["variance"].in_memory().num_rows <= 40 < len(settled["variance"])
            assert p.engine.intervals.in_memory().num_rows <= 5
            view = build_snapshot(ingest, RateMeter()).devices[0]
            settled_shown = [a for a in view.anomalies if a.program_idx in p.engine.settled_runs]
            assert 0 < len(settled_shown) <= 3 and view.anomalous_pmis == flagged
            assert stores_snapshots(tmp_path / "live") == want, attempt
            assert summary(ingest)["anomalies"] == want_doc["anomalies"]
            entries = p.store.segments("anomalies")
            assert [e.get("current", False) for e in entries].count(True) == 1 and len(
                {e["seq"] for e in entries if not e.get("current")}
            ) > 1  # appended at two commits
            for log in (settled["variance"], p.engine.intervals):  # the newest rows, as they are in the store
                newest = log.in_memory()
                assert newest.num_rows and newest.equals(log.table().slice(len(log) - newest.num_rows))
        finally:
            ingest.close()
