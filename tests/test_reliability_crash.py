"""Crash and restart: a real pmwatch child SIGKILLed at random moments, restarted each time, ends
with the store and the verdicts of one clean run (nothing lost, nothing counted twice).

The normal run kills a handful of times; the ``slow`` tests kill at least 200 times
(``PMWATCH_KILLS`` overrides both counts)."""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from faultkit import (
    SMALL_COMMITS,
    anomaly_keys,
    child_env,
    differences,
    pmwatch_command,
    run_pmwatch,
    store_content,
    verdict_view,
)

from pmwatch.sim import SimOptions, simulate

OK = (0, 1, 2)  # ran: nothing new, new anomalies, new critical ones
SIM = dict(seed=11, boots_per_day=(2, 2), runs_per_boot=(2, 2), iterations=(4, 5), fault_rate=0.15)


def _kills(default: int) -> int:
    return int(os.environ.get("PMWATCH_KILLS", default))


@dataclass
class Clean:
    """One uninterrupted ``--once --json --all`` run: its output, its store, how long it took."""

    logdir: Path
    config: Path
    doc: dict
    content: dict
    seconds: float


@dataclass
class Tally:
    """What a series of kill trials did."""

    kills: int = 0
    trials: int = 0
    recoveries: list[float] = field(default_factory=list)  # duration of each completing run after kills
    printed_then_killed: int = 0  # children killed after their output was complete, before it was remembered


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> Clean:
    root = tmp_path_factory.mktemp("crash")
    logdir = root / "logs"
    simulate(logdir, SimOptions(**SIM))
    config = root / "pmwatch.toml"
    config.write_text(SMALL_COMMITS)
    started = time.monotonic()
    result = run_pmwatch(logdir, root / "store", "--once", "--json", "--all", config=config)
    seconds = time.monotonic() - started
    assert result.returncode in OK, result.stderr
    doc = json.loads(result.stdout)
    assert doc["anomalies"], "the scenario should have anomalies to compare"
    return Clean(logdir, config, doc, store_content(root / "store"), seconds)


def _document(out: str) -> dict | None:
    """The JSON document a child printed, or None if it was killed before printing all of it."""
    try:
        return json.loads(out)
    except ValueError:
        return None


def _trial(clean: Clean, store: Path, rng: random.Random, max_kills: int, tally: Tally) -> list[tuple[list, bool]]:
    """Run ``--once --json`` (new anomalies only) on a fresh store, SIGKILLing each child after a
    random delay, until ``max_kills`` kills or a run that finishes first. Returns what every child
    printed completely, as (anomaly keys, was it killed)."""
    cmd = pmwatch_command(clean.logdir, store, "--once", "--json", config=clean.config)
    killed_here = 0
    printed: list[tuple[list, bool]] = []
    while True:
        started = time.monotonic()
        child = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=child_env())
        delay = rng.uniform(0.0, clean.seconds * 1.2) if killed_here < max_kills else None
        try:
            out, err = child.communicate(timeout=delay if delay is not None else 300)
        except subprocess.TimeoutExpired:
            child.send_signal(signal.SIGKILL)
            out, _ = child.communicate()
            killed_here += 1
            tally.kills += 1
            doc = _document(out)
            if doc is not None:
                tally.printed_then_killed += 1
                printed.append((anomaly_keys(doc), True))
            continue
        assert child.returncode in OK and "Traceback" not in err, err
        if killed_here:
            tally.recoveries.append(time.monotonic() - started)
        tally.trials += 1
        printed.append((anomaly_keys(json.loads(out)), False))
        return printed


def _kill_trials(clean: Clean, tmp_path: Path, kills: int, seed: int) -> Tally:
    """Kill trials until ``kills`` kills; after each, check what a cron consumer saw and the store."""
    rng = random.Random(seed)
    tally = Tally()
    want = anomaly_keys(clean.doc)
    while tally.kills < kills:
        store = tmp_path / f"store{tally.trials}"
        printed = _trial(clean, store, rng, min(8, kills - tally.kills), tally)
        seen = [k for keys, _ in printed for k in keys]
        assert sorted(set(seen)) == sorted(set(want)), "an anomaly was lost (or invented) for the --once consumer"
        # An anomaly is printed twice only if the child that printed it first was killed before it
        # could remember having printed it (at-least-once, never lost).
        once = [k for keys, killed in printed if not killed for k in keys]
        assert len(once) == len(set(once)), "a finished run reported an anomaly again"
        final = run_pmwatch(clean.logdir, store, "--once", "--json", "--all", config=clean.config)
        assert verdict_view(json.loads(final.stdout)) == verdict_view(clean.doc)
        got = store_content(store)
        assert got == clean.content, differences(got, clean.content)
        shutil.rmtree(store)
    return tally


def _report(name: str, clean: Clean, tally: Tally) -> None:
    worst = max(tally.recoveries, default=0.0)
    print(
        f"\n{name}: {tally.kills} SIGKILLs over {tally.trials} trials, all equal to a clean run "
        f"({clean.seconds:.2f} s); slowest recovering run {worst:.2f} s; "
        f"{tally.printed_then_killed} killed after printing"
    )


def test_sigkill_during_once_at_random_moments_changes_nothing(clean, tmp_path):
    tally = _kill_trials(clean, tmp_path, _kills(5), seed=1)
    assert tally.kills >= _kills(5)
    _report("--once", clean, tally)


@pytest.mark.slow
def test_two_hundred_sigkills_during_once(clean, tmp_path):
    tally = _kill_trials(clean, tmp_path, _kills(200), seed=2)
    assert tally.kills >= _kills(200)
    _report("--once (slow)", clean, tally)


def _follow_with_kills(tmp_path: Path, kills: int, seed: int, rotation: str, rotate_bytes: int) -> tuple[int, Path, Path]:
    """A live simulator writing (rotating every ``rotate_bytes`` by ``rotation``) while
    ``pmwatch --jsonl`` follows and is SIGKILLed at random moments and restarted; returns
    (kills, logdir, store)."""
    logdir, store = tmp_path / "logs", tmp_path / "store"
    boots = max(2, kills // 2)  # about 3 s of writing per boot: time for the kills
    options = SimOptions(
        seed=5, boots_per_day=(boots, boots), runs_per_boot=(1, 1), iterations=(2, 3), power_loss_rate=0.0, fault_rate=0.15
    )
    writer = threading.Thread(
        target=simulate, args=(logdir, options), kwargs=dict(live=True, speed=40.0, rotate_bytes=rotate_bytes, rotation=rotation)
    )
    writer.start()
    while not logdir.exists():
        time.sleep(0.01)
    config = tmp_path / "pmwatch.toml"
    config.write_text(SMALL_COMMITS + "commit_interval_s = 0.3\npoll_interval_s = 0.05\n")
    rng = random.Random(seed)
    done = 0
    try:
        while writer.is_alive():
            child = subprocess.Popen(
                pmwatch_command(logdir, store, "--jsonl", config=config),
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                text=True,
                env=child_env(),
            )
            writer.join(timeout=rng.uniform(0.3, 2.5))
            child.send_signal(signal.SIGKILL if done < kills else signal.SIGTERM)
            _, err = child.communicate()
            assert "Traceback" not in err, err
            done += 1
    finally:
        writer.join()
    for name, root in (("OperationData.xml", b"</OperationData>\n"), ("SensingData.xml", b"</SensingData>\n")):
        with open(logdir / name, "ab") as fh:  # the controller stops: its documents are complete
            fh.write(root)
    return min(done, kills), logdir, store


def _check_follow(tmp_path: Path, kills: int, seed: int, rotation: str = "rename", rotate_bytes: int = 1_500_000) -> None:
    done, logdir, store = _follow_with_kills(tmp_path, kills, seed, rotation, rotate_bytes)
    assert done > 0, "the writer finished before any kill"
    final = run_pmwatch(logdir, store, "--once", "--json", "--all")
    assert final.returncode in OK, final.stderr
    clean = run_pmwatch(logdir, tmp_path / "clean", "--once", "--json", "--all")
    assert verdict_view(json.loads(final.stdout)) == verdict_view(json.loads(clean.stdout))
    # a record's file is named as when it was read: x for a live run, x.3.gz for a fresh one
    got, want = store_content(store, without=("file",)), store_content(tmp_path / "clean", without=("file",))
    assert got == want, differences(got, want)
    print(f"\n--jsonl under a live writer ({rotation}): {done} SIGKILLs, store equal to a clean run")


def test_sigkill_while_following_a_live_writer(tmp_path):
    _check_follow(tmp_path, _kills(4), seed=3)


def test_sigkill_while_following_compressed_rotation(tmp_path):
    """logrotate's compress every 150 kB: kills land while archives are half written."""
    _check_follow(tmp_path, _kills(4), seed=6, rotation="compress", rotate_bytes=150_000)


@pytest.mark.slow
@pytest.mark.parametrize("rotation, rotate_bytes", [("rename", 1_500_000), ("compress delaycompress", 150_000)])
def test_many_sigkills_while_following_a_live_writer(tmp_path, rotation, rotate_bytes):
    _check_follow(tmp_path, _kills(40), seed=4, rotation=rotation, rotate_bytes=rotate_bytes)
