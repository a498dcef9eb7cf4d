"""Channels: the (joint, parameter) pairs a device's sensing log measures, numbered in first-seen order.

Joint 1..7 are the arm's joints; joint 0 holds the per-device pose (x, y, z, roll, pitch, yaw).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

POSE_JOINT = 0
#: Channels one device may have (a 7-joint arm with every known parameter and the pose has 62);
#: values of channels past it are dropped and counted (``too_many_channels``).
MAX_CHANNELS = 1024
#: Units of the parameters pmwatch knows; others are kept without a unit.
UNITS = {
    "angle": "rad",
    "current": "A",
    "voltage": "V",
    "temperature": "degC",
    "torque": "N m",
    "speed": "rad/s",
    "x": "m",
    "y": "m",
    "z": "m",
    "roll": "rad",
    "pitch": "rad",
    "yaw": "rad",
}


def channel_label(joint: int, parameter: str) -> str:
    """``J2 current`` or ``pose x``."""
    return f"pose {parameter}" if joint == POSE_JOINT else f"J{joint} {parameter}"


@dataclass
class Channels:
    """Numbering of one device's channels; ids never change once given."""

    keys: list[tuple[int, str]] = field(default_factory=list)
    _ids: dict[tuple[int, str], int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._ids = {k: i for i, k in enumerate(self.keys)}

    def id(self, joint: int, parameter: str) -> int:
        """The id of the channel, given now if it is new; -1 for a new one past :data:`MAX_CHANNELS`."""
        key = (joint, parameter)
        found = self._ids.get(key)
        if found is None:
            if len(self.keys) >= MAX_CHANNELS:
                return -1
            found = self._ids[key] = len(self.keys)
            self.keys.append(key)
        return found

    def __len__(self) -> int:
        return len(self.keys)


def by_channel(ch: np.ndarray) -> np.ndarray:
    """The stable order of samples by channel id. A stable sort of small integers is a radix
    sort, so the ids are narrowed to the smallest type that holds them (6× faster than int32)."""
    if len(ch) == 0:
        return np.empty(0, np.intp)
    return np.argsort(ch.astype(np.min_scalar_type(int(ch.max())), copy=False), kind="stable")
