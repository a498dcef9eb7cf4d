"""Memory and time against log size: ``pmwatch LOGDIR --once`` on logs of 1×, 4× and 16× a base size.

The simulator writes frame-shape logs of ``--base-days`` × 1, 4 and 16 days (one robot, the same
seed). Each is ingested from an empty store ``--runs`` times in a child process; the table gives the
medians of the wall time and of the peak RSS, and the peak RSS relative to the 1× log. Peak RSS must
stay flat: pmwatch holds a bounded window of samples, not the log. While the reading process runs,
the memory of both is sampled every ``--sample`` seconds (0.05: the 1-day log is read in about 2 s;
over 8 runs of it its peak moved 180-197 MB sampled every 0.25 s, 183-191 MB every 0.05 s, with
the same median; a sample costs about 4 ms).

    python benchmarks/memory_growth.py [--runs 3] [--base-days 1] [--factors 1 4 16] [--workdir DIR] [--keep]

Not a test: timings depend on the machine; see docs/performance.md for the latest figures.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import tempfile
from pathlib import Path

from common import add_sized_log_arguments, log_bytes, machine, once, sized_logs, ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=3)
    add_sized_log_arguments(parser, [1, 4, 16])
    parser.add_argument("--sample", type=float, default=0.05, help="seconds between memory samples of the two processes")
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-memory-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    results = []
    try:
        for factor in args.factors:
            logs = sized_logs(work, factor, args)
            size, n_ticks = log_bytes(logs), ticks(logs, "frame")
            wall, rss = [], []
            for i in range(args.runs):
                store = work / f"store-{factor}x-{i}"
                elapsed, peak = once(logs, store, sample_s=args.sample)
                shutil.rmtree(store)
                wall.append(elapsed)
                rss.append(peak)
            if not args.keep:
                shutil.rmtree(logs)  # before the next, larger one is written
            results.append(
                {
                    "factor": factor,
                    "days": args.base_days * factor,
                    "mb": size / 1e6,
                    "ticks": n_ticks,
                    "runs": args.runs,
                    "wall_s": statistics.median(wall),
                    "s_per_100mb": statistics.median(wall) / size * 1e8,
                    "peak_rss_mb": statistics.median(rss),
                    "peak_rss_max_mb": max(rss),
                    "wall_runs_s": wall,
                    "rss_runs_mb": rss,
                    "sample_s": args.sample,
                }
            )
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    base = results[0]["peak_rss_mb"]
    print(f"frame-shape logs, medians of {args.runs} runs of pmwatch LOGDIR --once from an empty store")
    print(f"{'size':>5} {'days':>4} {'MB':>6} {'ticks':>9} | {'wall s':>7} {'s/100 MB':>8} | {'peak RSS MB':>11} {'vs 1x':>6}")
    for r in results:
        print(
            f"{r['factor']:4d}x {r['days']:4d} {r['mb']:6.0f} {r['ticks']:9d} | {r['wall_s']:7.1f} {r['s_per_100mb']:8.2f} | "
            f"{r['peak_rss_mb']:11.0f} {r['peak_rss_mb'] / base:6.2f}"
        )
    print(json.dumps({"benchmark": "memory_growth", **machine(), "results": results}))


if __name__ == "__main__":
    main()
