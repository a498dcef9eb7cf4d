"""Sensing signals of one boot, sampled at the robot model's rate: angles, currents, voltages, temperatures, pose.

The arm follows the boot's trajectory pieces; overload adds payload and a tracking lag,
vibration a smooth oscillation. Currents come from the rigid-body model (inertia, gravity,
friction, payload), voltages sag with the total current drawn from the supply, temperatures
follow a first-order thermal model of each motor, and every sensor adds its own noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pmwatch.sim import robot
from pmwatch.sim.scenario import Boot

SENSING_DELAY_MS = 300  # the controller starts sensing shortly after Boot:ON
JOINT_PARAMETERS = ("angle", "current", "voltage", "temperature")
POSE_PARAMETERS = ("x", "y", "z", "roll", "pitch", "yaw")
N_VALUES = 6 * len(JOINT_PARAMETERS) + len(POSE_PARAMETERS)

SUPPLY_VOLTS = 12.0
BUS_OHMS = 0.08
LINE_OHMS = 0.05
PUMP_AMPS = 0.45
WINDING_OHMS = np.array([2.2, 2.6, 2.2, 4.0, 4.0, 4.5])
IDLE_WATTS = np.array([0.6, 0.7, 0.6, 0.3, 0.3, 0.25])
THERMAL_K_PER_W = np.array([4.5, 4.0, 4.5, 6.0, 6.0, 7.0])
THERMAL_TAU_S = np.array([900.0, 1000.0, 900.0, 600.0, 600.0, 500.0])
TEMPERATURE_STEP = 0.0625  # the drives report temperature in 1/16 degC


@dataclass
class Thermal:
    """Motor temperatures carried from one boot to the next (they cool while the power is off)."""

    temps: np.ndarray
    at_ms: float
    ambient: float = 24.0

    def cool_until(self, t_ms: float) -> None:
        dt = max(0.0, (t_ms - self.at_ms) / 1000.0)
        self.temps = self.ambient + (self.temps - self.ambient) * np.exp(-dt / THERMAL_TAU_S)
        self.at_ms = t_ms


@dataclass
class BootSignals:
    """Samples of one boot: nominal and actual sampling times (ms) and values (n, 30)."""

    t_ms: np.ndarray
    t_sampled: np.ndarray
    values: np.ndarray


def _steps(times_values: list[tuple[float, float]], t: np.ndarray) -> np.ndarray:
    steps = sorted(times_values, key=lambda tv: tv[0])
    times = np.array([s[0] for s in steps])
    vals = np.array([float(s[1]) for s in steps])
    idx = np.searchsorted(times, t, side="right") - 1
    return vals[np.clip(idx, 0, len(vals) - 1)]


def _commanded(boot: Boot, t: np.ndarray) -> np.ndarray:
    q = np.empty((len(t), 6))
    starts = [p[0] for p in boot.pieces]
    bounds = np.searchsorted(t, starts, side="left")
    bounds = np.append(bounds, len(t))
    for i, (_, _, f) in enumerate(boot.pieces):
        lo, hi = bounds[i], bounds[i + 1]
        if hi > lo:
            q[lo:hi] = f(t[lo:hi])
    first = bounds[0]
    if first > 0:
        q[:first] = boot.pieces[0][2](t[:first])
    return q


DRIFT_RETURN_MS = 1000.0  # a drifted joint is brought back within a second after its run


def _apply_effects(boot: Boot, t: np.ndarray, q: np.ndarray, sample_ms: float) -> None:
    """Change the arm's actual angles ``q`` in place: tracking lag, vibration, drift."""
    for effect in boot.effects:
        kind, t0, t1 = effect[0], effect[1], effect[2]
        if kind in ("spike", "dropout"):
            continue
        if kind == "drift":
            lo, hi = np.searchsorted(t, [t0, t1 + DRIFT_RETURN_MS])
            tt = t[lo:hi]
            ramp = np.where(tt <= t1, tt - t0, (t1 - t0) * (1.0 - (tt - t1) / DRIFT_RETURN_MS))
            q[lo:hi, effect[3] - 1] += effect[4] * ramp
            continue
        lo, hi = np.searchsorted(t, [t0, t1])
        if hi <= lo:
            continue
        if kind == "lag":
            alpha = sample_ms / (effect[3] + sample_ms)
            out = q[lo:hi].copy()
            for k in range(1, hi - lo):
                out[k] = out[k - 1] + alpha * (q[lo + k] - out[k - 1])
            q[lo:hi] = out
        else:
            joint, amp, hz, phase = effect[3], effect[4], effect[5], effect[6]
            tt = t[lo:hi]
            envelope = np.sin(np.pi * (tt - t0) / (t1 - t0)) ** 2
            q[lo:hi, joint - 1] += amp * envelope * np.sin(2 * np.pi * hz * (tt - t0) / 1000.0 + phase)


def _apply_spikes(boot: Boot, t: np.ndarray, current: np.ndarray) -> None:
    """A collision's short current pulse, sized from the joint's largest current in the motion."""
    for effect in boot.effects:
        if effect[0] != "spike":
            continue
        _, t0, t1, joint, factor, m0, m1 = effect
        lo, hi = np.searchsorted(t, [t0, t1])
        mlo, mhi = np.searchsorted(t, [m0, m1])
        if hi <= lo or mhi <= mlo:
            continue
        peak = max(float(np.abs(current[mlo:mhi, joint - 1]).max()), 0.2)
        bump = np.sin(np.pi * (t[lo:hi] - t0) / (t1 - t0)) ** 2
        current[lo:hi, joint - 1] += factor * peak * bump


def _apply_dropouts(boot: Boot, t: np.ndarray, values: np.ndarray) -> None:
    """A joint's sensors lost for a while: its four values missing, or frozen at the last reading."""
    for effect in boot.effects:
        if effect[0] != "dropout":
            continue
        _, t0, t1, joint, frozen = effect
        lo, hi = np.searchsorted(t, [t0, t1])
        cols = slice(4 * (joint - 1), 4 * joint)
        if hi <= lo:
            continue
        values[lo:hi, cols] = values[max(lo - 1, 0), cols] if frozen else np.nan


def _temperatures(current: np.ndarray, t: np.ndarray, thermal: Thermal) -> np.ndarray:
    """Integrate the thermal model once per second; hold the value within each second."""
    thermal.cool_until(float(t[0]))
    second = ((t - t[0]) // 1000).astype(np.int64)
    edges = np.flatnonzero(np.diff(second)) + 1
    starts = np.concatenate([[0], edges])
    mean_sq = np.add.reduceat(current**2, starts, axis=0) / np.diff(np.append(starts, len(t)))[:, None]
    temps = np.empty((len(starts), 6))
    state = thermal.temps.copy()
    decay = np.exp(-1.0 / THERMAL_TAU_S)
    for k in range(len(starts)):
        power = WINDING_OHMS * mean_sq[k] + IDLE_WATTS
        steady = thermal.ambient + THERMAL_K_PER_W * power
        state = steady + (state - steady) * decay
        temps[k] = state
    thermal.temps, thermal.at_ms = state, float(t[-1])
    return temps[np.searchsorted(starts, np.arange(len(t)), side="right") - 1]


def boot_signals(boot: Boot, rng: np.random.Generator, thermal: Thermal, m: robot.Model = robot.NIRYO) -> BootSignals:
    """Everything the sensing log records for ``boot`` of a robot ``m``."""
    first = int(np.ceil((boot.on_ms + SENSING_DELAY_MS) / m.sample_ms))
    last = int((boot.off_ms - 1) // m.sample_ms)
    t_nominal = np.arange(first, last + 1, dtype=np.int64) * int(m.sample_ms)
    n = len(t_nominal)
    t = t_nominal + np.clip(rng.normal(0.0, 0.8, n), -2.5, 2.5)

    q = _commanded(boot, t)
    _apply_effects(boot, t, q, m.sample_ms)
    seconds = t / 1000.0
    qd = np.gradient(q, seconds, axis=0)
    qdd = np.gradient(qd, seconds, axis=0)
    payload = _steps(boot.payload_steps, t)
    pump = _steps([(a, float(b)) for a, b in boot.pump_steps], t)

    tool = _steps(boot.inertia_steps, t) if boot.inertia_steps else None
    current = np.empty((n, 6))
    for lo in range(0, n, 20_000):
        hi = min(n, lo + 20_000)
        extra = None if tool is None else tool[lo:hi]
        current[lo:hi] = robot.joint_currents(q[lo:hi], qd[lo:hi], qdd[lo:hi], payload[lo:hi], boot.friction, extra, m)
    _apply_spikes(boot, t, current)
    temps = _temperatures(current, t, thermal)

    drift = 0.04 * np.sin(2 * np.pi * (t / 3_600_000.0) / 7.0)
    supply = SUPPLY_VOLTS + drift - BUS_OHMS * (np.abs(current).sum(1) + PUMP_AMPS * pump)
    voltage = supply[:, None] - LINE_OHMS * np.abs(current)

    angle_m = q + rng.normal(0.0, m.angle_noise, (n, 6))
    current_m = current + rng.normal(0.0, 1.0, (n, 6)) * (m.current_noise + m.current_noise_share * np.abs(current))
    voltage_m = voltage + rng.normal(0.0, m.voltage_noise, (n, 6))
    temp_m = np.round((temps + rng.normal(0.0, 0.03, (n, 6))) / TEMPERATURE_STEP) * TEMPERATURE_STEP
    pose_m = np.empty((n, 6))
    for lo in range(0, n, 20_000):
        hi = min(n, lo + 20_000)
        pose_m[lo:hi] = robot.pose(angle_m[lo:hi], m)
    pose_m[:, :3] += rng.normal(0.0, 5e-5, (n, 3))

    values = np.empty((n, N_VALUES))
    for j in range(6):
        values[:, 4 * j : 4 * j + 4] = np.column_stack([angle_m[:, j], current_m[:, j], voltage_m[:, j], temp_m[:, j]])
    values[:, 24:] = pose_m
    _apply_dropouts(boot, t, values)
    return BootSignals(t_nominal, t, values)
