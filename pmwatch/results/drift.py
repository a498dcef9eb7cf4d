"""Drift: how each motion's E_PMI moves from program run to program run.

A fault shows in one execution; wear and a slowly loosening part show as a trend of the same
motion (PM_id) over many runs, each of which looks normal to the comparison within its run.
Per PM_id and channel, the trend is the Theil–Sen slope (the median of the pairwise slopes,
robust to a few odd runs) of the run medians of E_PMI over the INFO-only executions, against the
time of each run. It is reported relative to the channel's level, as the change over the span
of runs it was measured on.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pmwatch.detect.base import floor_vector, nan_median, quiet_nan
from pmwatch.detect.engine import DetectionEngine
from pmwatch.timebase import iso_utc

DAY_MS = 86_400_000


def theil_sen(t: np.ndarray, y: np.ndarray) -> float | np.ndarray:
    """The median of the slopes between every pair of points with distinct t (NaN points skipped;
    NaN when fewer than two remain); for a 2-D ``y``, of every column at once."""
    y = np.asarray(y, dtype=np.float64)
    columns = y[:, None] if y.ndim == 1 else y
    i, j = np.triu_indices(len(t), k=1)
    dt = t[j] - t[i]
    ok = dt != 0
    i, j, dt = i[ok], j[ok], dt[ok]
    with np.errstate(invalid="ignore"):
        slopes = (columns[j] - columns[i]) / dt[:, None]
    valid = ~np.isnan(columns[j]) & ~np.isnan(columns[i])
    with quiet_nan():
        out = np.atleast_1d(nan_median(np.where(valid, slopes, np.nan)))
    out[(np.isnan(slopes) & valid).any(axis=0)] = np.nan  # as np.median of them all: a NaN slope (inf - inf) makes it NaN
    return float(out[0]) if y.ndim == 1 else out


def run_levels(engine: DetectionEngine) -> dict[int, list[tuple[int, int, np.ndarray]]]:
    """Per PM_id, in run order: (program_idx, first INFO-only start in ms, median E_PMI of its
    INFO-only executions per channel) for every program run, settled ones included."""
    c = len(engine.channels)
    out = {pm_id: [(r, t, _padded(level, c)) for r, t, level in kept] for pm_id, kept in engine.levels.items()}
    for g in engine.groups:  # one PM_idx is one PM_id in one run
        level = engine.level(g)
        if level is not None:
            row = engine.row(g)
            out.setdefault(row["pm_id"], []).append((row["program_idx"], *level))
    return {pm_id: sorted(levels, key=lambda x: x[0]) for pm_id, levels in sorted(out.items())}


def _padded(level: np.ndarray, width: int) -> np.ndarray:
    """``level`` with NaN for channels found after it was kept (np.pad costs 18 µs a call)."""
    if len(level) == width:
        return level
    out = np.full(width, np.nan)
    out[: len(level)] = level
    return out


def drift_rows(
    engine: DetectionEngine, floors: dict[str, float], min_runs: int = 3, min_change: float = 0.05, window: int = 50
) -> list[dict[str, Any]]:
    """Every (PM_id, channel) whose E_PMI changed by at least ``min_change`` of its level over
    its last ``window`` program runs (at least ``min_runs``), largest change first."""
    c = len(engine.channels)
    floor = floor_vector(floors, engine.channels)
    rows: list[dict[str, Any]] = []
    identity: dict[int, dict[str, Any]] = {}
    for row in engine.pm_rows.values():
        identity.setdefault(row["pm_id"], row)
    for pm_id, levels in run_levels(engine).items():
        levels = levels[-window:]
        if len(levels) < min_runs or pm_id not in identity:
            continue
        runs = [r for r, _, _ in levels]
        times = np.array([t for _, t, _ in levels], dtype=float)
        medians = np.array([m for _, _, m in levels])
        with quiet_nan():
            level = nan_median(medians)
        span_ms = times[-1] - times[0]
        first = identity[pm_id]
        program, version = engine.programs.get(first["program_id"], ("", ""))
        motion, command = engine.motions.get(first["motion_id"], ("", ""))
        slopes = np.asarray(theil_sen(times, medians))  # per ms, per channel (a 2-D y gives an array)
        for ch in range(c):
            if (~np.isnan(medians[:, ch])).sum() < min_runs:
                continue
            slope = float(slopes[ch])
            change = slope * span_ms / max(abs(level[ch]), floor[ch])
            if not np.isfinite(change) or abs(change) < min_change:
                continue
            joint, parameter = engine.channels[ch]
            rows.append(
                {
                    "device": engine.device,
                    "pm_id": pm_id,
                    "program_id": first["program_id"],
                    "program": program,
                    "version": version,
                    "motion_id": first["motion_id"],
                    "motion": motion,
                    "command": command,
                    "joint": joint,
                    "parameter": parameter,
                    "runs": len(runs),
                    "first_run": runs[0],
                    "last_run": runs[-1],
                    "from": iso_utc(int(times[0])),
                    "to": iso_utc(int(times[-1])),
                    "level": float(level[ch]),
                    "slope_per_day": slope * DAY_MS,
                    "change": float(change),
                }
            )
    rows.sort(key=lambda r: -abs(r["change"]))
    return rows
