"""A command in a real terminal: a tmux session of its own, typed into with ``send-keys`` and read
with ``capture-pane``; and the walk through the live UI that every real-terminal test takes."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import time
from collections.abc import Callable, Mapping
from pathlib import Path

import pytest

needs_tmux = pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux (.ci/run installs it)")

ANOMALY_ROW = re.compile(r"\d\d:\d\d:\d\d +\d+ ")  # time, then PMI_idx, in the anomalies table


class Terminal:
    """``command`` run by bash in a detached tmux session on a tmux server of its own (so that it
    gets this process's environment and ``env``, not an older server's), ``width`` × ``height``."""

    def __init__(
        self, command: str, cwd: Path, status_file: Path, env: Mapping[str, str] | None = None, width: int = 120, height: int = 36
    ) -> None:
        self.socket = f"pmwatch-test-{time.time_ns()}"
        self.status_file = status_file
        # the terminal's own size, not one inherited from the test runner's environment
        assignments = " ".join(shlex.quote(f"{k}={v}") for k, v in (env or {}).items())
        script = (
            f"env -u COLUMNS -u LINES {assignments} bash -c {shlex.quote(command)}; echo $? > {shlex.quote(str(status_file))}"
        )
        self._tmux("-f", "/dev/null", "new-session", "-d", "-s", "t", "-x", str(width), "-y", str(height), "-c", str(cwd), script)
        self._tmux("set-option", "-t", "t", "remain-on-exit", "on")

    def _tmux(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(["tmux", "-L", self.socket, *args], capture_output=True, text=True, check=True)

    def screen(self, history: bool = False) -> str:
        """What the terminal shows now (with ``history``, what scrolled off the top too); a
        line that wrapped at the terminal's width comes as one."""
        return self._tmux("capture-pane", "-p", "-J", *(("-S", "-") if history else ()), "-t", "t").stdout

    def wait_for(self, predicate: Callable[[str], bool], timeout: float = 90.0, what: str = "what was expected") -> str:
        """The screen, once ``predicate`` holds for it (a loaded machine can take far longer than a fixed pause)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            text = self.screen()
            if predicate(text):
                return text
            if self.status_file.exists():
                break  # the command ended: the screen will not change
            time.sleep(0.2)
        raise AssertionError(f"the terminal never showed {what}:\n{self.screen()}")

    def keys(self, *keys: str) -> None:
        self._tmux("send-keys", "-t", "t", *keys)

    def exit_status(self, timeout: float = 30.0) -> int:
        """The command's exit status, once it has ended."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not self.status_file.exists():
            time.sleep(0.2)
        text = self.status_file.read_text().strip() if self.status_file.exists() else ""
        assert text, f"the command did not end within {timeout} s:\n{self.screen()}"
        return int(text)

    def close(self) -> None:
        subprocess.run(["tmux", "-L", self.socket, "kill-server"], capture_output=True)

    def __enter__(self) -> Terminal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def walk_the_ui(term: Terminal, start_timeout: float = 90.0) -> None:
    """The live UI on a log with anomalies, as a user first meets it: the main screen with PM_idx
    variances and anomaly rows, ``?`` help, Enter on an anomaly opens its traceback, ``q`` quits
    with status 0."""
    term.wait_for(
        lambda s: "PM_idx variances" in s and "anomalies" in s and ANOMALY_ROW.search(s) is not None,
        start_timeout,
        "the main screen with anomaly rows",
    )
    term.keys("?")
    term.wait_for(lambda s: "pmwatch keys" in s and "first / last row" in s, what="the help screen")
    term.keys("Escape")
    term.wait_for(lambda s: "pmwatch keys" not in s and "PM_idx variances" in s, what="the main screen again")
    term.keys("Enter")
    trace = term.wait_for(lambda s: "motion command" in s and "PMI_idx" in s and "boot_idx" in s, what="a traceback")
    assert "verdicts" in trace
    term.keys("Escape")
    term.wait_for(lambda s: "PM_idx variances" in s, what="the main screen after the traceback")
    term.keys("q")
    assert term.exit_status() == 0, term.screen()
