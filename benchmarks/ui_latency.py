"""How fast the live UI answers while a robot writes: key press → screen updated.

The simulator appends live (default 10× real time) while the UI follows the logs in its pipeline
thread. The script presses ``c`` (next channel, which redraws the status line and the PM_idx
table) again and again and measures the time until the status line shows the new channel.
It also measures how soon the first screen appears on a large existing backlog.

    python benchmarks/ui_latency.py [--speed 10] [--presses 60] [--backlog-days 1]

Prints a table and a JSON line. Not a test: timings depend on the machine.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from textual import events

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.store import Store
from pmwatch.ui import make_app


def _status(app) -> str:
    return str(app.query_one("#status").render())


async def key_latency(logs: Path, store: Path, presses: int) -> list[float]:
    config = load_config(Path("/dev/null"))
    app = make_app(logs, Store(store, logs), config, build_detectors(config), follow=True)
    out: list[float] = []
    async with app.run_test(size=(120, 40)) as pilot:
        while app.snapshot is None or not app.snapshot.devices or not app.snapshot.devices[0].channels:
            await pilot.pause(0.05)
        await pilot.pause(1.0)
        for _ in range(presses):
            before = _status(app)
            started = time.perf_counter()
            # post the key as the terminal driver does (Pilot.press would also wait for the app
            # to be idle, which it never is while a robot streams data)
            app.post_message(events.Key("c", "c"))
            while _status(app) == before:
                await asyncio.sleep(0.0005)
            out.append(time.perf_counter() - started)
            await asyncio.sleep(0.1)
    return out


async def first_paint(logs: Path, store: Path) -> tuple[float, float]:
    """Seconds until the first snapshot is on screen, and until the backlog is indexed."""
    config = load_config(Path("/dev/null"))
    app = make_app(logs, Store(store, logs), config, build_detectors(config), follow=True)
    started = time.perf_counter()
    first = None
    async with app.run_test(size=(120, 40)) as pilot:
        while True:
            await pilot.pause(0.02)
            snap = app.snapshot
            if snap is not None and first is None:
                first = time.perf_counter() - started
            if snap is not None and snap.devices and snap.backlog_bytes == 0 and snap.read_bytes > 0:
                return first or 0.0, time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--speed", type=float, default=10.0)
    parser.add_argument("--presses", type=int, default=60)
    parser.add_argument("--backlog-days", type=int, default=1)
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="pmwatch-ui-bench-"))

    live = work / "live"
    writer = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "pmwatch",
            "simulate",
            str(live),
            "--seed",
            "5",
            "--boots",
            "1-1",
            "--runs",
            "6-6",
            "--iterations",
            "8-8",
            "--live",
            "--speed",
            str(args.speed),
        ],
        stdout=subprocess.DEVNULL,
    )
    while not (live / "SensingData.xml").exists():
        time.sleep(0.05)
    try:
        latencies = asyncio.run(key_latency(live, work / "store-live", args.presses))
    finally:
        writer.kill()
        writer.wait()

    backlog = work / "backlog"
    subprocess.run(
        [sys.executable, "-m", "pmwatch", "simulate", str(backlog), "--seed", "6", "--days", str(args.backlog_days)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    size = sum(p.stat().st_size for p in backlog.iterdir())
    paint, indexed = asyncio.run(first_paint(backlog, work / "store-backlog"))

    ms = sorted(1000 * x for x in latencies)
    result = {
        "benchmark": "ui_latency",
        "machine": platform.platform(),
        "python": platform.python_version(),
        "speed": args.speed,
        "presses": len(ms),
        "key_median_ms": statistics.median(ms),
        "key_p95_ms": ms[int(0.95 * (len(ms) - 1))],
        "key_max_ms": ms[-1],
        "backlog_mb": size / 1e6,
        "first_paint_s": paint,
        "backlog_indexed_s": indexed,
    }
    print(
        f"key press → screen updated, simulator live at {args.speed:g}x: median {result['key_median_ms']:.1f} ms, "
        f"p95 {result['key_p95_ms']:.1f} ms, max {result['key_max_ms']:.1f} ms over {len(ms)} presses"
    )
    print(f"backlog of {result['backlog_mb']:.0f} MB: first screen after {paint:.2f} s, indexed after {indexed:.1f} s")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
