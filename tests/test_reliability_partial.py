"""Logs with a part missing, late or unreadable, as real systems leave them: an operation log
without a sensing log (its logger off, as in the paper's Fig. 8), a sensing log alone, a robot
whose files appear in any order while the follower runs, a real recording's sensor dropouts as
empty frames, and files named like logs that are not (UTF-16, binary, JSON, HTML, empty)."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
import threading
import time
from datetime import datetime
from pathlib import Path

import pytest
from helpers import device_doc, fig8_records, make_ingest, op_log, run_once

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.parse import bulk as bulk_module
from pmwatch.pipeline import Ingest
from pmwatch.report import summary
from pmwatch.store import Store

UR3_CSV = Path(__file__).parent / "data" / "ur3_cobotops" / "dataset_02052023.csv"
SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"


def judged_once(logs: Path, store: Path) -> dict:
    """A --once run with every shipped detector, as the command runs it."""
    config = load_config(Path("/dev/null"))
    ingest = Ingest(logs, Store(store, logs), config, build_detectors(config))
    try:
        ingest.run_once()
        return summary(ingest)
    finally:
        ingest.close()


def test_an_operation_log_alone_indexes_every_execution_and_says_what_it_cannot_judge(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "OperationData.xml").write_text(op_log(fig8_records("A")))
    doc = judged_once(logs, tmp_path / "store")
    d = device_doc(doc)
    assert d["counts"]["pmi_idx"] == 48 and d["counts"]["pm_idx"] == 13  # the paper's Fig. 8, every detector on
    assert d["coverage"] == ["no sensing log: every execution is indexed, but only its duration can be judged"]
    assert all(a.get("joint") is None for a in doc["anomalies"])  # nothing judged on a channel it does not have


def test_a_sensing_log_alone_indexes_nothing_and_says_why(tmp_path, simulated):
    source, _ = simulated(seed=3)
    logs = tmp_path / "logs"
    logs.mkdir()
    shutil.copy(next(source.glob("SensingData*.xml")), logs)
    d = device_doc(judged_once(logs, tmp_path / "store"))
    assert d["counts"]["pmi_idx"] == 0 and d["files"][0]["complete"]
    assert d["coverage"] and d["coverage"][0].startswith("no operation log:")


def _follow(
    logs: Path, store: Path, errors: list[BaseException], **overrides
) -> tuple[Ingest, threading.Event, threading.Thread]:
    ingest = make_ingest(logs, store, ingest__commit_interval_s=0.2, ingest__poll_interval_s=0.05, **overrides)
    ingest.set_detectors(build_detectors(ingest.config))
    stop = threading.Event()

    def run() -> None:
        try:
            ingest.follow(stop)
        except BaseException as exc:  # noqa: BLE001 - the test reports whatever stopped the follower
            errors.append(exc)

    thread = threading.Thread(target=run)
    thread.start()
    return ingest, stop, thread


def _until(check, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout  # a generous bound, not a timing assertion
    while time.monotonic() < deadline and not check():
        time.sleep(0.05)


def _anomalies(doc: dict, device: str) -> list[int]:
    return sorted(a["pmi_idx"] for a in doc["anomalies"] if a["device"] == device)


def _new_robot_in_two_steps(tmp_path: Path, simulated, first: str, pause_s: float, **overrides) -> tuple[dict, dict]:
    """Follow robot a; then robot b's ``first`` log appears, and ``pause_s`` later its other log.
    The follower's final summary, and that of one run over the final files."""
    robot_a, _ = simulated(seed=4, device="a")
    robot_b, truth_b = simulated(seed=5, device="b")
    logs = tmp_path / "logs"
    shutil.copytree(robot_a, logs / "a")
    errors: list[BaseException] = []
    ingest, stop, thread = _follow(logs, tmp_path / "store", errors, **overrides)
    try:
        _until(lambda: "a" in ingest.pipelines and ingest.backlog_bytes() == 0)
        (logs / "b").mkdir()
        shutil.copy(next(robot_b.glob(f"{first}*.xml")), logs / "b")
        _until(lambda: "b" in ingest.pipelines and ingest.backlog_bytes() == 0)
        time.sleep(pause_s)
        assert not errors and thread.is_alive()
        second = "SensingData" if first == "OperationData" else "OperationData"
        shutil.copy(next(robot_b.glob(f"{second}*.xml")), logs / "b")
        expected = truth_b["devices"][0]["counts"]["pmi_idx"]
        _until(lambda: ingest.backlog_bytes() == 0 and device_doc(summary(ingest), "b")["counts"]["pmi_idx"] == expected)
        time.sleep(0.5)  # the last commit
    finally:
        stop.set()
        thread.join()
    assert not errors, errors
    followed = summary(ingest)
    ingest.close()
    return followed, judged_once(logs, tmp_path / "fresh")


@pytest.mark.parametrize("first", ["OperationData", "SensingData"])
def test_a_new_robot_whose_files_come_seconds_apart_is_followed_as_if_read_at_once(first, tmp_path, simulated):
    """A new robot folder whose logs appear a second apart, beside a robot already followed: the
    follower goes on for both and ends where one run over the final files ends (executions wait
    ``ingest.sensing_wait_s`` for a sensing log that has not appeared yet)."""
    followed, fresh = _new_robot_in_two_steps(tmp_path, simulated, first, pause_s=1.0)
    for name in ("a", "b"):
        assert device_doc(followed, name)["counts"] == device_doc(fresh, name)["counts"]
        assert _anomalies(followed, name) == _anomalies(fresh, name)
    assert "sensing_after_operation" not in device_doc(followed, "b")["problems"]


def test_a_sensing_log_later_than_the_wait_is_counted_not_silent(tmp_path, simulated):
    """With the wait over before the sensing log appears, the executions indexed meanwhile keep
    no samples: a counted problem at the sensing file, and every other execution judged as usual."""
    followed, fresh = _new_robot_in_two_steps(tmp_path, simulated, "OperationData", pause_s=1.0, ingest__sensing_wait_s=0.0)
    b = device_doc(followed, "b")
    assert b["counts"] == device_doc(fresh, "b")["counts"] and b["problems"].get("sensing_after_operation") == 1
    assert any(m.startswith("b/SensingData") and "duration only" in m for m in b["messages"])
    assert _anomalies(followed, "a") == _anomalies(fresh, "a")


def ur3_frame_log(out: Path) -> int:
    """The UR3 CobotOps recording as a frame-shape sensing log, one frame a row, each joint with its
    current, temperature and speed; a row without them (a dropout) an empty frame. Returns the
    number of empty frames."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>\n<SensingData device="1" tickUnit="10ms">\n']
    empty = 0
    with UR3_CSV.open(newline="") as f:
        rows = csv.reader(f, delimiter=";")
        head = next(rows)
        for row in rows:
            if len(row) < 2 or not row[1]:
                continue
            v = dict(zip(head, row))
            tick = round(datetime.fromisoformat(v["Timestamp"].replace("Z", "+00:00")).timestamp() * 100)
            joints = []
            for j in range(6):
                names = (f"Current_J{j}", "Temperature_T0" if j == 0 else f"Temperature_J{j}", f"Speed_J{j}")
                values = [v[n].replace(",", ".") for n in names]
                if all(values):
                    joints.append(
                        f'    <Joint id="{j + 1}" current="{values[0]}" temperature="{values[1]}" speed="{values[2]}"/>\n'
                    )
            if len(joints) < 6:
                empty += 1
                lines.append(f'  <Frame tick="{tick}"></Frame>\n')
            else:
                lines.append(f'  <Frame tick="{tick}">\n{"".join(joints)}  </Frame>\n')
    out.write_text("".join(lines))
    return empty


@pytest.fixture(scope="module")
def ur3_dropouts(tmp_path_factory) -> Path:
    from pmwatch.importers.ur3_cobotops import import_ur3_cobotops

    logs = tmp_path_factory.mktemp("ur3") / "logs"
    import_ur3_cobotops(UR3_CSV, logs)
    assert ur3_frame_log(logs / "SensingData.xml") == 54
    return logs


@pytest.mark.parametrize("scanner", ["compiled", "numpy"])
def test_the_ur3_recording_with_its_dropouts_as_empty_frames(scanner, ur3_dropouts, tmp_path, monkeypatch):
    """The crash of issue 26: frames without a joint among regular ones, read in bulk."""
    if scanner == "numpy":
        monkeypatch.setattr(bulk_module, "_scan", None)
    elif bulk_module._scan is None:
        pytest.skip("pmwatch was built without its C scanner")
    doc = judged_once(ur3_dropouts, tmp_path / "store")
    d = device_doc(doc)
    truth = json.loads((ur3_dropouts / "truth.json").read_text())["devices"][0]["counts"]
    assert d["counts"]["pmi_idx"] == truth["pmi_idx"] and not d["problems"], d["problems"]
    assert doc["anomalies"]
    # the first 950 lines, a log cut in a frame: read as far as it goes
    cut = tmp_path / "cut"
    cut.mkdir()
    shutil.copy(ur3_dropouts / "OperationData.xml", cut)
    (cut / "SensingData.xml").write_text("".join(ur3_dropouts.joinpath("SensingData.xml").read_text().splitlines(True)[:950]))
    assert device_doc(run_once(cut, tmp_path / "cut-store"))["counts"]["pmi_idx"] == d["counts"]["pmi_idx"]


NOT_LOGS = {  # what a file named OperationData.xml holds -> the reason it is refused (None: it waits)
    "utf-16": (
        lambda op: op.decode().replace('encoding="UTF-8"', 'encoding="UTF-16"').encode("utf-16"),
        "UTF-16 text (byte-order mark ff fe)",
    ),
    "utf-32": (lambda op: op.decode().encode("utf-32"), "UTF-32 text"),
    "binary": (lambda op: bytes(range(256)) * 50, "binary data (a NUL byte at offset 0)"),
    "json": (lambda op: b'{"records": [1, 2, 3]}\n', 'not XML: it starts with \'{"records"'),
    "html": (lambda op: b"<!DOCTYPE html><html><body>Not found</body></html>\n", "refused: document declares a DTD"),
    "empty": (lambda op: b"", None),
    "half a first record": (lambda op: op[:120], None),
}


@pytest.mark.parametrize("kind", NOT_LOGS)
def test_a_file_named_like_a_log_that_cannot_be_read_is_listed_with_its_reason(kind, tmp_path):
    make, reason = NOT_LOGS[kind]
    logs = tmp_path / "logs"
    logs.mkdir()
    shutil.copy(SAMPLE / "SensingData.xml", logs)
    (logs / "OperationData.xml").write_bytes(make((SAMPLE / "OperationData.xml").read_bytes()))
    run = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--store", str(tmp_path / "store")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    doc = json.loads(run.stdout)
    assert "internal error" not in run.stderr, run.stderr
    if reason is None:  # may still become a log: listed, the status unchanged
        assert run.returncode == 0 and doc["waiting"] == ["OperationData.xml"] and not doc["refused_files"]
    else:  # never a log: listed with its reason, and a warning while it is there
        assert run.returncode == 1 and doc["status"] == "WARNING"
        assert len(doc["refused_files"]) == 1 and doc["refused_files"][0].startswith("OperationData.xml: ")
        assert reason in doc["refused_files"][0], doc["refused_files"]
    assert device_doc(doc)["files"][-1]["path"] == "SensingData.xml"  # the rest is read


def test_a_byte_that_is_not_utf8_in_the_root_start_tag_loses_only_the_tag(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    op = (SAMPLE / "OperationData.xml").read_bytes()
    (logs / "OperationData.xml").write_bytes(
        op.replace(b'<OperationData device="1"', b'<OperationData device="1" site="\xff"', 1)
    )
    doc = run_once(logs, tmp_path / "store")
    d = device_doc(doc)
    clean = json.loads((SAMPLE / "truth.json").read_text())["devices"][0]["counts"]
    assert d["counts"]["pmi_idx"] == clean["pmi_idx"]  # every execution after the tag is indexed
    assert d["problems"]["skipped_record"] == 1 and d["messages"][0].startswith("OperationData.xml:0: not well-formed")
