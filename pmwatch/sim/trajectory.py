"""Trajectories of single motion executions, and the faults that change them.

A trajectory is a function of time (milliseconds from its start) to joint angles. Joint moves use
a quintic time scaling (zero speed and acceleration at both ends, as real controllers blend);
linear moves follow a straight tool path at gluing speed through inverse kinematics. Faults
modify the time scaling (rushed, stretched, interrupted, stop-and-go) or the start (position
error); overload and vibration act later, on the measured signals.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pmwatch.sim import robot
from pmwatch.sim.programs import DWELL_SECONDS, Command

GLUE_SPEED = 0.06  # m/s along the outline while the pump is on
TRAVEL_SPEED = 0.15  # m/s for other linear moves
LINEAR_ACCEL = 0.5  # m/s^2
MIN_MOVE_MS = 250.0


def quintic(tau: np.ndarray) -> np.ndarray:
    """Smooth 0 → 1 time scaling with zero speed and acceleration at both ends."""
    t = np.clip(tau, 0.0, 1.0)
    return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)


def _joint_move_ms(delta: np.ndarray, m: robot.Model) -> float:
    d = np.abs(delta)
    by_speed = 1.875 * d / m.max_speed
    by_accel = np.sqrt(5.7735 * d / m.max_accel)
    return max(MIN_MOVE_MS, 1000.0 * float(np.max(np.maximum(by_speed, by_accel))))


def _linear_move_ms(length: float, speed: float) -> float:
    return max(MIN_MOVE_MS, 1000.0 * max(1.875 * length / speed, np.sqrt(5.7735 * length / LINEAR_ACCEL)))


@dataclass
class Execution:
    """How one command is executed from ``qa``: duration, time scaling and path.

    ``plan_ms`` is the nominal duration; ``warp`` maps time (ms) to path fraction in [0, 1];
    ``duration_ms`` is when the controller logs END (it may stop early or late).
    """

    command: Command
    qa: np.ndarray
    glue: bool
    plan_ms: float
    duration_ms: float = 0.0
    stop_fraction: float | None = None
    pause: tuple[float, float] | None = None  # (fraction, pause ms)
    nudge: np.ndarray | None = None  # start offset applied just before START (rad)
    model: robot.Model = robot.NIRYO
    _lin: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.duration_ms == 0.0:
            self.duration_ms = self.plan_ms

    @classmethod
    def plan(cls, command: Command, qa: np.ndarray, glue: bool, model: robot.Model = robot.NIRYO) -> Execution:
        """The nominal execution of ``command`` by robot ``model``, starting at joint angles ``qa``."""
        qb = np.asarray(command.q_target)
        if command.kind == "linear":
            pa = robot.pose(qa[None, :], model)[0, :3]
            length = float(np.linalg.norm(np.asarray(command.xyz) - pa))
            ms = _linear_move_ms(length, GLUE_SPEED if glue else TRAVEL_SPEED)
        elif command.moves:
            ms = _joint_move_ms(qb - qa, model)
        else:
            ms = 1000.0 * DWELL_SECONDS[command.kind]
        return cls(command, qa.copy(), glue, ms, model=model)

    # --- faults that change the motion itself -------------------------------------------
    def scale(self, factor: float) -> None:
        """Run the whole motion ``factor`` times as long (< 1 rushed, > 1 stretched)."""
        self.plan_ms *= factor
        self.duration_ms = self.plan_ms

    def interrupt(self, fraction: float) -> None:
        """Stop the motion at ``fraction`` of its time (protective stop), END logged shortly after."""
        self.stop_fraction = fraction
        self.duration_ms = self.plan_ms * fraction + 120.0 + 250.0

    def stop_and_go(self, fraction: float, pause_ms: float) -> None:
        """Pause at ``fraction`` of the time for ``pause_ms``, then finish the motion."""
        self.pause = (fraction, pause_ms)
        self.duration_ms = self.plan_ms + pause_ms

    # --- evaluation ------------------------------------------------------------------------
    def _fraction(self, t: np.ndarray) -> np.ndarray:
        """Path fraction s(t) for times ``t`` (ms since START)."""
        tau = t / self.plan_ms
        if self.pause is not None:
            frac, pause = self.pause
            t_p = frac * self.plan_ms
            shifted = np.where(t < t_p, t, np.where(t < t_p + pause, t_p, t - pause))
            return quintic(shifted / self.plan_ms)
        if self.stop_fraction is None:
            return quintic(tau)
        # Emergency stop: from the stop instant, decelerate at a constant rate within 120 ms.
        t_s = self.stop_fraction * self.plan_ms
        tau_s = self.stop_fraction
        s_s = quintic(np.array(tau_s))
        v_s = 30.0 * tau_s**2 * (1 - tau_s) ** 2 / self.plan_ms  # ds/dt at the stop, 1/ms
        brake = 120.0
        dt = np.clip(t - t_s, 0.0, brake)
        after = s_s + v_s * dt - 0.5 * (v_s / brake) * dt * dt
        return np.where(t < t_s, quintic(tau), after)

    def joints(self, t: np.ndarray) -> np.ndarray:
        """Commanded joint angles (n, 6) at times ``t`` (ms since START)."""
        s = self._fraction(np.asarray(t, dtype=float))[:, None]
        qb = np.asarray(self.command.q_target)
        if not self.command.moves:
            return np.broadcast_to(self.qa, (len(s), 6)).copy()
        if self.command.kind != "linear":
            return self.qa + (qb - self.qa) * s
        # Straight tool path; a start that is off the nominal path is pulled in smoothly.
        if self._lin is None:
            pa = robot.pose(self.qa[None, :], self.model)[0, :3]
            nominal_start = robot.inverse_tool_down(pa[None, :], tool_roll=float(qb[5]), m=self.model)[0]
            self._lin = (pa, np.asarray(self.command.xyz), self.qa - nominal_start)
        pa, pb, offset = self._lin
        path = pa + (pb - pa) * s
        q = robot.inverse_tool_down(path, tool_roll=float(qb[5]), m=self.model)
        return q + offset * (1.0 - s)

    def end_joints(self) -> np.ndarray:
        """Where the arm is when the motion ends (short of the target if interrupted)."""
        return self.joints(np.array([self.duration_ms]))[0]
