"""Live latency: from a motion's END record being written to its verdict on ``pmwatch --jsonl``.

The simulator writes ``--devices`` robots live (100 Hz sensing, ``--speed`` × real time), one
sub-directory each, while ``python -m pmwatch LOGDIR --jsonl`` follows them in a child process.
The writers note the wall clock right after each operation record is flushed; a reader thread
notes the wall clock when each verdict line arrives. Afterwards the store's PMI table maps every
PMI to the time of its END record, and the latency of a PMI is

    (first ``verdict`` line for the PMI arriving) − (its END record flushed).

Both clocks are ``time.time()`` on the same machine. Prints the median, p99 and max per
configuration as a table and a JSON line.

    python benchmarks/live_latency.py [--seconds 90] [--configs 1x1 1x10 8x1] [--workdir DIR] [--keep]

A configuration ``DxS`` is D devices at S × real time. Not a test: see docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
from common import machine

from pmwatch.sim import SimOptions
from pmwatch.sim.output import write_live
from pmwatch.sim.scenario import build_history
from pmwatch.store.device import DeviceStore
from pmwatch.tables import SCHEMAS


def writer(out: Path, device: str, seed: int, speed: float, stop: threading.Event, written: dict[int, float]) -> None:
    """One robot writing live into ``out``; ``written`` gets record time (ms) → wall clock."""
    options = SimOptions(seed=seed, device=device, days=1, fault_rate=0.05, power_loss_rate=0.0, quirks=False)

    def note(times: list[int], wall: float) -> None:
        for t in times:
            written.setdefault(int(t), wall)

    write_live(build_history(options), out, speed=speed, max_off_seconds=0.5, on_operation=note, stop=stop)


def reader(stream, arrivals: dict[tuple[str, int], float]) -> None:
    """Note when the first verdict line of each (device, PMI) arrives."""
    for line in stream:
        now = time.time()
        try:
            doc = json.loads(line)
        except ValueError:
            continue
        if doc.get("type") == "verdict" and doc.get("detector") == "verdict":
            arrivals.setdefault((doc["device"], doc["pmi_idx"]), now)


def measure(devices: int, speed: float, seconds: float, work: Path) -> dict[str, object]:
    logdir, store = work / f"logs-{devices}x{speed:g}", work / f"store-{devices}x{speed:g}"
    logdir.mkdir()
    stop = threading.Event()
    written = {f"robot{k}": {} for k in range(devices)}
    child = subprocess.Popen(
        [sys.executable, "-m", "pmwatch", str(logdir), "--jsonl", "--store", str(store)],
        stdout=subprocess.PIPE,
        text=True,
        bufsize=1,
    )
    arrivals: dict[tuple[str, int], float] = {}
    listening = threading.Thread(target=reader, args=(child.stdout, arrivals), daemon=True)
    listening.start()
    threads = [
        threading.Thread(target=writer, args=(logdir / name, name, 11 + k, speed, stop, written[name]), daemon=True)
        for k, name in enumerate(written)
    ]
    for t in threads:
        t.start()
    time.sleep(seconds)
    stop.set()
    for t in threads:
        t.join()
    time.sleep(2.0)  # let the last verdicts arrive
    child.send_signal(signal.SIGINT)
    child.wait(timeout=60)
    listening.join(timeout=10)
    latencies = []
    for name in written:
        device = DeviceStore(store, name)
        device.load()
        pmis = device.read("pmis", SCHEMAS["pmis"])
        ends = pmis["end_time"].cast(pa.int64()).to_pylist()
        for pmi_idx, end in zip(pmis["pmi_idx"].to_pylist(), ends):
            wrote, got = written[name].get(end), arrivals.get((name, pmi_idx))
            if wrote is not None and got is not None:
                latencies.append((got - wrote) * 1000)
    ms = np.array(latencies)
    judged = sum(1 for k in arrivals if k[0] in written)
    return {
        "devices": devices,
        "speed": speed,
        "seconds": seconds,
        "pmis": int(len(ms)),
        "verdicts": judged,
        "median_ms": float(np.median(ms)) if len(ms) else None,
        "p99_ms": float(np.percentile(ms, 99)) if len(ms) else None,
        "max_ms": float(ms.max()) if len(ms) else None,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=90.0, help="how long the robots write, per configuration")
    parser.add_argument("--configs", nargs="+", default=["1x1", "1x10", "8x1"], help="DEVICESxSPEED, e.g. 8x1")
    parser.add_argument("--workdir", type=Path, help="where to write the logs and stores (default: a new temporary directory)")
    parser.add_argument("--keep", action="store_true", help="keep the logs and stores written (about 90 MB a run)")
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-latency-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    results = []
    try:
        for config in args.configs:
            devices, speed = config.split("x")
            results.append(measure(int(devices), float(speed), args.seconds, work))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    print("END record flushed → first verdict line on pmwatch --jsonl (ms)")
    print(f"{'devices':>7} {'speed':>5} {'PMIs':>5} | {'median':>7} {'p99':>7} {'max':>7}")
    for r in results:
        cells = [f"{r[k]:7.1f}" if r[k] is not None else "      -" for k in ("median_ms", "p99_ms", "max_ms")]
        print(f"{r['devices']:7d} {r['speed']:5g} {r['pmis']:5d} | {' '.join(cells)}")
    print(json.dumps({"benchmark": "live_latency", **machine(), "results": results}))


if __name__ == "__main__":
    main()
