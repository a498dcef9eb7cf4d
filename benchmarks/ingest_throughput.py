"""Ingest throughput: ``pmwatch LOGDIR --once`` from an empty store against bare expat on the same files.

The simulator writes a frame-shape and a value-shape log directory of at least ``--min-mb`` MB each
(under a temporary directory). Every run then times, one after the other on the same files:

- bare expat: ``pyexpat.ParserCreate()`` without handlers, fed every XML file in 4 MiB chunks
  (the practical floor of parsing in Python);
- pmwatch: ``python -m pmwatch LOGDIR --once --store FRESH`` in a child process, end to end (parse,
  index, features, store, detection, report), with its peak RSS (its reading process included);
  once as configured by default (the sensing logs read in a second process, on the other core)
  and once in one process (``ingest.reader_process_bytes = 0``).

It prints medians of ``--runs`` runs as a table and a JSON line: ticks/s, MB/s, the ratio pmwatch ÷
bare-expat throughput (computed per run, then the median) and × real time of one robot at 100 Hz.

    python benchmarks/ingest_throughput.py [--runs 3] [--min-mb 200] [--workdir DIR] [--keep]

Not a test: timings depend on the machine; see docs/performance.md for the latest figures.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import statistics
import tempfile
from pathlib import Path

from common import bare_expat, log_bytes, machine, once, simulate, ticks

#: (shape, seed, boots per day): about 16 MB (frame) and 110 MB (value) per boot
RECIPES = (("frame", 1, "5-5"), ("value", 2, "2-2"))
#: pmwatch as configured by default (a second process reads the sensing logs of a large backlog),
#: and in one process (``ingest.reader_process_bytes = 0``)
MODES = ("default", "one process")


def make_log(work: Path, shape: str, seed: int, boots: str, min_mb: float) -> Path:
    """A simulated log directory of at least ``min_mb`` MB: as many days as that takes."""
    days = 1
    while True:
        out = work / f"{shape}-{days}d"
        simulate(out, shape, seed, days, boots)
        size = log_bytes(out)
        if size >= min_mb * 1e6:
            return out
        shutil.rmtree(out)
        days = max(days + 1, math.ceil(days * min_mb * 1e6 / size))


def measure(logdir: Path, shape: str, runs: int, work: Path) -> list[dict[str, object]]:
    """Medians of ``runs`` runs of bare expat and of pmwatch in each mode, one after the other."""
    size, n_ticks = log_bytes(logdir), ticks(logdir, shape)
    one_process = work / "one-process.toml"
    one_process.write_text("[ingest]\nreader_process_bytes = 0\n")
    expat_s: list[float] = []
    timed: dict[str, tuple[list[float], list[float], list[float]]] = {mode: ([], [], []) for mode in MODES}
    for i in range(runs):
        expat_s.append(bare_expat(logdir))
        for mode, (pm_s, rss, ratios) in timed.items():
            store = work / f"store-{shape}-{i}"
            elapsed, peak = once(logdir, store, one_process if mode == "one process" else None)
            shutil.rmtree(store)
            pm_s.append(elapsed)
            rss.append(peak)
            ratios.append(expat_s[-1] / elapsed)  # throughput ratio: pmwatch MB/s ÷ expat MB/s
    e = statistics.median(expat_s)
    out = []
    for mode, (pm_s, rss, ratios) in timed.items():
        p = statistics.median(pm_s)
        out.append(
            {
                "shape": shape,
                "mode": mode,
                "mb": size / 1e6,
                "ticks": n_ticks,
                "runs": runs,
                "expat_s": e,
                "expat_mb_s": size / 1e6 / e,
                "expat_ticks_s": n_ticks / e,
                "pmwatch_s": p,
                "pmwatch_mb_s": size / 1e6 / p,
                "pmwatch_ticks_s": n_ticks / p,
                "realtime_x": n_ticks / p / 100,
                "ratio": statistics.median(ratios),
                "ratio_runs": ratios,
                "pmwatch_runs_s": pm_s,
                "expat_runs_s": expat_s,
                "peak_rss_mb": statistics.median(rss),
                "peak_rss_max_mb": max(rss),
            }
        )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--min-mb", type=float, default=200.0)
    parser.add_argument("--workdir", type=Path, help="where to write the logs (default: a new temporary directory)")
    parser.add_argument("--keep", action="store_true", help="keep the generated logs")
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-ingest-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        results = [
            r
            for shape, seed, boots in RECIPES
            for r in measure(make_log(work, shape, seed, boots, args.min_mb), shape, args.runs, work)
        ]
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    print(f"medians of {args.runs} runs; ratio = pmwatch throughput ÷ bare-expat throughput, measured in each run")
    print(
        f"{'shape':6} {'pmwatch':12} {'MB':>6} {'ticks':>9} | {'expat s':>7} {'MB/s':>6} | {'pmwatch s':>9} {'MB/s':>6} {'ticks/s':>8} {'x real':>7} | {'ratio':>5} | {'peak RSS MB':>11}"
    )
    for r in results:
        print(
            f"{r['shape']:6} {r['mode']:12} {r['mb']:6.0f} {r['ticks']:9d} | {r['expat_s']:7.2f} {r['expat_mb_s']:6.0f} | {r['pmwatch_s']:9.2f} "
            f"{r['pmwatch_mb_s']:6.1f} {r['pmwatch_ticks_s']:8.0f} {r['realtime_x']:7.0f} | {r['ratio']:5.2f} | {r['peak_rss_mb']:11.0f}"
        )
    print(json.dumps({"benchmark": "ingest_throughput", **machine(), "results": results}))


if __name__ == "__main__":
    main()
