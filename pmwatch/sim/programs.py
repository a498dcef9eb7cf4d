"""Gluing programs: "draw the outline of a car mat", as sequences of motion commands.

Every program starts and ends at the same home pose (the paper's data generator does the same),
so that its loop iterations are repeatable executions of the same motions. A new version of a
program moves its mat slightly, which changes every command it issues.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pmwatch.sim import robot

GLUE_HEIGHT = 0.060  # tool tip above the base plane while gluing (m)
APPROACH_HEIGHT = 0.120
HOME_XYZ = (0.20, 0.0, 0.22)
MAT_MASS = 0.08  # kg, carried between Gripper_Close and Gripper_Open

MOVE_KINDS = ("joints", "pose", "linear")
DWELL_SECONDS = {"pump_on": 0.35, "pump_off": 0.30, "grip_close": 0.60, "grip_open": 0.50}

_NAMES_A = {
    "joints": "moveJoints",
    "pose": "movePose",
    "linear": "moveLinear",
    "pump_on": "pumpOn",
    "pump_off": "pumpOff",
    "grip_close": "Gripper_Close",
    "grip_open": "Gripper_Open",
}
_NAMES_B = {
    "joints": "move_joints",
    "pose": "move_pose",
    "linear": "move_linear",
    "pump_on": "pump_on",
    "pump_off": "pump_off",
    "grip_close": "gripper_close",
    "grip_open": "gripper_open",
}


def _num(value: float, digits: int) -> str:
    text = f"{value:.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


@dataclass(frozen=True)
class Command:
    """One motion command: its kind and, for moves, the joint target (and tip position)."""

    kind: str
    q_target: tuple[float, ...]
    xyz: tuple[float, float, float] | None = None

    @property
    def moves(self) -> bool:
        return self.kind in MOVE_KINDS

    def text(self, style: str) -> str:
        """The command as the controller logs it in message style ``A`` or ``B``."""
        name = (_NAMES_A if style == "A" else _NAMES_B)[self.kind]
        if self.kind == "joints":
            if style == "A":
                args = [_num(np.degrees(v), 1) for v in self.q_target]
            else:
                args = [_num(v, 4) for v in self.q_target]
        elif self.kind in ("pose", "linear"):
            assert self.xyz is not None
            if style == "A":
                args = [_num(v * 1000, 1) for v in self.xyz] + ["0", "0", _num(np.degrees(self.q_target[5]), 1)]
            else:
                args = [_num(v, 4) for v in self.xyz] + ["0", "0", _num(self.q_target[5], 4)]
        else:
            args = []
        return f"{name}({','.join(args)})"


def joint_text(q: tuple[float, ...]) -> str:
    """Joint angles in degrees, as style A's ``startPos``/``targetPos`` fields print them."""
    return "(" + ",".join(_num(np.degrees(v), 1) for v in q) + ")"


@dataclass(frozen=True)
class Program:
    """A program type: name (per message style), version and its commands in order."""

    key: str
    name_a: str
    name_b: str
    version: str
    commands: tuple[Command, ...]

    def name(self, style: str) -> str:
        return self.name_a if style == "A" else self.name_b


def _at(xyz: tuple[float, float, float], m: robot.Model) -> tuple[float, float, float]:
    """A point of the desktop arm's layout, scaled to model ``m``'s workspace."""
    return (xyz[0] * m.workspace, xyz[1] * m.workspace, xyz[2] * m.workspace)


def _ik(xyz: tuple[float, float, float], m: robot.Model) -> tuple[float, ...]:
    return tuple(float(v) for v in robot.inverse_tool_down(np.array([xyz]), m=m)[0])


def home_q(m: robot.Model = robot.NIRYO) -> tuple[float, ...]:
    """Joint angles of the home pose every program starts and ends at."""
    return _ik(_at(HOME_XYZ, m), m)


def _move(kind: str, xyz: tuple[float, float, float], m: robot.Model) -> Command:
    at = _at(xyz, m)
    return Command(kind, _ik(at, m), at)


def _still(kind: str, xyz: tuple[float, float, float], m: robot.Model) -> Command:
    return Command(kind, _ik(_at(xyz, m), m))


def _outline(corners: list[tuple[float, float]], m: robot.Model) -> list[Command]:
    """Approach, descend, glue along the closed outline, lift off and return home."""
    start = corners[0]
    above = (start[0], start[1], APPROACH_HEIGHT)
    down = (start[0], start[1], GLUE_HEIGHT)
    cmds = [_move("pose", above, m), _move("linear", down, m)]
    cmds.append(_still("pump_on", down, m))
    for x, y in corners[1:] + corners[:1]:
        cmds.append(_move("linear", (x, y, GLUE_HEIGHT), m))
    cmds.append(_still("pump_off", down, m))
    cmds.append(Command("joints", home_q(m)))
    return cmds


def _pick_and_place(stack: tuple[float, float], fixture: tuple[float, float], m: robot.Model) -> list[Command]:
    s_up, s_down = (*stack, APPROACH_HEIGHT + 0.02), (*stack, 0.07)
    f_up, f_down = (*fixture, APPROACH_HEIGHT + 0.02), (*fixture, 0.07)
    return [
        _move("pose", s_up, m),
        _move("linear", s_down, m),
        _still("grip_close", s_down, m),
        _move("linear", s_up, m),
        _move("pose", f_up, m),
        _move("linear", f_down, m),
        _still("grip_open", f_down, m),
        Command("joints", home_q(m)),
    ]


def _rect(cx: float, cy: float, w: float, h: float) -> list[tuple[float, float]]:
    return [(cx - w / 2, cy - h / 2), (cx + w / 2, cy - h / 2), (cx + w / 2, cy + h / 2), (cx - w / 2, cy + h / 2)]


def _trapezoid(cx: float, cy: float, w: float, h: float, cut: float) -> list[tuple[float, float]]:
    return [(cx - w / 2, cy - h / 2), (cx + w / 2, cy - h / 2), (cx + w / 2 - cut, cy + h / 2), (cx - w / 2, cy + h / 2)]


_CATALOG = (
    ("front", "GlueMatFront", "glue_mat_front", lambda dx, m: _outline(_rect(0.25 + dx, 0.07, 0.14, 0.09), m)),
    ("rear", "GlueMatRear", "glue_mat_rear", lambda dx, m: _outline(_rect(0.26 + dx, -0.09, 0.11, 0.08), m)),
    ("driver", "GlueMatDriver", "glue_mat_driver", lambda dx, m: _outline(_trapezoid(0.23 + dx, 0.13, 0.12, 0.08, 0.04), m)),
    (
        "passenger",
        "GlueMatPassenger",
        "glue_mat_passenger",
        lambda dx, m: _outline(_trapezoid(0.23 + dx, -0.15, 0.12, 0.07, 0.03), m),
    ),
    ("place", "PlaceMat", "place_mat", lambda dx, m: _pick_and_place((0.16, -0.20 + dx), (0.30 + dx, 0.0), m)),
)


def program(index: int, revision: int = 0, m: robot.Model = robot.NIRYO) -> Program:
    """Program number ``index`` (0-based) at ``revision`` (0 is version 1.0.0), for robot model ``m``.

    The first five are the catalogue above; further ones are rectangles placed around the table
    (the layout is the desktop arm's, scaled to the model's workspace).
    """
    dx = 0.008 * revision
    version = f"1.{revision}.0"
    if index < len(_CATALOG):
        key, name_a, name_b, build = _CATALOG[index]
        return Program(key, name_a, name_b, version, tuple(build(dx, m)))
    k = index - len(_CATALOG) + 1
    angle = 0.6 * k
    cx, cy = 0.25 + 0.03 * np.cos(angle) + dx, 0.10 * np.sin(angle)
    corners = _rect(cx, cy, 0.08 + 0.01 * (k % 3), 0.06 + 0.01 * (k % 2))
    return Program(f"extra{k}", f"GlueMatExtra{k}", f"glue_mat_extra{k}", version, tuple(_outline(corners, m)))
