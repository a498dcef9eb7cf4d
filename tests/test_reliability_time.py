"""Times outside what a log can mean (before 1970, after 2200, past int64): a counted problem at
the record's place, never a crash, and the rest of the log judged as if the record were sound."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"


def _once(logs: Path, store: Path) -> tuple[int, dict, str]:
    run = subprocess.run([sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--all", "--store", str(store)],
                         capture_output=True, text=True, timeout=300)
    return run.returncode, json.loads(run.stdout) if run.stdout else {}, run.stderr


def _verdicts(doc: dict) -> list[tuple]:
    return sorted((a["pmi_idx"], a["detector"]) for a in doc["anomalies"])


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> dict:
    code, doc, err = _once(SAMPLE, tmp_path_factory.mktemp("clean") / "store")
    assert code in (1, 2), err
    return doc


def _damaged(tmp_path: Path, name: str, old: str, new: str, after: int) -> tuple[Path, int]:
    """A copy of the sample logs with the first ``old`` after byte ``after`` of ``name`` made ``new``;
    the byte offset of the record it is in."""
    logs = tmp_path / "logs"
    shutil.copytree(SAMPLE, logs)
    text = (logs / name).read_text()
    at = text.index(old, after)
    (logs / name).write_text(text[:at] + new + text[at + len(old):])
    tag = "<DataFrame" if name.startswith("Operation") else "<Frame"
    return logs, len(text[: text.rindex(tag, 0, at + len(tag))].encode())


@pytest.mark.parametrize("tick", ["9223372036854775807", "1000000000000000", "-5"])
def test_an_operation_tick_outside_the_times_is_counted_and_its_datetime_used(tick, clean, tmp_path):
    logs, offset = _damaged(tmp_path, "OperationData.xml", "<DateTime>", f"<Tick>{tick}</Tick><DateTime>", 5000)
    code, doc, err = _once(logs, tmp_path / "store")
    assert code in (1, 2) and "internal error" not in err, err
    device = doc["devices"][0]
    assert device["problems"]["bad_time"] == 1
    assert f"OperationData.xml:{offset}: Tick {tick} is outside the times pmwatch accepts (1970 to 2200); its DateTime is used" in device["messages"]
    assert device["counts"] == clean["devices"][0]["counts"]
    assert _verdicts(doc) == _verdicts(clean)
    code, again, err = _once(logs, tmp_path / "store")  # the run after it, from the store
    assert code in (1, 2) and "internal error" not in err and _verdicts(again) == _verdicts(clean), err


def test_a_datetime_outside_the_times_skips_its_record_only(clean, tmp_path):
    logs, offset = _damaged(tmp_path, "OperationData.xml", "<Identifier>#EVENT", "<Identifier>#EVENT", 0)
    text = (logs / "OperationData.xml").read_text()
    stamp = text.index("<DateTime>", offset) + len("<DateTime>")
    (logs / "OperationData.xml").write_text(text[:stamp] + "2250" + text[stamp + 4:])  # an event record: no section moves
    code, doc, err = _once(logs, tmp_path / "store")
    assert code in (1, 2) and "internal error" not in err, err
    device = doc["devices"][0]
    assert device["problems"]["bad_time"] == 1 and any(m.startswith(f"OperationData.xml:{offset}: DateTime '2250") for m in device["messages"])
    assert device["counts"]["pmi_idx"] == clean["devices"][0]["counts"]["pmi_idx"]


@pytest.mark.parametrize("prefix", ["9", "-"])
def test_a_sensing_tick_outside_the_times_drops_that_frame_only(prefix, clean, tmp_path):
    logs, offset = _damaged(tmp_path, "SensingData.xml", '<Frame tick="', f'<Frame tick="{prefix}', 300_000)
    code, doc, err = _once(logs, tmp_path / "store")
    assert code in (1, 2) and "internal error" not in err, err
    device = doc["devices"][0]
    assert device["problems"]["bad_time"] == 1
    assert any(m.startswith(f"SensingData.xml:{offset}: tick {prefix}") and "outside the times" in m for m in device["messages"]), device["messages"]
    assert device["counts"] == clean["devices"][0]["counts"]
    assert _verdicts(doc) == _verdicts(clean)
