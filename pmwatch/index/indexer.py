"""The PM indexer of one device: an incremental state machine over its operation events.

It assigns the PM index (docs/index.md): ``boot_idx``, ``program_id``, ``program_idx``,
``motion_id``, ``motion_idx``, ``PM_id``, ``PM_idx`` and ``PMI_idx``, in log order, and joins
sensing samples to each motion execution. Its whole state can be saved and restored (see
:mod:`pmwatch.index.checkpoint`), so that a restarted pmwatch continues every counter and
identity unchanged; the sections it keeps open are in :mod:`pmwatch.index.sections`.

Irregular input is handled and counted, never guessed silently: a new ``Boot:ON`` while sections
are open (power loss) closes them as *truncated* at the last time seen; an END for a motion that
is not open is an *orphan*; an INFO that comes before its START waits for it; a section boundary
that goes back in time is moved to the previous boundary, so executions never overlap.
"""

from __future__ import annotations

from dataclasses import replace

from pmwatch.index.guard import TimeGuard
from pmwatch.index.join import NEVER, Features, SampleJoin, features
from pmwatch.index.sections import (
    ClosedMotion,
    OpenBoot,
    OpenMotion,
    OpenRun,
    Outbox,
    boot_row,
    motion_row,
    pm_idx_row,
    pmi_row,
    program_row,
    program_run_row,
)
from pmwatch.parse.operation import OpEvent
from pmwatch.parse.rules import Action
from pmwatch.parse.sensing import Samples
from pmwatch.parse.sensing_reader import Piece
from pmwatch.problems import Problem, ProblemLog
from pmwatch.timebase import SEGMENT_MS, clock_ms, iso_utc


class DeviceIndexer:
    """The PM index of one device (see the module docstring)."""

    def __init__(self, device: str, reorder_ms: int, problems: ProblemLog, max_jump_ms: int = 3_600_000) -> None:
        self.device = device
        self.problems = problems
        self.max_jump_ms = max_jump_ms
        self.segment = 0  # the operation log's time segment (a clock set back starts the next)
        #: a record whose time jumped more than max_jump_ms ahead, until the next one decides (see take)
        self.held: tuple[OpEvent, Action | None] | None = None
        self.applied_ms = NEVER  # time of the latest record applied
        self.before_ms = NEVER  # time of the record applied before it: where a section it cuts short ends
        self.join = SampleJoin(reorder_ms)
        self.guard = TimeGuard(self.join, max_jump_ms)
        #: Does the device write a sensing log? Without one, executions are final at their END.
        self.has_sensing = False
        #: hold ended executions for a sensing log that may still appear (a live mode's choice,
        #: not part of the state: a restart decides again)
        self.hold_for_sensing = False
        self.counters = dict.fromkeys(("boot_idx", "program_idx", "motion_idx", "pm_idx", "event_idx"), 0)
        self.program_ids: dict[tuple[str, str], int] = {}
        self.motion_ids: dict[tuple[int, str, str], int] = {}
        self.boot: OpenBoot | None = None
        self.run: OpenRun | None = None
        self.motion: OpenMotion | None = None
        self.ignored_motion: str | None = None  # a motion started outside any program
        self.pending_info: Action | None = None  # a motion INFO that came before its START
        self.boundary_ms = NEVER  # time of the latest section boundary
        self.last_ms = NEVER  # latest operation time seen
        self.awaiting: list[ClosedMotion] = []
        self.out = Outbox()
        self.completed: list[int] = []  # PMI_idx completed since the caller last looked

    # --- counts ---------------------------------------------------------------------------
    def counts(self) -> dict[str, int]:
        """Number of distinct values of each index so far (open sections included)."""
        c = self.counters
        return {
            "boot_idx": c["boot_idx"],
            "program_id": len(self.program_ids),
            "program_idx": c["program_idx"],
            "motion_id": len(self.motion_ids),
            "motion_idx": c["motion_idx"],
            "pm_id": len(self.motion_ids),
            "pm_idx": c["pm_idx"],
            "pmi_idx": c["motion_idx"],
        }

    # --- operation events ---------------------------------------------------------------------
    def take(self, event: OpEvent, action: Action | None) -> list[tuple[OpEvent, dict | None]]:
        """:meth:`apply` ``event`` (its time keyed by the current time segment, see
        :data:`~pmwatch.timebase.SEGMENT_MS`), unless its time jumps more than ``max_jump_ms``
        ahead of or behind the record before it: such a record is held until the next one says
        what it was. A next record on the new time (within ``max_jump_ms`` of it) means the
        clock moved: set forward (or a robot off for a while), the held record is applied as it
        is; set back, a new time segment starts with it. A next record back on the old time
        means one record was stamped wrong, and it is applied at the next record's time,
        counted as ``bad_time``. Returns each record applied now with its events-table row (see
        :meth:`apply`)."""
        done = []
        event = _shifted(event, self.segment * SEGMENT_MS)
        if self.held is not None:
            held, held_action = self.held
            self.held = None
            ahead = held.t_ms > self.applied_ms
            if abs(event.t_ms - held.t_ms) <= self.max_jump_ms:  # the clock moved
                if not ahead:
                    self.segment = self.guard.op_segment = self.segment + 1
                    held, event = _shifted(held, SEGMENT_MS), _shifted(event, SEGMENT_MS)
            elif abs(event.t_ms - self.applied_ms) <= self.max_jump_ms or (ahead and event.t_ms < held.t_ms):
                moved = max(event.t_ms, self.applied_ms)
                hours = (held.t_ms - self.applied_ms) / 3_600_000
                self._problem(
                    "bad_time",
                    held,
                    f"time {clock_ms(held.t_ms)} jumps {abs(hours):.1f} h {'ahead of' if ahead else 'behind'} the "
                    f"records before and after it; taken as {clock_ms(moved)}, the next record's",
                )
                held = _shifted(held, moved - held.t_ms)
            done.append((held, self.apply(held, held_action)))
        if self.applied_ms != NEVER and abs(event.t_ms - self.applied_ms) > self.max_jump_ms:
            self.held = (event, action)
        else:
            done.append((event, self.apply(event, action)))
        if done:
            self._op_at()
        return done

    def _op_at(self, ended: bool = False) -> None:
        """Tell the guard where the operation log is, so that the sensing values that wait for it
        to reach their time segment go on once it has, or has gone on (or ``ended``) without a
        step back of its own."""
        first = self.guard.waiting[0] if self.guard.waiting else None
        late, dropped = self.guard.op_at(self.segment, self.applied_ms, ended)
        self._guarded(dropped)
        if late and first is not None:
            self.problems.add(
                Problem(
                    "late_sample",
                    first.file,
                    first.offset,
                    f"{late} values arrived more than {self.join.reorder_ms} ms out of order and were dropped",
                ),
                late,
            )

    def release_held(self) -> list[tuple[OpEvent, dict | None]]:
        """Apply a held record as it is (its log has ended: no next record will come); sensing
        values that wait for a step back of the operation log go on without it."""
        done = []
        if self.held is not None:
            (event, action), self.held = self.held, None
            done.append((event, self.apply(event, action)))
        self._op_at(ended=True)
        return done

    def apply(self, event: OpEvent, action: Action | None) -> dict | None:
        """Advance the state machine by one operation event (``action`` None for events).

        Returns the row of the ``events`` table the record became, if it became one."""
        self.last_ms = max(self.last_ms, event.t_ms)
        self.before_ms, self.applied_ms = self.applied_ms, event.t_ms
        if action is None:
            return self._event(event)
        if self.boot is None and action.kind != "boot_on":
            self._open_boot(event, implicit=True)
        starts = action.kind == "motion_start"
        # a record that opens a section belongs to it, not to the motion it may cut short: a Boot:ON
        # after a power loss would otherwise stretch that motion over the hours the robot was off
        if self.motion is not None and action.kind not in ("motion_start", "program_on", "boot_on"):
            self._touch(self.motion, event)
        row = None
        if event.level > 1 and not starts:  # an abnormal END belongs to the motion it ends
            row = self._record_event(event)
        getattr(self, "_" + action.kind)(event, action)
        if event.level > 1 and starts:
            row = self._record_event(event)
        return row

    def _boundary(self, event: OpEvent) -> int:
        """The event's time, moved forward to the latest boundary if it went back in time."""
        t = event.t_ms
        if t < self.boundary_ms:
            self._problem(
                "non_monotonic_time", event, f"time {t} is before the previous section boundary; using {self.boundary_ms}"
            )
            t = self.boundary_ms
        self.boundary_ms = t
        return t

    @staticmethod
    def _touch(m: OpenMotion, event: OpEvent) -> None:
        """Note a record inside a motion's section: its time and its level."""
        m.last_op_ms = max(m.last_op_ms, event.t_ms)
        if event.level == 2:
            m.n_warn += 1
        elif event.level == 3:
            m.n_error += 1

    def _event(self, event: OpEvent) -> dict:
        if self.boot is None:
            self._open_boot(event, implicit=True)
        if self.motion is not None:
            self._touch(self.motion, event)
        return self._record_event(event)

    def _record_event(self, event: OpEvent) -> dict:
        self.counters["event_idx"] += 1
        row = {
            "event_idx": self.counters["event_idx"],
            "t_ms": event.t_ms,
            "level": event.level,
            "identifier": event.identifier,
            "message": event.message,
            "boot_idx": self.boot.boot_idx if self.boot else None,
            "program_idx": self.run.program_idx if self.run else None,
            "pmi_idx": self.motion.pmi_idx if self.motion else None,
            "file": event.file,
            "offset": event.offset,
        }
        self.out.events.append(row)
        return row

    def _problem(self, kind: str, event: OpEvent, message: str) -> None:
        self.problems.add(Problem(kind, event.file, event.offset, message))

    # --- boots --------------------------------------------------------------------------------
    def _open_boot(self, event: OpEvent, implicit: bool) -> None:
        if implicit:
            self._problem("implicit_boot", event, "records before any Boot:ON; opening a boot for them")
        self.counters["boot_idx"] += 1
        self.boot = OpenBoot(self.counters["boot_idx"], self._boundary(event), implicit, event.file, event.offset)

    def _boot_on(self, event: OpEvent, action: Action) -> None:
        if self.boot is not None:
            self._close_boot(event, truncated=True)
        self._open_boot(event, implicit=False)

    def _boot_off(self, event: OpEvent, action: Action) -> None:
        self._close_boot(event, truncated=False)

    def _close_boot(self, event: OpEvent, truncated: bool) -> None:
        at = self._boundary(event)
        if self.run is not None:
            self._close_run(event, at, truncated=True)
        assert self.boot is not None
        end = self.before_ms if truncated else at
        if truncated:
            self._problem(
                "truncated_boot", event, f"boot {self.boot.boot_idx} had no Boot:OFF; closed at the last record before this one"
            )
        b = self.boot
        self.out.boots.append(boot_row(b, max(end, b.start_ms), truncated))
        self.boot = None

    def last_seen(self) -> int:
        """The last time seen in the logs of this device (operation or sensing), as its clock
        showed it (:func:`~pmwatch.timebase.clock_ms`)."""
        return clock_ms(max(self.last_ms, self.join.sense_wm))

    # --- program runs ------------------------------------------------------------------------
    def _program_on(self, event: OpEvent, action: Action) -> None:
        at = self._boundary(event)
        if self.run is not None:
            self._close_run(event, at, truncated=True)
        assert self.boot is not None
        self.counters["program_idx"] += 1
        name = action.name or ""
        self.run = OpenRun(
            self.counters["program_idx"],
            self.boot.boot_idx,
            name,
            action.version,
            action.run,
            at,
            event.file,
            event.offset,
            on_name=name,
        )

    def _program_info(self, event: OpEvent, action: Action) -> None:
        run = self.run
        if run is None:
            self._problem("unmatched_info", event, "program INFO while no program is running")
            return
        if run.program_id is not None:
            self._problem("unmatched_info", event, f"program INFO after program run {run.program_idx}'s identity was fixed")
            return
        if action.name:
            run.name = action.name
        if action.version:
            run.version = action.version

    def _program_off(self, event: OpEvent, action: Action) -> None:
        run = self.run
        names = {run.name.casefold(), run.on_name.casefold()} if run else set()
        if run is None or (action.name and action.name.casefold() not in names):
            self._problem("orphan_end", event, f"program OFF ({event.message[:60]}) while that program is not running")
            return
        self._close_run(event, self._boundary(event), truncated=False)

    def _program_id(self, run: OpenRun) -> int:
        if run.program_id is None:
            key = (run.name.casefold(), run.version or "")
            pid = self.program_ids.get(key)
            if pid is None:
                pid = self.program_ids[key] = len(self.program_ids) + 1
                self.out.programs.append(program_row(run, pid))
            run.program_id = pid
        return run.program_id

    def _close_run(self, event: OpEvent, at: int, truncated: bool) -> None:
        run = self.run
        assert run is not None
        if self.motion is not None:
            self._close_motion(event, at, truncated=True)
        pid = self._program_id(run)
        if truncated:
            self._problem(
                "truncated_program", event, f"program run {run.program_idx} had no OFF; closed at the last record before this one"
            )
        # a run cut short ends at the last record before the one that cut it: a time of the operation
        # log alone, not of how far the sensing log happened to be read (the motion in it ends at its
        # own last sample, once its samples are in)
        self.out.program_runs.append(program_run_row(run, pid, max(self.before_ms if truncated else at, run.start_ms), truncated))
        self.run = None

    # --- motions -------------------------------------------------------------------------------
    def _motion_start(self, event: OpEvent, action: Action) -> None:
        at = self._boundary(event)
        if self.motion is not None:
            self._close_motion(event, at, truncated=True)
        if self.run is None:
            self._problem("motion_outside_program", event, f"motion {action.name} started while no program is running")
            self.ignored_motion = (action.name or "").casefold()
            return
        self.ignored_motion = None
        assert self.boot is not None
        self.counters["motion_idx"] += 1
        m = OpenMotion(
            self.counters["motion_idx"],
            self.run.program_idx,
            self.boot.boot_idx,
            action.name or "",
            action.command,
            at,
            event.file,
            event.offset,
            event.t_ms,
        )
        self._touch(m, event)
        info = self.pending_info
        self.pending_info = None
        if info is not None:
            if (info.name or "").casefold() == m.name.casefold():
                self._take_info(m, info)
            else:
                self._problem("unmatched_info", event, f"INFO for motion {info.name} was followed by START of {m.name}")
        self.motion = m
        if m.command is not None:  # style B: the START names the command
            self._resolve(m)

    def _take_info(self, m: OpenMotion, info: Action) -> None:
        if info.command:
            m.command = info.command
        m.start_pos, m.target_pos = info.start_pos, info.target_pos

    def _motion_info(self, event: OpEvent, action: Action) -> None:
        m = self.motion
        if m is None:
            if self.ignored_motion is not None and (action.name or "").casefold() == self.ignored_motion:
                return
            self.pending_info = action  # maybe its START follows (INFO logged first)
            return
        if (action.name or "").casefold() != m.name.casefold():
            self._problem("unmatched_info", event, f"INFO for motion {action.name} while {m.name} is running")
            return
        if m.motion_id is not None:
            self._problem("unmatched_info", event, f"INFO for motion {m.name} after its identity was fixed")
            return
        self._take_info(m, action)
        self._resolve(m)

    def _motion_end(self, event: OpEvent, action: Action) -> None:
        m = self.motion
        name = (action.name or "").casefold()
        if m is None:
            if self.ignored_motion is not None and (not name or name == self.ignored_motion):
                self.ignored_motion = None
                return
            self._problem("orphan_end", event, f"END ({event.message[:60]}) for a motion that is not running")
            return
        if action.command and m.command and action.command != m.command or (name and name != m.name.casefold()):
            self._problem("orphan_end", event, f"END ({event.message[:60]}) does not match the running motion {m.name}")
            return
        self._close_motion(event, self._boundary(event), truncated=False)

    def _resolve(self, m: OpenMotion) -> None:
        """Fix the motion's identity: motion_id, PM_id, PM_idx and its iteration in the PM_idx."""
        if m.motion_id is not None:
            return
        run = self.run
        assert run is not None
        pid = self._program_id(run)
        key = (pid, m.name.casefold(), m.command or "")
        mid = self.motion_ids.get(key)
        if mid is None:
            mid = self.motion_ids[key] = len(self.motion_ids) + 1
            self.out.motions.append(motion_row(m, mid, pid))
        pm_idx = run.pm_of_motion.get(mid)
        if pm_idx is None:
            self.counters["pm_idx"] += 1
            pm_idx = run.pm_of_motion[mid] = self.counters["pm_idx"]
            self.out.pm_idx.append(pm_idx_row(run, m, pm_idx, mid, pid))
        run.executions[pm_idx] = run.executions.get(pm_idx, 0) + 1
        m.motion_id, m.pm_id, m.pm_idx, m.program_id, m.iteration = mid, mid, pm_idx, pid, run.executions[pm_idx]

    def _close_motion(self, event: OpEvent, at: int, truncated: bool) -> None:
        m = self.motion
        assert m is not None
        self._resolve(m)
        self.awaiting.append(ClosedMotion(m, max(at, m.start_ms), truncated))
        self.motion = None

    # --- sensing ---------------------------------------------------------------------------------
    def add_pieces(self, pieces: list[Piece]) -> int:
        """Take newly read sensing values, a chunk's pieces (see :mod:`pmwatch.index.guard`);
        return how many were too late (outside the reorder window). A frame stamped far from the
        values before and after it is dropped here, counted as ``bad_time``."""
        late, dropped = self.guard.add(pieces)
        self._guarded(dropped)
        return late

    def _guarded(self, dropped: list[tuple[Piece, int]]) -> None:
        """Count the frames the guard dropped (each with the time of the values around it)."""
        for p, neighbour in dropped:
            hours = (p.first_t - neighbour) / 3_600_000
            self.problems.add(
                Problem(
                    "bad_time",
                    p.file,
                    p.offset,
                    f"time {clock_ms(p.first_t)} jumps {abs(hours):.1f} h {'ahead of' if hours > 0 else 'behind'} "
                    f"the values before and after it; its {len(p.samples)} values are dropped",
                )
            )

    @property
    def expects_sensing(self) -> bool:
        """Do ended executions wait for samples (the device has a sensing log, or one may come)?"""
        return self.has_sensing or self.hold_for_sensing

    def advance(self, sensing_ended: bool = False) -> None:
        """Release samples the reorder window lets go and finish every PMI whose samples are in.

        ``sensing_ended`` says the device's sensing log has ended for now (its root element was
        closed), so every sample read so far may be released.
        """
        if sensing_ended and self.guard.held is not None:
            held = self.guard.held
            late = self.guard.flush()
            if late:
                self.problems.add(
                    Problem(
                        "late_sample",
                        held.file,
                        held.offset,
                        f"{late} values arrived more than {self.join.reorder_ms} ms out of order and were dropped",
                    ),
                    late,
                )
        self.out.raw.extend(self.join.release(self.join.sense_wm if sensing_ended else None))
        # Once the sensing log has ended, no sample can still come for a closed execution.
        done = 0
        while done < len(self.awaiting) and (
            not self.expects_sensing or sensing_ended or self.join.ready(self.awaiting[done].end_ms)
        ):
            done += 1
        if done:
            self._finish(self.awaiting[:done])
            del self.awaiting[:done]
        keep_from = self.boundary_ms
        if self.motion is not None:
            keep_from = min(keep_from, self.motion.start_ms)
        if self.awaiting:
            keep_from = min(keep_from, self.awaiting[0].motion.start_ms)
        self.join.discard_before(keep_from)

    def _finish(self, closed_motions: list[ClosedMotion]) -> None:
        """Index closed motions whose samples are all released, with their features."""
        windows = [(self.join.take(c.motion.start_ms, c.end_ms), c.motion.start_ms, c.end_ms) for c in closed_motions]
        for closed, (samples, _, _), feats in zip(closed_motions, windows, features(windows)):
            self._finish_one(closed, samples, feats)

    def _finish_one(self, closed: ClosedMotion, samples: Samples, feats: Features) -> None:
        m = closed.motion
        end = closed.end_ms
        if closed.truncated:
            end = max(m.start_ms, m.last_op_ms, feats.last_t)
            # counted once its samples are in, to name the last one; at its START, which never ended
            self.problems.add(
                Problem(
                    "truncated_motion",
                    m.file,
                    m.offset,
                    f"motion execution {m.pmi_idx} ({m.name}) interrupted (power loss / no END), boot {m.boot_idx}, "
                    f"last sample at {iso_utc(end)}; not judged",
                )
            )
        self.out.pmis.append(pmi_row(closed, end, int(len(samples))))
        self.out.features.append((m.pmi_idx, feats))
        self.completed.append(m.pmi_idx)


def _shifted(e: OpEvent, by: int) -> OpEvent:
    """``e`` with its time ``by`` ms later."""
    return replace(e, t_ms=e.t_ms + by) if by else e
