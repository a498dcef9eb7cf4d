"""Live memory against log age: a live run that follows a backlog of 1, 4 and 15 days to its end.

The simulator writes the paper-scale robot of ``paper_scale.py`` (40 program runs a day) for each
of ``--days``. A child process follows each log from an empty store as the live UI does
(``Ingest.follow``, a snapshot of the views after every round, no Textual), and stops once every
byte is read and committed. The table gives its peak memory (both processes, as the other
benchmarks count it) and what it holds of the rows settled program runs left: a live run of
months must hold no more than a run of days (docs/reliability.md).

    python benchmarks/live_memory.py [--days 1 4 15] [--workdir DIR] [--keep]

Not a test: see docs/performance.md for the latest figures.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import threading
from pathlib import Path

from common import machine, run_child
from paper_scale import simulate_days


def follow(logdir: Path, store: Path, out: Path) -> None:
    """The child: follow ``logdir`` to its end as the UI does; write what it holds to ``out``."""
    os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")  # as pmwatch's main() sets up, before Arrow loads
    from pmwatch import arrow_without_pandas
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.glibc_heap import tune_allocator
    from pmwatch.pipeline import Ingest
    from pmwatch.snapshot import RateMeter, build_snapshot
    from pmwatch.store import Store

    arrow_without_pandas.install()
    tune_allocator()
    config = load_config(Path("/dev/null"))
    ingest = Ingest(logdir, Store(store, logdir), config, build_detectors(config, None, None))
    stop, meter = threading.Event(), RateMeter()

    def every_round(ing: Ingest) -> bool:
        build_snapshot(ing, meter)
        if not ing.backlog_bytes() and not any(p.bytes_since_commit for p in ing.pipelines.values()) and ing.pipelines:
            stop.set()  # read, judged and committed
        return True

    ingest.follow(stop, control=every_round)
    p = next(iter(ingest.pipelines.values()))
    engine = p.engine
    assert engine is not None
    logs = {
        "settled anomalies": engine.settled["anomalies"],
        "settled variance": engine.settled["variance"],
        "intervals": engine.intervals,
    }
    held = {name: log.in_memory() for name, log in logs.items()}
    view = p.settled_view
    result = {
        "pmis": p.indexer.counts().get("pmi_idx"),
        "settled_runs": len(engine.settled_runs),
        "rows": {name: len(log) for name, log in logs.items()},
        "held_rows": {name: t.num_rows for name, t in held.items()},
        "held_mb": (sum(t.nbytes for t in held.values()) + (sum(t.nbytes for t in view._newest.values()) if view else 0)) / 1e6,
    }
    ingest.close()
    out.write_text(json.dumps(result))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--days", type=int, nargs="+", default=[1, 4, 15])
    parser.add_argument("--workdir", type=Path, help="where to write (default: a new temporary directory); logs there are reused")
    parser.add_argument("--keep", action="store_true", help="keep the generated logs")
    parser.add_argument("--follow", nargs=3, type=Path, metavar=("LOGDIR", "STORE", "OUT"), help=argparse.SUPPRESS)  # the child
    args = parser.parse_args()
    if args.follow:
        follow(*args.follow)
        return
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-live-memory-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    results = []
    try:
        for days in args.days:
            logdir, store, out = work / f"logs-{days}d", work / "live-store", work / "live.json"
            simulate_days(logdir, days)
            shutil.rmtree(store, ignore_errors=True)
            wall, peak, code = run_child([sys.executable, __file__, "--follow", str(logdir), str(store), str(out)], sample_s=0.1)
            if code != 0:
                raise SystemExit(f"the live run on {days} days failed with exit status {code}")
            results.append({"days": days, "wall_s": wall, "peak_mb": peak, **json.loads(out.read_text())})
            shutil.rmtree(store, ignore_errors=True)
            if not args.keep:
                shutil.rmtree(logdir)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    first = results[0]["peak_mb"]
    print(
        f"{'days':>4} {'PMIs':>7} {'settled runs':>12} {'settled rows':>13} {'rows held':>10} {'MB held':>8} {'peak MB':>8} {'vs first':>8} {'wall s':>7}"
    )
    for r in results:
        print(
            f"{r['days']:4d} {r['pmis']:7d} {r['settled_runs']:12d} {sum(r['rows'].values()):13d} {sum(r['held_rows'].values()):10d} "
            f"{r['held_mb']:8.2f} {r['peak_mb']:8.0f} {r['peak_mb'] / first:7.2f}x {r['wall_s']:7.1f}"
        )
    print(json.dumps({"benchmark": "live_memory", **machine(), "results": results}))


if __name__ == "__main__":
    main()
