"""The paper's baseline (SPEC §4, §VI-D): fixed windows of the raw stream, no PM index."""

from __future__ import annotations

from typing import Any

import numpy as np

from pmwatch.detect.base import Interval, StreamDetector, floor_vector
from pmwatch.hookspecs import hookimpl

PAPER_TICK_MS = 10


class StaticWindow(StreamDetector):
    """Cuts each channel into windows of ``window_ticks`` ticks of the paper's 10 ms clock (40:
    0.4 s, whatever tick unit the device logs in), aligned to multiples of the window since the
    epoch, and flags a window whose mean differs from the previous window's by more than
    ``threshold`` relative to max(|previous mean|, floor). Consecutive flagged windows form one
    interval. A window after a gap (no samples in the window before) is not compared."""

    name = "static_window"
    relative_threshold = "threshold"
    description = "fixed 0.4 s windows compared with the previous window (paper baseline)"

    def __init__(self, window_ticks: int = 40, threshold: float = 0.15, floors: dict[str, float] | None = None) -> None:
        self.window_ticks = window_ticks
        self.threshold = threshold
        self.floors = dict(floors or {})

    def feed(self, t: np.ndarray, v: np.ndarray, state: dict[str, Any], joint: int, parameter: str) -> list[Interval]:
        width = self.window_ticks * PAPER_TICK_MS
        if len(t) == 0:
            return []
        windows = (t // width).astype(np.int64)
        if windows[0] == windows[-1] and state.get("w") in (None, int(windows[0])):
            # live, a call brings a few frames: they only continue the open window
            state["values"] = (state["values"] if state.get("w") is not None else []) + np.asarray(v, dtype=float).tolist()
            state["w"] = int(windows[0])
            return []
        floor = float(floor_vector(self.floors, [(joint, parameter)])[0])
        # the window still open from the last call, continued by these samples
        if state.get("w") is not None:
            windows = np.concatenate([[state["w"]] * len(state["values"]), windows])
            v = np.concatenate([np.asarray(state["values"], dtype=float), v])
        starts = np.concatenate([[0], np.flatnonzero(np.diff(windows)) + 1])  # samples come in time order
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
        out: list[Interval] = []
        run = state.get("open")
        for k in range(len(done)):
            w = int(done[k])
            if flagged[k]:
                if run is not None and run[1] == w * width:
                    run = [run[0], (w + 1) * width, max(run[2], float(score[k]))]
                else:
                    if run is not None:
                        out.append(Interval(int(run[0]), int(run[1]), joint, parameter, float(run[2])))
                    run = [w * width, (w + 1) * width, float(score[k])]
            elif run is not None:
                out.append(Interval(int(run[0]), int(run[1]), joint, parameter, float(run[2])))
                run = None
        # an interval stays open only while the next window can still continue it
        if run is not None and run[1] != int(ids[last]) * width:
            out.append(Interval(int(run[0]), int(run[1]), joint, parameter, float(run[2])))
            run = None
        state["open"], state["pw"], state["pm"] = run, int(done[-1]), float(means[-1])
        return out


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [StaticWindow]


@hookimpl
def pmwatch_config_defaults() -> dict:
    return {"detectors": {"static_window": {"window_ticks": 40, "threshold": 0.15}}}
