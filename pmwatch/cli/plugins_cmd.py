"""``pmwatch plugins``: list the loaded plugins (``list``, the default), start one (``new``),
and run the detector conformance check on installed ones (``check``)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from pmwatch import output
from pmwatch.errors import PmwatchError

EXIT_FAILED_CHECK = 1


def plugins_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plugins",
        help="list the loaded plugins and their detectors; start a plugin (new); check installed ones (check)",
        description="List the loaded plugins, their detectors, versions and parameters (docs/plugins.md).",
    )
    p.add_argument("--json", action="store_true", help="as JSON")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=_run_list)
    actions = p.add_subparsers(dest="action", metavar="{list,new,check}")
    actions.add_parser("list", help="list the loaded plugins (the default)").set_defaults(run=_run_list)
    new = actions.add_parser(
        "new",
        help="write a detector plugin to start from",
        description="Write an installable plugin pmwatch-NAME into DIR (default ./pmwatch-NAME): a pyproject.toml "
        "with the pmwatch entry point, a detector class NAME written with pmwatch.detect, and its tests "
        "(pmwatch.testing.check_detector among them), which pass as written.",
    )
    new.add_argument("name", help="the detector's name: a lower-case identifier (also the entry point's)")
    new.add_argument("dir", nargs="?", type=Path, help="directory to write, absent or empty (default ./pmwatch-NAME)")
    new.set_defaults(run=_run_new)
    check = actions.add_parser(
        "check",
        help="run the detector conformance check on installed plugins",
        description="Run pmwatch.testing.check_detector on every detector of the loaded plugins (or of the plugin "
        "or the detector NAME) and print one verdict per detector; exit status 0 when every one passes, 1 when not.",
    )
    check.add_argument("name", nargs="?", help="a plugin (its entry-point name) or a detector; default: every one")
    check.add_argument("--config", type=Path, help="configuration file", default=argparse.SUPPRESS)
    check.set_defaults(run=_run_check)


def _run_list(args: argparse.Namespace) -> int:
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors, describe
    from pmwatch.plugins import plugin_infos, plugin_manager

    config = load_config(args.config)
    detectors = build_detectors(config)
    active = {d.name: d.params() for d in [*detectors.pm, *detectors.stream]}
    infos = plugin_infos(plugin_manager(config.get("plugins.disable")))
    doc: list[dict[str, Any]] = [
        {
            "name": i.name,
            "source": i.source,
            "version": i.version,
            "detectors": [{**describe(c), "parameters": active.get(c.name, describe(c)["parameters"])} for c in i.detectors],
        }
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
            if "error" in d:
                lines.append(f"    {d['error']}")
    output.write("\n".join(lines))
    return 0


def _run_new(args: argparse.Namespace) -> int:
    from pmwatch.cli.plugin_template import write_template

    out = args.dir if args.dir is not None else Path(f"pmwatch-{args.name.replace('_', '-')}")
    files = write_template(args.name, out)
    output.write(
        f"wrote {out} ({len(files)} files): cd {out} && pip install -e '.[test]' && pytest, "
        f"then pmwatch plugins check {args.name}"
    )
    return 0


def _run_check(args: argparse.Namespace) -> int:
    from pmwatch.config import load_config
    from pmwatch.plugins import plugin_infos, plugin_manager
    from pmwatch.testing import check_detector

    config = load_config(args.config)
    infos = plugin_infos(plugin_manager(config.get("plugins.disable")))
    every = [cls for i in infos for cls in i.detectors]
    chosen = [
        (i, cls)
        for i in infos
        for cls in i.detectors
        if args.name is None or args.name in (i.name, i.name.rsplit(".", 1)[-1], cls.name, i.source)
    ]
    if not chosen:
        known = sorted({i.name.rsplit(".", 1)[-1] for i in infos} | {c.name for c in every})
        raise PmwatchError(f"plugins check {args.name}: no loaded plugin or detector of that name (loaded: {', '.join(known)})")
    lines, failed = [], 0
    for info, cls in chosen:
        where = f"{cls.name} ({info.source} {info.version})"
        try:
            check_detector(cls, others=every)
        except Exception as exc:  # an AssertionError names what is wrong; anything else is the detector's bug
            failed += 1
            what = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
            kind = "" if isinstance(exc, AssertionError) else f"{type(exc).__name__}: "
            lines.append(f"FAIL {where}: {kind}{what}")
        else:
            lines.append(f"ok   {where}")
    lines.append(f"{len(chosen) - failed} of {len(chosen)} detectors keep the detector contract")
    output.write("\n".join(lines))
    return EXIT_FAILED_CHECK if failed else 0
