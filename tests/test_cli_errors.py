"""Error paths with a next step, through the real command line: no log directory (how to give
one), a mistyped option or subcommand (what was likely meant), a store bound only to a log
directory that is there, ``export`` with one directory, ``--prom`` into a missing directory;
and ``--prom`` and ``--nagios`` per the textfile collector's and the Nagios plugin conventions."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from pmwatch.nagios import status_line

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"


def _pmwatch(args: list[str], tmp: Path, cwd: Path | None = None, **env: str) -> subprocess.CompletedProcess:
    environ = {k: v for k, v in os.environ.items() if k != "PMWATCH_LOGDIR"}
    environ.update(HOME=str(tmp / "home"), XDG_STATE_HOME=str(tmp / "state"), XDG_CONFIG_HOME=str(tmp / "cfg"), **env)
    return subprocess.run(
        [sys.executable, "-m", "pmwatch", *map(str, args)], capture_output=True, text=True, env=environ, cwd=cwd, timeout=300
    )


def _last_line(run: subprocess.CompletedProcess) -> str:
    lines = run.stderr.strip().splitlines()
    assert lines and "Traceback" not in run.stderr, run.stderr
    return lines[-1]


@pytest.mark.skipif(Path("/var/log/cobot").exists(), reason="this machine has the default log directory")
def test_no_log_directory_says_how_to_give_one(tmp_path):
    run = _pmwatch(["--once"], tmp_path)
    line = _last_line(run)
    assert run.returncode == 3 and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert line.startswith("pmwatch: /var/log/cobot (the default): no such log directory")
    assert "pmwatch LOGDIR" in line and "PMWATCH_LOGDIR" in line and "sample_logs" in line
    env_run = _pmwatch(["--once"], tmp_path, PMWATCH_LOGDIR=str(tmp_path / "gone"))
    assert env_run.returncode == 3 and f"{tmp_path / 'gone'} ($PMWATCH_LOGDIR): no such log directory" in env_run.stderr


@pytest.mark.parametrize(
    "args, hint",
    [
        ([SAMPLE, "--onec"], "unrecognized arguments: --onec (did you mean --once?)"),
        ([SAMPLE, "--once", "--nagois"], "(did you mean --nagios?)"),
        (["export", SAMPLE, "OUT", "--formt", "csv"], "(did you mean --format?)"),
        (["exprot", SAMPLE], "exprot: no such log directory, nor a command (did you mean export?)"),
        (["trac", SAMPLE, "3"], "(did you mean trace?)"),
    ],
)
def test_a_mistyped_option_or_command_names_what_was_meant(args, hint, tmp_path):
    run = _pmwatch(args, tmp_path)
    assert run.returncode == 3 and hint in _last_line(run), run.stderr
    assert not (tmp_path / "state").exists(), "nothing ran"


def test_a_store_is_bound_only_to_a_log_directory_that_is_there(tmp_path):
    store = tmp_path / "S"
    failed = _pmwatch(["/nonexistent", "--once", "--store", store], tmp_path)
    assert failed.returncode == 3 and _last_line(failed) == "pmwatch: /nonexistent: no such log directory"
    assert not store.exists()
    fixed = _pmwatch([SAMPLE, "--once", "--store", store], tmp_path)
    assert fixed.returncode in (0, 1, 2), fixed.stderr


def test_export_with_one_directory_holding_logs_refuses_the_ambiguity(tmp_path):
    before = sorted(p.name for p in SAMPLE.iterdir())
    run = _pmwatch(["export", "sample_logs", "--store", tmp_path / "S"], tmp_path, cwd=SAMPLE.parent, PMWATCH_LOGDIR=str(SAMPLE))
    assert run.returncode == 3, run.stderr
    assert "export sample_logs: one directory given, taken as OUT" in _last_line(run)
    assert "pmwatch export LOGDIR OUT" in _last_line(run)
    assert sorted(p.name for p in SAMPLE.iterdir()) == before and not (tmp_path / "S").exists()


def test_prom_into_a_missing_directory_exits_3_and_creates_nothing(tmp_path):
    target = tmp_path / "missing" / "pmwatch.prom"
    run = _pmwatch([SAMPLE, "--once", "--store", tmp_path / "S", "--prom", target], tmp_path)
    assert run.returncode == 3 and f"--prom {target}: no such directory" in _last_line(run)
    assert not target.parent.exists()
    assert not (tmp_path / "S").exists(), "refused before the run"


def test_prom_follows_the_textfile_collector_conventions(tmp_path):
    target = tmp_path / "pmwatch.prom"
    run = _pmwatch([SAMPLE, "--once", "--store", tmp_path / "S", "--prom", target], tmp_path)
    assert run.returncode in (0, 1, 2), run.stderr
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == [], "no temporary file left"
    text = target.read_text()
    assert text.endswith("\n")
    helped = set(re.findall(r"^# HELP (\w+) \S", text, re.M))
    typed = dict(re.findall(r"^# TYPE (\w+) (counter|gauge)$", text, re.M))
    samples = re.findall(r"^(\w+)(?:\{[^}]*\})? (\S+)$", text, re.M)
    assert samples and helped == set(typed)
    for name, value in samples:
        assert name in typed, name
        float(value)
    assert all(name.endswith("_total") for name, kind in typed.items() if kind == "counter")


def test_nagios_is_a_plugin_status_line_with_perfdata(tmp_path):
    run = _pmwatch([SAMPLE, "--once", "--all", "--nagios", "--store", tmp_path / "S"], tmp_path)
    status = {0: "OK", 1: "WARNING", 2: "CRITICAL"}[run.returncode]
    line = run.stdout.strip()
    assert "\n" not in line and line.startswith(f"PMWATCH {status} - ")
    text, _, perf = line.partition(" | ")
    assert "|" not in text and re.fullmatch(r"('[^']+'|[\w.-]+)=[\d.]+[a-z]*;[\d]*;[\d]*;0( \S+)*", perf), perf


@pytest.mark.unit
@pytest.mark.parametrize(
    "n, mode, said", [(1, "new", "1 new anomaly ("), (2, "new", "2 new anomalies ("), (1, "all", "1 anomaly reported (")]
)
def test_nagios_counts_agree_with_their_noun(n, mode, said):
    anomaly = {"severity": "warning", "pmi_idx": 4, "program": "P", "motion": "M", "device": "1", "detector": "verdict"}
    device = {"device": "1", "problems": {}, "counts": {"pmi_idx": 9}, "lag_s": 1.0, "anomalies": {"reported": n}}
    doc = {
        "anomalies": [anomaly] * n,
        "totals": {"reported": n, "critical": 0, "current": n},
        "devices": [device],
        "selection": {"mode": mode},
        "problems": {},
        "status": "WARNING",
    }
    assert status_line(doc).startswith(f"PMWATCH WARNING - {said}")
