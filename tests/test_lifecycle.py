"""The life of an alert: cron runs over a growing log report each anomaly with its state, list
what an earlier run reported and is no longer anomalous under ``cleared``, and so end where one
run over the final log ends (docs/operations.md, "The life of an alert")."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pyarrow as pa
import pyarrow.feather as feather
import pytest
from helpers import in_process
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmwatch.store.reported import ReportedLog, anomaly_key

#: a log of a few days with faults: several program runs per boot, so that a cut lands mid-run
SIM = dict(seed=11, days=2, boots_per_day=(1, 2), runs_per_boot=(2, 3), iterations=(4, 6), fault_rate=0.06)


def once(logs: Path, store: Path, config: Path, *more: str) -> tuple[int, dict]:
    status, out, _ = in_process(str(logs), "--once", "--json", "--store", str(store), "--config", str(config), *more)
    return status, json.loads(out)


def keys(anomalies: list[dict]) -> set:
    return {anomaly_key(a) for a in anomalies}


@pytest.fixture(scope="module")
def logs(simulated) -> Path:
    return simulated(**SIM)[0]


@pytest.fixture
def config(tmp_path) -> Path:
    path = tmp_path / "pmwatch.toml"
    path.write_text("[detection]\nsettle_after_runs = 3\n")  # runs settle within the log: final verdicts appear
    return path


def grow(src: Path, dst: Path, fraction: float) -> None:
    """Append to the logs in ``dst`` what a controller has written of ``src``'s by then: the
    first ``fraction`` of each log's bytes, its daily files filled in order (a byte cut,
    anywhere in a record)."""
    dst.mkdir(parents=True, exist_ok=True)
    for kind in ("OperationData", "SensingData"):
        files = sorted(src.glob(f"{kind}*.xml"))
        left = int(sum(f.stat().st_size for f in files) * fraction)
        for f in files:
            data = f.read_bytes()[:left]
            left -= len(data)
            if data:
                with open(dst / f.name, "ab") as fh:
                    fh.write(data[fh.tell() :])


def test_a_log_read_in_cron_runs_ends_where_one_run_over_it_ends(logs, tmp_path, config):
    """The scenario of issue 29: half of the log, then the rest."""
    whole_status, whole = once(logs, tmp_path / "whole", config)
    assert whole["anomalies"] and whole_status in (1, 2)
    states = {a["state"] for a in whole["anomalies"]}
    assert states <= {"provisional", "final"} and "final" in states  # runs settled within the log

    growing = tmp_path / "logs"
    grow(logs, growing, 0.5)
    _, first = once(growing, tmp_path / "cron", config)
    assert first["cleared"] == []
    grow(logs, growing, 1.0)
    status, second = once(growing, tmp_path / "cron", config)
    reported = keys(first["anomalies"]) - keys(second["cleared"]) | keys(second["anomalies"])
    assert reported == keys(whole["anomalies"])
    assert keys(second["cleared"]) <= keys(first["anomalies"])
    assert all(a["state"] == "cleared" for a in second["cleared"])
    assert second["totals"]["cleared"] == len(second["cleared"])
    last_status, last = once(growing, tmp_path / "cron", config)
    assert (last_status, last["anomalies"], last["cleared"]) == (0, [], [])  # nothing new, nothing cleared
    assert status == (max((2 if a["severity"] == "critical" else 1 for a in second["anomalies"]), default=0))


@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cuts=st.lists(st.floats(0.02, 0.98), min_size=1, max_size=4).map(sorted))
def test_any_sequence_of_cron_runs_reports_what_one_run_reports(logs, tmp_path_factory, config, cuts):
    run = tmp_path_factory.mktemp("cron")
    _, whole = once(logs, run / "whole", config)
    growing, open_keys = run / "logs", set()
    for fraction in [*cuts, 1.0]:
        grow(logs, growing, fraction)
        _, doc = once(growing, run / "store", config)
        assert keys(doc["cleared"]) <= open_keys
        open_keys = (open_keys - keys(doc["cleared"])) | keys(doc["anomalies"])
    assert open_keys == keys(whole["anomalies"])
    status, doc = once(growing, run / "store", config)
    assert (status, doc["anomalies"], doc["cleared"]) == (0, [], [])


def test_a_fast_sample_of_random_cuts(logs, tmp_path, config):
    """Three cuts, one mid-boot, of the slow search above."""
    _, whole = once(logs, tmp_path / "whole", config)
    growing, open_keys = tmp_path / "logs", set()
    for fraction in (0.23, 0.61, 0.87, 1.0):
        grow(logs, growing, fraction)
        _, doc = once(growing, tmp_path / "store", config)
        open_keys = (open_keys - keys(doc["cleared"])) | keys(doc["anomalies"])
    assert open_keys == keys(whole["anomalies"])


def test_final_only_reports_a_verdict_once_it_cannot_change(logs, tmp_path, config):
    _, whole = once(logs, tmp_path / "whole", config)
    _, final = once(logs, tmp_path / "final", config, "--final-only")
    assert final["selection"]["final_only"] is True
    assert keys(final["anomalies"]) == keys(a for a in whole["anomalies"] if a["state"] == "final")
    assert all(a["state"] == "final" for a in final["anomalies"])


def test_text_nagios_and_prometheus_show_what_was_cleared(logs, tmp_path, config):
    """An operator goes back from a loose false-alarm target of the combined verdict to the
    default: what only the loose target flagged in runs not settled yet is cleared (a settled run
    keeps its verdicts, docs/operations.md)."""
    loose = tmp_path / "loose.toml"
    loose.write_text(config.read_text() + "[detectors.verdict]\nfalse_alarm = 0.3\n")
    _, before = once(logs, tmp_path / "store", loose)
    shutil.copytree(tmp_path / "store", tmp_path / "copy")
    _, after = once(logs, tmp_path / "copy", config, "--all")
    gone = keys(before["anomalies"]) - keys(after["anomalies"])
    assert gone, "the loose target flags more"
    store = ["--store", str(tmp_path / "store"), "--config", str(config)]
    prom = tmp_path / "pmwatch.prom"
    status, line, _ = in_process(str(logs), "--once", "--nagios", "--prom", str(prom), *store)
    assert status == 0 and line.startswith("PMWATCH OK - no new anomalies")  # a cleared alarm pages nobody
    assert f"; {len(gone)} cleared" in line and f"cleared={len(gone)};" in line
    metrics = prom.read_text()
    assert f'pmwatch_cleared_anomalies{{device="1"}} {len(gone)}' in metrics
    assert 'state="final"' in metrics
    once(logs, tmp_path / "store", loose)  # loose again: those anomalies are new again
    _, text, _ = in_process(str(logs), "--once", *store)
    assert f"cleared: {len(gone)} reported earlier, no longer anomalous" in text
    assert text.count("[cleared]") == min(15, sum(k[2] is not None for k in gone))


def test_the_memory_of_what_was_reported(tmp_path):
    def anomaly(pmi: int, state: str = "provisional") -> dict:
        return {"device": "1", "detector": "verdict", "pmi_idx": pmi, "start_ms": 1000 * pmi, "reasons": [], "state": state}

    log = ReportedLog(tmp_path)
    assert log.new([anomaly(1), anomaly(2)]) == [anomaly(1), anomaly(2)]
    log.add([anomaly(1), anomaly(2)], 5000)
    log.save()
    log.close()
    log = ReportedLog(tmp_path)
    assert log.new([anomaly(1), anomaly(2), anomaly(3)]) == [anomaly(3)]
    cleared = log.cleared([anomaly(2)])
    assert cleared == [{**anomaly(1), "state": "cleared"}]  # the record as reported
    assert log.cleared([anomaly(2)], devices={"2"}) == []  # a device the run did not see is not judged absent
    log.clear(cleared, 6000)
    log.update([anomaly(2, "final")])
    log.save()
    log.close()
    log = ReportedLog(tmp_path)
    assert log.cleared([anomaly(2)]) == []  # cleared once
    assert log.new([anomaly(1)]) == [anomaly(1)]  # anomalous again: reported again
    rows = {r["pmi_idx"]: r for r in feather.read_table(tmp_path / "reported.arrow").to_pylist()}
    assert rows[2]["state"] == "final" and rows[1]["cleared_at"] is not None


def test_a_memory_written_before_states_were_kept(tmp_path):
    old = pa.table(
        {
            "device": ["1"],
            "detector": ["verdict"],
            "pmi_idx": pa.array([7], pa.int32()),
            "joint": pa.array([None], pa.int8()),
            "parameter": pa.array([None], pa.string()),
            "start_time": pa.array([7000], pa.timestamp("ms", "UTC")),
            "reported_at": pa.array([9000], pa.timestamp("ms", "UTC")),
        }
    )
    from pmwatch.store.integrity import checked_table_bytes
    from pmwatch.store.segments import write_options

    (tmp_path / "reported.arrow").write_bytes(checked_table_bytes(old, write_options("reported")))
    log = ReportedLog(tmp_path)
    seven = {"device": "1", "detector": "verdict", "pmi_idx": 7, "start_ms": 7000, "reasons": [], "state": "final"}
    assert log.new([seven]) == []  # still known as reported
    assert log.cleared([]) == []  # but never listed as cleared: its record was not kept
