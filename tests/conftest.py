"""Shared fixtures (simulated log directories, made once per test session and reused), the slow
marker, and the options of the installed-product suite in ``tests/installed/``."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from pmwatch.sim import SimOptions, simulate  # noqa: E402

SMALL = dict(boots_per_day=(2, 2), runs_per_boot=(1, 2), iterations=(2, 3))


@pytest.fixture(scope="session")
def simulated(tmp_path_factory):
    """``simulated(**options)`` → (directory, truth) of a small simulated log, cached by options."""
    cache: dict[tuple, tuple[Path, dict]] = {}

    def make(**overrides):
        options = {**SMALL, **overrides}
        rotate = options.pop("rotate_bytes", 0)
        key = tuple(sorted((k, str(v)) for k, v in options.items())) + (rotate,)
        if key not in cache:
            out = tmp_path_factory.mktemp("sim")
            truth = simulate(out, SimOptions(**options), rotate_bytes=rotate)
            cache[key] = (out, truth)
        return cache[key]

    return make


@pytest.fixture(scope="session")
def three_days(tmp_path_factory):
    """The 3-day set of docs/evaluation.md (37 program runs, so that runs settle): (directory,
    the device's truth)."""
    logs = tmp_path_factory.mktemp("three_days")
    truth = simulate(logs, SimOptions(seed=4, days=3, power_loss_rate=0.1))
    return logs, truth["devices"][0]


def pytest_collection_modifyitems(config, items):
    """Long runs (``@pytest.mark.slow``) run only when asked for, with ``-m slow`` or
    ``PMWATCH_SLOW=1``: the plain ``python -m pytest`` of CI runs their fast samples only."""
    if "slow" in (config.getoption("markexpr") or "") or os.environ.get("PMWATCH_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="a long run: select it with -m slow (or PMWATCH_SLOW=1)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


def pytest_addoption(parser):
    group = parser.getgroup("pmwatch installed", "the suite of an installed pmwatch (tests/installed/, run by .ci/run)")
    group.addoption(
        "--installed",
        metavar="PMWATCH",
        type=Path,
        help="the console script of a pmwatch installed in a virtual environment of its own: run tests/installed/test_installed.py against it",
    )
    group.addoption(
        "--installed-c",
        choices=("built", "absent"),
        default="built",
        help="whether that install must have the C modules (built) or the numpy fallback only (absent)",
    )
    group.addoption(
        "--readme-clone",
        metavar="DIR",
        type=Path,
        help="a fresh clone: run the README's first command there, verbatim, in a real terminal (tests/installed/test_readme.py)",
    )


INSTALLED_SUITE = {"test_installed.py": "--installed", "test_readme.py": "--readme-clone"}


def pytest_ignore_collect(collection_path, config):
    """``tests/installed/`` tests an installed product, not this checkout: each of its files runs
    only when its option names what to test."""
    if collection_path.parent.name == "installed" and collection_path.name in INSTALLED_SUITE:
        return config.getoption(INSTALLED_SUITE[collection_path.name]) is None
    return None
