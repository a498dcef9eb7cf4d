"""What the command line's commands share: exit statuses, options, the log directory, the store and its lock."""

from __future__ import annotations

import argparse
import difflib
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from pmwatch.errors import PmwatchError

if TYPE_CHECKING:
    from pmwatch.config import Config
    from pmwatch.parse.second_process import Started

EXIT_USAGE = 3


EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report it


def positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def parse_suggesting(parser: argparse.ArgumentParser, args_list: list[str]) -> argparse.Namespace:
    """``parser.parse_args(args_list)``, where an unknown option close to one the (sub)command
    takes is refused with that one: ``--onec`` (did you mean --once?)."""
    args, extra = parser.parse_known_args(args_list)
    if extra:
        chosen = parser
        for action in parser._actions:  # the subcommand's own parser, for its options
            if isinstance(action, argparse._SubParsersAction) and getattr(args, action.dest, None) in action.choices:
                chosen = action.choices[getattr(args, action.dest)]
        options = [o for action in chosen._actions for o in action.option_strings]
        hint = ""
        for word in extra:
            close = difflib.get_close_matches(word.partition("=")[0], options, n=1) if word.startswith("-") else []
            if close:
                hint = f" (did you mean {close[0]}?)"
                break
        chosen.error(f"unrecognized arguments: {' '.join(extra)}{hint}")
    return args


def store_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--store", type=Path, help="store directory (default: one per LOGDIR under the user's state directory)")
    p.add_argument(
        "--config", type=Path, help="configuration file (default: the user's config directory, then /etc/pmwatch.toml)"
    )


def detector_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--threshold", type=positive, help="relative threshold of every detector that has one (default 0.15, the paper's)"
    )
    p.add_argument(
        "--detector", action="append", metavar="NAME", help="run only this detector (repeatable; requirements are added)"
    )


def ingested(
    args: argparse.Namespace,
    progress: bool = False,
    settle: bool = True,
    reading_process: Started | None = None,
    config: Config | None = None,
):
    """Config, detectors and a finished --once ingest for commands that need the judged index.

    With ``progress``, a long run on a terminal shows a progress bar on stderr. Without
    ``settle``, every program run stays in memory, judged (docs/performance.md).
    ``reading_process``: see :func:`start_reading_early` (the ingest takes it up or ends it).
    ``config``: the configuration, if already loaded."""
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors
    from pmwatch.pipeline import Ingest

    config = config if config is not None else load_config(args.config)
    detectors = build_detectors(config, args.detector, args.threshold)
    logdir = resolve_logdir(args, config)
    ingest = Ingest(
        logdir,
        open_store(args, config, logdir, role="reader"),
        config,
        detectors,
        settle_after_runs=None if settle else 0,
        reading_process=reading_process,
    )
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


def resolve_logdir(args: argparse.Namespace, config) -> Path:
    if args.logdir is not None:
        return args.logdir
    env = os.environ.get("PMWATCH_LOGDIR")
    if env:
        return Path(env)
    return Path(config.get("logdir"))


def require_logdir(args: argparse.Namespace, config, logdir: Path) -> None:
    """Refuse a log directory that is not there (before any store is bound to it), saying where it
    came from and, when none was given, how to give one."""
    if logdir.is_dir():
        return
    what = "no such log directory" if not logdir.exists() else "not a directory"
    if args.logdir is not None:
        raise PmwatchError(f"{logdir}: {what}")
    origin = (
        "$PMWATCH_LOGDIR"
        if os.environ.get("PMWATCH_LOGDIR")
        else f"logdir in {config.sources['logdir']}"
        if config.sources.get("logdir", "default") != "default"
        else "the default"
    )
    raise PmwatchError(
        f"{logdir} ({origin}): {what}; name one (pmwatch LOGDIR), or set PMWATCH_LOGDIR or logdir in the configuration; "
        "to try pmwatch: pmwatch sample_logs (in its source tree), or pmwatch simulate DIR and then pmwatch DIR"
    )


LOCKS: list = []  # the store locks this call of main() holds, released when it returns
LIVE_WAITS_FOR_ONCE_S = 3600.0  # the UI started beside a cron run waits for it this long


def store_path(args: argparse.Namespace, config, logdir: Path) -> Path:
    from pmwatch.paths import default_store_path

    return args.store or (Path(config.get("store")) if config.get("store") else default_store_path(logdir))


def open_store(args: argparse.Namespace, config, logdir: Path, role: str = "writer"):
    """The store of ``logdir``, locked for this process, or, for a ``reader`` (``--once``,
    ``trace``, ``export``, ``evaluate``, ``rates``) beside the pmwatch that holds the lock, opened
    read-only on what that one has committed. A cron run that holds it is waited for
    (``ingest.lock_wait_s``); a live one (the UI, ``--jsonl``) is current. ``live``: the UI
    and ``--jsonl``, which wait for a cron run to finish (saying so) and refuse another live one."""
    from pmwatch.store import MARKER, Store
    from pmwatch.store.lock import StoreLock

    require_logdir(args, config, logdir)  # a store is bound to a log directory that is there
    path = store_path(args, config, logdir)
    resolved, root = path.resolve(), logdir.resolve()
    if resolved == root or root in resolved.parents:
        raise PmwatchError(f"the store {path} is inside the log directory {logdir}; pmwatch never writes there (use --store)")
    mine = "live" if role == "live" else "once"
    lock, wait = StoreLock(path), float(config.get("ingest.lock_wait_s"))
    if (path / MARKER).is_file() and not lock.try_acquire(0, mine):
        pid, holder = lock.holder()
        if role == "reader" and (holder == "live" or not lock.try_acquire(wait, mine)):
            store = Store(path, logdir, create=False, read_only=True)
            store.notes.append(f"the store is being written by pmwatch pid {pid} ({holder}): reported from what it has committed")
            return store
        if role == "live" and holder == "once":
            print(f"pmwatch: waiting for the pmwatch --once run (pid {pid}) that writes {path} to finish", file=sys.stderr)
            wait = LIVE_WAITS_FOR_ONCE_S
    store = Store(path, logdir)
    if not lock.held:
        lock.acquire(wait, mine)
    LOCKS.append(lock)
    return store


def outside(path: Path, logdir: Path, what: str) -> None:
    """Refuse to write ``path`` inside the log directory."""
    resolved, root = path.resolve(), logdir.resolve()
    if resolved == root or root in resolved.parents:
        raise PmwatchError(f"{what} {path} is inside the log directory {logdir}; pmwatch never writes there")


def start_reading_early(args: argparse.Namespace, config: Config) -> Started | None:
    """For a first run over a large backlog, the reading process, started before the rest of
    pmwatch is loaded (:func:`~pmwatch.parse.second_process.start_for_backlog`)."""
    from pmwatch.parse.second_process import start_for_backlog

    logdir = resolve_logdir(args, config)
    if not logdir.is_dir():
        return None  # the ingest says why
    return start_for_backlog(logdir, store_path(args, config, logdir), int(config.get("ingest.reader_process_bytes")))
