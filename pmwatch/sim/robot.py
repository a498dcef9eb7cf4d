"""Six-axis cobots: geometry, limits, kinematics and dynamics of a few robot models.

The chain, from the base: J1 yaw about the vertical; J2 shoulder pitch; J3 elbow pitch; J4 forearm
roll; J5 wrist pitch; J6 tool roll. At zero angles the upper arm points straight up and the
forearm points forward, horizontally. All functions are vectorised over samples: angles come as
an ``(n, 6)`` array and results are arrays with a leading ``n`` axis. Every model shares the chain;
link lengths, masses, gear ratios, friction, sensor noise and sample rate differ (``MODELS``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81
N_JOINTS = 6


@dataclass(frozen=True)
class Model:
    """One robot model's physics and sensing (SI units; angles in rad, currents in A)."""

    name: str
    lower: np.ndarray  # joint limits (rad), in this chain's zero positions
    upper: np.ndarray
    max_speed: np.ndarray  # planner's speed and acceleration limits (rad/s, rad/s^2)
    max_accel: np.ndarray
    shoulder_height: float  # m: shoulder height, upper arm, forearm (elbow to wrist), wrist to tip
    upper_arm: float
    forearm: float
    tool: float
    mass_upper: float  # kg: upper arm, forearm, wrist, tool
    mass_forearm: float
    mass_wrist: float
    mass_tool: float
    rotor_inertia: np.ndarray  # reflected rotor inertia (kg m^2)
    viscous: np.ndarray  # viscous (N m s/rad) and Coulomb (N m) friction
    coulomb: np.ndarray
    torque_per_amp: np.ndarray  # motor constant times gear ratio (N m / A)
    holding_current: np.ndarray  # drawn at standstill by the drives (A), on top of the load
    workspace: float  # the programs' Cartesian layout (made for the desktop arm) is scaled by this
    sample_ms: float  # sensing period
    angle_noise: float  # rad, standard deviation
    current_noise: float  # A, plus ``current_noise_share`` of the current
    current_noise_share: float
    voltage_noise: float  # V


#: A desktop cobot of the Niryo One class (0.43 m reach, 0.3 kg payload), sampled at 100 Hz.
NIRYO = Model(
    name="niryo",
    lower=np.array([-3.05, -0.80, -1.40, -3.05, -1.74, -2.57]),
    upper=np.array([3.05, 1.45, 1.30, 3.05, 1.91, 2.57]),
    max_speed=np.array([1.2, 1.0, 1.2, 1.8, 1.8, 2.2]),
    max_accel=np.array([2.5, 2.0, 2.5, 4.0, 4.0, 5.0]),
    shoulder_height=0.183,
    upper_arm=0.210,
    forearm=0.2215,
    tool=0.085,
    mass_upper=0.38,
    mass_forearm=0.30,
    mass_wrist=0.12,
    mass_tool=0.15,
    rotor_inertia=np.array([0.060, 0.080, 0.050, 0.008, 0.006, 0.003]),
    viscous=np.array([0.30, 0.40, 0.30, 0.05, 0.04, 0.02]),
    coulomb=np.array([0.12, 0.15, 0.12, 0.02, 0.02, 0.01]),
    torque_per_amp=np.array([1.6, 2.2, 1.8, 0.35, 0.30, 0.20]),
    holding_current=np.array([0.10, 0.12, 0.10, 0.04, 0.04, 0.03]),
    workspace=1.0,
    sample_ms=10.0,
    angle_noise=2e-4,
    current_noise=0.012,
    current_noise_share=0.02,
    voltage_noise=0.008,
)

#: A cobot of the 5 kg class (about 0.85 m reach): heavy links, high gear ratios, harmonic-drive
#: friction, quieter sensors, sampled at 125 Hz (every 8 ms: it needs ``--tick-unit 1ms``).
MEDIUM = Model(
    name="medium",
    lower=np.array([-3.10, -1.20, -2.40, -3.10, -2.00, -3.10]),
    upper=np.array([3.10, 1.60, 2.00, 3.10, 2.40, 3.10]),
    max_speed=np.array([1.0, 0.8, 1.0, 1.6, 1.6, 2.0]),
    max_accel=np.array([1.8, 1.5, 1.8, 3.0, 3.0, 4.0]),
    shoulder_height=0.163,
    upper_arm=0.425,
    forearm=0.392,
    tool=0.140,
    mass_upper=3.4,
    mass_forearm=1.4,
    mass_wrist=1.2,
    mass_tool=0.9,
    rotor_inertia=np.array([0.90, 1.10, 0.60, 0.08, 0.06, 0.04]),
    viscous=np.array([3.0, 4.0, 2.5, 0.50, 0.40, 0.30]),
    coulomb=np.array([2.0, 2.5, 1.6, 0.40, 0.35, 0.25]),
    torque_per_amp=np.array([10.5, 11.5, 9.0, 2.6, 2.4, 2.2]),
    holding_current=np.array([0.25, 0.30, 0.25, 0.10, 0.10, 0.08]),
    workspace=1.9,
    sample_ms=8.0,
    angle_noise=5e-5,
    current_noise=0.02,
    current_noise_share=0.008,
    voltage_noise=0.02,
)

#: A light, quick educational arm (about 0.35 m reach): light links, low gear ratios, noisy
#: current sensing, sampled at 50 Hz.
COMPACT = Model(
    name="compact",
    lower=np.array([-2.90, -0.70, -1.30, -2.90, -1.80, -2.90]),
    upper=np.array([2.90, 1.50, 1.40, 2.90, 2.00, 2.90]),
    max_speed=np.array([1.8, 1.5, 1.8, 2.5, 2.5, 3.0]),
    max_accel=np.array([4.0, 3.5, 4.0, 6.0, 6.0, 8.0]),
    shoulder_height=0.150,
    upper_arm=0.175,
    forearm=0.185,
    tool=0.070,
    mass_upper=0.22,
    mass_forearm=0.18,
    mass_wrist=0.08,
    mass_tool=0.10,
    rotor_inertia=np.array([0.020, 0.030, 0.020, 0.004, 0.003, 0.002]),
    viscous=np.array([0.12, 0.18, 0.12, 0.03, 0.02, 0.015]),
    coulomb=np.array([0.08, 0.10, 0.08, 0.015, 0.015, 0.008]),
    torque_per_amp=np.array([0.9, 1.2, 1.0, 0.25, 0.22, 0.15]),
    holding_current=np.array([0.08, 0.10, 0.08, 0.03, 0.03, 0.02]),
    workspace=0.82,
    sample_ms=20.0,
    angle_noise=5e-4,
    current_noise=0.025,
    current_noise_share=0.035,
    voltage_noise=0.015,
)

MODELS = {m.name: m for m in (NIRYO, MEDIUM, COMPACT)}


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


def chain(q: np.ndarray, m: Model = NIRYO) -> Chain:
    """Forward kinematics of every joint for angles ``q`` of shape (n, 6)."""
    q = np.atleast_2d(q)
    n = q.shape[0]
    ex = np.broadcast_to([1.0, 0.0, 0.0], (n, 3))
    ey = np.broadcast_to([0.0, 1.0, 0.0], (n, 3))
    ez = np.broadcast_to([0.0, 0.0, 1.0], (n, 3))
    r1 = _rot_z(q[:, 0])
    shoulder = np.broadcast_to([0.0, 0.0, m.shoulder_height], (n, 3)).copy()
    r2 = r1 @ _rot_y(q[:, 1])
    elbow = shoulder + _apply(r2, ez * m.upper_arm)
    r3 = r2 @ _rot_y(q[:, 2])
    wrist = elbow + _apply(r3, ex * m.forearm)
    r4 = r3 @ _rot_x(q[:, 3])
    r5 = r4 @ _rot_y(q[:, 4])
    r6 = r5 @ _rot_x(q[:, 5])
    tip = wrist + _apply(r6, ex * m.tool)
    base = np.zeros((n, 3))
    origins = np.stack([base, shoulder, elbow, wrist, wrist, wrist], axis=1)
    axes = np.stack(
        [ez.copy(), _apply(r1, ey), _apply(r2, ey), _apply(r3, ex), _apply(r4, ey), _apply(r5, ex)],
        axis=1,
    )
    return Chain(origins, axes, elbow, wrist, tip, r6)


def pose(q: np.ndarray, m: Model = NIRYO) -> np.ndarray:
    """Tool pose (n, 6): x, y, z (m) and roll, pitch, yaw (rad, Z-Y-X convention).

    The tool frame's z axis points back along the tool, so a tool pointing straight down (the
    working orientation when gluing) reads roll = pitch = 0, far from the Euler singularity.
    """
    c = chain(q, m)
    r = c.tool_rotation @ _rot_y(np.full(c.tip.shape[0], -np.pi / 2))
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    pitch = np.arcsin(np.clip(-r[:, 2, 0], -1.0, 1.0))
    roll = np.arctan2(r[:, 2, 1], r[:, 2, 2])
    return np.column_stack([c.tip, roll, pitch, yaw])


def inverse_tool_down(xyz: np.ndarray, tool_roll: float = 0.0, m: Model = NIRYO) -> np.ndarray:
    """Joint angles (n, 6) that put the tool tip at ``xyz`` (n, 3) pointing straight down.

    Elbow-up solution of the shoulder-elbow pair; J4 = 0, J5 keeps the tool vertical, J6 is set to
    ``tool_roll``. Raises ``ValueError`` for a point out of reach or outside the joint limits.
    """
    xyz = np.atleast_2d(np.asarray(xyz, dtype=float))
    wrist = xyz + np.array([0.0, 0.0, m.tool])
    q1 = np.arctan2(wrist[:, 1], wrist[:, 0])
    r = np.hypot(wrist[:, 0], wrist[:, 1])
    h = wrist[:, 2] - m.shoulder_height
    d2 = r * r + h * h
    cos_elbow = (d2 - m.upper_arm**2 - m.forearm**2) / (2 * m.upper_arm * m.forearm)
    if np.any(np.abs(cos_elbow) > 1.0):
        raise ValueError("target out of reach")
    # Upper arm at angle q2 from vertical, forearm perpendicular to it at q3 = 0: the angle between
    # upper arm and forearm is pi/2 + q3.
    inner = np.arccos(np.clip(cos_elbow, -1.0, 1.0))  # 0 when straight
    q3 = inner - np.pi / 2
    # Direction to the wrist, measured from vertical, minus the offset the elbow bend causes.
    to_wrist = np.arctan2(r, h)
    offset = np.arctan2(m.forearm * np.sin(inner), m.upper_arm + m.forearm * np.cos(inner))
    q2 = to_wrist - offset
    q5 = np.pi / 2 - (q2 + q3)
    q6 = np.full_like(q1, tool_roll)
    q = np.column_stack([q1, q2, q3, np.zeros_like(q1), q5, q6])
    if np.any(q < m.lower) or np.any(q > m.upper):
        raise ValueError("target outside the joint limits")
    return q


def gravity_torque(q: np.ndarray, payload: np.ndarray | float, m: Model = NIRYO) -> np.ndarray:
    """Static torque (n, 6) each joint must deliver to hold the arm and ``payload`` (kg) still."""
    c = chain(q, m)
    n = c.tip.shape[0]
    payload = np.broadcast_to(np.asarray(payload, dtype=float), (n,))
    shoulder = c.origins[:, 1]
    masses = [
        (np.full(n, m.mass_upper), (shoulder + c.elbow) / 2),
        (np.full(n, m.mass_forearm), (c.elbow + c.wrist) / 2),
        (np.full(n, m.mass_wrist), c.wrist),
        (m.mass_tool + payload, c.tip),
    ]
    down = np.array([0.0, 0.0, -GRAVITY])
    tau = np.zeros((n, N_JOINTS))
    for j in range(N_JOINTS):
        origin, axis = c.origins[:, j], c.axes[:, j]
        first = {0: 0, 1: 0, 2: 1, 3: 2, 4: 2, 5: 3}[j]  # links moved by joint j
        for mass, com in masses[first:]:
            moment = np.cross(com - origin, mass[:, None] * down)
            tau[:, j] -= np.einsum("ni,ni->n", moment, axis)
    return tau


def inertia(q: np.ndarray, payload: np.ndarray | float, m: Model = NIRYO) -> np.ndarray:
    """Effective inertia (n, 6) about each joint axis: reflected rotor plus the links beyond it."""
    c = chain(q, m)
    n = c.tip.shape[0]
    payload = np.broadcast_to(np.asarray(payload, dtype=float), (n,))
    shoulder = c.origins[:, 1]
    masses = [
        (np.full(n, m.mass_upper), (shoulder + c.elbow) / 2),
        (np.full(n, m.mass_forearm), (c.elbow + c.wrist) / 2),
        (np.full(n, m.mass_wrist), c.wrist),
        (m.mass_tool + payload, c.tip),
    ]
    out = np.broadcast_to(m.rotor_inertia, (n, N_JOINTS)).copy()
    for j in range(N_JOINTS):
        origin, axis = c.origins[:, j], c.axes[:, j]
        first = {0: 0, 1: 0, 2: 1, 3: 2, 4: 2, 5: 3}[j]
        for mass, com in masses[first:]:
            rel = com - origin
            along = np.einsum("ni,ni->n", rel, axis)[:, None] * axis
            dist2 = np.einsum("ni,ni->n", rel - along, rel - along)
            out[:, j] += mass * dist2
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
    m: Model = NIRYO,
) -> np.ndarray:
    """Signed motor current (n, 6) in A for motion ``q, qd, qdd`` carrying ``payload`` kg.

    Torque = inertia * acceleration + gravity + viscous and Coulomb friction (times ``friction``
    per joint: a worn joint has more); the drive adds a holding current in the direction of the
    torque. ``tool_inertia`` (n,) adds a tool's own inertia (kg m^2) about the wrist joints 4-6.
    """
    tau = inertia(q, payload, m) * qdd + gravity_torque(q, payload, m)
    if tool_inertia is not None:
        tau[:, 3:] += tool_inertia[:, None] * qdd[:, 3:]
    tau += friction * (m.viscous * qd + m.coulomb * np.tanh(qd / 0.02))
    current = tau / m.torque_per_amp
    return current + m.holding_current * np.tanh(current / 0.05)
