"""The ``pmwatch`` command line: the main run over a log directory (the UI, ``--once``, ``--jsonl``), its
parsing and its exit statuses; the subcommands are in :mod:`pmwatch.cli.commands`. Heavy modules
(Textual above all) are imported only when used."""

from __future__ import annotations

import argparse
import atexit
import contextlib
import difflib
import io
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from pmwatch import __version__, output
from pmwatch.cli.commands import SUBCOMMANDS, sub_parser
from pmwatch.cli.common import (
    EXIT_INTERRUPTED,
    EXIT_USAGE,
    LOCKS,
    detector_options,
    ingested,
    open_store,
    outside,
    parse_suggesting,
    resolve_logdir,
    start_reading_early,
    store_options,
)
from pmwatch.errors import PmwatchError, StoreDamaged
from pmwatch.output import StdoutError


def _main_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pmwatch",
        description="Find programmable motion-faults in collaborative robots from their growing XML logs.",
        epilog="commands:\n"
        "  simulate OUTDIR          write a simulated cobot log directory\n"
        "  trace LOGDIR PMI_IDX     the whole chain behind one motion execution\n"
        "  plugins [new|check]      list the loaded plugins and detectors; start a plugin; check installed ones\n"
        "  evaluate LOGDIR          compare verdicts with a truth file\n"
        "  rates LOGDIR             the anomaly rate per program x joint x parameter (the paper's Table 2)\n"
        "  import SOURCE CSV OUTDIR convert a real robot data set into pmwatch logs\n"
        "  export [LOGDIR] OUT      write the store's tables as Parquet or CSV (docs/querying.md)\n"
        "  config --show            the effective configuration and where each value came from\n"
        "  schema                   the JSON Schema of the --once --json document\n"
        "  store check|repair       check every file of the store against its checksum; repair it\n"
        "exit status of --once: 0 nothing new, 1 new anomalies, 2 a new critical one, 3 could not run, 130 interrupted\n"
        "(pmwatch COMMAND --help for each)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "logdir", nargs="?", type=Path, help="log directory (default: $PMWATCH_LOGDIR, the config's logdir, /var/log/cobot)"
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument(
        "--once",
        action="store_true",
        help="ingest what is there, judge, print a summary and exit (without it: the live terminal UI)",
    )
    mode.add_argument(
        "--jsonl", action="store_true", help="follow the logs and print one JSON object per new verdict (until interrupted)"
    )
    parser.add_argument("--json", action="store_true", help="with --once: print the summary as JSON")
    parser.add_argument("--scores", action="store_true", help="with --once --json: add every judged PMI's score per detector")
    parser.add_argument(
        "--all-detectors",
        action="store_true",
        help="list every detector's anomalies (and --jsonl verdicts), not only the combined verdict's",
    )
    cron = parser.add_argument_group("cron and monitoring (with --once; see docs/operations.md)")
    which = cron.add_mutually_exclusive_group()
    which.add_argument(
        "--all",
        action="store_true",
        help="report every current anomaly, not only those new since the previous run (does not change what counts as new)",
    )
    which.add_argument(
        "--since",
        metavar="TIME",
        help="report the anomalies that started at or after TIME (log time): 2020-05-19, 2020-05-19T14:00+02:00, or 6h, 2d back from now",
    )
    which.add_argument(
        "--from-end",
        action="store_true",
        help="on the first run of a store, report nothing and remember the backlog as seen (like check_logfiles)",
    )
    cron.add_argument(
        "--final-only",
        action="store_true",
        help="report final verdicts only: an anomaly is reported once its verdict can no longer change, never withdrawn",
    )
    cron.add_argument(
        "--nagios", action="store_true", help="print one Nagios plugin line with performance data instead of the summary"
    )
    cron.add_argument(
        "--prom", type=Path, metavar="FILE", help="also write Prometheus textfile-collector metrics to FILE (atomically)"
    )
    store_options(parser)
    detector_options(parser)
    parser.add_argument("--version", action="version", version=f"pmwatch {__version__}")
    parser.set_defaults(run=_run_main)
    return parser


def _run_main(args: argparse.Namespace) -> int:
    if args.jsonl:
        return _run_jsonl(args)
    once_only = [
        flag
        for flag, on in (
            ("--json", args.json),
            ("--all", args.all),
            ("--since", args.since),
            ("--from-end", args.from_end),
            ("--final-only", args.final_only),
            ("--nagios", args.nagios),
            ("--prom", args.prom),
        )
        if on
    ]
    if not args.once:
        if once_only:
            raise PmwatchError(f"{once_only[0]} needs --once")
        return _run_ui(args)
    if args.json and args.nagios:
        raise PmwatchError("--json and --nagios are two forms of the same output; choose one")
    return _run_once(args)


def _run_once(args: argparse.Namespace) -> int:
    """``--once``: ingest, report what is new (or --all, --since), exit with the documented status."""
    from pmwatch.config import load_config

    config = load_config(args.config)
    if args.prom is not None:
        from pmwatch.prometheus import check_writable

        check_writable(args.prom)  # before the run: its anomalies are reported next run if the file cannot be written
    early = start_reading_early(args, config)  # before once and report, which load the rest of pmwatch
    try:
        from pmwatch import once, report

        started = once.now_ms()
        if args.since is not None:
            selection = once.Selection("since", once.parse_since(args.since, started), final_only=args.final_only)
        else:
            selection = once.Selection("all" if args.all else "new", from_end=args.from_end, final_only=args.final_only)
        # every PMI's scores need every run
        config, ingest = ingested(args, progress=True, settle=not args.scores, reading_process=early, config=config)
    except BaseException:
        if early is not None:
            early.close()  # (if the ingest took it up, it has ended it already)
        raise
    try:
        if args.prom is not None:
            outside(args.prom, ingest.logdir, "--prom")
        doc = report.summary(ingest, scores=args.scores, all_anomalies=args.all_detectors)
        result = once.outcome(doc, ingest, config, selection, args.argv, started)
    finally:
        ingest.close()
    try:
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
    finally:
        result.close()
    return result.status


def _run_ui(args: argparse.Namespace) -> int:
    """The live terminal UI (Textual is imported only here)."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors

    config = load_config(args.config)
    detectors = build_detectors(config, args.detector, args.threshold)
    logdir = resolve_logdir(args, config)
    store = open_store(args, config, logdir, role="live")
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
    from pmwatch.pipeline import Ingest

    config = load_config(args.config)
    detectors = build_detectors(config, args.detector, args.threshold)
    logdir = resolve_logdir(args, config)
    ingest = Ingest(logdir, open_store(args, config, logdir, role="live"), config, detectors, verdict_changes=True)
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


STORE_RERUNS = 8  # a command found store files damaged this many times in a row stops with the error


def _run_recovering(args: argparse.Namespace) -> int:
    """``args.run(args)``, run again when it finds a store file damaged: that file is in the
    quarantine by then, and the run again recovers the store without it, and says so under
    ``recovery`` (docs/reliability.md)."""
    for _ in range(STORE_RERUNS):
        try:
            return args.run(args)
        except StoreDamaged:
            while LOCKS:
                LOCKS.pop().release()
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
    directory when the words do not make the subcommand; ``./export`` always is. A first word
    that is no directory but close to a subcommand's name, and an unknown option close to one,
    are refused with what was likely meant."""
    if not args_list or args_list[0] not in SUBCOMMANDS:
        _refuse_near_command(args_list)
        return parse_suggesting(_main_parser(), args_list)
    try:
        return parse_suggesting(sub_parser(), args_list)
    except SystemExit as exc:
        if exc.code == 0 or not Path(args_list[0]).is_dir():
            raise
    usage.seek(0)
    usage.truncate()  # the subcommand's complaint does not apply to the directory
    return parse_suggesting(_main_parser(), args_list)


def _refuse_near_command(args_list: list[str]) -> None:
    """A first word like ``exprot``: neither a path nor a subcommand, but close to one."""
    word = args_list[0] if args_list else ""
    if not word or word.startswith("-") or "/" in word or Path(word).exists():
        return
    close = difflib.get_close_matches(word, SUBCOMMANDS, n=1, cutoff=0.75)
    if close:
        raise PmwatchError(f"{word}: no such log directory, nor a command (did you mean {close[0]}?)")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pmwatch`` console script; returns the exit status (docs/operations.md)."""
    import time

    # Arrow's default allocator (mimalloc) keeps freed pages: peak RSS of --once on a 277 MB log
    # is 354 MB with it and 293 MB with the system allocator, at the same speed (docs/performance.md)
    os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")
    from pmwatch import arrow_without_pandas
    from pmwatch.glibc_heap import tune_allocator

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

        return _could_not_run(
            crash.one_line(f"{type(exc).__name__}: {exc}", crash.write_report(exc, args_list)), args_list, started
        )
    finally:
        while LOCKS:
            LOCKS.pop().release()
