"""A six-axis desktop cobot of the Niryo One class: geometry, limits, kinematics and dynamics.

The chain, from the base: J1 yaw about the vertical; J2 shoulder pitch; J3 elbow pitch; J4 forearm
roll; J5 wrist pitch; J6 tool roll. At zero angles the upper arm points straight up and the
forearm points forward, horizontally. All functions are vectorised over samples: angles come as
an ``(n, 6)`` array and results are arrays with a leading ``n`` axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81
N_JOINTS = 6

# Joint limits (rad): the spans of a Niryo One, expressed in this model's zero positions.
LOWER = np.array([-3.05, -0.80, -1.40, -3.05, -1.74, -2.57])
UPPER = np.array([3.05, 1.45, 1.30, 3.05, 1.91, 2.57])
# Speed and acceleration limits used by the trajectory planner (rad/s, rad/s^2).
MAX_SPEED = np.array([1.2, 1.0, 1.2, 1.8, 1.8, 2.2])
MAX_ACCEL = np.array([2.5, 2.0, 2.5, 4.0, 4.0, 5.0])

# Geometry (m): shoulder height, upper arm, forearm (elbow to wrist centre), wrist to tool tip.
SHOULDER_HEIGHT = 0.183
UPPER_ARM = 0.210
FOREARM = 0.2215
TOOL = 0.085

# Masses (kg): upper arm, forearm, wrist, tool (glue nozzle and small gripper).
MASS_UPPER = 0.38
MASS_FOREARM = 0.30
MASS_WRIST = 0.12
MASS_TOOL = 0.15
RATED_PAYLOAD = 0.30

# Reflected rotor inertia (kg m^2), viscous (N m s/rad) and Coulomb (N m) friction per joint.
ROTOR_INERTIA = np.array([0.060, 0.080, 0.050, 0.008, 0.006, 0.003])
VISCOUS = np.array([0.30, 0.40, 0.30, 0.05, 0.04, 0.02])
COULOMB = np.array([0.12, 0.15, 0.12, 0.02, 0.02, 0.01])
# Torque per ampere at the joint (motor constant times gear ratio), N m / A.
TORQUE_PER_AMP = np.array([1.6, 2.2, 1.8, 0.35, 0.30, 0.20])
# Current drawn at standstill by the drives (A), on top of the load.
HOLDING_CURRENT = np.array([0.10, 0.12, 0.10, 0.04, 0.04, 0.03])
# The controller samples its sensors every SAMPLE_MS milliseconds (100 Hz).
SAMPLE_MS = 10.0


def _rot_z(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _rot_y(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def _rot_x(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _apply(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("nij,nj->ni", r, v)


@dataclass(frozen=True)
class Chain:
    """Positions (n, 3) of joint origins and unit axes (n, 3) of every joint, plus the tool frame."""

    origins: np.ndarray  # (n, 6, 3)
    axes: np.ndarray  # (n, 6, 3)
    elbow: np.ndarray
    wrist: np.ndarray
    tip: np.ndarray
    tool_rotation: np.ndarray  # (n, 3, 3)


def chain(q: np.ndarray) -> Chain:
    """Forward kinematics of every joint for angles ``q`` of shape (n, 6)."""
    q = np.atleast_2d(q)
    n = q.shape[0]
    ex = np.broadcast_to([1.0, 0.0, 0.0], (n, 3))
    ey = np.broadcast_to([0.0, 1.0, 0.0], (n, 3))
    ez = np.broadcast_to([0.0, 0.0, 1.0], (n, 3))
    r1 = _rot_z(q[:, 0])
    shoulder = np.broadcast_to([0.0, 0.0, SHOULDER_HEIGHT], (n, 3)).copy()
    r2 = r1 @ _rot_y(q[:, 1])
    elbow = shoulder + _apply(r2, ez * UPPER_ARM)
    r3 = r2 @ _rot_y(q[:, 2])
    wrist = elbow + _apply(r3, ex * FOREARM)
    r4 = r3 @ _rot_x(q[:, 3])
    r5 = r4 @ _rot_y(q[:, 4])
    r6 = r5 @ _rot_x(q[:, 5])
    tip = wrist + _apply(r6, ex * TOOL)
    base = np.zeros((n, 3))
    origins = np.stack([base, shoulder, elbow, wrist, wrist, wrist], axis=1)
    axes = np.stack(
        [ez.copy(), _apply(r1, ey), _apply(r2, ey), _apply(r3, ex), _apply(r4, ey), _apply(r5, ex)],
        axis=1,
    )
    return Chain(origins, axes, elbow, wrist, tip, r6)


def pose(q: np.ndarray) -> np.ndarray:
    """Tool pose (n, 6): x, y, z (m) and roll, pitch, yaw (rad, Z-Y-X convention).

    The tool frame's z axis points back along the tool, so a tool pointing straight down (the
    working orientation when gluing) reads roll = pitch = 0, far from the Euler singularity.
    """
    c = chain(q)
    r = c.tool_rotation @ _rot_y(np.full(c.tip.shape[0], -np.pi / 2))
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    pitch = np.arcsin(np.clip(-r[:, 2, 0], -1.0, 1.0))
    roll = np.arctan2(r[:, 2, 1], r[:, 2, 2])
    return np.column_stack([c.tip, roll, pitch, yaw])


def inverse_tool_down(xyz: np.ndarray, tool_roll: float = 0.0) -> np.ndarray:
    """Joint angles (n, 6) that put the tool tip at ``xyz`` (n, 3) pointing straight down.

    Elbow-up solution of the shoulder-elbow pair; J4 = 0, J5 keeps the tool vertical, J6 is set to
    ``tool_roll``. Raises ``ValueError`` for a point out of reach or outside the joint limits.
    """
    xyz = np.atleast_2d(np.asarray(xyz, dtype=float))
    wrist = xyz + np.array([0.0, 0.0, TOOL])
    q1 = np.arctan2(wrist[:, 1], wrist[:, 0])
    r = np.hypot(wrist[:, 0], wrist[:, 1])
    h = wrist[:, 2] - SHOULDER_HEIGHT
    d2 = r * r + h * h
    cos_elbow = (d2 - UPPER_ARM**2 - FOREARM**2) / (2 * UPPER_ARM * FOREARM)
    if np.any(np.abs(cos_elbow) > 1.0):
        raise ValueError("target out of reach")
    # Upper arm at angle q2 from vertical, forearm perpendicular to it at q3 = 0: the angle between
    # upper arm and forearm is pi/2 + q3.
    inner = np.arccos(np.clip(cos_elbow, -1.0, 1.0))  # 0 when straight
    q3 = inner - np.pi / 2
    # Direction to the wrist, measured from vertical, minus the offset the elbow bend causes.
    to_wrist = np.arctan2(r, h)
    offset = np.arctan2(FOREARM * np.sin(inner), UPPER_ARM + FOREARM * np.cos(inner))
    q2 = to_wrist - offset
    q5 = np.pi / 2 - (q2 + q3)
    q6 = np.full_like(q1, tool_roll)
    q = np.column_stack([q1, q2, q3, np.zeros_like(q1), q5, q6])
    if np.any(q < LOWER) or np.any(q > UPPER):
        raise ValueError("target outside the joint limits")
    return q


def gravity_torque(q: np.ndarray, payload: np.ndarray | float) -> np.ndarray:
    """Static torque (n, 6) each joint must deliver to hold the arm and ``payload`` (kg) still."""
    c = chain(q)
    n = c.tip.shape[0]
    payload = np.broadcast_to(np.asarray(payload, dtype=float), (n,))
    shoulder = c.origins[:, 1]
    masses = [
        (np.full(n, MASS_UPPER), (shoulder + c.elbow) / 2),
        (np.full(n, MASS_FOREARM), (c.elbow + c.wrist) / 2),
        (np.full(n, MASS_WRIST), c.wrist),
        (MASS_TOOL + payload, c.tip),
    ]
    down = np.array([0.0, 0.0, -GRAVITY])
    tau = np.zeros((n, N_JOINTS))
    for j in range(N_JOINTS):
        origin, axis = c.origins[:, j], c.axes[:, j]
        first = {0: 0, 1: 0, 2: 1, 3: 2, 4: 2, 5: 3}[j]  # links moved by joint j
        for m, com in masses[first:]:
            moment = np.cross(com - origin, m[:, None] * down)
            tau[:, j] -= np.einsum("ni,ni->n", moment, axis)
    return tau


def inertia(q: np.ndarray, payload: np.ndarray | float) -> np.ndarray:
    """Effective inertia (n, 6) about each joint axis: reflected rotor plus the links beyond it."""
    c = chain(q)
    n = c.tip.shape[0]
    payload = np.broadcast_to(np.asarray(payload, dtype=float), (n,))
    shoulder = c.origins[:, 1]
    masses = [
        (np.full(n, MASS_UPPER), (shoulder + c.elbow) / 2),
        (np.full(n, MASS_FOREARM), (c.elbow + c.wrist) / 2),
        (np.full(n, MASS_WRIST), c.wrist),
        (MASS_TOOL + payload, c.tip),
    ]
    out = np.broadcast_to(ROTOR_INERTIA, (n, N_JOINTS)).copy()
    for j in range(N_JOINTS):
        origin, axis = c.origins[:, j], c.axes[:, j]
        first = {0: 0, 1: 0, 2: 1, 3: 2, 4: 2, 5: 3}[j]
        for m, com in masses[first:]:
            rel = com - origin
            along = np.einsum("ni,ni->n", rel, axis)[:, None] * axis
            dist2 = np.einsum("ni,ni->n", rel - along, rel - along)
            out[:, j] += m * dist2
    # A small wrist point mass still has rotational inertia about its own axis.
    out[:, 3:] += 1e-4
    return out


def joint_currents(
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    payload: np.ndarray | float,
    friction: np.ndarray | float = 1.0,
    tool_inertia: np.ndarray | None = None,
) -> np.ndarray:
    """Signed motor current (n, 6) in A for motion ``q, qd, qdd`` carrying ``payload`` kg.

    Torque = inertia * acceleration + gravity + viscous and Coulomb friction (times ``friction``
    per joint: a worn joint has more); the drive adds a holding current in the direction of the
    torque. ``tool_inertia`` (n,) adds a tool's own inertia (kg m^2) about the wrist joints 4-6.
    """
    tau = inertia(q, payload) * qdd + gravity_torque(q, payload)
    if tool_inertia is not None:
        tau[:, 3:] += tool_inertia[:, None] * qdd[:, 3:]
    tau += friction * (VISCOUS * qd + COULOMB * np.tanh(qd / 0.02))
    current = tau / TORQUE_PER_AMP
    return current + HOLDING_CURRENT * np.tanh(current / 0.05)
