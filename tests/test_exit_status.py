"""Honest exit statuses: a bug in any mode or subcommand exits 3 with one line on stderr that names
its crash report, never a traceback and never 0. The bug is put in with a ``sitecustomize`` on
the child's path, as real code would fail: the product has no switch for it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"

STORE = ["--store", "{tmp}/store"]
# mode -> (the module, the function made to fail in it, the arguments after `pmwatch`)
BROKEN = {
    "--once": ("pmwatch.report", "summary", [SAMPLE, "--once", *STORE]),
    "--once --json": ("pmwatch.report", "summary", [SAMPLE, "--once", "--json", *STORE]),
    "--jsonl": ("pmwatch.ingest", "Ingest.follow", [SAMPLE, "--jsonl", *STORE]),
    "trace": ("pmwatch.traceback", "trace", ["trace", SAMPLE, "1", *STORE]),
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
        f"setattr({target}, {attr!r}, broken)\n")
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
    assert lines[0].startswith(f"pmwatch: internal error, please report it: RuntimeError: made to fail in {name} (the traceback is in ")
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
