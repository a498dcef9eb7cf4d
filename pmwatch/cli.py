"""The ``pmwatch`` command line. Heavy modules (Textual above all) are imported only when used."""

from __future__ import annotations

import argparse
import atexit
import contextlib
import io
import json
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from pmwatch import __version__, output
from pmwatch.errors import PmwatchError, StoreDamaged
from pmwatch.output import StdoutError

if TYPE_CHECKING:
    from pmwatch.config import Config
    from pmwatch.parse.process import Started

EXIT_USAGE = 3
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report it


def _range(text: str) -> tuple[int, int]:
    """``3-10`` or ``5`` as an inclusive (min, max) pair."""
    try:
        lo, _, hi = text.partition("-")
        a, b = int(lo), int(hi or lo)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected N or MIN-MAX, got {text!r}") from None
    if a < 1 or b < a:
        raise argparse.ArgumentTypeError(f"expected 1 <= MIN <= MAX, got {text!r}")
    return a, b


def _fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number between 0 and 1, got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a number between 0 and 1, got {text!r}")
    return value


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _rotation(text: str) -> str:
    """logrotate's directives, checked (:class:`pmwatch.sim.rotation.Rotation`)."""
    from pmwatch.sim.rotation import Rotation

    try:
        Rotation.parse(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _simulate_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="write a simulated cobot log directory (with a truth file)",
        description="Simulate a six-axis cobot running gluing programs and write its operation and "
        "sensing logs, plus truth.json naming every faulty execution and the index counts to expect.",
    )
    p.add_argument("outdir", type=Path, help="directory to write (must be empty or absent)")
    p.add_argument("--seed", type=int, default=1, help="random seed; the same seed gives the same bytes (default 1)")
    p.add_argument("--days", type=int, default=1, help="days of operation (default 1)")
    p.add_argument("--programs", type=int, default=5, help="number of different programs (default 5)")
    p.add_argument("--fault-rate", type=_fraction, default=0.03, help="fraction of executions with a fault (default 0.03)")
    p.add_argument("--style", choices=("A", "B"), default="A", help="operation message style (default A)")
    p.add_argument("--shape", choices=("frame", "value"), default="frame", help="sensing record shape (default frame)")
    p.add_argument("--device", default="1", help="device name written into the logs (default 1)")
    p.add_argument("--tick-unit", choices=("10ms", "1ms"), default="10ms", help="sensing tick unit (default 10ms)")
    p.add_argument("--start", default="2020-05-19", help="first day, YYYY-MM-DD (default 2020-05-19)")
    p.add_argument("--timezone", default="UTC", help="device local time zone for DateTime (default UTC)")
    p.add_argument("--boots", type=_range, default=(3, 10), metavar="MIN-MAX", help="boots per day (default 3-10)")
    p.add_argument("--runs", type=_range, default=(2, 4), metavar="MIN-MAX", help="program runs per boot (default 2-4)")
    p.add_argument("--iterations", type=_range, default=(3, 8), metavar="MIN-MAX", help="loop iterations per run (default 3-8)")
    p.add_argument("--power-loss-rate", type=_fraction, default=0.1, help="fraction of boots that end in a power loss (default 0.1)")
    p.add_argument("--overload-run-rate", type=_fraction, default=0.0, help="fraction of program runs in which a heavier tool is fitted from some iteration on (default 0)")
    p.add_argument("--wear-per-day", type=_fraction, default=0.0, metavar="FRACTION", help="growth of one joint's friction per day, e.g. 0.05 (default 0: no wear)")
    p.add_argument("--wear-joint", type=int, choices=range(1, 7), default=2, metavar="1-6", help="the joint that wears (default 2)")
    p.add_argument("--revision-rate", type=_fraction, default=0.1, help="chance an operator edits a program before a boot (default 0.1)")
    p.add_argument("--no-quirks", action="store_true", help="write textbook logs, without the quirks real controllers show")
    p.add_argument("--gzip-archives", action="store_true", help="gzip every day but the last (or every rotated file with --rotate-size)")
    p.add_argument("--rotate-size", type=int, default=0, metavar="BYTES", help="rotate files when they reach BYTES, like logrotate (0: one file per day)")
    live = p.add_argument_group("live mode")
    live.add_argument("--live", action="store_true", help="append in real time (100 Hz), root elements left open")
    live.add_argument("--speed", type=_positive, default=1.0, help="time factor in live mode, e.g. 10 for ten times real time")
    live.add_argument("--rotation", type=_rotation, default="rename", metavar="DIRECTIVES",
                      help="how live files are rotated with --rotate-size, as logrotate's directives: rename (the default), copytruncate, compress, delaycompress, dateext, 'dateformat FMT', 'extension EXT', e.g. 'compress delaycompress dateext'")
    p.set_defaults(run=_run_simulate)


def _run_simulate(args: argparse.Namespace) -> int:
    from pmwatch.sim import SimOptions, simulate
    from pmwatch.timebase import tick_unit_ms, zone

    zone(args.timezone)  # validates the name
    if args.outdir.exists() and any(args.outdir.iterdir()):
        raise PmwatchError(f"{args.outdir} is not empty; choose a new directory")
    options = SimOptions(
        seed=args.seed,
        days=args.days,
        programs=args.programs,
        fault_rate=args.fault_rate,
        style=args.style,
        shape=args.shape,
        device=args.device,
        start=args.start,
        timezone=args.timezone,
        tick_unit_ms=tick_unit_ms(args.tick_unit),
        boots_per_day=args.boots,
        runs_per_boot=args.runs,
        iterations=args.iterations,
        power_loss_rate=args.power_loss_rate,
        overload_run_rate=args.overload_run_rate,
        wear_per_day=args.wear_per_day,
        wear_joint=args.wear_joint,
        revision_rate=args.revision_rate,
        quirks=not args.no_quirks,
        gzip_archives=args.gzip_archives,
    )
    if args.days < 1 or args.programs < 1:
        raise PmwatchError("--days and --programs must be at least 1")
    try:
        truth = simulate(args.outdir, options, live=args.live, speed=args.speed, rotate_bytes=args.rotate_size, rotation=args.rotation)
    except KeyboardInterrupt:
        return 130
    counts = truth["devices"][0]["counts"]
    output.write(f"wrote {args.outdir}: {counts['boot_idx']} boots, {counts['program_idx']} program runs, "
                 f"{counts['pmi_idx']} motion executions, {len(truth['devices'][0]['faults'])} faulty")
    return 0


def _store_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--store", type=Path, help="store directory (default: one per LOGDIR under the user's state directory)")
    p.add_argument("--config", type=Path, help="configuration file (default: the user's config directory, then /etc/pmwatch.toml)")


def _detector_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--threshold", type=_positive, help="relative threshold of every detector that has one (default 0.15, the paper's)")
    p.add_argument("--detector", action="append", metavar="NAME", help="run only this detector (repeatable; requirements are added)")


def _main_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pmwatch",
        description="Find programmable motion-faults in collaborative robots from their growing XML logs.",
        epilog="commands:\n"
        "  simulate OUTDIR          write a simulated cobot log directory\n"
        "  trace LOGDIR PMI_IDX     the whole chain behind one motion execution\n"
        "  plugins                  list the loaded plugins and detectors\n"
        "  evaluate LOGDIR          compare verdicts with a truth file\n"
        "  import SOURCE CSV OUTDIR convert a real robot data set into pmwatch logs\n"
        "  export [LOGDIR] OUT      write the store's tables as Parquet or CSV (docs/querying.md)\n"
        "  config --show            the effective configuration and where each value came from\n"
        "  schema                   the JSON Schema of the --once --json document\n"
        "  store check|repair       check every file of the store against its checksum; repair it\n"
        "exit status of --once: 0 nothing new, 1 new anomalies, 2 a new critical one, 3 could not run, 130 interrupted\n"
        "(pmwatch COMMAND --help for each)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("logdir", nargs="?", type=Path, help="log directory (default: $PMWATCH_LOGDIR, the config's logdir, /var/log/cobot)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--once", action="store_true", help="ingest what is there, judge, print a summary and exit (without it: the live terminal UI)")
    mode.add_argument("--jsonl", action="store_true", help="follow the logs and print one JSON object per new verdict (until interrupted)")
    parser.add_argument("--json", action="store_true", help="with --once: print the summary as JSON")
    parser.add_argument("--scores", action="store_true", help="with --once --json: add every judged PMI's score per detector")
    parser.add_argument("--all-detectors", action="store_true", help="list every detector's anomalies (and --jsonl verdicts), not only the combined verdict's")
    cron = parser.add_argument_group("cron and monitoring (with --once; see docs/operations.md)")
    which = cron.add_mutually_exclusive_group()
    which.add_argument("--all", action="store_true", help="report every current anomaly, not only those new since the previous run (does not change what counts as new)")
    which.add_argument("--since", metavar="TIME", help="report the anomalies that started at or after TIME (log time): 2020-05-19, 2020-05-19T14:00+02:00, or 6h, 2d back from now")
    which.add_argument("--from-end", action="store_true", help="on the first run of a store, report nothing and remember the backlog as seen (like check_logfiles)")
    cron.add_argument("--nagios", action="store_true", help="print one Nagios plugin line with performance data instead of the summary")
    cron.add_argument("--prom", type=Path, metavar="FILE", help="also write Prometheus textfile-collector metrics to FILE (atomically)")
    _store_options(parser)
    _detector_options(parser)
    parser.add_argument("--version", action="version", version=f"pmwatch {__version__}")
    parser.set_defaults(run=_run_main)
    return parser


def _plugins_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plugins", help="list the loaded plugins and their detectors", description="List the loaded plugins, their detectors, versions and parameters.")
    p.add_argument("--json", action="store_true", help="as JSON")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=_run_plugins)


def _run_plugins(args: argparse.Namespace) -> int:
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors, describe
    from pmwatch.plugins import plugin_infos, plugin_manager

    config = load_config(args.config)
    active = {d.name: d.params() for d in [*build_detectors(config).pm, *build_detectors(config).stream]}
    infos = plugin_infos(plugin_manager(config.get("plugins.disable")))
    doc = [
        {"name": i.name, "source": i.source, "version": i.version,
         "detectors": [{**describe(c), "parameters": active.get(c.name, describe(c)["parameters"])} for c in i.detectors]}
        for i in infos
    ]
    if args.json:
        output.write(json.dumps({"plugins": doc}, indent=1, default=str))
        return 0
    lines = []
    for plugin in doc:
        lines.append(f"{plugin['name']} ({plugin['source']} {plugin['version']})")
        for d in plugin["detectors"]:
            params = ", ".join(f"{k}={v}" for k, v in d["parameters"].items() if k != "floors")
            requires = f" requires {', '.join(d['requires'])}" if d["requires"] else ""
            lines.append(f"  {d['name']} [{d['kind']}] v{d['version']}: {d['description']}{requires}")
            if params:
                lines.append(f"    {params}")
    output.write("\n".join(lines))
    return 0


def _trace_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("trace", help="the whole chain behind one motion execution", description="Ingest LOGDIR, judge, and print everything known about one PMI: its place in the PM index, program and motion command, every channel's E_PMI against the representative's, each detector's verdict, and the WARN/ERROR events near it.")
    p.add_argument("logdir", type=Path)
    p.add_argument("pmi_idx", type=int)
    p.add_argument("--device", help="the device (needed when LOGDIR holds several)")
    p.add_argument("--json", action="store_true", help="as JSON")
    _store_options(p)
    _detector_options(p)
    p.set_defaults(run=_run_trace)


def _ingested(args: argparse.Namespace, progress: bool = False, settle: bool = True, reading_process: Started | None = None,
              config: Config | None = None):
    """Config, detectors and a finished --once ingest for commands that need the judged index.

    With ``progress``, a long run on a terminal shows a progress bar on stderr. Without
    ``settle``, every program run stays in memory, judged (docs/performance.md).
    ``reading_process``: see :func:`_start_reading_early` (the ingest takes it up or ends it).
    ``config``: the configuration, if already loaded."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.ingest import Ingest

    config = config if config is not None else load_config(args.config)
    detectors = build_detectors(config, args.detector, args.threshold)
    logdir = _resolve_logdir(args, config)
    ingest = Ingest(logdir, _open_store(args, config, logdir), config, detectors, settle_after_runs=None if settle else 0,
                    reading_process=reading_process)
    bar = None
    if progress and sys.stderr.isatty():
        from pmwatch.progress import ReadProgress

        bar = ReadProgress(ingest, float(config.get("progress.after_s")))
    try:
        ingest.run_once(on_progress=bar)
    except BaseException:
        ingest.close()
        raise
    finally:
        if bar is not None:
            bar.close()
    return config, ingest


def _run_trace(args: argparse.Namespace) -> int:
    from pmwatch.traceback import trace

    config, ingest = _ingested(args, settle=False)
    ingest.close()
    devices = [args.device] if args.device else sorted(ingest.pipelines)
    found = []
    for name in devices:
        p = ingest.pipelines.get(name)
        if p is None:
            raise PmwatchError(f"no device {name!r} in {ingest.logdir}")
        t = trace(p.engine, args.pmi_idx, int(config.get("faults.before_ms")), int(config.get("faults.after_ms")))
        if t is not None:
            found.append(t)
    if not found:
        raise PmwatchError(f"no judged motion execution with PMI_idx {args.pmi_idx}")
    if len(found) > 1:
        raise PmwatchError(f"PMI_idx {args.pmi_idx} exists on devices {', '.join(t['device'] for t in found)}; choose one with --device")
    from pmwatch.report import trace_text

    output.write(json.dumps(found[0], indent=1) if args.json else trace_text(found[0]))
    return 0


def _resolve_logdir(args: argparse.Namespace, config) -> Path:
    if args.logdir is not None:
        return args.logdir
    env = os.environ.get("PMWATCH_LOGDIR")
    if env:
        return Path(env)
    return Path(config.get("logdir"))


_LOCKS: list = []  # the store locks this call of main() holds, released when it returns


def _store_path(args: argparse.Namespace, config, logdir: Path) -> Path:
    from pmwatch.state import default_store_path

    return args.store or (Path(config.get("store")) if config.get("store") else default_store_path(logdir))


def _open_store(args: argparse.Namespace, config, logdir: Path):
    from pmwatch.store import Store
    from pmwatch.store.lock import StoreLock

    path = _store_path(args, config, logdir)
    resolved, root = path.resolve(), logdir.resolve()
    if resolved == root or root in resolved.parents:
        raise PmwatchError(f"the store {path} is inside the log directory {logdir}; pmwatch never writes there (use --store)")
    store = Store(path, logdir)
    lock = StoreLock(path)
    lock.acquire(float(config.get("ingest.lock_wait_s")))
    _LOCKS.append(lock)
    return store


def _outside(path: Path, logdir: Path, what: str) -> None:
    """Refuse to write ``path`` inside the log directory."""
    resolved, root = path.resolve(), logdir.resolve()
    if resolved == root or root in resolved.parents:
        raise PmwatchError(f"{what} {path} is inside the log directory {logdir}; pmwatch never writes there")


def _run_main(args: argparse.Namespace) -> int:
    if args.jsonl:
        return _run_jsonl(args)
    once_only = [flag for flag, on in (("--json", args.json), ("--all", args.all), ("--since", args.since), ("--from-end", args.from_end),
                                        ("--nagios", args.nagios), ("--prom", args.prom)) if on]
    if not args.once:
        if once_only:
            raise PmwatchError(f"{once_only[0]} needs --once")
        return _run_ui(args)
    if args.json and args.nagios:
        raise PmwatchError("--json and --nagios are two forms of the same output; choose one")
    return _run_once(args)


def _start_reading_early(args: argparse.Namespace, config: Config) -> Started | None:
    """For a first run over a large backlog, the reading process, started before the rest of
    pmwatch is loaded (:func:`~pmwatch.parse.process.start_for_backlog`)."""
    from pmwatch.parse.process import start_for_backlog

    logdir = _resolve_logdir(args, config)
    if not logdir.is_dir():
        return None  # the ingest says why
    return start_for_backlog(logdir, _store_path(args, config, logdir), int(config.get("ingest.reader_process_bytes")))


def _run_once(args: argparse.Namespace) -> int:
    """``--once``: ingest, report what is new (or --all, --since), exit with the documented status."""
    from pmwatch.config import load_config

    config = load_config(args.config)
    early = _start_reading_early(args, config)  # before once and report, which load the rest of pmwatch
    try:
        from pmwatch import once, report

        started = once.now_ms()
        if args.since is not None:
            selection = once.Selection("since", once.parse_since(args.since, started))
        else:
            selection = once.Selection("all" if args.all else "new", from_end=args.from_end)
        # every PMI's scores need every run
        config, ingest = _ingested(args, progress=True, settle=not args.scores, reading_process=early, config=config)
    except BaseException:
        if early is not None:
            early.close()  # (if the ingest took it up, it has ended it already)
        raise
    try:
        if args.prom is not None:
            _outside(args.prom, ingest.logdir, "--prom")
        doc = report.summary(ingest, scores=args.scores, all_anomalies=args.all_detectors)
        result = once.outcome(doc, ingest, config, selection, args.argv, started)
    finally:
        ingest.close()
    if args.prom is not None:
        from pmwatch import prometheus

        prometheus.write(args.prom, prometheus.metrics(result.doc, result.current))
    if args.nagios:
        from pmwatch.nagios import status_line

        output.write(status_line(result.doc))
    elif args.json:
        output.write_parts(report.json_parts(result.doc))
    else:
        output.write(report.text(result.doc))
    result.remember()  # only once the report is out: one that could not be written is reported again next run
    return result.status


def _run_ui(args: argparse.Namespace) -> int:
    """The live terminal UI (Textual is imported only here)."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors

    config = load_config(args.config)
    detectors = build_detectors(config, args.detector, args.threshold)
    logdir = _resolve_logdir(args, config)
    if not logdir.is_dir():
        raise PmwatchError(f"{logdir}: no such log directory" if not logdir.exists() else f"{logdir}: not a directory")
    store = _open_store(args, config, logdir)
    from pmwatch.ui import make_app, run

    status, problem = run(make_app(logdir, store, config, detectors, selected=args.detector))
    if problem is not None:
        print(f"pmwatch: {problem}", file=sys.stderr)
    return status


def _run_jsonl(args: argparse.Namespace) -> int:
    """Follow the logs; print each verdict as it is made or changes, one JSON object a line."""
    import signal
    import threading

    from pmwatch import report
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.ingest import Ingest

    config = load_config(args.config)
    detectors = build_detectors(config, args.detector, args.threshold)
    logdir = _resolve_logdir(args, config)
    ingest = Ingest(logdir, _open_store(args, config, logdir), config, detectors, verdict_changes=True)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    printed: dict[str, int] = {}

    def emit(ing: Ingest) -> None:
        lines = [json.dumps(line) for line in report.live_lines(ing, printed, all_detectors=args.all_detectors)]
        if lines:
            output.write("\n".join(lines))

    try:
        ingest.follow(stop, on_step=emit, step_bytes=int(config.get("ingest.chunk_bytes")) * 4)
        emit(ingest)
    finally:
        ingest.close()
    return 0


def _evaluate_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("evaluate", help="compare verdicts with a truth file", description="Ingest LOGDIR, judge, and compare every detector's verdicts with a truth file (the simulator's or an importer's): PMI precision, recall and F1, program-run accuracy, false-positive intervals, recall per fault type.")
    p.add_argument("logdir", type=Path)
    p.add_argument("--truth", type=Path, help="truth file (default: LOGDIR/truth.json, or truth.json in each device folder)")
    p.add_argument("--table", action="store_true", help="also print the anomaly rate per joint x parameter x program (the paper's Table 2)")
    p.add_argument("--json", action="store_true", help="as JSON")
    _store_options(p)
    _detector_options(p)
    p.set_defaults(run=_run_evaluate)


def _truth_entries(args: argparse.Namespace, logdir: Path) -> dict[str, dict]:
    paths = [args.truth] if args.truth else sorted(logdir.glob("truth.json")) + sorted(logdir.glob("*/truth.json"))
    if not paths:
        raise PmwatchError(f"no truth file: give --truth, or put truth.json in {logdir}")
    entries = {}
    for path in paths:
        try:
            doc = json.loads(Path(path).read_text(encoding="utf-8"))
            for d in doc["devices"]:
                entries[d["device"]] = d
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise PmwatchError(f"{path}: not a readable truth file ({exc})") from None
    return entries


def _run_evaluate(args: argparse.Namespace) -> int:
    from pmwatch.evaluate import anomaly_table, device_report

    config, ingest = _ingested(args, settle=False)
    ingest.close()
    truths = _truth_entries(args, ingest.logdir)
    reports, tables = [], []
    for name, p in sorted(ingest.pipelines.items()):
        if name not in truths:
            continue
        reports.append(device_report(p.engine, truths[name]))
        if args.table:
            tables.extend({"device": name, **row} for row in anomaly_table(p.engine))
    if not reports:
        raise PmwatchError(f"the truth file names none of the devices found ({', '.join(sorted(ingest.pipelines))})")
    if args.json:
        output.write(json.dumps({"evaluation": reports, **({"table": tables} if args.table else {})}, indent=1))
        return 0
    from pmwatch.report import evaluation_text

    output.write(evaluation_text(reports, tables if args.table else None))
    return 0


def _config_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("config", help="show the effective configuration and where each value came from",
                       description="Read the configuration (--config, else the user's config directory, else /etc/pmwatch.toml) "
                       "over the defaults, check it, and print every setting with where its value came from.")
    p.add_argument("--show", action="store_true", help="print the effective configuration (the default action)")
    p.add_argument("--json", action="store_true", help="as JSON: {key: {value, source}}")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=_run_config)


def _run_config(args: argparse.Namespace) -> int:
    from pmwatch.config import effective, load_config, show
    from pmwatch.detect.configure import build_detectors

    config = load_config(args.config)
    build_detectors(config)  # adds the plugins' defaults and checks every detector's parameters
    if args.json:
        doc = {"file": str(config.path) if config.path else None,
               "settings": {key: {"value": value, "source": source} for key, value, source in effective(config)}}
        output.write(json.dumps(doc, indent=1))
    else:
        output.write(show(config))
    return 0


def _export_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("export", help="write the store's tables as Parquet or CSV, partitioned by device and date",
                       description="Bring the store up to date with LOGDIR, then write its tables (executions with features, "
                       "anomalies, PM_idx variances, events, fault records, ...) under OUT as OUT/<table>/device=<d>/date=<day>/, "
                       "which DuckDB, polars, pandas and Spark read as they are (docs/querying.md).")
    p.add_argument("logdir", nargs="?", type=Path, help="log directory (default: $PMWATCH_LOGDIR, the config's logdir, /var/log/cobot)")
    p.add_argument("out", type=Path, help="directory to write: absent, empty, or an earlier export (whose files are replaced; nothing else in OUT is touched)")
    p.add_argument("--format", choices=("parquet", "csv"), default="parquet", help="file format (default parquet)")
    _store_options(p)
    _detector_options(p)
    p.set_defaults(run=_run_export)


def _run_export(args: argparse.Namespace) -> int:
    from pmwatch.export import export

    config, ingest = _ingested(args, progress=True)
    try:
        _outside(args.out, ingest.logdir, "the export")
        _outside(args.out, ingest.store.path, "the export")
        rows = export(ingest, args.out, args.format)
    finally:
        ingest.close()
    written = ", ".join(f"{name} {n}" for name, n in rows.items() if n)
    output.write(f"wrote {args.out} ({args.format}, {len(ingest.pipelines)} devices): {written or 'no rows'}")
    return 0


def _schema_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("schema", help="print the JSON Schema of the --once --json document",
                       description="Print the JSON Schema (draft 2020-12) that every --once --json document of this "
                       "pmwatch validates against, as shipped inside the installation (docs/operations.md).")
    p.set_defaults(run=_run_schema)


def _run_schema(args: argparse.Namespace) -> int:
    from pmwatch import package_files

    output.write(package_files.read_text("report.schema.json"), end="")
    return 0


SUBCOMMANDS: dict[str, Callable[[argparse._SubParsersAction], None]] = {
    "config": _config_parser,
    "export": _export_parser,
    "simulate": _simulate_parser,
    "trace": _trace_parser,
    "plugins": _plugins_parser,
    "evaluate": _evaluate_parser,
    "schema": _schema_parser,
    "import": lambda sub: __import__("pmwatch.importers.cli", fromlist=["add_parser"]).add_parser(sub),
    "store": lambda sub: __import__("pmwatch.store.check", fromlist=["add_parser"]).add_parser(sub),
}


def _sub_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pmwatch")
    sub = parser.add_subparsers(dest="command", required=True)
    for build in SUBCOMMANDS.values():
        build(sub)
    return parser


STORE_RERUNS = 8  # a command found store files damaged this many times in a row stops with the error


def _run_recovering(args: argparse.Namespace) -> int:
    """``args.run(args)``, run again when it finds a store file damaged: that file is in the
    quarantine by then, and the run again recovers the store without it, and says so under
    ``recovery`` (docs/reliability.md)."""
    for _ in range(STORE_RERUNS):
        try:
            return args.run(args)
        except StoreDamaged:
            while _LOCKS:
                _LOCKS.pop().release()
    return args.run(args)


def _could_not_run(message: str, args_list: list[str], started_ms: int, status: int = EXIT_USAGE) -> int:
    """Say why pmwatch could not do its job (or was interrupted), in the form the caller asked
    for; return ``status``."""
    print(f"pmwatch: {message}", file=sys.stderr)
    if args_list and args_list[0] in SUBCOMMANDS and not Path(args_list[0]).is_dir() or "--once" not in args_list:
        return status
    try:
        if "--nagios" in args_list:
            output.write(f"PMWATCH UNKNOWN - {message.replace('|', '/')}")
        elif "--json" in args_list:
            from pmwatch.once import error_document

            output.write(json.dumps(error_document(message, args_list, started_ms, status), indent=1))
    except StdoutError:
        output.discard()  # stdout cannot take the reason either: stderr has it
    return status


def _undelivered(exc: StdoutError) -> int:
    """stdout did not take the output: one line, exit status 3."""
    print(f"pmwatch: cannot write the report to stdout: {exc}", file=sys.stderr)
    output.discard()
    return EXIT_USAGE


def entry() -> NoReturn:
    """The ``pmwatch`` console script and ``python -m pmwatch``: :func:`main`, then the exit
    without the interpreter's teardown.

    Python exits as usual up to its last step: it joins every thread and runs every other exit
    handler (registered after this one, so they run before it). Then the output is flushed and
    the process ends, without freeing the run's objects one by one, which took 50-70 ms of a
    0.8 s restart (docs/performance.md). If main() does not return, Python exits as it would."""
    output.hold_closed_stdout()
    status: list[int] = []
    atexit.register(_exit_without_teardown, status)
    status.append(main())
    raise SystemExit(status[0])


def _exit_without_teardown(status: list[int]) -> None:
    if not status:
        return
    try:
        output.flush()  # anything printed other than through pmwatch.output (a plugin's print, say)
    except StdoutError as exc:
        status[0] = _undelivered(exc)
    with contextlib.suppress(OSError, ValueError, AttributeError):  # stderr closed or broken: nowhere left to say it
        sys.stderr.flush()
    os._exit(status[0])


def _parse(args_list: list[str], usage: io.StringIO) -> argparse.Namespace:
    """The command line parsed as a subcommand when its first word names one, else as a log
    directory. A log directory named like a subcommand (``pmwatch export --once``) is read as the
    directory when the words do not make the subcommand; ``./export`` always is."""
    if not args_list or args_list[0] not in SUBCOMMANDS:
        return _main_parser().parse_args(args_list)
    try:
        return _sub_parser().parse_args(args_list)
    except SystemExit as exc:
        if exc.code == 0 or not Path(args_list[0]).is_dir():
            raise
    usage.seek(0)
    usage.truncate()  # the subcommand's complaint does not apply to the directory
    return _main_parser().parse_args(args_list)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pmwatch`` console script; returns the exit status (docs/operations.md)."""
    import time

    # Arrow's default allocator (mimalloc) keeps freed pages: peak RSS of --once on a 277 MB log
    # is 354 MB with it and 293 MB with the system allocator, at the same speed (docs/performance.md)
    os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")
    from pmwatch import arrow_without_pandas
    from pmwatch.allocator import tune_allocator

    arrow_without_pandas.install()
    tune_allocator()
    started = int(time.time() * 1000)
    args_list = list(sys.argv[1:] if argv is None else argv)
    usage = io.StringIO()
    try:
        with contextlib.redirect_stderr(usage):
            args = _parse(args_list, usage)
        args.argv = args_list
        return _run_recovering(args)
    except PmwatchError as exc:
        return _could_not_run(str(exc), args_list, started)
    except StdoutError as exc:  # a full disk, a closed stdout, a reader gone (`pmwatch … | head`)
        return _undelivered(exc)
    except KeyboardInterrupt:
        return _could_not_run("interrupted", args_list, started, EXIT_INTERRUPTED)
    except OSError as exc:  # the file system refused something the checks could not foresee
        return _could_not_run(f"{exc.filename or ''}{': ' if exc.filename else ''}{exc.strerror or exc}", args_list, started)
    except SystemExit as exc:  # argparse: --help and --version exit 0, usage errors 2 (ours: 3)
        code = exc.code if isinstance(exc.code, int) else EXIT_USAGE
        if code == 0:
            return 0
        lines = usage.getvalue().strip().splitlines()
        sys.stderr.write("".join(line + "\n" for line in lines[:-1]))
        return _could_not_run(lines[-1].partition("error: ")[2] if lines else "invalid arguments", args_list, started)
    except Exception as exc:  # a bug: its traceback goes to a crash report; exit 3 ("could not run"), never 1
        from pmwatch import crash

        return _could_not_run(crash.one_line(f"{type(exc).__name__}: {exc}", crash.write_report(exc, args_list)), args_list, started)
    finally:
        while _LOCKS:
            _LOCKS.pop().release()
