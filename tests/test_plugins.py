"""Plugins: the hooks, third-party detectors through entry points, and one conformance suite that
every registered detector (shipped or third-party) must pass."""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch import hookspecs
from pmwatch.detect.base import Detector, Population, StreamDetector, Verdicts
from pmwatch.detect.engine import dependency_order
from pmwatch.plugins import DEFAULT_PLUGINS, detector_classes, plugin_manager

THIRD_PARTY = textwrap.dedent('''
    """A third-party detector written only against pmwatch's public plugin API."""
    import numpy as np
    import pmwatch
    from pmwatch.detect import Detector, Verdicts

    class LongestRun(Detector):
        """Flags an execution much longer than the longest other one of its PM_idx."""
        name = "longest_run"
        description = "duration against the other executions of the PM_idx"
        version = "0.3"

        def __init__(self, factor: float = 1.5):
            self.factor = factor

        def judge(self, group, population):
            d = group.duration_ms.astype(float)
            others = np.array([np.delete(d, i).max() if len(d) > 1 else np.nan for i in range(len(d))])
            score = d / others
            return Verdicts(score, np.nan_to_num(score) > self.factor)

    @pmwatch.hookimpl
    def pmwatch_register_detectors():
        return [LongestRun]

    @pmwatch.hookimpl
    def pmwatch_config_defaults():
        return {"detectors": {"longest_run": {"factor": 1.5}}}
''')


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
    assert set(detector_classes(pm)) == {"median_residual", "variance_filter", "pm_method", "static_window", "history_residual",
                                         "duration_residual", "shape_residual", "spread_residual", "verdict"}
    blocked = plugin_manager(["static_window"], autoload=False)
    assert "static_window" not in detector_classes(blocked)


def test_every_hook_is_documented_and_named_for_pmwatch():
    specs = [f for name, f in inspect.getmembers(hookspecs, inspect.isfunction) if hasattr(f, "pmwatch_spec")]
    assert {f.__name__ for f in specs} == {"pmwatch_register_detectors", "pmwatch_config_defaults"}
    for f in specs:
        assert f.__name__.startswith("pmwatch_") and len((f.__doc__ or "").strip()) > 40
    docs = (Path(__file__).parents[1] / "docs" / "plugins.md").read_text()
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


# --- conformance suite --------------------------------------------------------------------------

def _all_classes() -> list[type]:
    sys.path.insert(0, str(Path(__file__).parent))
    namespace: dict = {}
    exec(compile(THIRD_PARTY, "longest_run_plugin", "exec"), namespace)
    return sorted({*detector_classes(plugin_manager(autoload=False)).values(), namespace["LongestRun"]}, key=lambda c: c.name)


CLASSES = _all_classes()


CHANNELS = [(1, "angle"), (2, "current"), (0, "z")]
#: What a PM_idx can hold: regular data, and the edges real robots reach (a robot whose sensing
#: logger is off has no channels; a sensor dropout leaves executions without samples).
SHAPES = ["regular", "no channels", "no samples", "a channel all NaN"]
TIMED = {"duration_residual", "verdict"}  # judge an execution's duration too, which needs no sample


def _group(rng: np.random.Generator, n: int, shape: str = "regular"):
    from pmwatch.detect.group import Context, PMGroup

    channels = [] if shape == "no channels" else CHANNELS
    c = len(channels)
    mean = rng.normal(1.0, 0.1, (n, c))
    mean[rng.random((n, c)) < 0.05] = np.nan
    count = np.full((n, c), 40.0)
    if shape == "no samples":
        mean[:], count[:] = np.nan, 0
    elif shape == "a channel all NaN":
        mean[:, 1], count[:, 1] = np.nan, 0
    dur = rng.integers(400, 600, n)
    ctx = Context("1", 1, 1, 1, 1, 1, 1, "P", "1", "Motion1", "movePose(1)")
    start = np.arange(n) * 1000
    return PMGroup(ctx, channels, np.arange(1, n + 1), np.arange(1, n + 1), start, start + dur, dur, rng.integers(0, 2, n) * (rng.random(n) < 0.2),
                   np.zeros(n, np.int64), np.zeros(n, bool), mean, mean * 0.1, count, mean - 0.1, mean + 0.1)


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.name)
def test_conformance_parameters(cls):
    d = cls()
    assert cls.name and cls.name.isidentifier() and (cls.description or cls.__doc__)
    params = d.params()
    assert set(params) == set(cls.param_names())
    assert d.clone() == d and d.clone() is not d and repr(d).startswith(cls.__name__ + "(")
    for key, value in params.items():
        assert getattr(d, key) == value


@pytest.mark.parametrize("cls", [c for c in CLASSES if issubclass(c, Detector)], ids=lambda c: c.name)
@pytest.mark.parametrize("n", [1, 2, 7])
@pytest.mark.parametrize("shape", SHAPES)
def test_conformance_pm_detector_verdicts(cls, n, shape):
    rng = np.random.default_rng(n)
    channels = [] if shape == "no channels" else CHANNELS
    required = {c.name: c for c in CLASSES if issubclass(c, Detector)}
    chain = dependency_order([required[name]() for name in _closure(cls, required)])
    groups = [_group(rng, n, shape) for _ in range(5)]
    copies = [g.mean.copy() for g in groups]
    verdicts: dict[str, list[Verdicts]] = {}
    for det in chain:
        population = None
        for i, g in enumerate(groups):
            g.results = {r: verdicts[r][i] for r in det.requires}
        if det.population:
            population = Population(np.array([det.measure(g) for g in groups]))
        verdicts[det.name] = [det.judge(g, population) for g in groups]
    for v in verdicts[cls.name]:
        assert v.score.shape in ((n,), (n, len(channels)))
        if shape in ("no channels", "no samples"):  # nothing measured: nothing can be anomalous but the time
            assert not v.pmi_anomalous().any() or cls.name in TIMED
        assert v.anomalous.shape == v.score.shape and v.anomalous.dtype == bool
        assert not np.isinf(v.score).any() or cls.population
        for key, arr in v.details.items():
            assert arr.shape[0] == n, key
        assert v.pmi_score().shape == (n,) and v.pmi_anomalous().shape == (n,)
    again = [cls().judge(g, None if not cls.population else Population(np.array([cls().measure(x) for x in groups]))) for g in groups]
    for a, b in zip(verdicts[cls.name], again):
        assert np.array_equal(a.score, b.score, equal_nan=True) and np.array_equal(a.anomalous, b.anomalous)
    for g, before in zip(groups, copies):
        assert np.array_equal(g.mean, before, equal_nan=True)  # detectors do not change their input


def _closure(cls, classes) -> list[str]:
    out = []
    for req in cls().requires:  # an instance's: they may depend on its parameters
        out += [name for name in _closure(classes[req], classes) if name not in out]
    return out + [cls.name]


STREAMS = [c for c in CLASSES if issubclass(c, StreamDetector)]


@pytest.mark.parametrize("cls", STREAMS, ids=lambda c: c.name)
@settings(max_examples=40, deadline=None)
@given(cuts=st.lists(st.integers(min_value=1, max_value=399), max_size=8), seed=st.integers(0, 1000))
def test_conformance_stream_detector_chunking(cls, cuts, seed):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.integers(8, 13, 400)).astype(np.int64)
    v = np.repeat(rng.normal(1.0, 0.4, 40), 10) + rng.normal(0, 0.01, 400)
    whole = cls().feed(t, v, {"tick_ms": 10}, 2, "current")
    det, state, parts = cls(), {"tick_ms": 10}, []
    bounds = [0, *sorted(set(cuts)), 400]
    for lo, hi in zip(bounds, bounds[1:]):
        parts += det.feed(t[lo:hi], v[lo:hi], state, 2, "current")
        json.dumps(state)  # the engine saves this state in the checkpoint
    assert parts == whole
