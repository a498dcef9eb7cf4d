"""Times a log cannot mean (before 1970, after 2200, past int64) and one record stamped far ahead:
a counted problem at the record's place, never a crash, and the rest of the log judged as if the
record were sound; a clock that really moved forward is kept."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from datetime import datetime, timedelta
from pathlib import Path

import pytest

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"


def _once(logs: Path, store: Path) -> tuple[int, dict, str]:
    run = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(logs), "--once", "--json", "--all", "--store", str(store)],
        capture_output=True,
        text=True,
        timeout=300,
    )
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
    (logs / name).write_text(text[:at] + new + text[at + len(old) :])
    tag = "<DataFrame" if name.startswith("Operation") else "<Frame"
    return logs, len(text[: text.rindex(tag, 0, at + len(tag))].encode())


def _one_bad_time(logs: Path, store: Path) -> tuple[dict, dict]:
    """A run over logs with one bad time: it judges (no internal error) and counts that one; the
    document and its device."""
    code, doc, err = _once(logs, store)
    assert code in (1, 2) and "internal error" not in err, err
    device = doc["devices"][0]
    assert device["problems"]["bad_time"] == 1, device["messages"]
    return doc, device


@pytest.mark.parametrize("tick", ["9223372036854775807", "1000000000000000", "-5"])
def test_an_operation_tick_outside_the_times_is_counted_and_its_datetime_used(tick, clean, tmp_path):
    logs, offset = _damaged(tmp_path, "OperationData.xml", "<DateTime>", f"<Tick>{tick}</Tick><DateTime>", 5000)
    doc, device = _one_bad_time(logs, tmp_path / "store")
    assert (
        f"OperationData.xml:{offset}: Tick {tick} is outside the times pmwatch accepts (1970 to 2200); its DateTime is used"
        in device["messages"]
    )
    assert device["counts"] == clean["devices"][0]["counts"]
    assert _verdicts(doc) == _verdicts(clean)
    code, again, err = _once(logs, tmp_path / "store")  # the run after it, from the store
    assert code in (1, 2) and "internal error" not in err and _verdicts(again) == _verdicts(clean), err


def test_a_datetime_outside_the_times_skips_its_record_only(clean, tmp_path):
    logs, offset = _damaged(tmp_path, "OperationData.xml", "<Identifier>#EVENT", "<Identifier>#EVENT", 0)
    text = (logs / "OperationData.xml").read_text()
    stamp = text.index("<DateTime>", offset) + len("<DateTime>")
    (logs / "OperationData.xml").write_text(text[:stamp] + "2250" + text[stamp + 4 :])  # an event record: no section moves
    _, device = _one_bad_time(logs, tmp_path / "store")
    assert any(m.startswith(f"OperationData.xml:{offset}: DateTime '2250") for m in device["messages"])
    assert device["counts"]["pmi_idx"] == clean["devices"][0]["counts"]["pmi_idx"]


@pytest.mark.parametrize("prefix", ["9", "-"])
def test_a_sensing_tick_outside_the_times_drops_that_frame_only(prefix, clean, tmp_path):
    logs, offset = _damaged(tmp_path, "SensingData.xml", '<Frame tick="', f'<Frame tick="{prefix}', 300_000)
    doc, device = _one_bad_time(logs, tmp_path / "store")
    assert any(
        m.startswith(f"SensingData.xml:{offset}: tick {prefix}") and "outside the times" in m for m in device["messages"]
    ), device["messages"]
    assert device["counts"] == clean["devices"][0]["counts"]
    assert _verdicts(doc) == _verdicts(clean)


def test_one_record_stamped_a_decade_ahead_is_counted_and_the_log_judged_as_clean(clean, tmp_path):
    """The issue's case: one Motion2:END dated 2030 in a 2020 log stopped monitoring for the rest
    of it (every later boundary moved to 2030, executions without samples, no anomaly)."""
    logs, _ = _damaged(tmp_path, "OperationData.xml", "Motion2:END", "Motion2:END", 0)
    text = (logs / "OperationData.xml").read_text()
    end = text.index("Motion2:END")
    stamp = text.rindex("<DateTime>2020", 0, end) + len("<DateTime>")
    offset = len(text[: text.rindex("<DataFrame", 0, stamp)].encode())
    (logs / "OperationData.xml").write_text(text[:stamp] + "2030" + text[stamp + 4 :])
    doc, device = _one_bad_time(logs, tmp_path / "store")
    assert "non_monotonic_time" not in device["problems"]
    assert any(
        m.startswith(f"OperationData.xml:{offset}: time ") and "ahead of the records before and after it" in m
        for m in device["messages"]
    )
    assert device["counts"] == clean["devices"][0]["counts"]
    # every verdict is the clean log's but the damaged execution's own (PMI 2, the first Motion2):
    # its END time is estimated, so its window and mean angle differ a little, which
    # feature_residual measures in units of the motion's own spread
    extra = set(_verdicts(doc)) - set(_verdicts(clean))
    assert set(_verdicts(clean)) <= set(_verdicts(doc))
    assert {a["motion"] for a in doc["anomalies"] if (a["pmi_idx"], a["detector"]) in extra} <= {"Motion2"}
    assert {pmi for pmi, _ in extra} <= {2}


@pytest.mark.parametrize("old, new", [("1589", "1689"), ("1589", "1489")], ids=["years ahead", "years behind"])
def test_one_sensing_frame_stamped_years_off_is_dropped_and_the_log_judged_as_clean(old, new, clean, tmp_path):
    """The issue's case: one tick 1589… made 1689… made every later value late by years (553,482
    dropped, 99 of 122 executions without samples, exit 0). Now that frame alone is dropped,
    counted at its place, and every other value is read."""
    logs, offset = _damaged(tmp_path, "SensingData.xml", f'<Frame tick="{old}', f'<Frame tick="{new}', 300_000)
    doc, device = _one_bad_time(logs, tmp_path / "store")
    assert any(
        m.startswith(f"SensingData.xml:{offset}: time ") and "the values before and after it" in m for m in device["messages"]
    ), device["messages"]
    assert "late_sample" not in device["problems"], device["messages"]
    assert device["counts"] == clean["devices"][0]["counts"]
    assert _verdicts(doc) == _verdicts(clean)


def test_a_clock_set_forward_is_kept_not_counted(clean, tmp_path):
    """Every record from some point on five hours later (the clock moved, or the robot stood still):
    the next records confirm the new time, nothing is counted, every execution is indexed."""
    logs, _ = _damaged(tmp_path, "OperationData.xml", "<DateTime>", "<DateTime>", 0)
    text = (logs / "OperationData.xml").read_text()
    cut = text.index("Boot:ON", text.index("Boot:ON") + 1)  # the second boot

    def later(m: re.Match) -> str:
        moment = datetime.strptime(m.group(2).strip(), "%Y-%m-%d %H:%M:%S.%f") + timedelta(hours=5)
        return f"<{m.group(1)}>{moment:%Y-%m-%d %H:%M:%S.%f}"[:-3]

    head = text[: text[:cut].lower().rindex("<datetime>")]
    (logs / "OperationData.xml").write_text(head + re.sub(r"<(datetime)>([^<]+)", later, text[len(head) :], flags=re.I))
    code, doc, err = _once(logs, tmp_path / "store")
    assert code in (0, 1, 2) and "internal error" not in err, err
    device = doc["devices"][0]
    assert "bad_time" not in device["problems"] and "non_monotonic_time" not in device["problems"], device["messages"]
    assert device["counts"] == clean["devices"][0]["counts"]
