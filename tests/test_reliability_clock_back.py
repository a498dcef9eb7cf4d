"""A clock set back between boots (issue 26): boot 2 of a simulated log, and everything after it,
stamped an hour before boot 1. pmwatch keys boot 2 in a new time segment: the same executions,
the same samples in each and the same verdicts as the log with a correct clock, but for the
times, through every reader path, after a restart in the middle of boot 2 and cut into random
chunks (the live path of the differential suite)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from datetime import datetime, timedelta
from pathlib import Path

import pytest
from helpers import run_once, table
from test_reliability_differential import read_every_way

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.pipeline import Ingest
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate
from pmwatch.store import Store
from pmwatch.timebase import SEGMENT_MS

_STAMP = re.compile(r"<DateTime>([^<]+)</DateTime>")
_TICK = re.compile(r'tick="(\d+)"')


def _when(text: str) -> datetime:
    return datetime.strptime(text.strip(), "%Y-%m-%d %H:%M:%S.%f")


def stepped_back(src: Path, dst: Path) -> int:
    """A copy of the one-day log pair in ``src`` whose records from the second boot on are stamped
    earlier, boot 2 starting an hour before boot 1 (whole seconds: ticks and DateTimes move
    alike); returns the step in ms."""
    dst.mkdir()
    op, sense = next(src.glob("OperationData*.xml")), next(src.glob("SensingData*.xml"))
    text = op.read_text()
    boots = [text.rindex("<DataFrame>", 0, m.start()) for m in re.finditer("Boot:ON", text)]
    first, second = (_when(_STAMP.search(text, b)[1]) for b in boots[:2])  # type: ignore[index]
    step = timedelta(seconds=int((second - first).total_seconds()) + 3600)

    def back(m: re.Match) -> str:
        return f"<DateTime>{_when(m[1]) - step:%Y-%m-%d %H:%M:%S.%f}"[:-3] + "</DateTime>"

    (dst / op.name).write_text(text[: boots[1]] + _STAMP.sub(back, text[boots[1] :]))
    tick_ms = 10
    from_tick = int((second - datetime(1970, 1, 1)).total_seconds() * 1000) // tick_ms
    back_ticks = int(step.total_seconds() * 1000) // tick_ms
    data = sense.read_text()
    (dst / sense.name).write_text(
        _TICK.sub(lambda m: f'tick="{int(m[1]) - back_ticks}"' if int(m[1]) >= from_tick else m[0], data)
    )
    return int(step.total_seconds() * 1000)


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> tuple[Path, Path, int]:
    """(a clean log pair of three boots, its copy with the clock set back at boot 2, the step)."""
    root = tmp_path_factory.mktemp("clock")
    options = SimOptions(
        seed=5, boots_per_day=(3, 3), runs_per_boot=(1, 1), iterations=(2, 2), programs=2, power_loss_rate=0.0, fault_rate=0.1
    )
    simulate(root / "clean", options)
    (root / "clean" / "truth.json").unlink()
    return root / "clean", root / "back", stepped_back(root / "clean", root / "back")


@pytest.fixture(scope="module")
def late_off(logs, tmp_path_factory) -> Path:
    """The stepped-back copy with boot 1's Boot:OFF three minutes after its last sensing value:
    the sensing log reaches its step back while the operation log is more than the lead behind
    its own, and waits for it."""
    folder = tmp_path_factory.mktemp("late") / "logs"
    shutil.copytree(logs[1], folder)
    op = next(folder.glob("OperationData*.xml"))
    text = op.read_text()
    stamp = _STAMP.search(text, text.rindex("<DataFrame>", 0, text.index("Boot:OFF")))
    assert stamp is not None
    later = f"<DateTime>{_when(stamp[1]) + timedelta(minutes=3):%Y-%m-%d %H:%M:%S.%f}"[:-3] + "</DateTime>"
    op.write_text(text[: stamp.start()] + later + text[stamp.end() :])
    return folder


@pytest.fixture(scope="module")
def clean_read(logs, tmp_path_factory) -> tuple[dict, list[tuple[int, int, int]]]:
    """The clean log read in process: its problems (the simulator writes an orphan END or so) and
    the samples of each execution."""
    store = tmp_path_factory.mktemp("clean") / "store"
    doc = run_once(logs[0], store)
    return doc["devices"][0]["problems"], _samples_per_execution(store)


def _once(logs: Path, store: Path) -> tuple[int, dict]:
    run = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--all", "--store", str(store)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert "internal error" not in run.stderr, run.stderr
    return run.returncode, json.loads(run.stdout)


def _verdicts(doc: dict) -> list[tuple]:
    return sorted(_verdicts_key(a) for a in doc["anomalies"])


def _samples_per_execution(store: Path) -> list[tuple[int, int, int]]:
    pmis = table(store, "pmis")
    return list(zip(pmis["pmi_idx"].to_pylist(), pmis["boot_idx"].to_pylist(), pmis["n_samples"].to_pylist()))


def test_once_indexes_and_judges_boot_2_as_with_a_correct_clock(logs, tmp_path):
    clean, back, step = logs
    code, doc = _once(back, tmp_path / "back")
    clean_code, clean_doc = _once(clean, tmp_path / "clean")
    device, clean_device = doc["devices"][0], clean_doc["devices"][0]
    assert device["problems"] == clean_device["problems"], device["messages"]
    assert not {"non_monotonic_time", "late_sample", "bad_time"} & set(device["problems"])
    assert device["counts"] == clean_device["counts"] and device["counts"]["boot_idx"] == 3
    assert _samples_per_execution(tmp_path / "back") == _samples_per_execution(tmp_path / "clean")
    assert code == clean_code and _verdicts(doc) == _verdicts(clean_doc) and doc["anomalies"]
    # the times are the clock's: those of boot 2 on an hour before boot 1, in the next segment
    for a, c in zip(sorted(doc["anomalies"], key=_verdicts_key), sorted(clean_doc["anomalies"], key=_verdicts_key)):
        later = a["boot_idx"] >= 2
        assert a["start_ms"] == c["start_ms"] + (SEGMENT_MS - step if later else 0)
        moved = datetime.fromisoformat(c["start"]) - timedelta(milliseconds=step if later else 0)
        assert datetime.fromisoformat(a["start"]) == moved


def _verdicts_key(a: dict) -> tuple:
    return (a.get("pmi_idx") or 0, a["detector"], a.get("joint") or 0, a.get("parameter") or "", a.get("score"))


def test_every_reader_path_reads_boot_2_alike_and_joins_its_samples(logs, clean_read, tmp_path, monkeypatch):
    _, back, _ = logs
    problems, samples = clean_read
    results = read_every_way(back, tmp_path, 3, monkeypatch)
    first, (doc, tables) = next(iter(results.items()))
    for name, (other_doc, other_tables) in results.items():
        assert other_tables == tables, (name, "vs", first)
        assert other_doc["devices"][0]["problems"] == problems, (name, other_doc["devices"][0]["messages"])
    assert _samples_per_execution(tmp_path / first) == samples


def _judging(logs: Path, store: Path) -> Ingest:
    """An ingest with every detector reading in small chunks, the operation log at most a second
    ahead of the sensing log."""
    config = load_config(
        Path("/dev/null"), {"ingest.commit_bytes": 1 << 20, "ingest.chunk_bytes": 4096, "ingest.max_lead_ms": 1000}
    )
    return Ingest(logs, Store(store, logs), config, build_detectors(config, None, None))


def _in_boot_2(ingest: Ingest, where: str) -> bool:
    """Is the reading where the restart is to be: the operation log in boot 2's segment, the
    sensing log not yet (``stepped``), the sensing values of boot 2 waiting for the operation
    log to get there (``waiting``), or being joined to its executions (``joining``)?"""
    if not ingest.pipelines:
        return False
    indexer = next(iter(ingest.pipelines.values())).indexer
    if where == "stepped":
        return indexer.segment == 1 and indexer.guard.segment == 0
    if where == "waiting":
        return bool(indexer.guard.waiting)
    return indexer.guard.segment == 1 and any(c.motion.boot_idx == 2 for c in indexer.awaiting)


@pytest.mark.parametrize("where", ["stepped", "waiting", "joining"])
def test_a_restart_in_the_middle_of_boot_2_reports_what_one_run_does(where, logs, late_off, clean_read, tmp_path):
    back = late_off if where == "waiting" else logs[1]
    problems, samples = clean_read
    whole = _judging(back, tmp_path / "whole")
    try:
        whole.run_once()
        whole_doc = summary(whole, all_anomalies=True)
        expected = _verdicts(whole_doc)
        assert expected
    finally:
        whole.close()
    ingest = _judging(back, tmp_path / "store")
    ingest.scan()
    try:
        while not _in_boot_2(ingest, where):
            assert ingest.pump(budget=4096), f"the reading never got to {where}"
        ingest.commit()  # what the indexer holds is in the checkpoint
    finally:
        ingest.close()
    again = _judging(back, tmp_path / "store")
    try:
        again.run_once()
        doc = summary(again, all_anomalies=True)
    finally:
        again.close()
    assert doc["devices"][0]["problems"] == problems, doc["devices"][0]["messages"]
    assert _verdicts(doc) == expected
    assert sorted(a["start_ms"] for a in doc["anomalies"]) == sorted(a["start_ms"] for a in whole_doc["anomalies"])
    assert _samples_per_execution(tmp_path / "store") == _samples_per_execution(tmp_path / "whole") == samples


def test_the_operation_log_reads_on_while_the_sensing_log_waits_for_it(late_off, tmp_path):
    """The sensing log at its step back, the operation log more than the lead behind its own: the
    next pass reads the operation log (which reaches the step and lets the values go on) and not
    the sensing log (whose values would pile up while they wait)."""
    ingest = _judging(late_off, tmp_path / "store")
    ingest.scan()
    try:
        while not _in_boot_2(ingest, "waiting"):
            assert ingest.pump(budget=4096), "the sensing values never waited"
        pipeline = next(iter(ingest.pipelines.values()))
        read = {s.kind: s.read_pos for s in pipeline.streams}
        ingest.pump(budget=4096)
        assert {s.kind: s.read_pos for s in pipeline.streams}["sensing"] == read["sensing"]
        assert {s.kind: s.read_pos for s in pipeline.streams}["operation"] > read["operation"]
        assert not pipeline.indexer.guard.waiting and pipeline.indexer.guard.segment == 1
    finally:
        ingest.close()
