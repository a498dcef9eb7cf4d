"""The live UI with Textual's Pilot: tables, traceback, threshold, filter, snapshots, a real terminal."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.store import Store
from pmwatch.ui import make_app
from pmwatch.ui.screens.trace import TraceScreen
from pmwatch.ui.widgets.anomaly_table import AnomalyTable
from pmwatch.ui.widgets.pm_table import PMTable
from pmwatch.ui.widgets.status import StatusBar

SAMPLE = Path(__file__).parents[1] / "sample_logs"
TRUTH = json.loads((SAMPLE / "truth.json").read_text())["devices"][0]


def app_for(tmp_path: Path, logdir: Path = SAMPLE):
    config = load_config(Path("/dev/null"))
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
        if snap and snap.devices and snap.backlog_bytes == 0 and snap.devices[0].counts["pmi_idx"] == TRUTH["counts"]["pmi_idx"] \
                and app.query_one(AnomalyTable).row_count >= rows:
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
        expected = (chosen.joint, chosen.parameter) if chosen.joint is not None else (2, "current")  # whole-execution reasons plot σ's channel
        assert (screen.view.joint, screen.view.parameter) == expected
        assert len(screen.view.curve[0]) > 10 and screen.view.rep_curve is not None
        text = screen.text()
        assert chosen.command in text and "ANOMALOUS" in text
        await pilot.press("c")  # next channel: the curves follow
        await until(pilot, lambda: (screen.view.joint, screen.view.parameter) != expected)
        assert (screen.view.joint, screen.view.parameter) != expected
        await pilot.press("escape")
        assert not isinstance(app.screen, TraceScreen)


def _once_count(threshold: float, tmp_path: Path) -> int:
    result = subprocess.run([sys.executable, "-m", "pmwatch", str(SAMPLE), "--once", "--json", "--all", "--threshold", str(threshold),
                             "--store", str(tmp_path / f"once-{threshold}")], capture_output=True, text=True)
    assert result.returncode in (0, 1, 2), result.stderr  # 1 or 2: it found anomalies
    return len({a["pmi_idx"] for a in json.loads(result.stdout)["anomalies"] if a["detector"] == "verdict"})


async def test_threshold_keys_agree_with_the_command_line(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        assert app.snapshot.devices[0].anomalous_pmis == _once_count(0.15, tmp_path)
        await pilot.press("minus", "minus")  # 0.15 → 0.05: strict, as for chip assembly
        await until(pilot, lambda: app.snapshot.threshold == pytest.approx(0.05))
        assert app.snapshot.threshold == pytest.approx(0.05)
        strict = app.snapshot.devices[0].anomalous_pmis
        assert strict == _once_count(0.05, tmp_path) and strict > _once_count(0.15, tmp_path)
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

@pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux (.ci/run installs it)")
def test_real_terminal_follows_a_live_log(tmp_path):
    logs, session = tmp_path / "logs", f"pmwatch-test-{time.time_ns()}"
    writer = subprocess.Popen([sys.executable, "-m", "pmwatch", "simulate", str(logs), "--seed", "44", "--boots", "1-1", "--runs", "3-3",
                               "--iterations", "5-5", "--fault-rate", "0.1", "--power-loss-rate", "0", "--live", "--speed", "20"])
    try:
        while not (logs / "SensingData.xml").exists():
            time.sleep(0.05)
        # the terminal's own size, not one inherited from the test runner's environment
        status_file = tmp_path / "exit-status"
        command = f"env -u COLUMNS -u LINES {sys.executable} -m pmwatch {logs} --store {tmp_path / 'store'}; echo $? > {status_file}"
        subprocess.run(["tmux", "new-session", "-d", "-s", session, "-x", "120", "-y", "36", command], check=True)
        subprocess.run(["tmux", "set-option", "-t", session, "remain-on-exit", "on"], check=True)

        def screen() -> str:
            return subprocess.run(["tmux", "capture-pane", "-p", "-t", session], capture_output=True, text=True).stdout

        def wait_for(predicate, timeout: float = 90.0) -> str:
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline:
                text = screen()
                if predicate(text):
                    return text
                time.sleep(0.2)
            raise AssertionError("the terminal never showed what was expected:\n" + screen())

        first = wait_for(lambda s: "PM_idx variances" in s and "device 1" in s)

        def anomalous(s: str) -> int:
            m = re.search(r"anomalous (\d+)", s)
            return int(m.group(1)) if m else 0

        later = wait_for(lambda s: anomalous(s) > 0 and re.search(r"\d\d:\d\d:\d\d +\d+ ", s) is not None)  # anomaly rows appeared while the log grew
        assert later != first
        subprocess.run(["tmux", "send-keys", "-t", session, "Enter"], check=True)
        trace = wait_for(lambda s: "motion command" in s and "PMI_idx" in s and "boot_idx" in s)
        assert "verdicts" in trace
        subprocess.run(["tmux", "send-keys", "-t", session, "Escape"], check=True)
        wait_for(lambda s: "anomalies" in s)
        subprocess.run(["tmux", "send-keys", "-t", session, "q"], check=True)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not status_file.exists():
            time.sleep(0.2)
        assert status_file.read_text().strip() == "0"
    finally:
        subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)
        writer.kill()
        writer.wait()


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
