"""What the live UI shows, as a user of lnav, k9s or htop expects it (issue 31): severity as
``--once`` marks it, a notice for a new critical anomaly, a layout that follows a resize, Home/End,
a traceback that scrolls to every channel with the reasons' figures, interrupted executions."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from rich.console import Console
from terminal import ANOMALY_ROW, Terminal, needs_tmux
from test_ui import SAMPLE, app_for, settled, until

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.report import finding
from pmwatch.store import Store
from pmwatch.ui import make_app
from pmwatch.ui.messages import PipelineNews
from pmwatch.ui.screens.help import HelpScreen
from pmwatch.ui.screens.trace import ChannelTable, TraceScreen, chain_table
from pmwatch.ui.widgets.anomaly_table import AnomalyTable
from pmwatch.ui.widgets.pm_table import PMTable


def _once(tmp_path: Path) -> dict:
    """``pmwatch --once --json`` on the sample logs: what the UI must agree with."""
    result = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(SAMPLE), "--once", "--json", "--store", str(tmp_path / "once")],
        capture_output=True,
        text=True,
    )
    assert result.returncode in (1, 2), result.stderr
    return json.loads(result.stdout)


def _text(renderable: object) -> str:
    console = Console(file=io.StringIO(), width=400, color_system=None)
    console.print(renderable)
    return console.file.getvalue()


async def test_severity_is_a_column_and_agrees_with_once(tmp_path):
    doc = _once(tmp_path)
    critical = {a["pmi_idx"] for a in doc["anomalies"] if a["severity"] == "critical"}
    app = app_for(tmp_path)
    async with app.run_test(size=(160, 40)) as pilot:
        await settled(pilot)
        table = app.query_one(AnomalyTable)
        shown = {a.pmi_idx: str(table.get_row_at(i)[3]) for i, a in enumerate(table.rows_shown)}
        assert shown.keys() == {a["pmi_idx"] for a in doc["anomalies"]}
        assert {p for p, s in shown.items() if s == "critical"} == critical
        assert 0 < len(critical) < len(shown)  # the sample logs have both
        assert f"{len(critical)} critical" in table.border_subtitle
        durations = [i for i, a in enumerate(table.rows_shown) if a.joint is None and set(a.reasons) == {"duration_residual"}]
        assert durations and all(str(table.get_row_at(i)[2]) == "duration" for i in durations)
        states = {a.pmi_idx: str(table.get_row_at(i)[4]) for i, a in enumerate(table.rows_shown)}
        assert states == {a["pmi_idx"]: a["state"] for a in doc["anomalies"]}  # the state --once reports


async def test_settled_anomalies_are_final_in_the_table(tmp_path):
    config = load_config(Path("/dev/null"), {"detection.settle_after_runs": 1})
    app = make_app(SAMPLE, Store(tmp_path / "store", SAMPLE), config, build_detectors(config))
    async with app.run_test(size=(160, 40)) as pilot:
        await settled(pilot)
        table = app.query_one(AnomalyTable)
        states = [str(table.get_row_at(i)[4]) for i in range(len(table.rows_shown))]
        assert "final" in states and "provisional" in states  # the last run has not settled
        for i, a in enumerate(table.rows_shown):
            assert (states[i] == "final") == a.final


async def test_a_new_critical_anomaly_is_a_notice_and_rings_the_bell_when_asked(tmp_path, monkeypatch):
    config = load_config(Path("/dev/null"), {"alerts.bell": True})
    store = Store(tmp_path / "store", SAMPLE)
    app = make_app(SAMPLE, store, config, build_detectors(config), follow=True, interval_s=0.05)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        notes: list[tuple[str, str]] = []
        bells: list[int] = []
        monkeypatch.setattr(app, "notify", lambda message, title="", **kw: notes.append((title, message)))
        monkeypatch.setattr(app, "bell", lambda: bells.append(1))
        snap = app.snapshot
        view = snap.devices[0]
        rows = {app.severity_of(a): a for a in view.anomalies if a.detector in snap.headline}

        def arrive(row):
            app.post_message(PipelineNews(replace(snap, devices=(replace(view, anomalies=(row, *view.anomalies)),))))

        arrive(replace(rows["warning"], pmi_idx=9998, t_ms=rows["warning"].t_ms + 1))
        await pilot.pause(0.5)
        assert notes == [] and bells == []  # the backlog's critical anomalies and a new warning are no news
        arrive(replace(rows["critical"], pmi_idx=9999, t_ms=rows["critical"].t_ms + 1))
        await until(pilot, lambda: notes)
        assert notes[0][0] == "new critical anomaly" and "PMI 9999" in notes[0][1] and bells == [1]


async def test_a_resize_reflows_the_tables_both_ways(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(160, 40)) as pilot:
        await settled(pilot)
        tables, pm, anomalies = app.query_one("#tables"), app.query_one(PMTable), app.query_one(AnomalyTable)

        def side_by_side() -> bool:
            return pm.region.y == anomalies.region.y and pm.region.x < anomalies.region.x

        await until(pilot, side_by_side)
        assert tables.has_class("wide") and side_by_side()
        await pilot.resize_terminal(100, 40)
        await until(pilot, lambda: pm.region.y < anomalies.region.y)
        assert not tables.has_class("wide") and pm.region.x == anomalies.region.x
        await pilot.resize_terminal(160, 40)
        await until(pilot, side_by_side)
        assert tables.has_class("wide") and side_by_side()


async def test_home_and_end_jump_to_the_first_and_last_row(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        for table in (app.query_one(AnomalyTable), app.query_one(PMTable)):
            table.focus()
            await pilot.press("end")
            await until(pilot, lambda t=table: t.scroll_y == t.max_scroll_y)  # scrolled at the next refresh
            assert table.cursor_row == table.row_count - 1 > 0 and table.scroll_x == 0
            assert table.scroll_y == table.max_scroll_y > 0  # the last row is on screen
            await pilot.press("home")
            await until(pilot, lambda t=table: t.scroll_y == 0)
            assert table.cursor_row == 0 and table.scroll_y == 0 and table.scroll_x == 0


async def test_the_progress_bar_shows_the_first_catch_up_only(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 30)) as pilot:
        await settled(pilot)
        progress = app.query_one("#progress")
        assert not progress.display
        heights = (app.query_one("#tables").region.y, app.query_one("#tables").region.height)
        snap = app.snapshot
        app.post_message(PipelineNews(replace(snap, backlog_bytes=4096)))  # the log grew while following
        await until(pilot, lambda: "behind 4.1 kB" in str(app.query_one("#status").render()))
        assert not progress.display and heights == (app.query_one("#tables").region.y, app.query_one("#tables").region.height)


async def test_the_traceback_opens_at_the_flagged_channel_scrolls_to_every_one_and_gives_the_figures(tmp_path):
    doc = _once(tmp_path)
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        await settled(pilot)
        table = app.query_one(AnomalyTable)
        row = next(i for i, a in enumerate(table.rows_shown) if a.joint is not None and len(a.reasons) > 1)
        chosen = table.rows_shown[row]
        table.move_cursor(row=row)
        await pilot.press("enter")
        await until(pilot, lambda: isinstance(app.screen, TraceScreen))
        screen = app.screen
        channels = screen.query_one(ChannelTable)
        chain = screen.view.chain
        assert channels.row_count == len(chain["channels"]) == 30
        here = chain["channels"][channels.cursor_row]
        assert (here["joint"], here["parameter"]) == (chosen.joint, chosen.parameter)
        # every reason with the figures --once prints for it
        once = next(a for a in doc["anomalies"] if a["pmi_idx"] == chosen.pmi_idx)
        shown = _text(chain_table(chain))
        assert all(part in shown for part in finding(once).split("; "))
        assert screen.view.rep_curve is not None and len(screen.view.rep_curve[0]) and screen.view.reference
        await pilot.press("end")
        await until(pilot, lambda: channels.scroll_y == channels.max_scroll_y)
        assert channels.cursor_row == 29 and channels.scroll_y == channels.max_scroll_y > 0
        await pilot.press("home")
        await until(pilot, lambda: channels.scroll_y == 0)
        assert channels.cursor_row == 0 and channels.scroll_y == 0
        await pilot.press("down", "enter")  # plot the second channel
        second = chain["channels"][1]
        await until(pilot, lambda: (screen.view.joint, screen.view.parameter) == (second["joint"], second["parameter"]))
        assert (screen.view.joint, screen.view.parameter) == (second["joint"], second["parameter"])
        assert channels.cursor_row == 1


async def test_an_interrupted_execution_is_not_an_anomaly_and_its_traceback_says_so(tmp_path):
    doc = _once(tmp_path)
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        await settled(pilot)
        view = app.snapshot.devices[0]
        (pmi,) = [
            int(m.group(1))
            for m in map(re.compile(r"motion execution (\d+) .*interrupted \(power loss / no END\)").search, view.messages)
            if m
        ]
        assert pmi not in {a.pmi_idx for a in view.anomalies}
        assert pmi not in {a["pmi_idx"] for a in doc["anomalies"]}
        app.request_trace(view.device, pmi, 5, "current")
        await until(pilot, lambda: isinstance(app.screen, TraceScreen))
        chain = app.screen.view.chain
        assert chain["truncated"] and chain["duration_ms"] < 60_000  # not the hours the robot was off
        assert f"interrupted (power loss / no END), boot {chain['boot_idx']}, last sample at {chain['end']}" in _text(
            chain_table(chain)
        )
        assert not any(v["anomalous"] for v in chain["verdicts"].values())


async def test_help_explains_every_why_word_and_severity(tmp_path):
    app = app_for(tmp_path)
    async with app.run_test(size=(100, 34)) as pilot:
        await settled(pilot)
        await pilot.press("question_mark")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        words = {w for w, _ in app.screen.glossary}
        assert {app.snapshot.labels[r] for a in app.snapshot.devices[0].anomalies for r in a.reasons} <= words
        assert "paper" in words
        text = _text(app.screen.tables())
        for word in ("paper (why)", "critical", "warning", "provisional", "final", "duration", "interrupted"):
            assert word in text


@needs_tmux
def test_real_terminal_the_traceback_scrolls_to_the_last_channel_and_back(tmp_path):
    command = f"{sys.executable} -m pmwatch {SAMPLE} --store {tmp_path / 'store'}"
    with Terminal(command, tmp_path, tmp_path / "exit-status", width=100, height=34) as term:
        term.wait_for(lambda s: ANOMALY_ROW.search(s) is not None and "up to date" in s, 120, "the anomalies, caught up")
        term.keys("Enter")
        opened = term.wait_for(lambda s: "30 channels" in s and "why" in s, what="a traceback with its channels")
        assert "pose yaw" not in opened  # the last of the 30 is below the fold
        term.keys("End")
        term.wait_for(lambda s: "pose yaw" in s, what="the last channel")
        term.keys("Home")
        term.wait_for(lambda s: "J1 angle" in s and "pose yaw" not in s, what="the first channel again")
        term.keys("Escape")
        term.wait_for(lambda s: "PM_idx variances" in s, what="the main screen")
        term.keys("q")
        assert term.exit_status() == 0, term.screen()
