"""Environment faults around the log directory: files and folders pmwatch may not read, names that
are not regular files (a named pipe would block a reader for good, /dev/zero never ends), links
that lead nowhere. Each is one clear message naming the file, no traceback, the rest indexed.

Permissions do not stop root, and the suite may run as root: then the pmwatch child drops to
user ``nobody`` (after loading its modules, since the interpreter itself may live where nobody
cannot read) so that the kernel really refuses it."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
from collections.abc import Iterator
from pathlib import Path

import pytest
from faultkit import child_env, run_pmwatch
from helpers import device_doc

NOBODY = 65534
_AS_NOBODY = textwrap.dedent("""
    import contextlib, io, os, sys
    import pandas  # noqa: F401  pyarrow imports it lazily, and nobody cannot read root's Python
    from pmwatch.cli import main

    warm, argv = sys.argv[1], sys.argv[2:]
    with contextlib.redirect_stdout(io.StringIO()):
        main([warm, "--once", "--json", "--store", warm + ".store"])  # load every module while still root
    os.setgroups([])
    os.setgid(NOBODY)
    os.setuid(NOBODY)
    sys.exit(main(argv))
""").replace("NOBODY)", f"{NOBODY})")


@pytest.fixture
def public(simulated) -> Iterator[Path]:
    """A world-readable scratch directory (the test's own tmp_path is private to root) holding a
    copy of a small simulated log directory as ``logs``."""
    root = Path(tempfile.mkdtemp(prefix="pmwatch-env-", dir="/tmp"))
    root.chmod(0o755)
    logs = root / "logs"
    shutil.copytree(simulated(seed=61, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(2, 2))[0], logs)
    for path in [logs, *logs.rglob("*")]:
        path.chmod(0o755 if path.is_dir() else 0o644)
    (root / "stores").mkdir(mode=0o777)
    (root / "stores").chmod(0o777)
    yield root
    for path in root.rglob("*"):
        if path.is_dir() and not path.is_symlink():
            path.chmod(0o755)
    shutil.rmtree(root)


def _unprivileged(root: Path, *argv: str) -> subprocess.CompletedProcess:
    """``pmwatch *argv`` as a user that permissions apply to."""
    if os.geteuid() != 0:
        return subprocess.run(
            [sys.executable, "-m", "pmwatch", *argv], capture_output=True, text=True, env=child_env(), timeout=120
        )
    warm = root / "warm"  # a run over real logs, so that every code path has imported what it needs
    if not warm.exists():
        shutil.copytree(root / "logs", warm)
    return subprocess.run(
        [sys.executable, "-c", _AS_NOBODY, str(warm), *argv], capture_output=True, text=True, env=child_env(), timeout=120
    )


def _once(root: Path, logdir: Path, name: str) -> subprocess.CompletedProcess:
    return _unprivileged(root, str(logdir), "--once", "--json", "--store", str(root / "stores" / name))


def test_a_logdir_without_permission_is_one_clear_line(public):
    logs = public / "logs"
    logs.chmod(0o000)
    result = _once(public, logs, "a")
    assert result.returncode == 3 and "Traceback" not in result.stderr, result.stderr
    assert result.stdout.count("\n") <= 1 or json.loads(result.stdout)["exit_status"] == 3
    assert f"{logs}: permission denied" in result.stderr + result.stdout


def test_unreadable_files_and_folders_are_named_and_the_rest_is_indexed(public):
    logs = public / "logs"
    clean = _once(public, logs, "clean")
    assert clean.returncode != 3, clean.stderr
    secret = logs / "OperationData-secret.xml"
    shutil.copy(next(logs.glob("Operation*.xml")), secret)
    secret.chmod(0o000)
    closed = logs / "2"
    closed.mkdir()
    shutil.copy(next(logs.glob("Sensing*.xml")), closed / "SensingData.xml")
    closed.chmod(0o000)
    result = _once(public, logs, "b")
    assert result.returncode != 3 and "Traceback" not in result.stderr, result.stderr
    doc = json.loads(result.stdout)
    assert device_doc(doc)["counts"] == device_doc(json.loads(clean.stdout))["counts"]
    assert doc["problems"] == {"unreadable_file": 2}, doc["messages"]
    assert any(m.startswith("OperationData-secret.xml:0: cannot read: Permission denied") for m in doc["messages"])
    assert any(str(closed) in m and "Permission denied" in m for m in doc["messages"]), doc["messages"]


def test_a_store_directory_without_permission_is_one_clear_line(public):
    locked = public / "stores" / "locked"
    locked.mkdir(mode=0o555)
    locked.chmod(0o555)
    result = _unprivileged(public, str(public / "logs"), "--once", "--store", str(locked / "store"))
    assert result.returncode == 3 and "Traceback" not in result.stderr, result.stderr
    assert "cannot create the store" in result.stderr and "Permission denied" in result.stderr


def test_pipes_devices_and_broken_links_are_refused_without_blocking(simulated, tmp_path):
    logs = tmp_path / "logs"
    shutil.copytree(simulated(seed=61, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(2, 2))[0], logs)
    os.mkfifo(logs / "OperationData-pipe.xml")  # opening it for reading would wait for a writer forever
    (logs / "SensingData-zero.xml").symlink_to("/dev/zero")
    (logs / "SensingData-dangling.xml").symlink_to(tmp_path / "nowhere")
    (logs / "OperationData-loop.xml").symlink_to(logs / "OperationData-loop.xml")
    result = run_pmwatch(logs, tmp_path / "store", "--once", "--json", timeout=60)
    assert result.returncode != 3 and "Traceback" not in result.stderr, result.stderr
    doc = json.loads(result.stdout)
    assert doc["problems"] == {"unreadable_file": 4}
    reasons = {m.split(":")[0]: m for m in doc["messages"]}
    assert "not a regular file" in reasons["OperationData-pipe.xml"] and "not a regular file" in reasons["SensingData-zero.xml"]
    assert "No such file" in reasons["SensingData-dangling.xml"] and "symbolic links" in reasons["OperationData-loop.xml"]
    assert device_doc(doc)["counts"]["pmi_idx"] > 0


def test_a_logdir_that_is_a_file_is_one_clear_line(tmp_path):
    (tmp_path / "file").write_text("x")
    result = run_pmwatch(tmp_path / "file", tmp_path / "store", "--once")
    assert result.returncode == 3 and "Traceback" not in result.stderr
    assert "not a directory" in result.stderr
