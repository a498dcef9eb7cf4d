"""Idle CPU of a live follower: a log directory where nothing is written, and files that never complete.

Each scenario is a log directory in a temporary directory: two days of one robot's logs rotated
by size (a log pair and its rotated files, as ``pmwatch simulate --rotate-size`` writes them),
then the same with an empty ``OperationData-empty.xml`` beside them, then with 10,000 junk
``SensingData-N.xml`` files as well (a third empty, a third with a root element but no complete
first record, a third not XML). ``pmwatch LOGDIR --jsonl`` (the headless live run) follows each from an empty store;
once it has read the backlog and settled, its CPU time (all its threads and any child process,
from /proc) is sampled over ``--windows`` windows of ``--window`` seconds while nothing is
written. The table gives, in % of one core, the whole measurement (which includes the periodic
rescans: one every 5 s or more, stretched for a large directory), the median window and the
highest.

    python benchmarks/idle_follower.py [--windows 6] [--window 10] [--settle 20] [--junk 10000]

Not a test: see docs/performance.md for the latest figures.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import descendants, machine

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid: int) -> float:
    """CPU time (user + system, s) of a process and its descendants so far."""
    total = 0
    for p in descendants(pid):
        try:
            fields = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()
        except (FileNotFoundError, ProcessLookupError):
            continue
        total += int(fields[11]) + int(fields[12])  # utime, stime (fields 14 and 15 of stat)
    return total / CLOCK_TICKS


def make_logs(logdir: Path, rotate_size: int) -> int:
    """Two days of one robot, rotated every ``rotate_size`` bytes; returns the number of log files.
    The simulator's last rotation leaves a sensing file that holds its root element and nothing
    else (a file that never completes): it is removed, so that the first scenario has none."""
    cmd = [
        sys.executable,
        "-m",
        "pmwatch",
        "simulate",
        str(logdir),
        "--seed",
        "5",
        "--days",
        "2",
        "--boots",
        "3-3",
        "--runs",
        "2-2",
        "--rotate-size",
        str(rotate_size),
    ]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    logs = [p for p in logdir.iterdir() if "Data.xml" in p.name]
    for p in logs:
        if b"<Frame" not in p.read_bytes() and b"<DataFrame" not in p.read_bytes():
            p.unlink()
    return sum(1 for p in logs if p.exists())


def add_junk(logdir: Path, n: int) -> None:
    """``n`` files named like sensing logs that never become one."""
    kinds = (b"", b'<?xml version="1.0"?>\n<SensingData device="1" tickUnit="10ms">\n  <Frame tick="1">\n', b"junk\n")
    for i in range(n):
        (logdir / f"SensingData-{i}.xml").write_bytes(kinds[i % 3])


def idle_cpu(logdir: Path, store: Path, settle_s: float, windows: int, window_s: float) -> tuple[float, list[float]]:
    """Follow ``logdir`` headless; after ``settle_s``, the CPU of the whole measurement and of
    each window, in % of a core."""
    child = subprocess.Popen(
        [sys.executable, "-m", "pmwatch", str(logdir), "--jsonl", "--store", str(store)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        time.sleep(settle_s)
        if child.poll() is not None:
            raise SystemExit(f"the follower exited with status {child.returncode}: {child.stderr.read().decode()[-500:]}")
        shares = []
        start_cpu, start = cpu_seconds(child.pid), time.monotonic()
        for _ in range(windows):
            cpu0, wall0 = cpu_seconds(child.pid), time.monotonic()
            time.sleep(window_s)
            shares.append(100 * (cpu_seconds(child.pid) - cpu0) / (time.monotonic() - wall0))
        return 100 * (cpu_seconds(child.pid) - start_cpu) / (time.monotonic() - start), shares
    finally:
        child.send_signal(signal.SIGTERM)
        try:
            child.wait(timeout=30)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--windows", type=int, default=6, help="measurement windows per scenario (default 6)")
    parser.add_argument("--window", type=float, default=10.0, help="seconds per window (default 10)")
    parser.add_argument(
        "--settle", type=float, default=20.0, help="seconds to let the follower read the backlog first (default 20)"
    )
    parser.add_argument("--junk", type=int, default=10_000, help="junk files in the last scenario (default 10000)")
    parser.add_argument("--rotate-size", type=int, default=20_000, help="rotation size of the simulated logs (default 20000)")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="pmwatch-idle-bench-"))
    results = []
    try:
        logdir = work / "logs"
        files = make_logs(logdir, args.rotate_size)
        scenarios = [
            (f"{files} log files", None),
            ("+ an empty OperationData-empty.xml", lambda: (logdir / "OperationData-empty.xml").write_bytes(b"")),
            (f"+ {args.junk} junk SensingData-N.xml", lambda: add_junk(logdir, args.junk)),
        ]
        for name, change in scenarios:
            if change is not None:
                change()
            store = work / "store"
            shutil.rmtree(store, ignore_errors=True)
            whole, shares = idle_cpu(logdir, store, args.settle, args.windows, args.window)
            results.append(
                {
                    "scenario": name,
                    "whole_pct": whole,
                    "median_pct": statistics.median(shares),
                    "max_pct": max(shares),
                    "windows_pct": shares,
                }
            )
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"% of a core over {args.windows} x {args.window:g} s")
    print(f"{'scenario':<40} {'whole':>6} {'median window':>14} {'highest window':>15}")
    for r in results:
        print(f"{r['scenario']:<40} {r['whole_pct']:6.2f} {r['median_pct']:14.2f} {r['max_pct']:15.2f}")
    print(
        json.dumps(
            {"benchmark": "idle_follower", **machine(), "window_s": args.window, "settle_s": args.settle, "results": results}
        )
    )


if __name__ == "__main__":
    main()
