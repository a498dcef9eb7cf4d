"""The store under damage: torn checkpoints and segments, a full disk, a failing fsync, a store
from a newer pmwatch. Recovery always lands on a sealed state and reads the logs again from its
offsets: the final store equals one clean run, nothing lost, nothing counted twice.

The normal run cuts each file at a dozen byte positions; the ``slow`` test at a hundred."""

from __future__ import annotations

import errno
import json
import os
import resource
import shutil
import signal
import subprocess
from pathlib import Path

import pytest
from faultkit import SMALL_COMMITS, child_env, differences, pmwatch_command, run_pmwatch, store_content
from helpers import device_doc, make_ingest, run_once

from pmwatch.errors import PmwatchError
from pmwatch.store import segments
from pmwatch.store.device import DeviceStore
from pmwatch.store.integrity import read_signed_json, signed_json

SIM = dict(seed=31, fault_rate=0.1)
COMMITS = dict(ingest__commit_bytes=1 << 20, ingest__chunk_bytes=1 << 16)


@pytest.fixture(scope="module")
def logs(simulated) -> Path:
    return simulated(**SIM)[0]


@pytest.fixture(scope="module")
def clean(logs, tmp_path_factory) -> dict:
    store = tmp_path_factory.mktemp("clean") / "store"
    run_once(logs, store, **COMMITS)
    return store_content(store)


@pytest.fixture(scope="module")
def halfway(logs, tmp_path_factory) -> Path:
    """A store that has read about half of the logs, in several commits (three checkpoints kept)."""
    store = tmp_path_factory.mktemp("half") / "store"
    ingest = make_ingest(logs, store, **COMMITS)
    ingest.scan()
    ingest.pump(budget=sum(p.stat().st_size for p in logs.glob("*.xml")) // 2)
    ingest.pump(budget=300_000)  # less than a commit's worth: the last commit below has rows of its own
    ingest.commit()
    ingest.close()
    assert len(list((store / "devices" / "1" / "checkpoints").glob("*.json"))) == 3
    return store


def _newest(store: Path) -> dict[str, Path]:
    """The files of the newest commit: its checkpoint, its largest segment, its held samples."""
    device = store / "devices" / "1"
    checkpoint = max((device / "checkpoints").glob("*.json"))
    doc = json.loads(checkpoint.read_text())
    mine = [(table, e) for table, entries in doc["segments"].items() for e in entries if e["seq"] == doc["seq"]]
    table, entry = max(mine, key=lambda te: te[1]["size"])
    held = next(iter(doc["held"].values()))
    return {"checkpoint": checkpoint, "segment": device / table / entry["name"], "held": device / "state" / held["name"]}


def _positions(size: int, n: int) -> list[int]:
    """``n`` cut positions spread over a file of ``size`` bytes, both ends included."""
    return sorted({0, 1, size - 1, *(size * i // n for i in range(1, n))})


def _cut_trials(logs: Path, halfway: Path, clean: dict, tmp_path: Path, n: int) -> int:
    trials = 0
    for which, path in _newest(halfway).items():
        for at in _positions(path.stat().st_size, n):
            store = tmp_path / "store"
            shutil.copytree(halfway, store)
            target = _newest(store)[which]
            with open(target, "r+b") as fh:
                fh.truncate(at)
            doc = device_doc(run_once(logs, store, **COMMITS))
            assert any("falling back to an older checkpoint" in note for note in doc["recovery"]), (which, at, doc["recovery"])
            got = store_content(store)
            assert got == clean, (which, at, differences(got, clean))
            shutil.rmtree(store)
            trials += 1
    return trials


def test_torn_checkpoint_segment_or_held_samples_recover_to_the_last_sealed_state(logs, halfway, clean, tmp_path):
    assert _cut_trials(logs, halfway, clean, tmp_path, 4) >= 12


@pytest.mark.slow
def test_torn_files_at_a_hundred_positions_each(logs, halfway, clean, tmp_path):
    assert _cut_trials(logs, halfway, clean, tmp_path, 100) >= 300


def test_a_flipped_byte_in_the_newest_segment_is_caught_by_its_crc(logs, halfway, clean, tmp_path):
    store = tmp_path / "store"
    shutil.copytree(halfway, store)
    segment = _newest(store)["segment"]
    data = bytearray(segment.read_bytes())
    data[len(data) // 2] ^= 0xFF
    segment.write_bytes(bytes(data))
    doc = device_doc(run_once(logs, store, **COMMITS))
    assert any("is damaged" in note for note in doc["recovery"])
    assert store_content(store) == clean


def test_every_checkpoint_torn_rebuilds_the_store_from_the_logs(logs, halfway, clean, tmp_path):
    store = tmp_path / "store"
    shutil.copytree(halfway, store)
    for checkpoint in (store / "devices" / "1" / "checkpoints").glob("*.json"):
        checkpoint.write_bytes(checkpoint.read_bytes()[:10])
    doc = device_doc(run_once(logs, store, **COMMITS))
    assert any("rebuilt from the logs" in note for note in doc["recovery"])
    assert store_content(store) == clean


class _FullDisk:
    """``open`` for the store's writer whose files take ``room`` more bytes, then fail as a full disk does."""

    def __init__(self, room: int) -> None:
        self.room = room

    def __call__(self, path, mode="r", *args, **kwargs):
        fh = open(path, mode, *args, **kwargs)
        if "w" not in mode:
            return fh
        outer = self

        class Writer:
            def __enter__(self):
                return self

            def __exit__(self, *exc):
                fh.close()

            def write(self, data: bytes) -> int:
                if len(data) > outer.room:
                    fh.write(data[: outer.room])
                    outer.room = 0
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                outer.room -= len(data)
                return fh.write(data)

            def __getattr__(self, name):
                return getattr(fh, name)

        return Writer()


def _failing_fsync(fd: int) -> None:
    raise OSError(errno.EIO, os.strerror(errno.EIO))


@pytest.mark.parametrize("fault", ["disk-full-early", "disk-full-late", "fsync-fails"])
def test_a_store_that_cannot_be_written_keeps_its_checkpoint_and_resumes(logs, halfway, clean, tmp_path, monkeypatch, fault):
    store = tmp_path / "store"
    shutil.copytree(halfway, store)
    before = sorted(p.name for p in (store / "devices" / "1" / "checkpoints").glob("*.json"))
    with monkeypatch.context() as m:
        if fault == "fsync-fails":
            m.setattr(segments.os, "fsync", _failing_fsync)
        else:
            m.setattr(segments, "open", _FullDisk(20_000 if fault == "disk-full-early" else 400_000), raising=False)
        ingest = make_ingest(logs, store, **COMMITS)
        with pytest.raises(PmwatchError, match="cannot write the store .*(No space left|Input/output error).*checkpoint"):
            ingest.run_once()
        with pytest.raises(PmwatchError, match="cannot write the store"):
            ingest.commit()  # nothing more is sealed by this process: it could seal rows twice
        ingest.close()
    after = sorted(p.name for p in (store / "devices" / "1" / "checkpoints").glob("*.json"))
    if fault != "disk-full-late":  # the first write failed: no commit went through
        assert after == before, "the checkpoint advanced past a failed write"
    assert not list(store.rglob(".*.tmp")), "a half-written file was left behind"
    checkpoint, _, notes = DeviceStore(store, "1").load()
    assert checkpoint is not None and f"{checkpoint['seq']:08d}.json" == after[-1] and not notes, notes
    run_once(logs, store, **COMMITS)  # space is back
    assert store_content(store) == clean


def _file_size_limit(limit: int):
    """A child's ``preexec_fn``: writes past ``limit`` bytes fail with EFBIG (the kernel refuses
    them as it does on a full disk, even for root); SIGXFSZ is ignored so that the write fails
    instead of killing the child."""

    def apply() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


@pytest.mark.parametrize("mode", ["--once", "--jsonl"])
def test_a_write_failure_in_a_real_child_is_one_clear_line_and_the_next_run_resumes(logs, halfway, clean, tmp_path, mode):
    store = tmp_path / "store"
    shutil.copytree(halfway, store)
    config = tmp_path / "pmwatch.toml"
    config.write_text(SMALL_COMMITS)
    before = sorted(p.name for p in (store / "devices" / "1" / "checkpoints").glob("*.json"))
    result = subprocess.run(
        pmwatch_command(logs, store, mode, config=config),
        capture_output=True,
        text=True,
        env=child_env(),
        preexec_fn=_file_size_limit(64 << 10),
        timeout=120,
    )
    assert result.returncode == 3 and "Traceback" not in result.stderr, result.stderr
    assert result.stderr.startswith("pmwatch: cannot write the store") and "File too large" in result.stderr
    assert sorted(p.name for p in (store / "devices" / "1" / "checkpoints").glob("*.json")) == before
    assert run_pmwatch(logs, store, "--once", config=config).returncode in (0, 1, 2)
    detection = ("anomalies", "pm_variance", "intervals")  # the halfway store was made without detectors
    got = {k: v for k, v in store_content(store).items() if k not in detection}
    assert got == {k: v for k, v in clean.items() if k not in detection}


def test_a_store_of_a_newer_schema_is_refused_with_a_message(logs, halfway, tmp_path):
    for where in ("marker", "checkpoint"):
        store = tmp_path / where
        shutil.copytree(halfway, store)
        # as a newer pmwatch would write them: with their checksums
        if where == "marker":
            marker = store / "pmwatch-store.json"
            marker.write_bytes(signed_json({**read_signed_json(marker), "schema": 99}, indent=1))
        else:
            checkpoint = _newest(store)["checkpoint"]
            checkpoint.write_bytes(signed_json({**read_signed_json(checkpoint), "store_schema": 99}))
        result = run_pmwatch(logs, store, "--once")
        assert result.returncode == 3 and "Traceback" not in result.stderr, result.stderr
        assert "newer pmwatch" in result.stderr and "schema 99" in result.stderr
        assert result.stderr.count("\n") == 1


def test_a_store_whose_creation_was_cut_short_is_created(logs, tmp_path):
    """Found by the 200-kill run: a SIGKILL between writing the store's marker and renaming it
    into place left a directory every later run refused ("exists and is not a pmwatch store")."""
    store = tmp_path / "store"
    store.mkdir()
    (store / ".pmwatch-store.json.tmp").write_bytes(b'{"format": "pmwa')
    result = run_pmwatch(logs, store, "--once")
    assert result.returncode in (0, 1, 2), result.stderr
    assert (store / "pmwatch-store.json").is_file() and not (store / ".pmwatch-store.json.tmp").exists()
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    refused = run_pmwatch(logs, tmp_path / "other", "--once")
    assert refused.returncode == 3 and "is not a pmwatch store" in refused.stderr
