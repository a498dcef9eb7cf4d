"""The checkpoint of a device's indexer: its state as JSON-able data and the samples it holds,
saved at a commit and restored at a restart, so that every counter and identity continues
unchanged. The format is kept as it is: older stores must restore."""

from __future__ import annotations

from dataclasses import asdict
from typing import TYPE_CHECKING, Any

from pmwatch.index.join import NEVER, coalesce
from pmwatch.index.sections import ClosedMotion, OpenBoot, OpenMotion, OpenRun
from pmwatch.parse.operation import OpEvent
from pmwatch.parse.rules import Action
from pmwatch.parse.sensing import Samples

if TYPE_CHECKING:
    from pmwatch.index.indexer import DeviceIndexer


def indexer_state(ix: DeviceIndexer) -> tuple[dict[str, Any], Samples]:
    """Everything needed to continue after a restart: JSON-able state and held samples."""
    guard, guarded = ix.guard.state()
    held = Samples.concat([*ix.join.released, *ix.join.pending, guarded])
    state = {
        "counters": ix.counters,
        "program_ids": [[k[0], k[1], v] for k, v in ix.program_ids.items()],
        "motion_ids": [[k[0], k[1], k[2], v] for k, v in ix.motion_ids.items()],
        "boot": asdict(ix.boot) if ix.boot else None,
        "run": _run_state(ix.run),
        "motion": _flat(ix.motion) if ix.motion else None,
        "ignored_motion": ix.ignored_motion,
        "pending_info": asdict(ix.pending_info) if ix.pending_info else None,
        "boundary_ms": ix.boundary_ms,
        "last_ms": ix.last_ms,
        "awaiting": [{"motion": _flat(c.motion), "end_ms": c.end_ms, "truncated": c.truncated} for c in ix.awaiting],
        "has_sensing": ix.has_sensing,
        "held": [_event_state(ix.held[0]), asdict(ix.held[1]) if ix.held[1] else None] if ix.held else None,
        "applied_ms": ix.applied_ms,
        "segment": ix.segment,
        "before_ms": ix.before_ms,
        "join": {
            "sense_wm": ix.join.sense_wm,
            "released_upto": ix.join.released_upto,
            "released": sum(len(p) for p in ix.join.released),
            "pending": sum(len(p) for p in ix.join.pending),
            "late": ix.join.late,
            "guard": guard,
        },
    }
    return state, held


def restore_indexer(ix: DeviceIndexer, state: dict[str, Any], held: Samples) -> None:
    """Continue ``ix`` from what :func:`indexer_state` gave."""
    ix.counters = dict(state["counters"])
    ix.program_ids = {(a, b): v for a, b, v in state["program_ids"]}
    ix.motion_ids = {(a, b, c): v for a, b, c, v in state["motion_ids"]}
    ix.boot = OpenBoot(**state["boot"]) if state["boot"] else None
    ix.run = _run_from_state(state["run"])
    ix.motion = OpenMotion(**state["motion"]) if state["motion"] else None
    ix.ignored_motion = state["ignored_motion"]
    ix.pending_info = Action(**state["pending_info"]) if state["pending_info"] else None
    ix.boundary_ms, ix.last_ms = state["boundary_ms"], state["last_ms"]
    ix.awaiting = [ClosedMotion(OpenMotion(**c["motion"]), c["end_ms"], c["truncated"]) for c in state["awaiting"]]
    ix.has_sensing = state["has_sensing"]
    record = state.get("held")
    ix.held = (OpEvent(**record[0]), Action(**record[1]) if record[1] else None) if record else None
    ix.applied_ms = state.get("applied_ms", ix.last_ms)
    ix.before_ms = state.get("before_ms", ix.applied_ms)
    ix.segment = state.get("segment", 0)
    j = state["join"]
    n = j["released"]
    ix.join.sense_wm, ix.join.released_upto, ix.join.late = j["sense_wm"], j["released_upto"], j["late"]
    m = n + j.get("pending", len(held) - n)
    ix.join.released = coalesce([held.take(slice(0, n))])
    ix.join.pending = coalesce([held.take(slice(n, m))])
    ix.guard.restore(j.get("guard"), held.take(slice(m, None)))
    if ix.guard.op_ms == NEVER:  # a checkpoint from before time segments
        ix.guard.op_ms, ix.guard.op_segment = ix.applied_ms, ix.segment


def _event_state(e: OpEvent) -> dict[str, Any]:
    """A held record as the checkpoint keeps it (its problem, if any, was counted when it was read)."""
    return {
        "t_ms": e.t_ms,
        "level": e.level,
        "identifier": e.identifier,
        "message": e.message,
        "file": e.file,
        "offset": e.offset,
    }


def _flat(motion: OpenMotion) -> dict[str, Any]:
    """The fields of ``motion`` (all scalars) as a dict: what ``asdict`` gives, without its
    recursive copy (hundreds of motions await their samples at a commit of a backlog)."""
    return dict(vars(motion))


def _run_state(run: OpenRun | None) -> dict[str, Any] | None:
    if run is None:
        return None
    d = asdict(run)
    d["pm_of_motion"] = [[k, v] for k, v in run.pm_of_motion.items()]
    d["executions"] = [[k, v] for k, v in run.executions.items()]
    return d


def _run_from_state(d: dict[str, Any] | None) -> OpenRun | None:
    if d is None:
        return None
    d = dict(d)
    d["pm_of_motion"] = {k: v for k, v in d["pm_of_motion"]}
    d["executions"] = {k: v for k, v in d["executions"]}
    return OpenRun(**d)
