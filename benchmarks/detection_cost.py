"""Detection cost against the size of a PM_idx: every default detector over synthetic groups.

Builds ``--groups`` PM groups of n executions each (n from ``--sizes``), with the channels of the
simulated cobot (6 joints × 4 parameters + 6 pose axes) and 16-bin profiles, feeds them to a
detection engine with the default detectors, and times one judgement of all of them (``run``),
then one more after a single execution is added to one group (the live case: one END arrives).
Medians of ``--runs`` repetitions, as a table and a JSON line.

    python benchmarks/detection_cost.py [--sizes 5 10 20 50 100] [--groups 40] [--runs 5]

Not a test: see docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np
from common import machine

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.execution import Execution

CHANNELS = [(j, p) for j in range(1, 7) for p in ("angle", "current", "voltage", "temperature")] + [
    (0, a) for a in ("x", "y", "z", "roll", "pitch", "yaw")
]
BINS = 16


def execution(rng: np.random.Generator, pmi: int, group: int, iteration: int) -> Execution:
    c = len(CHANNELS)
    mean = 1.0 + rng.normal(0, 0.01, c)
    row = {
        "pmi_idx": pmi,
        "pm_idx": group,
        "pm_id": group % 9,
        "motion_id": group % 9,
        "program_id": 1,
        "program_idx": group // 9,
        "boot_idx": 1,
        "iteration": iteration,
        "start_ms": pmi * 2000,
        "end_ms": pmi * 2000 + 1500,
        "duration_ms": 1500,
        "n_warn": 0,
        "n_error": 0,
        "truncated": False,
    }
    profile = mean[:, None] + rng.normal(0, 0.01, (c, BINS))
    return Execution(
        row,
        np.arange(c, dtype=np.int32),
        np.full(c, 150.0),
        mean,
        np.full(c, 0.05),
        mean - 0.1,
        mean + 0.1,
        np.full(c, 0.01),
        profile,
    )


def measure(size: int, groups: int, runs: int) -> dict[str, float]:
    config = load_config(Path("/dev/null"))
    full, one = [], []
    for r in range(runs):
        rng = np.random.default_rng(r)
        engine = DetectionEngine("1", list(build_detectors(config, None, None).pm))
        engine.set_channels(CHANNELS)
        engine.add_identities(
            [{"program_id": 1, "name": "P", "version": "1"}],
            [{"motion_id": m, "name": f"M{m}", "command": "movePose()"} for m in range(9)],
            [
                {"pm_idx": g, "pm_id": g % 9, "motion_id": g % 9, "program_id": 1, "program_idx": g // 9, "boot_idx": 1}
                for g in range(groups)
            ],
        )
        pmi = 0
        for g in range(groups):
            for i in range(size):
                pmi += 1
                engine.add_executions([execution(rng, pmi, g, i + 1)])
        started = time.perf_counter()
        engine.run()
        full.append(time.perf_counter() - started)
        engine.add_executions([execution(rng, pmi + 1, groups - 1, size + 1)])
        started = time.perf_counter()
        engine.run()
        one.append(time.perf_counter() - started)
    f, o = statistics.median(full), statistics.median(one)
    return {
        "pmis_per_pm_idx": size,
        "groups": groups,
        "judge_all_s": f,
        "ms_per_group": f / groups * 1e3,
        "us_per_pmi": f / (groups * size) * 1e6,
        "one_more_ms": o * 1e3,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[5, 10, 20, 50, 100])
    parser.add_argument("--groups", type=int, default=40)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    results = [measure(n, args.groups, args.runs) for n in args.sizes]
    print(f"default detectors, {len(CHANNELS)} channels, {args.groups} PM_idx, medians of {args.runs} runs")
    print(f"{'PMIs/PM_idx':>11} | {'judge all s':>11} {'ms/PM_idx':>9} {'µs/PMI':>7} | {'one END ms':>10}")
    for r in results:
        print(
            f"{r['pmis_per_pm_idx']:11d} | {r['judge_all_s']:11.3f} {r['ms_per_group']:9.2f} {r['us_per_pmi']:7.0f} | {r['one_more_ms']:10.1f}"
        )
    print(json.dumps({"benchmark": "detection_cost", **machine(), "results": results}))


if __name__ == "__main__":
    main()
