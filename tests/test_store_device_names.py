"""A device's name comes from its log: data, never a path. Every name gets a directory of its own
inside the store's devices/ folder, and the store of one device is never touched by another's."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pmwatch.store.device import MAX_DIR_NAME, safe_name

pytestmark = pytest.mark.unit  # in-process and quick: `python -m pytest -m unit` runs in seconds

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"
TRICKY = [
    ".",
    "..",
    "...",
    "",
    "/",
    "a/b",
    "../x",
    "x\x00y",
    "%",
    "%2E",
    "%00",
    " ",
    "é",
    "€",
    " AC",
    "%20AC",
    "1",
    "x" * 300,
    "x" * 300 + "y",
    "ロボット",
    "\\",
    "con",
    "-rf",
    "a" * MAX_DIR_NAME,
]


def test_every_name_gets_a_directory_of_its_own_that_stays_inside():
    names = [safe_name(n) for n in TRICKY]
    assert len(set(names)) == len(TRICKY), "two devices share a directory"
    for raw, name in zip(TRICKY, names):
        assert name not in ("", ".", "..") and "/" not in name and "\x00" not in name, (raw, name)
        assert len(name.encode()) <= MAX_DIR_NAME, (raw, name)
    assert safe_name("1") == "1" and safe_name("robot-3.a_b") == "robot-3.a_b"  # the names that always worked keep their place


def _tree_digest(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            h.update(p.relative_to(folder).as_posix().encode() + p.read_bytes())
    return h.hexdigest()


@pytest.mark.parametrize("device", [".", "..", "d" * 300])
def test_a_device_named_to_escape_leaves_the_store_and_the_other_device_alone(device, tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    for name in ("OperationData.xml", "SensingData.xml"):
        shutil.copy(SAMPLE / name, logs / name)
        text = (SAMPLE / name).read_text().replace('device="1"', f'device="{device}"', 1)
        (logs / name.replace("Data", f"Data-{len(device)}")).write_text(text)
    store = tmp_path / "store"
    docs = []
    for _ in range(3):
        run = subprocess.run(
            [sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--all", "--store", str(store)],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert run.returncode in (1, 2) and "internal error" not in run.stderr, run.stderr
        docs.append(json.loads(run.stdout))
        if len(docs) == 1:
            device_one = _tree_digest(store / "devices" / "1")
    counts = [{d["device"]: d["counts"] for d in doc["devices"]} for doc in docs]
    assert counts[0] == counts[1] == counts[2] and set(counts[0]) == {"1", device}
    assert counts[0]["1"] == counts[0][device]  # the same logs under two names
    assert all("recovery" not in d or not d["recovery"] for doc in docs for d in doc["devices"])
    assert _tree_digest(store / "devices" / "1") == device_one  # runs that found nothing new wrote nothing
    assert not (store / "checkpoints").exists() and not (store / "devices" / "checkpoints").exists()  # nothing escaped
    assert sorted(p.name for p in (store / "devices").iterdir()) == sorted(["1", safe_name(device)])
