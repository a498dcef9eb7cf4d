"""``pmwatch rates``: the paper's Table 2 from the logs alone, in its three forms."""

from __future__ import annotations

import csv
import io
import json
from collections import defaultdict

import pytest
from helpers import in_process

SIM = dict(seed=8, days=1, fault_rate=0.08, power_loss_rate=0.0)


def pmwatch(*argv: str) -> tuple[int, str]:
    status, out, _ = in_process(*argv)
    return status, out


@pytest.fixture(scope="module")
def logs(simulated):
    return simulated(**SIM)[0]


def test_table_2_counts_every_program_and_joint_channel_zeros_included(logs, tmp_path):
    store = ["--store", str(tmp_path / "s")]
    status, out = pmwatch("rates", str(logs), "--json", *store)
    assert status == 0
    doc = json.loads(out)
    rows, (overall,) = doc["rates"], doc["overall"]
    _, once = pmwatch(str(logs), "--once", "--json", "--all", "--detector", "pm_method", *store)
    report = json.loads(once)
    anomalies = report["anomalies"]
    # one row per program x joint x parameter with executions: every joint channel, zeros included
    channels = {(r["joint"], r["parameter"]) for r in rows}
    programs = {(r["program"], r["version"]) for r in rows}
    assert len(rows) == len(channels) * len(programs) and all(j >= 1 for j, _ in channels)
    assert any(r["anomalous"] == 0 for r in rows) and any(r["anomalous"] > 0 for r in rows)
    flagged: dict[tuple, set] = defaultdict(set)
    for a in anomalies:
        if a["joint"]:
            flagged[(a["program"], a["version"], a["joint"], a["parameter"])].add(a["pmi_idx"])
    for r in rows:
        assert r["anomalous"] == len(flagged[(r["program"], r["version"], r["joint"], r["parameter"])])
        assert r["rate"] == pytest.approx(r["anomalous"] / r["pmis"])
    assert sum(r["pmis"] for r in rows if (r["joint"], r["parameter"]) == min(channels)) == overall["pmis"]
    assert overall["pmis"] == report["devices"][0]["counts"]["pmi_idx"]
    assert overall["anomalous"] == len({a["pmi_idx"] for a in anomalies})
    assert 0 < overall["rate"] < 1

    _, text = pmwatch("rates", str(logs), *store)
    assert f"{overall['anomalous']} of {overall['pmis']} executions anomalous, {100 * overall['rate']:.2f} %" in text
    _, table = pmwatch("rates", str(logs), "--csv", *store)
    parsed = list(csv.DictReader(io.StringIO(table)))
    assert len(parsed) == len(rows) + 1 and parsed[-1]["program"] == "*"
    assert [int(p["anomalous"]) for p in parsed[:-1]] == [r["anomalous"] for r in rows]


def test_rates_of_a_detector_that_is_not_running(logs, tmp_path):
    status, _ = pmwatch("rates", str(logs), "--of", "nope", "--store", str(tmp_path / "s"))
    assert status == 3
