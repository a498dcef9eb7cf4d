"""Plugin authoring end to end: ``pmwatch plugins new`` writes a plugin that passes its own tests
as written, installs through its entry point and runs; ``pmwatch plugins check`` runs the
conformance check on installed plugins, one verdict a detector, exit 0 or 1."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"
BROKEN = '''
import numpy as np
from pmwatch import hookimpl
from pmwatch.detect import Detector, Verdicts


class WrongShape(Detector):
    """Returns one score too many."""

    name = "wrong_shape"

    def judge(self, group, population):
        n = len(group) + 1
        return Verdicts(np.zeros(n), np.zeros(n, bool))


@hookimpl
def pmwatch_register_detectors():
    return [WrongShape]
'''


def _run(args: list[str], cwd: Path | None = None, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, cwd=cwd, env=dict(os.environ, **env), timeout=600)


def _pmwatch(args: list[str], **env: str) -> subprocess.CompletedProcess:
    return _run([sys.executable, "-m", "pmwatch", *map(str, args)], **env)


@pytest.fixture(scope="module")
def made(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("authoring") / "pmwatch-spike-current"
    run = _pmwatch(["plugins", "new", "spike_current", out])
    assert run.returncode == 0 and run.stdout.startswith(f"wrote {out}"), run.stderr
    return out


@pytest.fixture(scope="module")
def site(made, tmp_path_factory) -> Path:
    """The generated plugin pip-installed (with its entry point) into a directory of its own."""
    target = tmp_path_factory.mktemp("site")
    pip = _run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-input", "--quiet", "--target", str(target), str(made)])
    assert pip.returncode == 0, pip.stdout + pip.stderr
    assert (
        "spike_current = pmwatch_spike_current"
        in next(target.glob("pmwatch_spike_current-*.dist-info/entry_points.txt")).read_text()
    )
    return target


def test_the_template_is_a_package_with_an_entry_point_a_detector_and_its_test(made):
    assert sorted(str(p.relative_to(made)) for p in made.rglob("*") if p.is_file()) == [
        "README.md",
        "pyproject.toml",
        "src/pmwatch_spike_current/__init__.py",
        "src/pmwatch_spike_current/py.typed",
        "tests/test_spike_current.py",
    ]
    assert '[project.entry-points.pmwatch]\nspike_current = "pmwatch_spike_current"' in (made / "pyproject.toml").read_text()
    assert "check_detector(SpikeCurrent" in (made / "tests" / "test_spike_current.py").read_text()


def test_the_template_passes_its_own_tests_as_written(made):
    run = _run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], cwd=made)
    assert run.returncode == 0 and "2 passed" in run.stdout, run.stdout + run.stderr


def test_the_installed_template_passes_the_check_and_runs(site):
    check = _pmwatch(["plugins", "check", "spike_current"], PYTHONPATH=str(site))
    assert check.returncode == 0, check.stdout + check.stderr
    assert check.stdout.splitlines() == [
        "ok   spike_current (pmwatch-spike-current 0.1.0)",
        "1 of 1 detectors keep the detector contract",
    ]
    listed = _pmwatch(["plugins"], PYTHONPATH=str(site))
    assert "spike_current [pm] v0.1.0" in listed.stdout
    once = _pmwatch(
        [SAMPLE, "--once", "--json", "--detector", "spike_current", "--store", site.parent / "store"], PYTHONPATH=str(site)
    )
    assert once.returncode in (0, 1, 2), once.stderr
    assert '"name": "spike_current"' in once.stdout


def test_check_names_a_detector_that_breaks_the_contract_and_exits_1(tmp_path):
    (tmp_path / "broken_plugin.py").write_text(BROKEN)
    info = tmp_path / "broken_plugin-0.2.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-plugin\nVersion: 0.2\n")
    (info / "entry_points.txt").write_text("[pmwatch]\nbroken = broken_plugin\n")
    every = _pmwatch(["plugins", "check"], PYTHONPATH=str(tmp_path))
    assert every.returncode == 1, every.stdout + every.stderr
    lines = every.stdout.splitlines()
    kept, total = (int(n) for n in re.fullmatch(r"(\d+) of (\d+) detectors keep the detector contract", lines[-1]).groups())
    assert "ok   verdict (builtin" in every.stdout and total - kept == 1  # the broken plugin's alone
    failed = [line for line in lines if line.startswith("FAIL")]
    assert len(failed) == 1 and failed[0].startswith("FAIL wrong_shape (broken-plugin 0.2): WrongShape(), 1 executions"), failed
    assert "score shape" in failed[0]
    one = _pmwatch(["plugins", "check", "broken"], PYTHONPATH=str(tmp_path))
    assert one.returncode == 1 and len(one.stdout.splitlines()) == 2


@pytest.mark.parametrize(
    "args, message",
    [
        (["plugins", "new", "Spike-1"], "a detector name is a lower-case identifier"),
        (["plugins", "check", "nosuch"], "plugins check nosuch: no loaded plugin or detector of that name"),
    ],
)
def test_bad_names_are_one_line(args, message, tmp_path):
    run = _pmwatch(args)
    assert run.returncode == 3 and message in run.stderr and len(run.stderr.strip().splitlines()) == 1, run.stderr


def test_new_refuses_a_directory_that_is_not_empty(tmp_path):
    (tmp_path / "keep.txt").write_text("mine")
    run = _pmwatch(["plugins", "new", "spike", tmp_path])
    assert run.returncode == 3 and "exists and is not an empty directory" in run.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["keep.txt"]
