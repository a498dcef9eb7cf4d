"""The README's first command, verbatim, on a fresh clone, in a real terminal: it installs pmwatch
(a regular install, not an editable one) and opens the live UI on sample_logs/, which this test
then walks through and quits. Run by .ci/run: ``python -m pytest tests/installed --readme-clone DIR``."""

from __future__ import annotations

from readme_commands import commands
from terminal import Terminal, needs_tmux, walk_the_ui


@needs_tmux
def test_the_readmes_first_command_opens_the_ui_and_q_exits_0(request, tmp_path):
    clone = request.config.getoption("--readme-clone").absolute()
    assert not (clone / ".venv").exists(), f"{clone} is not fresh: it has a .venv already"
    command = commands((clone / "README.md").read_text(encoding="utf-8"))["run"]
    # pmwatch keeps its store under the user's state directory: a fresh one, as on a fresh machine
    with Terminal(command, clone, tmp_path / "exit-status", env={"XDG_STATE_HOME": str(tmp_path / "state")}) as term:
        walk_the_ui(term, start_timeout=900)  # the install comes first
