"""The cost of checking the store's checksums: the same runs by this checkout and by the code before.

The simulator writes ``--days`` days of paper_scale.py's robot (10 boots a day, 4 program runs a
boot, 12 iterations a run). The baseline is ``--baseline REV`` (default: the code before the store
files carried checksums, the parent of the commit that added ``pmwatch/store/integrity.py``),
checked out in a temporary git worktree with its C modules built; both run as children with
``PYTHONPATH`` on their checkout, alternately (``--backlog-runs`` backlogs, ``--runs`` of the rest):

- the backlog: ``pmwatch LOGDIR --once --json`` from an empty store of its own (writes every
  segment and checkpoint; the checksummed code adds one to each checkpoint and the marker);
- a restart on one store (this checkout's): ``--once --json --all``, nothing new to read or write;
  the checksummed code checks the size and CRC-32 of every segment it reads (the index tables,
  what settled runs left, the saved verdicts);
- ``pmwatch export`` of that store to a new directory: it reads every table but the raw samples.

It prints the median wall and CPU time of each, and the ratios checksummed / baseline. On a
shared machine these move by more from run to run than the checks cost, so the script also
counts the checks themselves: a restart and an export of this checkout run once more in a child
whose CRC-32 function is wrapped to add up the bytes and the time of the checks the checksums
added, and of those the baseline makes too.

    python benchmarks/store_checksums.py [--days 3] [--runs 5] [--backlog-runs 3] [--baseline REV] [--workdir DIR] [--keep]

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
import time
from pathlib import Path

from common import log_bytes, machine
from paper_scale import simulate_days

ROOT = Path(__file__).resolve().parent.parent


def git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True, text=True).stdout.strip()


def default_baseline() -> str:
    """The parent of the commit that added pmwatch/store/integrity.py."""
    added = git("log", "--diff-filter=A", "--format=%H", "--", "pmwatch/store/integrity.py").splitlines()
    if not added:
        raise SystemExit("pmwatch/store/integrity.py is not committed yet: give --baseline REV")
    return f"{added[-1]}^"


def checkout(rev: str, where: Path) -> Path:
    """A worktree of ``rev`` at ``where``, with its C modules built in place."""
    if not (where / "pmwatch").is_dir():
        git("worktree", "add", "--detach", str(where), rev)
        subprocess.run(
            [sys.executable, "setup.py", "-q", "build_ext", "--inplace"],
            cwd=where,
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    return where


def pmwatch(code: Path, args: list[str], out: Path) -> tuple[float, float]:
    """``python -m pmwatch ARGS`` of the checkout ``code``: its wall time and CPU time (user and
    system, with the reading process it waited for) in seconds. On a machine that others share,
    the CPU time moves less from run to run than the wall time."""
    started = time.perf_counter()
    with open(out, "wb") as fh:
        child = subprocess.Popen([sys.executable, "-m", "pmwatch", *args], stdout=fh, env={**os.environ, "PYTHONPATH": str(code)})
        _, status, usage = os.wait4(child.pid, 0)
    elapsed = time.perf_counter() - started
    if os.waitstatus_to_exitcode(status) not in (0, 1, 2):
        raise SystemExit(
            f"pmwatch {' '.join(args)} ({code}) failed with exit status {os.waitstatus_to_exitcode(status)}: see {out}"
        )
    return elapsed, usage.ru_utime + usage.ru_stime


_PROBE = """
import json, sys, time, zlib
from pmwatch import cli
from pmwatch.store import integrity, segments
spent = {}  # per function that computes a CRC-32: [bytes, seconds]
class Counted:
    def crc32(self, data, value=0):
        started = time.perf_counter()
        try:
            return zlib.crc32(data, value)
        finally:
            entry = spent.setdefault(sys._getframe(1).f_code.co_name, [0, 0.0])
            entry[0] += memoryview(data).nbytes
            entry[1] += time.perf_counter() - started
segments.zlib = integrity.zlib = Counted()
started = time.perf_counter()
status = cli.main(sys.argv[1:])
print(json.dumps({"spent": spent, "wall_s": time.perf_counter() - started}), file=sys.stderr)
"""
#: the checks the checksums added: of a segment when it is read, of a checkpoint, the marker and
#: reported.arrow (the CRC-32 of what is written, and of the newest commit's segments at a
#: start, the baseline computes too)
NEW_CHECKS = ("read_table", "_crc_without_digits")


def checked(args: list[str]) -> dict[str, float]:
    """``pmwatch ARGS`` of this checkout in a child that counts its CRC-32 computations: MB and
    seconds of the checks the checksums added, of those the baseline makes too, and the run's
    wall time in the child (after its imports)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run(
        [sys.executable, "-c", _PROBE, *args], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    probe = json.loads(done.stderr.strip().splitlines()[-1])
    new = [v for k, v in probe["spent"].items() if k in NEW_CHECKS]
    old = [v for k, v in probe["spent"].items() if k not in NEW_CHECKS]
    return {
        "added_mb": round(sum(b for b, _ in new) / 1e6, 1),
        "added_s": round(sum(t for _, t in new), 4),
        "also_before_mb": round(sum(b for b, _ in old) / 1e6, 1),
        "also_before_s": round(sum(t for _, t in old), 4),
        "run_s": round(probe["wall_s"], 3),
    }


def which_pmwatch(code: Path) -> str:
    env = {**os.environ, "PYTHONPATH": str(code)}
    return subprocess.run(
        [sys.executable, "-c", "import pmwatch; print(pmwatch.__file__)"], env=env, check=True, capture_output=True, text=True
    ).stdout.strip()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--days", type=int, default=3)
    parser.add_argument("--runs", type=int, default=5, help="restarts and exports per checkout")
    parser.add_argument("--backlog-runs", type=int, default=3, help="backlogs per checkout")
    parser.add_argument("--baseline", help="the code to compare with (default: before the checksums)")
    parser.add_argument("--workdir", type=Path, help="where to write (default: a new temporary directory); logs there are reused")
    parser.add_argument("--keep", action="store_true", help="keep the logs, stores and the baseline's worktree")
    args = parser.parse_args()
    work = (args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-checksum-bench-"))).resolve()
    work.mkdir(parents=True, exist_ok=True)
    os.chdir(work)  # not a checkout: ``python -m`` puts the working directory first on the children's path
    logdir = work / f"logs-{args.days}d"
    baseline = work / "baseline"
    try:
        simulate_days(logdir, args.days)
        rev = args.baseline or default_baseline()
        codes = {"baseline": checkout(rev, baseline), "checksummed": ROOT}
        for name, code in codes.items():
            if not which_pmwatch(code).startswith(str(code)):
                raise SystemExit(f"the {name} children do not import pmwatch from {code}")
        times: dict[str, dict[str, list[tuple[float, float]]]] = {
            name: {"backlog": [], "restart": [], "export": []} for name in codes
        }
        for _ in range(args.backlog_runs):
            for name, code in codes.items():
                store = work / f"store-{name}"
                shutil.rmtree(store, ignore_errors=True)
                times[name]["backlog"].append(
                    pmwatch(code, [str(logdir), "--once", "--json", "--store", str(store)], work / "out.json")
                )
        shared = work / "store-checksummed"
        os.sync()  # the backlogs' writes on disk first: the timed runs do not share the disk with them
        pmwatch(
            codes["baseline"], [str(logdir), "--once", "--json", "--all", "--store", str(shared)], work / "out.json"
        )  # compiles its bytecode
        for _ in range(args.runs):
            for name, code in codes.items():
                times[name]["restart"].append(
                    pmwatch(code, [str(logdir), "--once", "--json", "--all", "--store", str(shared)], work / "out.json")
                )
            for name, code in codes.items():
                out = work / "export"
                shutil.rmtree(out, ignore_errors=True)
                times[name]["export"].append(
                    pmwatch(code, ["export", str(logdir), str(out), "--store", str(shared)], work / "export.txt")
                )
        probes = {
            "restart": checked([str(logdir), "--once", "--json", "--all", "--store", str(shared)]),
            "export": checked(["export", str(logdir), str(work / "export-probe"), "--store", str(shared)]),
        }
        store_bytes = sum(p.stat().st_size for p in shared.rglob("*") if p.is_file())
        raw_bytes = sum(p.stat().st_size for p in (shared / "devices").rglob("raw/**/*.arrow"))
        result = {
            **machine(),
            "baseline": git("rev-parse", "--short", rev),
            "checksummed": git("rev-parse", "--short", "HEAD"),
            "days": args.days,
            "log_mb": round(log_bytes(logdir) / 1e6),
            "store_mb": round(store_bytes / 1e6),
            "store_mb_without_raw": round((store_bytes - raw_bytes) / 1e6),
            "pmis": json.loads((work / "out.json").read_text())["devices"][0]["counts"]["pmi_idx"],
        }
        for kind in ("backlog", "restart", "export"):
            result[kind] = {}
            for at, clock in enumerate(("wall", "cpu")):
                before, after = (statistics.median(t[at] for t in times[name][kind]) for name in codes)
                result[kind][clock] = {
                    "baseline_s": round(before, 3),
                    "checksummed_s": round(after, 3),
                    "ratio": round(after / before, 3),
                    "runs_s": {name: [round(t[at], 3) for t in times[name][kind]] for name in codes},
                }
            if kind in probes:
                result[kind]["checks"] = probes[kind]
        print(json.dumps(result, indent=1))
    finally:
        if not args.keep:
            if baseline.exists():
                git("worktree", "remove", "--force", str(baseline))
            if args.workdir is None:
                shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
