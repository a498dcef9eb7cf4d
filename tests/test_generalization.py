"""The generalization protocol's script (benchmarks/generalization.py): its tables and its choice of defaults."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "benchmarks" / "generalization.py"


def _run(tmp_path: Path, *args: str) -> tuple[str, dict]:
    out = tmp_path / "figures.json"
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--quick", "--workdir", str(tmp_path / "logs"), "--json", str(out), *args],
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout, json.loads(out.read_text())


def _in_unit_range(doc: dict) -> bool:
    values = [v for per in doc["by_family"].values() for fig in per.values() for v in fig.values() if v is not None]
    return all(0.0 <= v <= 1.0 for v in values)


def test_two_families_give_every_table_and_a_choice_made_without_the_held_out_family(tmp_path):
    text, doc = _run(tmp_path, "--families", "start_offset,payload_loss", "--grid", "history_residual.threshold=6,30")
    for title in ("Recall per family", "Over every set", "`verdict` per family", "Per robot model", "Leave one family out"):
        assert title in text
    assert doc["sets"] == [["start_offset", "niryo", 1], ["payload_loss", "medium", 1]]
    assert doc["points"] == [{"detectors.history_residual.threshold": 6.0}, {"detectors.history_residual.threshold": 30.0}]
    assert _in_unit_range(doc)
    held = {r["held_out"]: r for r in doc["leave_one_family_out"]}
    assert set(held) == {"start_offset", "payload_loss"}
    # the point is chosen on the other family alone, and the figures are the held-out family's there
    for family, other in (("start_offset", "payload_loss"), ("payload_loss", "start_offset")):
        f1 = [point[other]["verdict"]["f1"] for point in doc["per_point"]]
        best = max(range(len(f1)), key=lambda i: (f1[i], -i))
        assert held[family]["chosen"] == doc["points"][best]
        assert held[family]["figures"] == doc["per_point"][best][family]["verdict"]


def test_an_unknown_family_is_refused(tmp_path):
    done = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--families", "spike"], capture_output=True, text=True)
    assert done.returncode == 2 and "unknown families spike" in done.stderr


@pytest.mark.slow
def test_the_quick_protocol_covers_every_family_and_model(tmp_path):
    text, doc = _run(tmp_path)
    assert len(doc["sets"]) == 13 and {s[1] for s in doc["sets"]} == {"niryo", "medium", "compact"}
    assert len(doc["leave_one_family_out"]) == 13
    assert _in_unit_range(doc)
    assert "13 log sets, 9 grid points" in text
