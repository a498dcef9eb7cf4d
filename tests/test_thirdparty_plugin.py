"""The third-party plugin in plugins/pmwatch-multivariate, installed for real and run end to end.

Its distribution is built from a copy of its source tree (no build files land in the repository)
and pip-installed into a directory of its own; with that directory on PYTHONPATH its entry point
is what `pmwatch plugins`, `pmwatch LOGDIR --once` and the switches that turn plugins off see.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PLUGIN = Path(__file__).parents[1] / "plugins" / "pmwatch-multivariate"
BUILTIN = {
    "median_residual",
    "variance_filter",
    "pm_method",
    "static_window",
    "history_residual",
    "duration_residual",
    "shape_residual",
    "spread_residual",
    "verdict",
}


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("thirdparty")


@pytest.fixture(scope="module")
def site(work) -> Path:
    """The directory the plugin is pip-installed into (built by the setuptools backend its pyproject names)."""
    source, target = work / "source", work / "site"
    shutil.copytree(PLUGIN, source, ignore=shutil.ignore_patterns("build", "dist", "*.egg-info", "__pycache__", ".*_cache"))
    pip = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--no-input",
            "--disable-pip-version-check",
            "--quiet",
            "--target",
            str(target),
            str(source),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert pip.returncode == 0, pip.stdout + pip.stderr
    assert (target / "pmwatch_multivariate" / "__init__.py").is_file()
    assert (
        "multivariate = pmwatch_multivariate"
        in next(target.glob("pmwatch_multivariate-*.dist-info/entry_points.txt")).read_text()
    )
    return target


@pytest.fixture(scope="module")
def logs(work) -> tuple[Path, set[int]]:
    """A small simulated log directory and the PMI_idx of its labelled faults."""
    out = work / "logs"
    sim = _pmwatch(["simulate", str(out), "--seed", "3", "--boots", "2-2", "--runs", "1-2", "--iterations", "3-4"])
    assert sim.returncode == 0, sim.stderr
    truth = json.loads((out / "truth.json").read_text())
    return out, {f["pmi_idx"] for d in truth["devices"] for f in d["faults"]}


def _config(work: Path, name: str, text: str = "") -> Path:
    """A configuration file (every run gets one, so that no user configuration plays a part)."""
    path = work / f"{name}.toml"
    path.write_text(text)
    return path


def _pmwatch(args: list[str], site: Path | None = None, **env: str) -> subprocess.CompletedProcess:
    """`python -m pmwatch ARGS`, with the plugin's site directory on PYTHONPATH when given."""
    base = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PMWATCH_DISABLE_PLUGIN_AUTOLOAD")}
    if site is not None:
        base["PYTHONPATH"] = str(site)
    return subprocess.run(
        [sys.executable, "-m", "pmwatch", *args], capture_output=True, text=True, env={**base, **env}, timeout=120
    )


def _plugins(site: Path | None, config: Path, **env: str) -> dict[str, dict]:
    run = _pmwatch(["plugins", "--json", "--config", str(config)], site, **env)
    assert run.returncode == 0, run.stderr
    return {p["name"]: p for p in json.loads(run.stdout)["plugins"]}


def _once(logdir: Path, store: Path, config: Path, site: Path | None, *extra: str, **env: str) -> dict:
    run = _pmwatch(
        [str(logdir), "--once", "--json", "--scores", "--store", str(store), "--config", str(config), *extra], site, **env
    )
    assert run.stdout and "Traceback" not in run.stderr, run.stderr
    return json.loads(run.stdout)


def test_plugin_is_listed_with_its_parameters(site, work):
    empty = _config(work, "empty")
    assert "multivariate" not in _plugins(None, empty)  # not installed in this environment: only the site directory brings it
    plugins = _plugins(site, empty)
    assert BUILTIN <= {d["name"] for p in plugins.values() for d in p["detectors"]}
    plugin = plugins["multivariate"]  # the entry point's name
    assert (plugin["source"], plugin["version"]) == ("pmwatch-multivariate", "0.1.0")
    [detector] = plugin["detectors"]
    assert (detector["name"], detector["kind"], detector["requires"]) == ("multivariate", "pm", [])
    floors = plugins["pmwatch.detectors.median_residual"]["detectors"][0]["parameters"]["floors"]
    assert detector["parameters"] == {
        "threshold": 1.5,
        "min_spread": 0.02,
        "min_reference": 3,
        "features": ["mean", "std", "duration"],
        "floors": floors,
    }
    text = _pmwatch(["plugins", "--config", str(empty)], site)
    assert "multivariate (pmwatch-multivariate 0.1.0)" in text.stdout and "multivariate [pm] v0.1.0" in text.stdout


def test_scores_and_anomalies_in_the_json(site, logs, work):
    logdir, faults = logs
    doc = _once(logdir, work / "store-on", _config(work, "empty"), site, "--all-detectors")
    assert {"multivariate", *BUILTIN} <= {d["name"] for d in doc["detectors"]}
    scores = {s["pmi_idx"]: s for s in doc["scores"] if s["detector"] == "multivariate"}
    assert set(scores) == {s["pmi_idx"] for s in doc["scores"] if s["detector"] == "median_residual"}  # every judged PMI
    judged = [s for s in scores.values() if s["score"] is not None]
    assert len(judged) > len(scores) / 2
    assert all(s["anomalous"] == (s["score"] is not None and s["score"] > 1.5) for s in scores.values())
    anomalies = [a for a in doc["anomalies"] if a["detector"] == "multivariate"]
    assert anomalies and {a["pmi_idx"] for a in anomalies} == {p for p, s in scores.items() if s["anomalous"]}
    assert all(a["joint"] is None and a["score"] > 1.5 and a["command"] for a in anomalies)  # one verdict per execution
    assert faults and faults <= {a["pmi_idx"] for a in anomalies}  # the simulator's labelled fault is found
    # its parameters come from the configuration like a shipped detector's
    strict = _once(
        logdir,
        work / "store-strict",
        _config(work, "strict", "[detectors.multivariate]\nthreshold = 1000.0\n"),
        site,
        "--all-detectors",
    )
    assert not [a for a in strict["anomalies"] if a["detector"] == "multivariate"]
    assert {s["pmi_idx"]: s["score"] for s in strict["scores"] if s["detector"] == "multivariate"} == {
        p: s["score"] for p, s in scores.items()
    }


def test_the_plugin_joins_the_combined_verdict_when_configured(site, logs, work):
    logdir, _ = logs
    config = _config(work, "component", '[detectors.verdict]\ncomponents = ["pm_method", "multivariate"]\n')
    doc = _once(logdir, work / "store-component", config, site)
    verdicts = [a for a in doc["anomalies"] if a["detector"] == "verdict"]
    assert {a["detector"] for a in doc["anomalies"]} == {"verdict"}  # by default only the combined verdict is listed
    assert any(r["detector"] == "multivariate" for a in verdicts for r in a["reasons"])


@pytest.mark.parametrize("switch", ["autoload", "config"])
def test_switched_off(site, logs, work, switch):
    if switch == "autoload":
        config, env = _config(work, "empty"), {"PMWATCH_DISABLE_PLUGIN_AUTOLOAD": "1"}
    else:
        config, env = _config(work, "disabled", '[plugins]\ndisable = ["multivariate"]\n'), {}
    plugins = _plugins(site, config, **env)
    assert "multivariate" not in plugins
    assert BUILTIN <= {d["name"] for p in plugins.values() for d in p["detectors"]}
    doc = _once(logs[0], work / f"store-{switch}", config, site, **env)
    assert BUILTIN <= {d["name"] for d in doc["detectors"]} and "multivariate" not in {d["name"] for d in doc["detectors"]}
    assert doc["scores"] and not [s for s in doc["scores"] + doc["anomalies"] if s["detector"] == "multivariate"]


def test_the_plugins_own_test_suite_passes():
    """The distribution's own tests (run from its directory, as its maintainers would)."""
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests"],
        cwd=PLUGIN,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert " passed" in result.stdout
