"""The paper's baseline (SPEC §4, §VI-D): fixed windows of the raw stream, no PM index."""

from __future__ import annotations

from typing import Any

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Interval, StreamDetector, check_number, floor_vector

PAPER_TICK_MS = 10


class StaticWindow(StreamDetector):
    """Cuts each channel into windows of ``window_ticks`` ticks of the paper's 10 ms clock (40:
    0.4 s, whatever tick unit the device logs in), aligned to multiples of the window since the
    epoch, and flags a window whose mean differs from the previous window's by more than
    ``threshold`` relative to max(|previous mean|, floor). Consecutive flagged windows form one
    interval. A window after a gap (no samples in the window before) is not compared."""

    name = "static_window"
    label = "static window"
    role = "baseline"
    relative_threshold = "threshold"
    description = "fixed 0.4 s windows compared with the previous window (paper baseline)"

    def __init__(self, window_ticks: int = 40, threshold: float = 0.15, floors: dict[str, float] | None = None) -> None:
        check_number("window_ticks", window_ticks, at_least=1, integer=True)
        check_number("threshold", threshold, above=0)
        self.window_ticks = window_ticks
        self.threshold = threshold
        self.floors = dict(floors or {})
        self._floor: dict[tuple[int, str], float] = {}

    def feed(self, t: np.ndarray, v: np.ndarray, state: dict[str, Any], joint: int, parameter: str) -> list[Interval]:
        width = self.window_ticks * PAPER_TICK_MS
        if len(t) == 0:
            return []
        windows = np.floor(t / width).astype(np.int64)  # = t // width for |t| < 2**53, twice as fast
        if windows[0] == windows[-1] and state.get("w") in (None, int(windows[0])):
            # live, a call brings a few frames: they only continue the open window
            state["values"] = (state["values"] if state.get("w") is not None else []) + np.asarray(v, dtype=float).tolist()
            state["w"] = int(windows[0])
            return []
        floor = self._floor.get((joint, parameter))
        if floor is None:
            floor = self._floor[joint, parameter] = float(floor_vector(self.floors, [(joint, parameter)])[0])
        # the window still open from the last call, continued by these samples
        if state.get("w") is not None:
            windows = np.concatenate([[state["w"]] * len(state["values"]), windows])
            v = np.concatenate([np.asarray(state["values"], dtype=float), v])
        starts = np.flatnonzero(np.concatenate([[True], windows[1:] != windows[:-1]]))  # samples come in time order
        ids = windows[starts]
        ends = np.append(starts[1:], len(windows))
        last = len(ids) - 1  # the newest window may still grow: it stays open in the state
        state["w"], state["values"] = int(ids[last]), v[starts[last] :].tolist()
        if last == 0:
            return []
        done = ids[:last]
        means = np.add.reduceat(v[: starts[last]], starts[:last]) / (ends[:last] - starts[:last])  # each window summed whole
        prev_w = np.concatenate([[state.get("pw", np.nan)], done[:-1]]).astype(float)
        prev_m = np.concatenate([[state.get("pm", np.nan)], means[:-1]])
        adjacent = prev_w == done - 1
        with np.errstate(invalid="ignore", divide="ignore"):
            score = np.where(adjacent, np.abs(means - prev_m) / np.maximum(np.abs(prev_m), floor), 0.0)
        flagged = score > self.threshold
        out, run = _runs(done, score, flagged, width, state.get("open"), joint, parameter)
        # an interval stays open only while the next window can still continue it
        if run is not None and run[1] != int(ids[last]) * width:
            out.append(Interval(int(run[0]), int(run[1]), joint, parameter, float(run[2])))
            run = None
        state["open"], state["pw"], state["pm"] = run, int(done[-1]), float(means[-1])
        return out


def _runs(
    done: np.ndarray, score: np.ndarray, flagged: np.ndarray, width: int, run: list[float] | None, joint: int, parameter: str
) -> tuple[list[Interval], list[float] | None]:
    """Consecutive flagged windows of ``done`` as intervals; the run still open after the last
    window is returned, not emitted. ``run`` is the run left open by the previous call. A
    flagged window always follows its previous window (the score of one after a gap is 0), so
    runs are the runs of consecutive flagged positions."""
    out: list[Interval] = []
    f = np.flatnonzero(flagged)
    continues = run is not None and len(f) > 0 and f[0] == 0 and run[1] == int(done[0]) * width
    if run is not None and not continues:
        out.append(Interval(int(run[0]), int(run[1]), joint, parameter, float(run[2])))
        run = None
    if not len(f):
        return out, run
    first = np.flatnonzero(np.concatenate([[True], f[1:] != f[:-1] + 1]))
    last = np.append(first[1:], len(f)) - 1
    top = np.maximum.reduceat(score[f], first)
    lo, hi = done[f[first]] * width, (done[f[last]] + 1) * width
    found: list[list[float]] = [[int(a), int(b), float(c)] for a, b, c in zip(lo.tolist(), hi.tolist(), top.tolist())]
    if continues and run is not None:
        found[0] = [run[0], found[0][1], max(run[2], found[0][2])]
    if f[-1] != len(done) - 1:  # the last run ended before the newest window
        out.extend(Interval(int(a), int(b), joint, parameter, c) for a, b, c in found)
        return out, None
    out.extend(Interval(int(a), int(b), joint, parameter, c) for a, b, c in found[:-1])
    return out, found[-1]


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [StaticWindow]
