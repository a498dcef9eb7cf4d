"""Paper scale: a two-week backlog of about 58 k PMIs (44 PM_ids, 5 programs), then restarts.

The simulator writes 14 days of one robot (10 boots a day, 4 program runs a boot, 12 iterations a
run, programs never edited: the paper's 57,855 PMIs over two weeks, its 44 PM_ids and 5 programs). In one run this
script times, on the same files:

- bare expat (no handlers, 4 MiB chunks) over every XML file: the parse floor;
- ``python -m pmwatch LOGDIR --once --json`` from an empty store: wall time, peak RSS, store
  size, PMIs and PM_ids indexed; the ratio wall ÷ bare expat (the target is ≤ 2);
- restart: ``--once --json`` again on that store, ``--runs`` times: wall time (median), peak RSS,
  and the bytes read (0 proves nothing is re-read);
- the same restarts on a store of at least 60 k PMIs, the restart target's size: ``--restart-days``
  (15) days of the same robot, indexed once first (untimed).

    python benchmarks/paper_scale.py [--days 14] [--restart-days 15] [--runs 3] [--workdir DIR] [--keep]

Not a test: see docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from common import bare_expat, log_bytes, machine, run_child


def once_json(logdir: Path, store: Path) -> tuple[float, float, dict]:
    """``pmwatch LOGDIR --once --json`` (every anomaly): wall time (s), peak RSS (MB), the summary."""
    out = store.with_suffix(".json")
    elapsed, rss, code = run_child(
        [sys.executable, "-m", "pmwatch", str(logdir), "--once", "--json", "--all", "--store", str(store)], out
    )
    if code not in (0, 1, 2):
        raise SystemExit(f"pmwatch --once failed with exit status {code}")
    return elapsed, rss, json.loads(out.read_text())


def simulate_days(logdir: Path, days: int) -> None:
    """The benchmark's robot for ``days`` days (kept logs of a finished run are reused)."""
    if not (logdir / "truth.json").exists():
        shutil.rmtree(logdir, ignore_errors=True)
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pmwatch",
                "simulate",
                str(logdir),
                "--seed",
                "7",
                "--days",
                str(days),
                "--boots",
                "10-10",
                "--runs",
                "4-4",
                "--iterations",
                "12-12",
                "--revision-rate",
                "0",
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )


def restarts(logdir: Path, store: Path, runs: int) -> dict[str, object]:
    """``runs`` restarts on ``store``: their wall times (and median), peak RSS and bytes read.

    The benchmark's own writes go to disk first (``os.sync``), so that the restarts do not share
    the disk and the CPU with writing them back: the backlog just indexed leaves 1.6 GB of store
    in the page cache, the simulator up to 8 GB of logs (a run without it timed 1.11 s on the
    15-day store right after writing it, and 0.87 s, median of seven, on the same store later)."""
    os.sync()
    timed = [once_json(logdir, store) for _ in range(runs)]
    return {
        "restart_s": statistics.median(r[0] for r in timed),
        "restart_runs_s": [r[0] for r in timed],
        "restart_rss_mb": max(r[1] for r in timed),
        "restart_read_bytes": [r[2]["devices"][0]["read_bytes"] for r in timed],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--days", type=int, default=14)
    parser.add_argument(
        "--restart-days", type=int, default=15, help="days of the store the restart target is timed on (at least 60 k PMIs)"
    )
    parser.add_argument("--runs", type=int, default=3, help="restarts to time")
    parser.add_argument("--workdir", type=Path, help="where to write (default: a new temporary directory); logs there are reused")
    parser.add_argument("--keep", action="store_true", help="keep the generated logs and store")
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-paper-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    logdir, store = work / f"logs-{args.days}d", work / "store"
    try:
        simulate_days(logdir, args.days)
        shutil.rmtree(store, ignore_errors=True)
        size = log_bytes(logdir)
        expat_s = bare_expat(logdir)
        wall, rss, doc = once_json(logdir, store)
        counts = doc["devices"][0]["counts"]
        store_mb = sum(p.stat().st_size for p in store.rglob("*") if p.is_file()) / 1e6
        result = {
            "days": args.days,
            "mb": size / 1e6,
            "pmis": counts.get("pmi_idx"),
            "pm_ids": counts.get("pm_id"),
            "programs": counts.get("program_id"),
            "expat_s": expat_s,
            "once_s": wall,
            "once_vs_expat": wall / expat_s,
            "peak_rss_mb": rss,
            "store_mb": store_mb,
            **restarts(logdir, store, args.runs),
        }
        large_logs, large_store = work / f"logs-{args.restart_days}d", work / "restart-store"
        simulate_days(large_logs, args.restart_days)
        shutil.rmtree(large_store, ignore_errors=True)
        _, _, large_doc = once_json(large_logs, large_store)
        large = {
            "days": args.restart_days,
            "pmis": large_doc["devices"][0]["counts"].get("pmi_idx"),
            **restarts(large_logs, large_store, args.runs),
        }
        if not args.keep:
            shutil.rmtree(large_store)
            shutil.rmtree(large_logs)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    r = result
    print(f"{r['days']} days, {r['mb']:.0f} MB of logs, {r['pmis']} PMIs, {r['pm_ids']} PM_ids, {r['programs']} programs")
    print(
        f"bare expat {r['expat_s']:.1f} s | pmwatch --once {r['once_s']:.1f} s = {r['once_vs_expat']:.2f}x the parse "
        f"| peak RSS {r['peak_rss_mb']:.0f} MB | store {r['store_mb']:.0f} MB"
    )
    for name, x in (("this store", r), (f"a store of {large['days']} days", large)):
        print(
            f"restart on {name} ({x['pmis']} PMIs), median of {args.runs}: {x['restart_s']:.2f} s {[round(t, 2) for t in x['restart_runs_s']]}, "
            f"peak RSS {x['restart_rss_mb']:.0f} MB, bytes re-read {x['restart_read_bytes']}"
        )
    print(json.dumps({"benchmark": "paper_scale", **machine(), "results": [result], "restart_store": large}))


if __name__ == "__main__":
    main()
