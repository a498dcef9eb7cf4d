"""The simulator's further fault families and robot models, read back from the logs by an independent reader."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from reference import motion_sections, operation_records, sensing_samples

from pmwatch.sim import SimOptions, robot, simulate
from pmwatch.sim.programs import program
from pmwatch.sim.robot import MODELS
from pmwatch.sim.scenario import ALL_FAULTS, FAULT_KINDS, build_history


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    """A log with every family in the mix, its truth entry, motion sections and samples."""
    out = tmp_path_factory.mktemp("families")
    options = SimOptions(
        seed=1,
        fault_rate=0.12,
        boots_per_day=(3, 3),
        runs_per_boot=(3, 3),
        iterations=(5, 6),
        power_loss_rate=0.0,
        faults=ALL_FAULTS,
        run_fault_rate=0.5,
    )
    truth = simulate(out, options)
    ops = operation_records(sorted(out.glob("Operation*")))
    sections, _ = motion_sections(ops, "A")
    samples = sensing_samples(sorted(out.glob("Sensing*")))
    return truth["devices"][0], sections, samples


def _window(samples, key, section):
    t, v = samples[key]
    mask = (t >= section.start_ms) & (t < section.end_ms)
    return v[mask]


def _same_motion(sections, s, exclude):
    key = (s.program, s.version, s.name, s.command)
    return [
        o
        for i, o in enumerate(sections)
        if (o.program, o.version, o.name, o.command) == key and i + 1 not in exclude and o.end_ms
    ]


def _faults(device, kind):
    found = [f for f in device["faults"] if f["fault"] == kind]
    assert found, f"the log has no {kind} fault to check"
    return found


def test_every_family_is_drawn_and_labelled(mixed):
    device, _, _ = mixed
    kinds = {f["fault"] for f in device["faults"]}
    assert set(ALL_FAULTS) - {"overload"} <= kinds
    assert all(f["joints"] for f in device["faults"])


def test_a_start_offset_is_small_and_the_motion_still_reaches_its_target(mixed):
    device, sections, samples = mixed
    faulty = {f["pmi_idx"] for f in device["faults"]}
    shifted_runs = {f["program_idx"] for f in device["faults"] if f["fault"] in ("drift", "tool_change", "payload_loss")}
    for f in _faults(device, "start_offset"):
        if f["program_idx"] in shifted_runs:
            continue  # a drifting joint moves the start too
        s, joint = sections[f["pmi_idx"] - 1], f["joints"][0]
        assert 0.01 <= f["params"]["offset_rad"] <= 0.05
        normal = _same_motion(sections, s, faulty)
        angle = _window(samples, (joint, "angle"), s)
        usual_start = np.median([_window(samples, (joint, "angle"), o)[0] for o in normal])
        usual_end = np.median([_window(samples, (joint, "angle"), o)[-1] for o in normal])
        assert abs(angle[0] - usual_start) > 0.6 * f["params"]["offset_rad"], f["pmi_idx"]
        assert abs(angle[-1] - usual_end) < 0.005, f["pmi_idx"]


def test_a_collision_spike_lasts_a_few_samples(mixed):
    device, sections, samples = mixed
    faulty = {f["pmi_idx"] for f in device["faults"]}
    for f in _faults(device, "collision_spike"):
        s = sections[f["pmi_idx"] - 1]
        normal = _same_motion(sections, s, faulty)
        jumps = []
        for joint in f["joints"]:
            current = _window(samples, (joint, "current"), s)
            usual = max(np.abs(np.diff(_window(samples, (joint, "current"), o))).max() for o in normal)
            jumps.append(np.abs(np.diff(current)).max() / usual)
        assert max(jumps) > 1.5, (f["pmi_idx"], jumps)
        assert 2 <= f["params"]["samples"] <= 5


def test_a_sensor_dropout_leaves_values_missing_or_frozen(mixed):
    device, sections, samples = mixed
    faulty = {f["pmi_idx"] for f in device["faults"]}
    for f in _faults(device, "sensor_dropout"):
        s, joint = sections[f["pmi_idx"] - 1], f["joints"][0]
        angle = _window(samples, (joint, "angle"), s)
        pose = _window(samples, (0, "x"), s)
        if f["params"]["frozen"]:
            runs = np.flatnonzero(np.diff(angle) == 0.0)
            assert len(runs) >= 0.25 * f["params"]["share"] * len(pose), f["pmi_idx"]
        else:
            assert len(angle) < (1 - 0.5 * f["params"]["share"]) * len(pose), f["pmi_idx"]
        assert _same_motion(sections, s, faulty)


def _run_of(device, fault):
    return [f for f in device["faults"] if f["program_idx"] == fault["program_idx"] and f["fault"] == fault["fault"]]


def test_payload_loss_lowers_the_current_from_its_iteration_on(mixed):
    device, sections, samples = mixed
    faulty = {f["pmi_idx"] for f in device["faults"]}
    checked = 0
    for f in _faults(device, "payload_loss"):
        s = sections[f["pmi_idx"] - 1]
        normal = [o for o in _same_motion(sections, s, faulty) if abs(o.start_ms - s.start_ms) < 3_600_000]
        if len(normal) < 3 or np.ptp(_window(samples, (2, "angle"), s)) > 0.01:
            continue  # compare motions that hold the arm still: gravity alone
        loaded = np.abs(_window(samples, (2, "current"), s)).mean()
        usual = np.median([np.abs(_window(samples, (2, "current"), o)).mean() for o in normal])
        assert loaded < usual, (f["pmi_idx"], loaded, usual)
        checked += 1
    assert checked


def test_drift_grows_over_the_iterations_of_its_run(mixed):
    device, sections, samples = mixed
    first = _faults(device, "drift")[0]
    run = _run_of(device, first)
    joint = first["params"]["joint"]
    by_position: dict[str, list[float]] = {}
    for f in run:
        s = sections[f["pmi_idx"] - 1]
        by_position.setdefault(s.name, []).append(_window(samples, (joint, "angle"), s)[0])
    name, starts = max(by_position.items(), key=lambda kv: len(kv[1]))
    assert len(starts) >= 2
    growth = abs(starts[-1] - starts[0])
    assert growth == pytest.approx(first["params"]["rad_per_iteration"] * (len(starts) - 1), rel=0.3), name


def test_tool_change_stays_to_the_end_of_its_run(mixed):
    device, _, _ = mixed
    for f in _faults(device, "tool_change"):
        run = [g for g in device["faults"] if g["program_idx"] == f["program_idx"]]
        last = max(g["iteration"] for g in run)
        iterations = {g["iteration"] for g in run if g["fault"] == "tool_change"}
        assert iterations == set(range(min(iterations), last + 1))
        assert f["params"]["payload_change_kg"] != 0 and f["params"]["tool_inertia_change"] != 0


@pytest.mark.unit
def test_the_default_mix_draws_only_the_first_seven_families():
    history = build_history(SimOptions(seed=3, days=2, fault_rate=0.2))
    kinds = {m.fault.kind for b in history.boots for r in b.runs for m in r.motions if m.fault}
    assert kinds <= set(FAULT_KINDS)
    assert not any(r.run_fault for b in history.boots for r in b.runs)


def test_an_unknown_family_is_refused_in_one_line(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "pmwatch", "simulate", str(tmp_path / "x"), "--faults", "spike,drift"],
        capture_output=True,
        text=True,
    )
    assert done.returncode != 0
    assert "unknown fault family spike" in done.stderr and "Traceback" not in done.stderr


# --- robot models ----------------------------------------------------------------------------


@pytest.mark.unit
@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_program_is_reachable_by_every_model(name):
    model = MODELS[name]
    for index in range(7):
        for command in program(index, 2, model).commands:
            q = np.asarray(command.q_target)
            assert np.all(q >= model.lower) and np.all(q <= model.upper), (name, index, command)
            if command.xyz is not None:
                assert np.allclose(robot.pose(q[None, :], model)[0, :3], command.xyz, atol=1e-9)


def test_the_simulate_command_offers_every_model():
    done = subprocess.run([sys.executable, "-m", "pmwatch", "simulate", "--help"], capture_output=True, text=True, check=True)
    assert "{" + ",".join(MODELS) + "}" in done.stdout


@pytest.mark.parametrize(("name", "tick"), [("medium", "1ms"), ("compact", "10ms")])
def test_another_model_samples_at_its_own_rate_with_its_own_physics(tmp_path, name, tick):
    out = tmp_path / name
    args = ["--seed", "4", "--boots", "1-1", "--runs", "2-2", "--iterations", "3-3", "--tick-unit", tick, "--style", "B"]
    subprocess.run([sys.executable, "-m", "pmwatch", "simulate", str(out), "--robot", name, *args], check=True)
    subprocess.run([sys.executable, "-m", "pmwatch", "simulate", str(tmp_path / "niryo"), *args], check=True)
    t, current = sensing_samples(sorted(out.glob("Sensing*")))[(2, "current")]
    t0, current0 = sensing_samples(sorted((tmp_path / "niryo").glob("Sensing*")))[(2, "current")]
    period = np.median(np.diff(t))
    assert period == pytest.approx(MODELS[name].sample_ms, abs=1.0)
    assert not np.isclose(np.abs(current).mean(), np.abs(current0).mean(), rtol=0.05)
    assert "<Message>START: move_" in "".join(p.read_text() for p in out.glob("Operation*"))


def test_a_model_whose_period_is_not_a_whole_number_of_ticks_is_refused(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "pmwatch", "simulate", str(tmp_path / "x"), "--robot", "medium"], capture_output=True, text=True
    )
    assert done.returncode != 0 and "add --tick-unit 1ms" in done.stderr and "Traceback" not in done.stderr
