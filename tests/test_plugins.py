"""Plugins: the hooks, third-party detectors through entry points, and the conformance checks
(pmwatch.testing) that every registered detector, shipped or third-party, must pass."""

from __future__ import annotations

import inspect
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pmwatch import hookimpl, hookspecs
from pmwatch.detect import Detector, StreamDetector, Verdicts
from pmwatch.errors import PmwatchError
from pmwatch.plugins import DEFAULT_PLUGINS, config_defaults, detector_classes, plugin_infos, plugin_manager
from pmwatch.testing import check_detector, make_group

DOCS = Path(__file__).parents[1] / "docs" / "plugins.md"
#: docs/plugins.md's example: a third-party detector written only against the public plugin API,
#: and its tests (so the example a plugin author copies is one that works)
THIRD_PARTY, THIRD_PARTY_TESTS = re.findall(r"```python\n(.*?)```", DOCS.read_text().split("## Writing a detector", 1)[1], re.S)[
    :2
]


@pytest.fixture(scope="module")
def third_party(tmp_path_factory) -> Path:
    """A directory that, on PYTHONPATH, installs a plugin distribution with a ``pmwatch`` entry point."""
    root = tmp_path_factory.mktemp("site")
    (root / "longest_run_plugin.py").write_text(THIRD_PARTY)
    info = root / "longest_run_plugin-0.3.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: longest-run-plugin\nVersion: 0.3\n")
    (info / "entry_points.txt").write_text("[pmwatch]\nlongest_run = longest_run_plugin\n")
    return root


def _pmwatch(args: list[str], env_extra: dict[str, str] | None = None, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = dict(os.environ, **(env_extra or {}))
    return subprocess.run([sys.executable, "-m", "pmwatch", *args], capture_output=True, text=True, env=env, cwd=cwd)


def test_builtin_detectors_are_registered_through_the_hooks():
    pm = plugin_manager(autoload=False)
    assert [pm.get_name(p) for p in pm.get_plugins()] != []
    assert set(DEFAULT_PLUGINS) <= {pm.get_name(p) for p in pm.get_plugins()}
    assert set(detector_classes(pm)) == {
        "median_residual",
        "variance_filter",
        "pm_method",
        "static_window",
        "history_residual",
        "duration_residual",
        "shape_residual",
        "spread_residual",
        "feature_residual",
        "verdict",
    }
    blocked = plugin_manager(["static_window"], autoload=False)
    assert "static_window" not in detector_classes(blocked)


class _Lone(Detector):
    name = "lone"


def _plugin_returning(detectors: object = None, defaults: object = None) -> object:
    class Odd:
        @hookimpl
        def pmwatch_register_detectors(self) -> object:
            return detectors

        @hookimpl
        def pmwatch_config_defaults(self) -> object:
            return defaults

    return Odd()


@pytest.mark.parametrize(
    "detectors, defaults, readers, message",
    [
        (
            _Lone,
            None,
            (detector_classes, config_defaults, plugin_infos),
            "plugin returned <class '.*_Lone'>, which is not a list of detector classes",
        ),
        (
            [int],
            None,
            (detector_classes, config_defaults, plugin_infos),
            "plugin returned <class 'int'>, which is not a named Detector",
        ),
        (
            None,
            ["cache", 100],
            (config_defaults,),
            r"plugin odd: pmwatch_config_defaults returned \['cache', 100\], which is not \{section: \{key: value\}\}",
        ),
    ],
)
def test_a_plugin_returning_the_wrong_thing_is_one_error(detectors, defaults, readers, message):
    """What a plugin's hook returns is checked where it is read: a wrong kind of value is a
    PmwatchError (one line), not a TypeError deep in pmwatch."""
    pm = plugin_manager(autoload=False)
    pm.register(_plugin_returning(detectors, defaults), name="odd")
    for read in readers:
        with pytest.raises(PmwatchError, match=message):
            read(pm)


def test_every_hook_is_documented_and_named_for_pmwatch():
    specs = [f for name, f in inspect.getmembers(hookspecs, inspect.isfunction) if hasattr(f, "pmwatch_spec")]
    assert {f.__name__ for f in specs} == {"pmwatch_register_detectors", "pmwatch_config_defaults"}
    for f in specs:
        assert f.__name__.startswith("pmwatch_") and len((f.__doc__ or "").strip()) > 40
    docs = DOCS.read_text()
    for f in specs:
        assert f.__name__ in docs


def test_third_party_plugin_through_entry_points(third_party, simulated, tmp_path):
    env = {"PYTHONPATH": str(third_party)}
    listing = _pmwatch(["plugins", "--json"], env)
    assert listing.returncode == 0, listing.stderr
    plugins = {p["name"]: p for p in json.loads(listing.stdout)["plugins"]}
    assert plugins["longest_run"]["source"] == "longest-run-plugin" and plugins["longest_run"]["version"] == "0.3"
    assert plugins["longest_run"]["detectors"][0]["parameters"] == {"factor": 1.5}
    assert "longest_run" in _pmwatch(["plugins"], env).stdout
    out, _ = simulated(seed=3)
    run = _pmwatch([str(out), "--once", "--json", "--scores", "--store", str(tmp_path / "s")], env)
    doc = json.loads(run.stdout)
    assert "longest_run" in {d["name"] for d in doc["detectors"]}
    assert any(s["detector"] == "longest_run" for s in doc["scores"])
    # switched off: no autoload, or blocked by name in the configuration
    off = _pmwatch(["plugins", "--json"], {**env, "PMWATCH_DISABLE_PLUGIN_AUTOLOAD": "1"})
    assert "longest_run" not in {p["name"] for p in json.loads(off.stdout)["plugins"]}
    config = tmp_path / "c.toml"
    config.write_text('[plugins]\ndisable = ["longest_run"]\n')
    blocked = _pmwatch(["plugins", "--json", "--config", str(config)], env)
    assert "longest_run" not in {p["name"] for p in json.loads(blocked.stdout)["plugins"]}


# --- conformance: every registered detector, and what the checks refuse --------------------------


def _all_classes() -> list[type]:
    namespace: dict = {}
    exec(compile(THIRD_PARTY, "longest_run_plugin", "exec"), namespace)
    return sorted({*detector_classes(plugin_manager(autoload=False)).values(), namespace["LongestRun"]}, key=lambda c: c.name)


def test_the_documented_example_and_its_tests_pass():
    namespace: dict = {}
    exec(compile(THIRD_PARTY + THIRD_PARTY_TESTS, "docs/plugins.md", "exec"), namespace)
    tests = [f for name, f in namespace.items() if name.startswith("test_")]
    assert len(tests) == 2
    for test in tests:
        test()


@pytest.mark.parametrize("cls", _all_classes(), ids=lambda c: c.name)
def test_every_detector_passes_the_conformance_checks(cls):
    check_detector(cls)


class _Flagger(Detector):
    """Flags every execution."""

    name = "flagger"

    def __init__(self, level: float = 1.0) -> None:
        self.level = level

    def judge(self, group, population):
        return Verdicts(np.full(len(group), self.level), np.ones(len(group), bool))


class _Renamed(_Flagger):
    """Keeps its parameter under another name."""

    name = "renamed"

    def __init__(self, level: float = 1.0) -> None:
        self.height = level


class _Meddler(_Flagger):
    """Changes the group it judges."""

    name = "meddler"

    def judge(self, group, population):
        group.mean += 1
        return Verdicts(np.zeros(len(group)), np.zeros(len(group), bool))


class _WrongShape(_Flagger):
    """Returns one score too many."""

    name = "wrong_shape"

    def judge(self, group, population):
        return Verdicts(np.zeros(len(group) + 1), np.zeros(len(group) + 1, bool))


class _Unsaved(StreamDetector):
    """Keeps a state the checkpoint cannot hold."""

    name = "unsaved"

    def feed(self, t, v, state, joint, parameter):
        state["seen"] = {len(t)}
        return []


@pytest.mark.parametrize(
    "cls, complaint",
    [
        (_Flagger, "anomalous with nothing measured"),
        (_Renamed, "not kept under its name"),
        (_Meddler, "changed its input"),
        (_WrongShape, "score shape"),
        (_Unsaved, "JSON-able"),
    ],
    ids=lambda x: x.name if isinstance(x, type) else "",
)
def test_the_conformance_checks_name_what_a_detector_does_wrong(cls, complaint):
    with pytest.raises(AssertionError, match=complaint):
        check_detector(cls)


def test_a_group_made_by_hand_is_what_a_detector_sees():
    g = make_group([[1.0, np.nan], [1.2, 0.5]], duration_ms=[900, 1100], n_warn=[0, 1])
    assert g.channels == [(1, "angle"), (2, "current")] and len(g) == 2
    assert g.count.tolist() == [[40.0, 0.0], [40.0, 40.0]] and g.info_only.tolist() == [True, False]
    assert (g.end_ms - g.start_ms).tolist() == [900, 1100] and g.start_ms[1] > g.end_ms[0]


def test_detector_defaults_are_the_constructors_and_configurable():
    """A detector states its defaults once, in ``__init__``: the configuration shows them and a bad
    value in the file is one line naming the key and the file."""
    pm = plugin_manager(autoload=False)
    for cls in detector_classes(pm).values():
        assert "pmwatch_config_defaults" not in vars(sys.modules[cls.__module__])
    shown = _pmwatch(["config", "--show"]).stdout
    assert "detectors.spread_residual.min_spread = 0.1" in shown and "detectors.verdict.components = [" in shown


@pytest.mark.parametrize(
    "setting, message",
    [
        ("threshold = nan", "a finite number"),
        ("min_run = 0", "min_run must be an integer at least 1"),
        ("min_run = 2.5", "min_run must be an integer at least 1"),
    ],
)
def test_a_bad_detector_parameter_is_one_line_naming_it(setting, message, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text(f"[detectors.spread_residual]\n{setting}\n")
    run = _pmwatch(["config", "--show", "--config", str(config)])
    assert run.returncode == 3 and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert message in run.stderr and str(config) in run.stderr
