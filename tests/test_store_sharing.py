"""One writer, many readers: a cron run beside the live pmwatch that holds the store reports from
what that one has committed, with the same new-since-last-run bookkeeping, and changes nothing
the writer owns; the live one started beside a cron run waits for it (docs/operations.md)."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from helpers import in_process

from pmwatch.store.lock import StoreLock

RUN_FIELDS = {"started", "finished", "argv", "lag_s", "read_bytes", "recovery", "store"}


def answer(text: str) -> dict:
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if k not in RUN_FIELDS}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value

    return strip(json.loads(text))


def files_of(store: Path) -> dict[str, str]:
    """Every file the writer owns, by content (the --once bookkeeping is the readers')."""
    return {
        str(p.relative_to(store)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(store.rglob("*"))
        if p.is_file() and not p.name.startswith("reported.") and p.name != "pmwatch-store.lock"
    }


@pytest.fixture(scope="module")
def logs(simulated) -> Path:
    return simulated(seed=23, fault_rate=0.08, power_loss_rate=0.0)[0]


@pytest.fixture
def config(tmp_path) -> Path:
    path = tmp_path / "pmwatch.toml"
    path.write_text("[ingest]\nlock_wait_s = 0.5\n")
    return path


def test_a_cron_run_beside_a_live_writer_reports_what_it_committed(logs, tmp_path, config):
    store = tmp_path / "store"
    args = ["--store", str(store), "--config", str(config)]
    status, alone, _ = in_process(str(logs), "--once", "--json", "--all", *args)
    assert status in (1, 2)
    before = files_of(store)
    live = StoreLock(store)
    live.acquire(0, "live")  # as the UI does while it is open
    try:
        beside_status, beside, _ = in_process(str(logs), "--once", "--json", "--all", *args)
        first_status, first, _ = in_process(str(logs), "--once", "--json", *args)
        again_status, again, _ = in_process(str(logs), "--once", "--json", *args)
        nagios_status, nagios, _ = in_process(str(logs), "--once", "--nagios", *args)
        assert files_of(store) == before  # a reader changes nothing the writer owns
    finally:
        live.release()
    doc = json.loads(beside)
    assert beside_status == status and doc["recovery"] == [
        f"the store is being written by pmwatch pid {os.getpid()} (live): reported from what it has committed"
    ]
    assert answer(beside) == answer(alone)  # the same anomalies, variances and counts
    assert nagios_status == 0 and nagios.startswith(f"PMWATCH OK - no new anomalies on device 1, {len(doc['anomalies'])} current")
    # the new-since-last-run bookkeeping: the first default run reports the backlog, the next nothing
    assert first_status == status and len(json.loads(first)["anomalies"]) == len(doc["anomalies"])
    assert again_status == 0 and json.loads(again)["anomalies"] == []
    assert in_process(str(logs), "--once", "--json", *args)[0] == 0  # and so does the writer's own, after


def test_a_reader_beside_a_cron_writer_waits_for_it_then_writes(logs, tmp_path, config):
    store = tmp_path / "store"
    args = ["--store", str(store), "--config", str(config)]
    in_process(str(logs), "--once", "--json", *args)
    cron = StoreLock(store)
    cron.acquire(0, "once")
    threading.Timer(0.2, cron.release).start()  # shorter than lock_wait_s: the reader gets the lock
    status, out, _ = in_process(str(logs), "--once", "--json", *args)
    assert status == 0 and json.loads(out)["recovery"] == []


def test_the_live_follower_started_beside_a_cron_run_waits_for_it(logs, tmp_path, config):
    """The reverse: ``--jsonl`` (as the UI) on a store a cron run writes starts when it is done."""
    store = tmp_path / "store"
    in_process(str(logs), "--once", "--json", "--store", str(store), "--config", str(config))
    cron = StoreLock(store)
    cron.acquire(0, "once")
    follower = subprocess.Popen(
        [sys.executable, "-m", "pmwatch", str(logs), "--jsonl", "--store", str(store), "--config", str(config)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(follower.stderr), daemon=True)  # type: ignore[arg-type]
    reader.start()
    try:
        deadline = time.monotonic() + 120  # (the interpreter starting on a loaded machine)
        while not any("waiting for" in line for line in lines) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert follower.poll() is None  # waiting, not refused
        cron.release()
        deadline = time.monotonic() + 60
        while StoreLock(store).holder()[1] != "live" and time.monotonic() < deadline:
            time.sleep(0.2)
        assert StoreLock(store).holder() == (str(follower.pid), "live")
    finally:
        follower.terminate()
        follower.wait(timeout=60)
        reader.join(timeout=10)
    err = "".join(lines)
    assert f"waiting for the pmwatch --once run (pid {os.getpid()})" in err
    assert "Traceback" not in err


def test_cron_beside_a_real_live_follower(logs, tmp_path, config):
    """Both running at once: ``--jsonl`` follows (and commits) while cron runs ask."""
    store = tmp_path / "store"
    args = ["--store", str(store), "--config", str(config)]
    status, alone, _ = in_process(str(logs), "--once", "--json", "--all", *args)
    follower = subprocess.Popen(
        [sys.executable, "-m", "pmwatch", str(logs), "--jsonl", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while StoreLock(store).holder() != (str(follower.pid), "live") and time.monotonic() < deadline:
            time.sleep(0.2)
        for _ in range(3):
            beside_status, beside, err = in_process(str(logs), "--once", "--json", "--all", *args)
            assert (beside_status, err) == (status, "") and answer(beside) == answer(alone)
        nagios_status, nagios, _ = in_process(str(logs), "--once", "--nagios", *args)
        assert nagios_status == status and nagios.startswith(("PMWATCH WARNING", "PMWATCH CRITICAL"))
        assert follower.poll() is None
    finally:
        follower.terminate()
        _, err = follower.communicate(timeout=60)
    assert "Traceback" not in err
