"""The ``pmwatch import`` subcommand: real robot data sets → a pmwatch log directory + truth.json.

Kept light (the importers, and numpy, are imported only when the command runs): the defaults
live in the importer modules; options left out on the command line are not passed on.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pmwatch import output

if TYPE_CHECKING:
    from pmwatch.importers.model import ImportResult

#: The RAD file kinds (``pmwatch.importers.rad.KINDS``).
RAD_KINDS = ("iterations", "weights", "velocity")
MESSAGES_SHOWN = 3  # per kind of irregular row


def _whole(text: str, minimum: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < minimum:
        raise argparse.ArgumentTypeError(f"expected at least {minimum}, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    return _whole(text, 1)


def _non_negative_int(text: str) -> int:
    return _whole(text, 0)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("csv", type=Path, help="the data set's CSV file")
    p.add_argument("outdir", type=Path, help="log directory to write (must be empty or absent)")
    p.add_argument("--device", default="1", help="device name written into the logs (default 1)")


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Add ``import ur3-cobotops CSV OUTDIR`` and ``import rad KIND CSV OUTDIR`` to ``sub``."""
    p = sub.add_parser(
        "import",
        help="convert a real robot data set into pmwatch logs (with a truth file)",
        description="Convert a public real-robot data set into a pmwatch log directory: OperationData.xml, "
        "SensingData.xml and truth.json with the data set's labels (never written into the logs). See docs/importers.md.",
    )
    sources = p.add_subparsers(dest="source", required=True, metavar="SOURCE")
    ur3 = sources.add_parser(
        "ur3-cobotops",
        help="UR3 CobotOps (UCI 963): one pick-and-place program, one execution per cycle",
        description="Convert the UR3 CobotOps CSV (';'-separated, decimal comma) into pmwatch logs.",
    )
    _common(ur3)
    ur3.add_argument("--gap-minutes", type=_positive_int, help="a pause longer than this starts a new boot (default 10)")
    ur3.set_defaults(run=run_ur3_cobotops)
    rad = sources.add_parser(
        "rad",
        help="RAD UR3e current traces: one execution per column group",
        description="Convert one RAD file (ITERATION-PLOTS, WEIGHTS-PLOT or VELOCITY-PLOT) into pmwatch logs.",
    )
    rad.add_argument(
        "kind",
        type=str.lower,
        choices=RAD_KINDS,
        metavar="KIND",
        help=f"which RAD file: {', '.join(k.upper() for k in RAD_KINDS)}",
    )
    _common(rad)
    rad.add_argument(
        "--nominal", help="the nominal column group (default W1 for weights, V100 for velocity, none for iterations)"
    )
    rad.add_argument(
        "--nominal-copies", type=_positive_int, help="executions of the nominal group (default: one more than the other groups)"
    )
    rad.add_argument(
        "--period-ms", type=_positive_int, help="time between samples (default 10, i.e. 100 Hz; the data set does not say)"
    )
    rad.add_argument("--pause-ms", type=_non_negative_int, help="idle time between executions (default 1000)")
    rad.add_argument("--start", help="time of the first sample, ISO 8601 (default 2022-06-27T08:00:00Z)")
    rad.set_defaults(run=run_rad)


def _given(args: argparse.Namespace, *names: str) -> dict[str, Any]:
    return {name: getattr(args, name) for name in names if getattr(args, name) is not None}


def _report(result: ImportResult) -> int:
    device = result.truth["devices"][0]
    c, report = device["counts"], result.report
    output.write(
        f"wrote {result.outdir}: {c['boot_idx']} boots, {c['program_idx']} program runs, {c['pmi_idx']} motion executions, "
        f"{len(device['faults'])} labelled faulty (truth.json)"
    )
    if report.counts:
        print(
            f"{report.rows} rows read; irregular rows: " + ", ".join(f"{k} {v}" for k, v in sorted(report.counts.items())),
            file=sys.stderr,
        )
        for messages in report.messages.values():
            for message in messages[:MESSAGES_SHOWN]:
                print(f"  {message}", file=sys.stderr)
    for note in report.notes:
        print(f"note: {note}", file=sys.stderr)
    return 0


def run_ur3_cobotops(args: argparse.Namespace) -> int:
    """``pmwatch import ur3-cobotops``; 0 when the logs were written."""
    from pmwatch.importers.ur3_cobotops import import_ur3_cobotops

    gap = {"gap_ms": args.gap_minutes * 60000} if args.gap_minutes is not None else {}
    return _report(import_ur3_cobotops(args.csv, args.outdir, device=args.device, **gap))


def run_rad(args: argparse.Namespace) -> int:
    """``pmwatch import rad``; 0 when the logs were written."""
    from pmwatch.importers.rad import import_rad

    options = _given(args, "nominal", "nominal_copies", "period_ms", "pause_ms", "start")
    return _report(import_rad(args.kind, args.csv, args.outdir, device=args.device, **options))
