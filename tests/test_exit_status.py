"""Honest exit statuses: a bug in any mode or subcommand exits 3 with one line on stderr that names
its crash report, never a traceback and never 0. The bug is put in with a ``sitecustomize`` on
the child's path, as real code would fail: the product has no switch for it. Output that cannot
be written (a full disk, a closed stdout, a reader gone) exits 3 in one line too, and an
interrupted run 130; --once then reports its anomalies again next run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import jsonschema
import pytest

from pmwatch import package_files

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"

STORE = ["--store", "{tmp}/store"]
# mode -> (the module, the function made to fail in it, the arguments after `pmwatch`)
BROKEN = {
    "--once": ("pmwatch.report", "summary", [SAMPLE, "--once", *STORE]),
    "--once --json": ("pmwatch.report", "summary", [SAMPLE, "--once", "--json", *STORE]),
    "--jsonl": ("pmwatch.pipeline.ingest", "Ingest.follow", [SAMPLE, "--jsonl", *STORE]),
    "trace": ("pmwatch.results.trace", "trace", ["trace", SAMPLE, "1", *STORE]),
    "export": ("pmwatch.export", "export", ["export", SAMPLE, "{tmp}/out", *STORE]),
    "evaluate": ("pmwatch.evaluate", "device_report", ["evaluate", SAMPLE, *STORE]),
    "plugins": ("pmwatch.plugins", "plugin_infos", ["plugins", "--config", "/dev/null"]),
}


def _hook(folder: Path, module: str, name: str) -> Path:
    """A sitecustomize that replaces ``module.name`` (``Class.method`` too) with a function that raises."""
    folder.mkdir()
    owner, _, attr = name.rpartition(".")
    target = f"m.{owner}" if owner else "m"
    (folder / "sitecustomize.py").write_text(
        f"import importlib\nm = importlib.import_module({module!r})\n"
        f"def broken(*args, **kwargs):\n    raise RuntimeError('made to fail in {name}')\n"
        f"setattr({target}, {attr!r}, broken)\n"
    )
    return folder


@pytest.mark.parametrize("mode", BROKEN)
def test_a_bug_exits_3_with_one_line_and_a_crash_report(mode, tmp_path):
    module, name, args = BROKEN[mode]
    hook = _hook(tmp_path / "hook", module, name)
    argv = [str(a).replace("{tmp}", str(tmp_path)) for a in args]
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "PYTHONPATH": str(hook), "XDG_STATE_HOME": str(tmp_path / "state")}
    run = subprocess.run([sys.executable, "-m", "pmwatch", *argv], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 3, (run.returncode, run.stderr)
    lines = run.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in run.stderr, run.stderr
    assert lines[0].startswith(
        f"pmwatch: internal error, please report it: RuntimeError: made to fail in {name} (the traceback is in "
    )
    report = Path(lines[0].rsplit("the traceback is in ", 1)[1].rstrip(")"))
    assert report.parent == tmp_path / "state" / "pmwatch" / "crash"
    text = report.read_text()
    assert "Traceback (most recent call last)" in text and ", in broken" in text
    assert f"argv: {' '.join(argv)}" in text


def test_a_crash_report_falls_back_to_the_temporary_directory(tmp_path, monkeypatch):
    from pmwatch import crash

    blocked = tmp_path / "state"
    blocked.write_text("a file where the state directory would be")
    monkeypatch.setenv("XDG_STATE_HOME", str(blocked))
    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    monkeypatch.setattr("tempfile.tempdir", None)
    try:
        raise KeyError("x")
    except KeyError as exc:
        report = crash.write_report(exc, ["--once"], context="a test")
    assert report is not None and report.parent == tmp_path / "tmp"
    assert "KeyError: 'x'" in report.read_text() and "while: a test" in report.read_text()
    assert crash.one_line("KeyError: 'x'", report).endswith(f"(the traceback is in {report})")
    assert crash.one_line("KeyError: 'x'", None).endswith("(no crash report could be written)")


# Output failures: the real console script, its stdout a full disk, a pipe nobody reads, or closed.
PMWATCH = Path(sys.executable).parent / "pmwatch"
VALIDATOR = jsonschema.Draft202012Validator(json.loads(package_files.read_text("report.schema.json")))
# mode -> the arguments after `pmwatch`: every form of output --once has, and each command that prints
PRINTING = {
    "--once": [SAMPLE, "--once", *STORE],
    "--once --json": [SAMPLE, "--once", "--json", *STORE],
    "--once --nagios": [SAMPLE, "--once", "--nagios", *STORE],
    "--once --prom": [SAMPLE, "--once", "--prom", "{tmp}/pmwatch.prom", *STORE],
    "--jsonl": [SAMPLE, "--jsonl", *STORE],
    "trace": ["trace", SAMPLE, "1", *STORE],
    "export": ["export", SAMPLE, "{tmp}/out", *STORE],
    "evaluate": ["evaluate", SAMPLE, *STORE],
    "plugins": ["plugins", "--config", "/dev/null"],
    "schema": ["schema"],
    "config --show": ["config", "--show", "--config", "/dev/null"],
}
# how stdout fails -> what the one line says
FAILING = {"full": "No space left on device", "pipe closed": "the reader closed the pipe", "closed": "stdout is closed"}


def _argv(args: list, tmp: Path) -> list[str]:
    return [str(a).replace("{tmp}", str(tmp)) for a in args]


def _env(tmp: Path) -> dict[str, str]:
    return {"PATH": "/usr/bin:/bin", "HOME": str(tmp), "XDG_STATE_HOME": str(tmp / "state")}


def _with_failing_stdout(how: str, argv: list[str], tmp: Path) -> subprocess.CompletedProcess:
    """Run pmwatch with its stdout ``how`` (a key of FAILING)."""
    if how == "closed":  # file descriptor 1 closed before pmwatch starts
        return subprocess.run(
            ["sh", "-c", 'exec "$0" "$@" >&-', PMWATCH, *argv], stderr=subprocess.PIPE, text=True, env=_env(tmp), timeout=300
        )
    if how == "full":
        with open("/dev/full", "w") as full:
            return subprocess.run([PMWATCH, *argv], stdout=full, stderr=subprocess.PIPE, text=True, env=_env(tmp), timeout=300)
    read, write = os.pipe()
    os.close(read)
    try:
        return subprocess.run([PMWATCH, *argv], stdout=write, stderr=subprocess.PIPE, text=True, env=_env(tmp), timeout=300)
    finally:
        os.close(write)


def _once_json(tmp: Path) -> dict:
    run = subprocess.run(
        [PMWATCH, SAMPLE, "--once", "--json", "--store", tmp / "store"],
        capture_output=True,
        text=True,
        env=_env(tmp),
        timeout=300,
    )
    doc = json.loads(run.stdout)
    VALIDATOR.validate(doc)
    assert doc["exit_status"] == run.returncode
    return doc


def _reported_again(tmp: Path) -> None:
    """The next run reports every anomaly of the store as new, as its first run would; the one after, none."""
    again = _once_json(tmp)
    assert again["selection"]["first_run"] and again["totals"]["reported"] == again["totals"]["current"] > 0
    assert _once_json(tmp)["totals"]["reported"] == 0


@pytest.mark.parametrize("how", FAILING)
@pytest.mark.parametrize("mode", PRINTING)
def test_output_that_cannot_be_written_exits_3_in_one_line_and_is_reported_again(mode, how, tmp_path):
    run = _with_failing_stdout(how, _argv(PRINTING[mode], tmp_path), tmp_path)
    assert run.returncode == 3, (run.returncode, run.stderr)
    assert run.stderr.splitlines() == [f"pmwatch: cannot write the report to stdout: {FAILING[how]}"], run.stderr
    if mode.startswith("--once"):
        _reported_again(tmp_path)


def test_a_reader_that_stops_after_10_bytes_is_an_output_failure(tmp_path):
    # `pmwatch LOGDIR --once --json | head -c 10`: the report (280 kB) is larger than the pipe holds
    with subprocess.Popen(
        [PMWATCH, SAMPLE, "--once", "--json", "--store", tmp_path / "store"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=_env(tmp_path),
    ) as run:
        head = run.stdout.read(10)
        run.stdout.close()
        stderr = run.stderr.read().decode()
        run.wait(timeout=300)
    assert head == b'{\n "schema' and run.returncode == 3, (run.returncode, stderr)
    assert stderr.splitlines() == ["pmwatch: cannot write the report to stdout: the reader closed the pipe"], stderr
    _reported_again(tmp_path)


@pytest.fixture(scope="module")
def large_log(tmp_path_factory):
    """A log that takes --once about a second to read: long enough to be interrupted while it runs."""
    from pmwatch.sim import SimOptions, simulate

    logs = tmp_path_factory.mktemp("large")
    simulate(logs, SimOptions(seed=71, boots_per_day=(4, 4), runs_per_boot=(3, 3), iterations=(6, 6)))
    return logs


@pytest.mark.parametrize("form", ["text", "--json", "--nagios"])
def test_ctrl_c_on_once_exits_130_in_one_line_and_the_next_run_reports_everything(form, large_log, tmp_path):
    store = tmp_path / "store"
    extra = [] if form == "text" else [form]
    with subprocess.Popen(
        [PMWATCH, large_log, "--once", *extra, "--store", store],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=_env(tmp_path),
        start_new_session=True,
    ) as run:
        deadline = time.monotonic() + 60
        while not (store / "pmwatch-store.json").exists() and run.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        os.killpg(run.pid, signal.SIGINT)  # what Ctrl-C does: the terminal signals the foreground process group
        stdout, stderr = run.communicate(timeout=300)
    assert run.returncode == 130, (run.returncode, stderr)
    assert stderr.splitlines() == ["pmwatch: interrupted"], stderr
    if form == "--json":
        doc = json.loads(stdout)
        VALIDATOR.validate(doc)
        assert (doc["exit_status"], doc["status"], doc["error"]) == (130, "UNKNOWN", "interrupted")
    else:
        assert stdout == ("PMWATCH UNKNOWN - interrupted\n" if form == "--nagios" else "")
    again = subprocess.run(
        [PMWATCH, large_log, "--once", "--json", "--store", store],
        capture_output=True,
        text=True,
        env=_env(tmp_path),
        timeout=300,
    )
    doc = json.loads(again.stdout)
    assert (
        doc["selection"]["first_run"]
        and doc["totals"]["reported"] == doc["totals"]["current"] > 0
        and again.returncode == doc["exit_status"]
    )


def test_a_stdout_whose_encoding_lacks_a_character_of_the_report_is_an_output_failure(tmp_path):
    run = subprocess.run(
        [PMWATCH, SAMPLE, "--once", "--store", tmp_path / "store"],
        capture_output=True,
        text=True,
        env={**_env(tmp_path), "PYTHONIOENCODING": "ascii"},
        timeout=300,
    )
    assert run.returncode == 3 and run.stderr.splitlines() == [
        "pmwatch: cannot write the report to stdout: its encoding, ascii, has no '\\u03c3' (PYTHONIOENCODING=utf-8 gives it one)"
    ], run.stderr
    _reported_again(tmp_path)
