"""Shared by the benchmark scripts: simulated logs, timed child processes with their peak RSS, the machine."""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import threading
import time
from datetime import UTC, datetime
from pathlib import Path
from xml.parsers import expat

import numpy as np

CHUNK = 4 << 20  # as pmwatch reads (ingest.chunk_bytes)
PYCACHE = Path(tempfile.gettempdir()) / "pmwatch-bench-pycache"


def _bytecode_as_installed() -> None:
    """Let the pmwatch children use compiled bytecode, as an installed pmwatch does (pip
    compiles it at install time). An editable install under ``PYTHONDONTWRITEBYTECODE``, as
    on the machines here, would otherwise compile pmwatch's 60 modules again in every child:
    about 0.06 s of each run. The bytecode goes to a cache outside the source tree."""
    os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
    os.environ["PYTHONPYCACHEPREFIX"] = str(PYCACHE)
    package = Path(__file__).resolve().parent.parent / "pmwatch"
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(package)], check=True, stdout=subprocess.DEVNULL)


_bytecode_as_installed()
_TICK = {"frame": re.compile(rb'<Frame tick="(-?\d+)"'), "value": re.compile(rb"<tickCount>(-?\d+)</tickCount>")}


def simulate(out: Path, shape: str, seed: int, days: int, boots: str) -> None:
    """Write a log directory with pmwatch's simulator; one that an earlier run with the same
    arguments finished (a kept ``--workdir``: the simulator is deterministic) is used as it is."""
    cmd = [
        sys.executable,
        "-m",
        "pmwatch",
        "simulate",
        str(out),
        "--seed",
        str(seed),
        "--days",
        str(days),
        "--boots",
        boots,
        "--shape",
        shape,
    ]
    made = out.with_name(out.name + ".simulated")  # beside the logs, not in them
    if out.is_dir() and made.is_file() and made.read_text() == " ".join(cmd[3:]):
        return
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    made.write_text(" ".join(cmd[3:]))


def add_sized_log_arguments(parser: argparse.ArgumentParser, factors: list[int]) -> None:
    """The options that choose the memory benchmarks' logs: one robot's frame-shape logs of
    ``--base-days`` × each of ``--factors`` days."""
    parser.add_argument("--factors", type=int, nargs="+", default=factors)
    parser.add_argument("--base-days", type=int, default=1)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--workdir", type=Path, help="where to write the logs (default: a new temporary directory)")
    parser.add_argument("--keep", action="store_true", help="keep the generated logs")


def sized_logs(work: Path, factor: int, args: argparse.Namespace) -> Path:
    """The log directory of ``factor`` × ``--base-days`` days under ``work`` (written unless an
    earlier run kept it)."""
    logs = work / f"logs-{factor}x"
    simulate(logs, "frame", args.seed, args.base_days * factor, "3-10")
    return logs


def xml_files(logdir: Path) -> list[Path]:
    return sorted(p for p in logdir.rglob("*.xml*") if p.is_file())


def log_bytes(logdir: Path) -> int:
    return sum(p.stat().st_size for p in xml_files(logdir))


def ticks(logdir: Path, shape: str) -> int:
    """Distinct sampling instants in the sensing logs."""
    found = [np.array(_TICK[shape].findall(p.read_bytes()), np.int64) for p in xml_files(logdir) if "Sensing" in p.name]
    return len(np.unique(np.concatenate(found))) if found else 0


def bare_expat(logdir: Path) -> float:
    """Seconds for expat without handlers to parse every XML file of ``logdir``, fed in chunks.

    The files are read once first, untimed: pmwatch, timed after it, finds them in the page
    cache, and so must expat (a cold cache made a 7.7 GB parse 64.6 s instead of 53.4 s)."""
    for path in xml_files(logdir):
        with path.open("rb") as f:
            while f.read(CHUNK):
                pass
    started = time.perf_counter()
    for path in xml_files(logdir):
        parser = expat.ParserCreate()
        with path.open("rb") as f:
            while data := f.read(CHUNK):
                parser.Parse(data, False)
    return time.perf_counter() - started


#: The process that starts the timed children (see run_child): it reads a JSON request a line
#: (the command, and where its stdout goes), answers with the child's pid, then with its wall
#: time, peak RSS (KiB) and wait status.
_LAUNCHER = """
import json, os, subprocess, sys, time
for line in sys.stdin:
    request = json.loads(line)
    out = open(request["stdout"], "wb") if request["stdout"] else subprocess.DEVNULL
    started = time.perf_counter()
    child = subprocess.Popen(request["cmd"], stdout=out, env=request["env"])
    print(json.dumps({"pid": child.pid}), flush=True)
    _, status, usage = os.wait4(child.pid, 0)
    print(json.dumps({"elapsed": time.perf_counter() - started, "maxrss_kb": usage.ru_maxrss, "status": status}), flush=True)
    if out is not subprocess.DEVNULL:
        out.close()
"""
_launcher: subprocess.Popen | None = None


def run_child(cmd: list[str], stdout: Path | None = None, sample_s: float = 0.25) -> tuple[float, float, int]:
    """Run ``cmd`` (its stdout to the file ``stdout``, or nowhere); return its wall time (s),
    its peak memory (MB) and its exit status.

    The peak memory is the child's peak RSS (exact, from the kernel), or, if larger, the peak of
    the proportional set size of the child and its own children together, sampled every
    ``sample_s`` (a sample of two processes takes about 4 ms; a short run sampled sparsely may
    miss its highest moment):
    pmwatch may read in a second process, whose private memory counts, while the library pages
    the two share count once.

    The children are started by a small launcher process, not by this script: Python starts
    a child with vfork, so until its exec the child runs in this script's address space, and
    the kernel counts that space's peak (the script's own peak, e.g. a whole log read to count
    its ticks) into the child's peak RSS. That made a 128 MB run show as 317 MB. The child gets
    this script's environment as it is at the call (the launcher's is that of the first call: an
    A/B of two checkouts by PYTHONPATH timed the first one twice)."""
    global _launcher
    if _launcher is None:
        _launcher = subprocess.Popen([sys.executable, "-c", _LAUNCHER], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert _launcher.stdin is not None and _launcher.stdout is not None
    _launcher.stdin.write(json.dumps({"cmd": cmd, "stdout": str(stdout) if stdout else None, "env": dict(os.environ)}) + "\n")
    _launcher.stdin.flush()
    pid = json.loads(_launcher.stdout.readline())["pid"]
    peak = [0.0]
    done = threading.Event()
    sampler = threading.Thread(target=_sample_tree_pss, args=(pid, peak, done, sample_s), daemon=True)
    sampler.start()
    result = json.loads(_launcher.stdout.readline())
    done.set()
    sampler.join()
    return (
        result["elapsed"],
        max(result["maxrss_kb"] / 1024, peak[0]),
        os.waitstatus_to_exitcode(result["status"]),
    )  # KiB on Linux


def _sample_tree_pss(pid: int, peak: list[float], done: threading.Event, every: float) -> None:
    """Every ``every`` seconds while ``pid`` has children of its own, the PSS of them all
    (reading smaps_rollup walks every mapping: sampled sparingly, and not at all for one
    process, whose peak RSS the kernel reports exactly)."""
    while not done.wait(every):
        tree = descendants(pid)
        if len(tree) > 1:
            peak[0] = max(peak[0], sum(map(pss_mb, tree)))


def descendants(pid: int) -> list[int]:
    """A process and all its descendants now."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        try:
            for task in os.listdir(f"/proc/{p}/task"):
                todo.extend(int(c) for c in Path(f"/proc/{p}/task/{task}/children").read_text().split())
        except (FileNotFoundError, ProcessLookupError, ValueError):
            continue
        out.append(p)
    return out


def pss_mb(pid: int) -> float:
    """Proportional set size (MB) of a process now (0 if it has gone)."""
    try:
        rollup = Path(f"/proc/{pid}/smaps_rollup").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return 0.0
    return next((int(line.split()[1]) for line in rollup.splitlines() if line.startswith("Pss:")), 0) / 1024


def once(logdir: Path, store: Path, config: Path | None = None, sample_s: float = 0.25) -> tuple[float, float]:
    """``pmwatch LOGDIR --once`` from an empty store: wall time (s) and peak RSS (MB), the
    latter sampled every ``sample_s`` while two processes read (see :func:`run_child`)."""
    extra = ["--config", str(config)] if config is not None else []
    elapsed, rss, code = run_child(
        [sys.executable, "-m", "pmwatch", str(logdir), "--once", "--store", str(store), *extra], sample_s=sample_s
    )
    if code not in (0, 1, 2):  # 1 and 2: new anomalies (docs/operations.md); 3: could not run
        raise SystemExit(f"pmwatch --once failed with exit status {code}")
    return elapsed, rss


def machine() -> dict[str, object]:
    cpu = next(
        (
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        ),
        platform.processor(),
    )
    return {
        "machine": platform.platform(),
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
    }
