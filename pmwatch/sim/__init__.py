"""The cobot log simulator (the paper's *dataGenerator*): ``pmwatch simulate``.

A six-axis desktop cobot runs gluing programs in loops, boots several times a day, and now and
then suffers a fault; the simulator writes what its controller would log (docs/formats.md) and
a truth file (docs/truth.md) naming every faulty execution and the index counts to expect.
"""

from __future__ import annotations

from pathlib import Path

from pmwatch.sim.output import write_batch, write_live
from pmwatch.sim.scenario import FAULT_KINDS, SimOptions, build_history

__all__ = ["FAULT_KINDS", "SimOptions", "simulate"]


def simulate(
    outdir: Path, options: SimOptions, *, live: bool = False, speed: float = 1.0, rotate_bytes: int = 0, rotation: str = "rename"
) -> dict:
    """Write a simulated log directory into ``outdir`` and return its truth document."""
    history = build_history(options)
    if live:
        return write_live(history, outdir, speed=speed, rotate_bytes=rotate_bytes, rotation=rotation)
    return write_batch(history, outdir, rotate_bytes=rotate_bytes)
