"""The installed product, as a user gets it: the console script of a pmwatch installed from a wheel
or an sdist into a virtual environment of its own, run from a directory outside the checkout.

Run by .ci/run, once per kind of install: ``python -m pytest tests/installed --installed
VENV/bin/pmwatch [--installed-c absent]``. Nothing here imports pmwatch: every check goes through
the console script, as a user's would."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import jsonschema
import pyarrow.dataset as ds
import pytest
from terminal import Terminal, needs_tmux, walk_the_ui

ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "sample_logs"
SAMPLE_COUNTS = json.loads((SAMPLE / "truth.json").read_text())["devices"][0]["counts"]


@pytest.fixture(scope="module")
def pmwatch(request) -> Path:
    script = request.config.getoption("--installed").absolute()
    assert script.is_file(), f"no console script at {script}"
    assert not script.is_relative_to(ROOT), f"{script} is inside the checkout: install into a virtual environment outside it"
    return script


@pytest.fixture
def elsewhere(tmp_path) -> Path:
    """A working directory that is not the checkout."""
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    return cwd


def run(pmwatch: Path, *args: object, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([str(pmwatch), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_it_is_the_installed_pmwatch_with_the_expected_modules(pmwatch, elsewhere, request):
    python = pmwatch.parent / "python"
    where = subprocess.run(
        [str(python), "-I", "-c", "import pmwatch; print(pmwatch.__file__)"],
        cwd=elsewhere,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert not Path(where).is_relative_to(ROOT), f"{where} is the checkout, not an install"
    assert "site-packages" in Path(where).parts
    compiled = subprocess.run(
        [str(python), "-I", "-c", "import pmwatch.parse._scan, pmwatch.index._features"],
        cwd=elsewhere,
        capture_output=True,
        text=True,
    )
    if request.config.getoption("--installed-c") == "built":
        assert compiled.returncode == 0, f"the C modules were not built: {compiled.stderr}"
    else:
        assert compiled.returncode != 0, "the C modules are there, but this install was to have the numpy fallback only"
    version = run(pmwatch, "--version", cwd=elsewhere)
    assert version.returncode == 0 and version.stdout.startswith("pmwatch ")


def test_once_json_validates_against_the_installed_schema(pmwatch, elsewhere, tmp_path):
    schema = run(pmwatch, "schema", cwd=elsewhere)
    assert schema.returncode == 0, schema.stderr
    validator = jsonschema.Draft202012Validator(json.loads(schema.stdout), format_checker=jsonschema.FormatChecker())
    first = run(pmwatch, SAMPLE, "--once", "--json", "--store", tmp_path / "store", cwd=elsewhere)
    assert first.returncode in (1, 2), first.stderr  # the sample logs hold labelled faults
    doc = json.loads(first.stdout)
    validator.validate(doc)
    assert doc["exit_status"] == first.returncode and doc["anomalies"]
    counts = doc["devices"][0]["counts"]
    assert {k: counts[k] for k in ("boot_idx", "program_idx", "pmi_idx")} == {
        k: SAMPLE_COUNTS[k] for k in ("boot_idx", "program_idx", "pmi_idx")
    }
    again = run(pmwatch, SAMPLE, "--once", "--json", "--store", tmp_path / "store", cwd=elsewhere)
    assert again.returncode == 0, again.stderr  # ran, nothing new
    validator.validate(json.loads(again.stdout))


def test_plugins_lists_the_shipped_detectors(pmwatch, elsewhere):
    listed = run(pmwatch, "plugins", "--json", cwd=elsewhere)
    assert listed.returncode == 0, listed.stderr
    names = {d["name"] for p in json.loads(listed.stdout)["plugins"] for d in p["detectors"]}
    assert {"median_residual", "variance_filter", "static_window", "verdict"} <= names


def test_simulate_then_once_trace_and_export(pmwatch, elsewhere, tmp_path):
    logs, store, out = tmp_path / "logs", tmp_path / "store", tmp_path / "export"
    made = run(
        pmwatch,
        "simulate",
        logs,
        "--seed",
        5,
        "--boots",
        "1-1",
        "--runs",
        "2-2",
        "--iterations",
        "5-5",
        "--fault-rate",
        "0.1",
        "--power-loss-rate",
        "0",
        cwd=elsewhere,
    )
    assert made.returncode == 0 and made.stdout.startswith(f"wrote {logs}"), made.stderr
    once = run(pmwatch, logs, "--once", "--json", "--store", store, cwd=elsewhere)
    assert once.returncode in (1, 2), once.stderr
    anomaly = json.loads(once.stdout)["anomalies"][0]
    trace = run(pmwatch, "trace", logs, anomaly["pmi_idx"], "--json", "--store", store, cwd=elsewhere)
    assert trace.returncode == 0, trace.stderr
    assert json.loads(trace.stdout)["pmi_idx"] == anomaly["pmi_idx"]
    exported = run(pmwatch, "export", logs, out, "--store", store, cwd=elsewhere)
    assert exported.returncode == 0, exported.stderr
    executions = ds.dataset(out / "pmis", format="parquet", partitioning="hive").to_table()
    assert executions.num_rows == json.loads(once.stdout)["devices"][0]["counts"]["pmi_idx"]


@needs_tmux
def test_the_live_ui_in_a_real_terminal(pmwatch, elsewhere, tmp_path):
    command = f"{pmwatch} {SAMPLE} --store {tmp_path / 'store'}"
    with Terminal(command, elsewhere, tmp_path / "exit-status") as term:
        walk_the_ui(term)


@needs_tmux
def test_a_live_ui_that_crashes_exits_3_with_one_line(pmwatch, elsewhere, tmp_path):
    hook = tmp_path / "hook"
    hook.mkdir()  # a sitecustomize that breaks the installed app on mount, as a bug would
    (hook / "sitecustomize.py").write_text(
        "import pmwatch.ui.app as a\n"
        "def on_mount(self):\n    raise RuntimeError('made to fail on mount')\n"
        "a.PmwatchApp.on_mount = on_mount\n"
    )
    env = {"PYTHONPATH": str(hook), "XDG_STATE_HOME": str(tmp_path / "state")}
    with Terminal(f"{pmwatch} {SAMPLE} --store {tmp_path / 'store'}", elsewhere, tmp_path / "exit-status", env=env) as term:
        assert term.exit_status(timeout=60) == 3
        lines = [line for line in term.screen(history=True).splitlines() if line.strip() and not line.startswith("Pane is dead")]
    assert lines[-1].startswith("pmwatch: internal error, please report it: RuntimeError: made to fail on mount"), lines
    assert (tmp_path / "state" / "pmwatch" / "crash").is_dir()
