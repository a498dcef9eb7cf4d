"""Where the peak memory of ``pmwatch LOGDIR --once`` is set: per commit, both processes.

A backlog is read in commits (every ``ingest.commit_bytes`` of log, 128 MB by default). Between
two commits the main process rises from what the last one left (its *floor*) to a maximum, while
the reading process parses the sensing logs beside it. This script runs ``pmwatch --once`` from
an empty store on frame-shape logs of ``--base-days`` × each factor (the memory benchmark's
logs: same seed), samples the proportional set size of both processes every ``--sample``
seconds, tells the commits apart by the number of the store's newest checkpoint (so pmwatch runs
as shipped, untouched), and prints, per stretch between commits: the highest sum of both, the
main process's highest and lowest (and what the lowest is made of), and the reading process's
highest. A run's peak is the highest stretch; a log whose stretches rise one after another grows
with its length.

    python benchmarks/memory_profile.py [--factors 1 16] [--base-days 1] [--workdir DIR] [--keep]

Not a test: see docs/performance.md ("Memory against log size").
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from common import add_sized_log_arguments, descendants, machine, pss_mb, sized_logs


def pss_by_kind(pid: int) -> dict[str, float]:
    """A process's PSS (MB) by kind of mapping: files (code and libraries), glibc's heap, and
    other anonymous memory (Python's small-object arenas, large arrays); {} if it has gone."""
    out = {"files": 0.0, "heap": 0.0, "anonymous": 0.0}
    kind = "anonymous"
    try:
        with open(f"/proc/{pid}/smaps") as f:
            for line in f:
                head, _, rest = line.partition(" ")
                if "-" in head and not head.endswith(":"):
                    name = rest.split()[4] if len(rest.split()) > 4 else ""
                    kind = (
                        "heap"
                        if name == "[heap]"
                        else ("files" if name.startswith("/") and "memfd:" not in name else "anonymous")
                    )
                elif head == "Pss:":
                    out[kind] += int(rest.split()[0]) / 1024
    except (FileNotFoundError, ProcessLookupError):
        return {}
    return out


def profile(logdir: Path, store: Path, every: float) -> list[dict[str, Any]]:
    """``pmwatch LOGDIR --once`` from an empty store, sampled: per stretch between commits, the
    highest PSS of both processes together, of the main one and of the reading one, and the main
    one's lowest (MB), split by kind of mapping."""
    child = subprocess.Popen(
        [sys.executable, "-m", "pmwatch", str(logdir), "--once", "--store", str(store)], stdout=subprocess.DEVNULL
    )
    stretches: list[dict[str, Any]] = []
    while child.poll() is None:
        commits = max((int(p.stem) for p in store.glob("devices/*/checkpoints/*.json") if p.stem.isdigit()), default=0)
        main = pss_mb(child.pid)
        reading = sum(pss_mb(p) for p in descendants(child.pid) if p != child.pid)
        while len(stretches) <= commits:
            stretches.append({"both_max": 0.0, "main_max": 0.0, "main_min": float("inf"), "reading_max": 0.0, "samples": 0})
        s = stretches[commits]
        if main:  # 0: the process has just gone
            s["both_max"] = max(s["both_max"], main + reading)
            s["main_max"] = max(s["main_max"], main)
            if main < s["main_min"]:
                s["main_min"] = main
                s["main_min_by_kind"] = pss_by_kind(child.pid)  # what the floor is made of
            s["reading_max"] = max(s["reading_max"], reading)
            s["samples"] += 1
        time.sleep(every)
    if child.returncode not in (0, 1, 2):
        raise SystemExit(f"pmwatch --once failed with exit status {child.returncode}")
    return [s for s in stretches if s["samples"]]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_sized_log_arguments(parser, [1, 16])
    parser.add_argument("--sample", type=float, default=0.02, help="seconds between samples of the two processes")
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-memory-profile-"))
    work.mkdir(parents=True, exist_ok=True)
    results = []
    try:
        for factor in args.factors:
            logs = sized_logs(work, factor, args)
            store = work / f"profile-store-{factor}x"
            shutil.rmtree(store, ignore_errors=True)
            stretches = profile(logs, store, args.sample)
            shutil.rmtree(store)
            if not args.keep:
                shutil.rmtree(logs)
            results.append({"factor": factor, "days": args.base_days * factor, "stretches": stretches})
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    for r in results:
        print(
            f"{r['factor']}x ({r['days']} days): per stretch between commits, PSS in MB (the last is the summary after the final commit)"
        )
        print(
            f"{'stretch':>7} | {'both, max':>9} | {'main, max':>9} {'main, min':>9} = {'files':>5} {'heap':>5} {'anon':>5} | {'reading, max':>12}"
        )
        for i, s in enumerate(r["stretches"]):
            kinds = s.get("main_min_by_kind") or {}
            low = (
                f"{s['main_min']:9.0f} = " + " ".join(f"{kinds.get(k, 0):5.0f}" for k in ("files", "heap", "anonymous"))
                if i
                else f"{'(start)':>9}   {'':>17}"
            )  # the first stretch starts with the process
            print(f"{i:7d} | {s['both_max']:9.0f} | {s['main_max']:9.0f} {low} | {s['reading_max']:12.0f}")
        print(f"{'peak':>7} | {max(s['both_max'] for s in r['stretches']):9.0f}")
    print(json.dumps({"benchmark": "memory_profile", **machine(), "sample_s": args.sample, "results": results}))


if __name__ == "__main__":
    main()
