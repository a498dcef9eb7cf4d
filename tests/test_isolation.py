"""Detector isolation through the real command line: a third-party detector that raises on one
PM_idx, one that requires it, one whose constructor raises and a stream detector that raises are
each left out where they fail; every other detector's anomalies are those of a run without them,
the failures are counted (``problems``, ``detector_errors``, ``pmwatch_detector_errors_total``)
and ``--once`` exits by the anomalies, never 3."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pmwatch.detect import Detector, Population, Verdicts
from pmwatch.detect.isolation import Isolation
from pmwatch.testing import make_group

PLUGIN = """
import numpy as np
from pmwatch import hookimpl
from pmwatch.detect import Detector, StreamDetector, Verdicts


class RaisesOnOne(Detector):
    name = "raises_on_one"

    def __init__(self, bad: int = 2) -> None:
        self.bad = bad

    def judge(self, group, population):
        if group.context.pm_idx == self.bad:
            raise ZeroDivisionError("made to fail")
        n = len(group)
        return Verdicts(np.zeros(n), np.zeros(n, bool))


class NeedsIt(Detector):
    name = "needs_it"
    requires = ("raises_on_one",)

    def judge(self, group, population):
        n = len(group)
        return Verdicts(np.zeros(n), np.zeros(n, bool))


class BrokenConstructor(Detector):
    name = "broken_constructor"

    def __init__(self) -> None:
        raise RuntimeError("cannot start")

    def judge(self, group, population):
        raise AssertionError("never made")


class BrokenStream(StreamDetector):
    name = "broken_stream"

    def feed(self, t, v, state, joint, parameter):
        raise KeyError("no state")


@hookimpl
def pmwatch_register_detectors():
    return [RaisesOnOne, NeedsIt, BrokenConstructor, BrokenStream]
"""
HOOK_PLUGIN = """
from pmwatch import hookimpl


@hookimpl
def pmwatch_register_detectors():
    raise ImportError("a module it needs is missing")
"""
MINE = {"raises_on_one", "needs_it", "broken_constructor", "broken_stream"}


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("site")
    (root / "failing_plugin.py").write_text(PLUGIN)
    info = root / "failing_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: failing-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[pmwatch]\nfailing = failing_plugin\n")
    (root / "hook_plugin.py").write_text(HOOK_PLUGIN)
    info = root / "hook_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: hook-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[pmwatch]\nhooked = hook_plugin\n")
    return root


def _once(logdir: Path, store: Path, site: Path | None, *more: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(site) if site else "", PMWATCH_DISABLE_PLUGIN_AUTOLOAD="0" if site else "1")
    args = [sys.executable, "-m", "pmwatch", str(logdir), "--once", "--store", str(store), "--all", "--all-detectors", *more]
    return subprocess.run(args, capture_output=True, text=True, env=env, timeout=600)


def _key(a: dict) -> tuple:
    return (a["detector"], a["device"], a.get("pmi_idx"), a.get("start"), a.get("joint"), a.get("parameter"), a.get("score"))


def test_a_raising_detector_leaves_every_other_detectors_anomalies_as_they_were(simulated, site, tmp_path):
    logdir, _ = simulated()
    without = _once(logdir, tmp_path / "s0", None, "--json")
    assert without.returncode in (0, 1, 2), without.stderr
    prom = tmp_path / "m.prom"
    with_it = _once(logdir, tmp_path / "s1", site, "--json", "--prom", str(prom))
    assert with_it.returncode == without.returncode, with_it.stderr
    assert "Traceback" not in with_it.stderr
    before, after = json.loads(without.stdout), json.loads(with_it.stdout)
    assert after["anomalies"], "the simulated faults are found"
    assert sorted(map(_key, after["anomalies"])) == sorted(map(_key, before["anomalies"]))
    assert MINE - {"broken_constructor"} <= {d["name"] for d in after["detectors"]}, "the others ran"

    device = after["devices"][0]
    errors = device["detector_errors"]
    assert errors["raises_on_one"] == 1 and errors["needs_it"] == 1 and errors["broken_stream"] == 1, errors
    assert device["problems"]["detector_error"] == sum(errors.values())
    assert any("raises_on_one: raised ZeroDivisionError: made to fail on PM_idx 2" in m for m in device["messages"])
    assert after["detector_errors"] == {"broken_constructor": 1, "plugin hooked": 1}
    assert after["problems"]["detector_error"] == 2
    assert (
        "plugin hooked: pmwatch_register_detectors raised ImportError: a module it needs is missing; its detectors are left out"
        in " ".join(after["messages"])
    )
    assert "broken_constructor" not in {d["name"] for d in after["detectors"]}

    metrics = prom.read_text()
    assert "# TYPE pmwatch_detector_errors_total counter" in metrics
    assert f'pmwatch_detector_errors_total{{device="{device["device"]}",detector="raises_on_one"}} 1' in metrics
    assert f'pmwatch_detector_errors_total{{device="{device["device"]}",detector="median_residual"}} 0' in metrics
    assert 'pmwatch_detector_errors_total{device="",detector="broken_constructor"} 1' in metrics


def test_the_text_summary_shows_the_failure(simulated, site, tmp_path):
    logdir, _ = simulated()
    run = _once(logdir, tmp_path / "s", site)
    assert run.returncode in (0, 1, 2), run.stderr
    assert "detector_error" in run.stdout
    assert "detector broken_constructor: raised RuntimeError: cannot start when made; it is left out of the run" in run.stdout


class _Population(Detector):
    """A population detector whose measure fails on groups of one execution and whose summary fails on demand."""

    name = "pop"
    population = True

    def __init__(self, fail_summary: bool = False) -> None:
        self.fail_summary = fail_summary

    def measure(self, group):
        if len(group) == 1:
            raise ValueError("one is not a population")
        return np.zeros(1)

    def summary(self, population):
        if self.fail_summary:
            raise RuntimeError("no summary")
        return np.zeros(1)

    def judge(self, group, population):
        n = len(group)
        return Verdicts(np.zeros(n), np.zeros(n, bool))


class _WrongShape(Detector):
    """Gives one verdict too many."""

    name = "wrong"

    def judge(self, group, population):
        return Verdicts(np.zeros(len(group) + 1), np.zeros(len(group) + 1, bool))


def _group(n: int, pm_idx: int):
    g = make_group([[1.0]] * n)
    g.context = dataclasses.replace(g.context, pm_idx=pm_idx)
    return g


@pytest.mark.unit
def test_a_failed_measure_or_summary_gives_no_verdict_and_is_counted():
    iso, det, measures = Isolation(), _Population(), {}
    one, three = _group(1, 1), _group(3, 2)
    iso.measure(det, one, measures)
    iso.measure(det, three, measures)
    assert list(measures) == [2] and iso.counts == {"pop": 1}
    population, summaries = Population(np.zeros((1, 1))), {"pop": np.zeros(1)}
    assert iso.summary(det, population, summaries) is not None
    assert iso.judge(det, one, population, measures) is None
    assert iso.judge(det, three, population, measures) is not None
    failing = _Population(fail_summary=True)
    assert iso.summary(failing, population, summaries) is None and iso.judge(failing, three, population, measures) is None
    assert summaries == {}, "forgotten: the next summary that works judges every group again"
    assert iso.summary(det, population, summaries) is not None and iso.judge(det, three, population, measures) is not None
    assert iso.counts == {"pop": 2} and any("summary raised RuntimeError: no summary" in m for m in iso.messages)


@pytest.mark.unit
def test_verdicts_of_the_wrong_shape_and_a_missing_requirement_are_failures():
    iso = Isolation()
    assert iso.judge(_WrongShape(), _group(2, 5), None) is None
    assert "returned verdicts of shape (3,) / (3,), not (2,) or (2, C)" in iso.messages[0]

    class Needs(_WrongShape):
        name = "needs"
        requires = ("wrong",)

    results = {"wrong": {1: Verdicts(np.zeros(1), np.zeros(1, bool))}, "needs": {2: Verdicts(np.zeros(1), np.zeros(1, bool))}}
    assert iso.judgeable(Needs(), {1, 2}, results) == {1}
    assert 2 not in results["needs"], "its earlier verdict is dropped"
    assert iso.counts == {"wrong": 1, "needs": 1}
