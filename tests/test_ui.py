"""The live UI with Textual's Pilot: tables, traceback, threshold, filter, snapshots, a real terminal."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from terminal import ANOMALY_ROW, Terminal, needs_tmux, walk_the_ui

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.pipeline import Ingest
from pmwatch.store import Store
from pmwatch.ui import make_app, outcome
from pmwatch.ui.screens.trace import TraceScreen
from pmwatch.ui.widgets.anomaly_table import AnomalyTable
from pmwatch.ui.widgets.pm_table import PMTable
from pmwatch.ui.widgets.status import StatusBar

SAMPLE = Path(__file__).parents[1] / "sample_logs"
TRUTH = json.loads((SAMPLE / "truth.json").read_text())["devices"][0]


def app_for(tmp_path: Path, logdir: Path = SAMPLE, config_file: Path = Path("/dev/null")):
    config = load_config(config_file)
    return make_app(logdir, Store(tmp_path / "store", logdir), config, build_detectors(config), follow=False, interval_s=0.05)


async def until(pilot, check, timeout: float = 20.0) -> None:
    """Let the app run until ``check()`` is true (or ``timeout`` seconds pass: the caller's assert
    then says what is missing). A loaded machine can take far longer than a fixed pause."""
    for _ in range(int(timeout / 0.05)):
        if check():
            return
        await pilot.pause(0.05)


async def settled(pilot, rows: int = 1) -> None:
    """Wait until the backlog is indexed and the anomalies table shows ``rows`` rows."""
    app = pilot.app
    for _ in range(400):
        await pilot.pause(0.05)
        snap = app.snapshot
        if (
            snap
            and snap.devices
            and snap.backlog_bytes == 0
            and snap.devices[0].counts["pmi_idx"] == TRUTH["counts"]["pmi_idx"]
            and app.query_one(AnomalyTable).row_count >= rows
        ):
            await pilot.pause(0.3)
            return
    raise AssertionError("the UI never showed the sample logs")


async def test_tables_fill_from_the_sample_logs(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        pm, anomalies = app.query_one(PMTable), app.query_one(AnomalyTable)
        assert pm.row_count == TRUTH["counts"]["pm_idx"]
        assert anomalies.row_count == sum(a.detector == "verdict" for a in app.snapshot.devices[0].anomalies)
        times = [a.t_ms for a in anomalies.rows_shown]
        assert times == sorted(times, reverse=True)  # newest first
        status = str(app.query_one("#status").render())
        assert "device 1" in status and f"PMIs {TRUTH['counts']['pmi_idx']}" in status and "threshold 0.15" in status
        await pilot.press("w")  # the static window's intervals join the table
        await until(pilot, lambda: anomalies.row_count > len(times))
        assert anomalies.row_count > len(times)


async def test_selecting_an_anomaly_shows_its_traceback(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        await settled(pilot)
        await pilot.press("n", "n")  # the third anomaly from the top
        chosen = app.query_one(AnomalyTable).selected()
        await pilot.press("enter")
        await until(pilot, lambda: isinstance(app.screen, TraceScreen))
        screen = app.screen
        assert isinstance(screen, TraceScreen)
        chain = screen.view.chain
        assert chain["pmi_idx"] == chosen.pmi_idx and chain["command"] == chosen.command and chain["motion"] == chosen.motion
        run = next(r for r in TRUTH["program_runs"] if r["program_idx"] == chain["program_idx"])
        assert (chain["program"], chain["version"], chain["boot_idx"]) == (run["program"], run["version"], run["boot_idx"])
        expected = (
            (chosen.joint, chosen.parameter) if chosen.joint is not None else (2, "current")
        )  # whole-execution reasons plot σ's channel
        assert (screen.view.joint, screen.view.parameter) == expected
        assert len(screen.view.curve[0]) > 10 and screen.view.rep_curve is not None
        text = screen.text()
        assert chosen.command in text and "ANOMALOUS" in text
        await pilot.press("c")  # next channel: the curves follow
        await until(pilot, lambda: (screen.view.joint, screen.view.parameter) != expected)
        assert (screen.view.joint, screen.view.parameter) != expected
        await pilot.press("escape")
        assert not isinstance(app.screen, TraceScreen)


def _once_count(threshold: float, tmp_path: Path, config_file: Path) -> int:
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "pmwatch",
            str(SAMPLE),
            "--once",
            "--json",
            "--all",
            "--threshold",
            str(threshold),
            "--store",
            str(tmp_path / f"once-{threshold}"),
            "--config",
            str(config_file),
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode in (0, 1, 2), result.stderr  # 1 or 2: it found anomalies
    return len({a["pmi_idx"] for a in json.loads(result.stdout)["anomalies"] if a["detector"] == "verdict"})


async def test_threshold_keys_agree_with_the_command_line(tmp_path):
    # the paper's method kept in the combined verdict: there the threshold moves the verdict too
    kept = tmp_path / "keep.toml"
    kept.write_text('[detectors.verdict]\nkeep = ["pm_method"]\n')
    app = app_for(tmp_path, config_file=kept)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        assert app.snapshot.devices[0].anomalous_pmis == _once_count(0.15, tmp_path, kept)
        await pilot.press("minus", "minus")  # 0.15 → 0.05: strict, as for chip assembly
        await until(pilot, lambda: app.snapshot.threshold == pytest.approx(0.05))
        assert app.snapshot.threshold == pytest.approx(0.05)
        strict = app.snapshot.devices[0].anomalous_pmis
        assert strict == _once_count(0.05, tmp_path, kept) and strict > _once_count(0.15, tmp_path, kept)
        await until(pilot, lambda: "threshold 0.05" in str(app.query_one("#status").render()))  # the next coalesced refresh
        assert "threshold 0.05" in str(app.query_one("#status").render())


async def test_the_filter_narrows_both_tables(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        pm, anomalies = app.query_one(PMTable), app.query_one(AnomalyTable)
        all_pm, all_anomalies = pm.row_count, anomalies.row_count
        program = anomalies.rows_shown[0].program
        await pilot.press("slash", *program.lower(), "enter")
        await until(pilot, lambda: pm.row_count < all_pm)
        assert 0 < pm.row_count < all_pm and 0 < anomalies.row_count <= all_anomalies
        assert all(a.program == program for a in anomalies.rows_shown)
        await pilot.press("slash", "space", *"j2", "space", *"current", "enter")
        await until(pilot, lambda: all(a.joint == 2 and a.parameter == "current" for a in anomalies.rows_shown))
        assert all(a.joint == 2 and a.parameter == "current" for a in anomalies.rows_shown)
        await pilot.press("escape")
        await until(pilot, lambda: pm.row_count == all_pm and anomalies.row_count == all_anomalies)
        assert pm.row_count == all_pm and anomalies.row_count == all_anomalies


async def test_help_lists_every_key(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        from pmwatch.ui.screens.help import KEYS, HelpScreen

        await pilot.press("question_mark")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))

        assert isinstance(app.screen, HelpScreen)
        bound = {b.key for b in app.BINDINGS}
        for key in ("q", "slash", "space", "d", "e", "w", "s"):
            assert any(key in k.split(",") for k in bound)
        assert len(KEYS) >= 13
        await pilot.press("escape")
        assert not isinstance(app.screen, HelpScreen)


async def test_a_pipeline_error_is_shown_not_fatal(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "OperationData.xml").write_bytes(b'<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "b">]><OperationData/>')
    app = app_for(tmp_path, logs)
    async with app.run_test(size=(100, 30)) as pilot:
        await until(pilot, lambda: app.snapshot and app.snapshot.devices and app.snapshot.devices[0].problems)
        assert app.snapshot.devices[0].problems == {"refused_file": 1}
        await pilot.press("e")
        await until(pilot, lambda: "refused" in str(app.query_one("#problems").render()))
        assert "refused" in str(app.query_one("#problems").render())
        assert app.is_running


# --- snapshots -----------------------------------------------------------------------------------


def test_main_screen_snapshot(snap_compare, tmp_path):
    async def ready(pilot):
        await settled(pilot)

    assert snap_compare(app_for(tmp_path), terminal_size=(100, 30), run_before=ready)


def test_traceback_screen_snapshot(snap_compare, tmp_path):
    async def ready(pilot):
        await settled(pilot)
        await pilot.press("enter")
        await until(pilot, lambda: isinstance(pilot.app.screen, TraceScreen))
        await pilot.pause(0.3)

    assert snap_compare(app_for(tmp_path), terminal_size=(100, 34), run_before=ready)


# --- a real terminal -----------------------------------------------------------------------------


@needs_tmux
def test_real_terminal_follows_a_live_log(tmp_path):
    logs = tmp_path / "logs"
    writer = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "pmwatch",
            "simulate",
            str(logs),
            "--seed",
            "44",
            "--boots",
            "1-1",
            "--runs",
            "3-3",
            "--iterations",
            "5-5",
            "--fault-rate",
            "0.1",
            "--power-loss-rate",
            "0",
            "--live",
            "--speed",
            "20",
        ]
    )
    try:
        while not (logs / "SensingData.xml").exists():
            time.sleep(0.05)
        command = f"{sys.executable} -m pmwatch {logs} --store {tmp_path / 'store'}"
        with Terminal(command, tmp_path, tmp_path / "exit-status") as term:
            first = term.wait_for(lambda s: "PM_idx variances" in s and "device 1" in s)

            def anomalous(s: str) -> int:
                m = re.search(r"anomalous (\d+)", s)
                return int(m.group(1)) if m else 0

            later = term.wait_for(
                lambda s: anomalous(s) > 0 and ANOMALY_ROW.search(s) is not None
            )  # rows appeared while the log grew
            assert later != first
            walk_the_ui(term)
    finally:
        writer.kill()
        writer.wait()


@needs_tmux
def test_real_terminal_a_ui_that_crashes_exits_3_with_one_line(tmp_path):
    """The command's own path, in a terminal: Textual's traceback is not printed, one line names the crash report."""
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(
        "import pmwatch.ui.app as a\n"
        "def on_mount(self):\n"
        "    raise RuntimeError('made to fail on mount')\n"
        "a.PmwatchApp.on_mount = on_mount\n"
    )
    command = f"{sys.executable} -m pmwatch {SAMPLE} --store {tmp_path / 'store'}"
    env = {"PYTHONPATH": str(hook), "XDG_STATE_HOME": str(tmp_path / "state")}
    with Terminal(command, tmp_path, tmp_path / "exit-status", env=env) as term:
        assert term.exit_status(timeout=60) == 3
        screen = term.screen(history=True)
    lines = [line for line in screen.splitlines() if line.strip() and not line.startswith("Pane is dead")]
    assert lines[-1].startswith("pmwatch: internal error, please report it: RuntimeError: made to fail on mount"), screen
    assert "Traceback" not in screen and "on_mount" not in screen, screen
    reports = list((tmp_path / "state" / "pmwatch" / "crash").glob("pmwatch-crash-*.txt"))
    assert len(reports) == 1 and "made to fail on mount" in reports[0].read_text() and "def on_mount" in reports[0].read_text()


async def test_a_refresh_while_the_app_closes_is_skipped(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        await settled(pilot)
        await app.query_one(StatusBar).remove()  # as when the app tears its widgets down
        app._fresh = True
        app._render_snapshot()  # the interval timer's call: nothing to draw on, no error
        assert app._fresh


async def test_a_refresh_after_the_last_screen_is_gone_is_skipped(tmp_path, monkeypatch):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        await settled(pilot)
        with monkeypatch.context() as m:
            m.setattr(type(app), "screen_stack", property(lambda self: []))  # as when the app has popped its screens
            app._fresh = True
            app._render_snapshot()  # the interval timer's last call: no screen, no error
            assert app._fresh


# --- failures: a non-zero exit status and one line, the traceback in a crash report --------------


async def test_a_crash_on_mount_exits_3_with_one_line_and_a_crash_report(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    app = app_for(tmp_path)

    def broken_compose(self):
        raise RuntimeError("a widget that cannot be built")

    monkeypatch.setattr(type(app), "compose", broken_compose)
    with pytest.raises(RuntimeError):
        async with app.run_test(size=(100, 30)) as pilot:
            await pilot.pause(0.2)
    status, line = outcome(app)
    assert status == 3 and "\n" not in line
    assert line.startswith("internal error, please report it: RuntimeError: a widget that cannot be built (the traceback is in ")
    report = Path(line.rsplit("the traceback is in ", 1)[1].rstrip(")"))
    assert report.is_relative_to(tmp_path / "state" / "pmwatch" / "crash")
    assert "broken_compose" in report.read_text() and "while: the live UI" in report.read_text()


async def test_a_pipeline_that_stops_on_a_bug_is_shown_then_exits_3(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    app = app_for(tmp_path)

    def broken_judge(self, *args, **kwargs):
        raise ZeroDivisionError("a bug in judging")

    monkeypatch.setattr(Ingest, "judge", broken_judge)
    async with app.run_test(size=(100, 30)) as pilot:
        await until(pilot, lambda: app.failed is not None)
        assert app.is_running  # the error stays on screen until the user quits
        assert "ZeroDivisionError: a bug in judging" in str(app.query_one("#problems").render())
        await pilot.press("q")
    status, line = outcome(app)
    assert status == 3 and line == app.failed and "\n" not in line
    report = Path(line.rsplit("the traceback is in ", 1)[1].rstrip(")"))
    assert "broken_judge" in report.read_text() and "pipeline thread" in report.read_text()


async def test_quitting_a_healthy_ui_exits_0(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        await pilot.press("q")
    assert outcome(app) == (0, None)


async def test_a_traceback_that_cannot_be_given_is_a_notice_not_a_failure(tmp_path, monkeypatch):
    app = app_for(tmp_path)
    notices: list[str] = []
    monkeypatch.setattr(app, "notify", lambda message, **kw: notices.append(message))
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        app.request_trace("1", 10**6, 2, "current")
        await until(pilot, lambda: bool(notices))
        assert notices == ["no judged execution PMI 1000000 on device 1"]
        await pilot.press("q")
    assert app.failed is None and outcome(app) == (0, None)
