"""Every store file checked: a byte flipped anywhere in a store ends in a clean store's answer or
one clear line, never in a different answer; ``pmwatch store check`` and ``repair``.

The fault-injection runs build a store from a small simulated log in several commits (three
checkpoints kept), then, for every file of it, one at a time, invert one byte of a copy and run
``pmwatch LOGDIR --once --json`` (in this process: the real command line, without the start of
a new interpreter) on the copy. The answer must be the clean copy's, but for what says how the
run went (times, bytes read, recovery notes, this run's problem messages), or exit 3 with one
``pmwatch: …`` line naming the file, and never a traceback. CI flips each file's middle byte;
the ``slow`` run a dozen bytes spread over each file.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from helpers import in_process

from pmwatch.store.integrity import QUARANTINE

SIM = dict(seed=31, fault_rate=0.1)
CONFIG = "[ingest]\ncommit_bytes = 4194304\nchunk_bytes = 262144\n"  # four commits of the 13 MB log
#: what says how a run went, not what it found (and where the copy of the store is)
RUN_FIELDS = {"started", "finished", "read_bytes", "recovery", "messages", "lag_s", "argv", "store"}


@pytest.fixture(scope="module")
def logs(simulated) -> Path:
    return simulated(**SIM)[0]


@pytest.fixture(scope="module")
def config(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("config") / "pmwatch.toml"
    path.write_text(CONFIG)
    return path


@pytest.fixture(autouse=True)
def _crash_reports_here(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))


def once(logs: Path, store: Path, config: Path, *more: str) -> tuple[int, str, str]:
    return in_process(str(logs), "--once", "--json", "--store", str(store), "--config", str(config), *more)


def answer(stdout: str) -> dict:
    """The ``--once --json`` document without what says how the run went."""

    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if k not in RUN_FIELDS}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value

    return strip(json.loads(stdout))


@pytest.fixture(scope="module")
def built(logs, config, tmp_path_factory) -> Path:
    """A store that read the logs in four commits, and a second run on it."""
    store = tmp_path_factory.mktemp("built") / "store"
    assert once(logs, store, config)[0] in (1, 2)
    assert once(logs, store, config)[0] == 0
    assert len(list((store / "devices" / "1" / "checkpoints").glob("*.json"))) == 3
    return store


@pytest.fixture(scope="module")
def clean(logs, config, built, tmp_path_factory) -> dict[str, tuple[int, dict]]:
    """The answers of a run on an undamaged copy: of every current anomaly (``--all``), and of
    the new ones (the default, which reads ``reported.arrow``)."""
    answers = {}
    for mode, more in (("all", ("--all",)), ("new", ())):
        store = tmp_path_factory.mktemp("clean") / "store"
        shutil.copytree(built, store)
        status, out, err = once(logs, store, config, *more)
        assert not err, err
        answers[mode] = (status, answer(out))
    return answers


def store_files(store: Path) -> list[Path]:
    return sorted(p for p in store.rglob("*") if p.is_file())


def flip_trials(logs: Path, config: Path, built: Path, clean: dict, work: Path, offsets) -> dict[str, int]:
    """Invert the byte at each of ``offsets(size)`` of every file of a copy of ``built``, one at
    a time, and run on the copy: each ends in the clean answer or one clear error. Returns how
    many cases ended each way: the clean answer after a recovery (noted under ``recovery``), the
    clean answer from a file the run does not read (``pmwatch store check`` names it), the error."""
    outcomes = {"recovered": 0, "not read": 0, "clear error": 0}
    for rel in [p.relative_to(built) for p in store_files(built)]:
        size = (built / rel).stat().st_size
        for at in offsets(size):
            store = work / "store"
            shutil.copytree(built, store)
            data = bytearray((store / rel).read_bytes())
            data[at] ^= 0xFF
            (store / rel).write_bytes(bytes(data))
            # reported.arrow is read by a default run only; every other file, --all shows all it holds
            mode = "new" if rel.name == "reported.arrow" else "all"
            status, out, err = once(logs, store, config, *(("--all",) if mode == "all" else ()))
            case = f"{rel} byte {at} of {size}: exit {status}, stderr {err!r}"
            assert "Traceback" not in err and "internal error" not in err, case
            if status == 3:
                lines = err.strip().splitlines()
                assert len(lines) == 1 and lines[0].startswith("pmwatch: ") and rel.name in lines[0] and "damaged" in lines[0], (
                    case
                )
                assert json.loads(out)["error"] == lines[0].removeprefix("pmwatch: "), case
                outcomes["clear error"] += 1
            else:
                assert (status, answer(out)) == clean[mode] and not err, case
                doc = json.loads(out)
                outcomes["recovered" if doc["recovery"] or any(d["recovery"] for d in doc["devices"]) else "not read"] += 1
            shutil.rmtree(store)
    return outcomes


def test_a_byte_flipped_in_the_middle_of_any_store_file(logs, config, built, clean, tmp_path):
    outcomes = flip_trials(logs, config, built, clean, tmp_path, lambda size: [size // 2])
    assert sum(outcomes.values()) == len(store_files(built))
    assert outcomes["clear error"] == 1  # reported.arrow: every current anomaly is reported again next run, said first
    assert outcomes["recovered"] >= 10


@pytest.mark.slow
def test_bytes_flipped_all_over_every_store_file(logs, config, built, clean, tmp_path):
    outcomes = flip_trials(
        logs, config, built, clean, tmp_path, lambda size: sorted({0, size - 1, *(size * i // 11 for i in range(1, 11))})
    )
    assert sum(outcomes.values()) >= 10 * len(store_files(built))


def _flip(file: Path, at: int | None = None) -> None:
    data = bytearray(file.read_bytes())
    data[len(data) // 2 if at is None else at] ^= 0xFF
    file.write_bytes(bytes(data))


def _segment(store: Path, table: str, oldest: bool = True) -> Path:
    return sorted((store / "devices" / "1" / table).rglob("*.arrow"))[0 if oldest else -1]


def test_with_its_logs_gone_a_damaged_store_names_the_file_and_the_command_that_repairs_it(simulated, config, tmp_path):
    logs = tmp_path / "logs"
    shutil.copytree(simulated(**SIM, rotate_bytes=3_000_000)[0], logs)
    store = tmp_path / "store"
    assert once(logs, store, config)[0] in (1, 2)
    (logs / "SensingData.xml.3").unlink()  # rotated out since: only the store holds what it said
    _flip(_segment(store, "pmis"))
    for _ in range(2):  # the damaged file is in the quarantine after the first: the second run says the same
        status, out, err = once(logs, store, config)
        assert status == 3 and len(err.splitlines()) == 1, err
        for words in ("pmis/", "damaged", "SensingData.xml.3", f"`pmwatch store repair {logs} --store {store}`"):
            assert words in err, (words, err)
    assert in_process("store", "check", str(logs), "--store", str(store))[0] == 1
    status, out, err = in_process("store", "repair", str(logs), "--store", str(store), "--config", str(config))
    assert status == 0 and not err, err
    assert f"device 1: SensingData.xml.3 no longer in {logs}: what only the store held of them is lost" in out.splitlines(), out
    assert f"{store}: " in out and "files checked, all intact" in out, out
    assert in_process("store", "check", str(logs), "--store", str(store))[0] == 0
    # the store is now what a first run over the logs that remain makes
    fresh = tmp_path / "fresh"
    want = once(logs, fresh, config, "--all")
    got = once(logs, store, config, "--all")
    assert (got[0], answer(got[1])) == (want[0], answer(want[1]))


def test_store_check_names_the_damage_a_run_does_not_read_and_repair_sets_it_aside(logs, config, built, clean, tmp_path):
    store = tmp_path / "store"
    shutil.copytree(built, store)
    raw, older = _segment(store, "raw"), sorted((store / "devices" / "1" / "checkpoints").glob("*.json"))[0]
    _flip(raw)
    _flip(older)
    damaged_bytes = {rel: rel.read_bytes() for rel in (raw, older)}
    status, out, err = in_process("store", "check", str(logs), "--store", str(store))
    assert status == 1 and not err
    damaged = [line for line in out.splitlines() if line.startswith("damaged: ")]
    assert damaged == [
        f"damaged: {older.relative_to(store)}: its checksum does not match its content",
        f"damaged: {raw.relative_to(store)}: does not match its CRC-32",
    ], out
    status, out, err = in_process("store", "repair", str(logs), "--store", str(store), "--config", str(config))
    assert status == 0 and out.splitlines()[-2].endswith("all intact"), out
    for rel, data in damaged_bytes.items():  # kept as they were found
        assert (store / QUARANTINE / rel.relative_to(store)).read_bytes() == data
    status, out, _ = once(logs, store, config, "--all")
    assert (status, answer(out)) == clean["all"]


def test_a_marker_that_is_not_json_is_written_again(logs, config, built, clean, tmp_path):
    store = tmp_path / "store"
    shutil.copytree(built, store)
    (store / "pmwatch-store.json").write_bytes(b"\x00" * 40)
    status, out, err = once(logs, store, config, "--all")
    assert (status, answer(out)) == clean["all"] and not err
    assert json.loads(out)["recovery"] == [
        f"pmwatch-store.json is damaged (not JSON (Expecting value: line 1 column 1 (char 0))): "
        f"moved to {QUARANTINE}/pmwatch-store.json and written again for {logs.resolve()}"
    ]
    assert in_process("store", "check", str(logs), "--store", str(store))[0] == 0


def test_a_store_written_without_checksums_is_read_and_its_marker_gets_one(logs, config, built, clean, tmp_path):
    """An earlier pmwatch's store: its checkpoints and marker without a checksum."""
    store = tmp_path / "store"
    shutil.copytree(built, store)
    for file in [store / "pmwatch-store.json", *(store / "devices" / "1" / "checkpoints").glob("*.json")]:
        file.write_text(json.dumps({k: v for k, v in json.loads(file.read_text()).items() if k != "checksum"}))
    status, out, err = once(logs, store, config, "--all")
    assert (status, answer(out)) == clean["all"] and not err
    assert json.loads((store / "pmwatch-store.json").read_text())["checksum"].startswith("crc32:")
