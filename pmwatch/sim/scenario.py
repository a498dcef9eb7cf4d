"""The simulated cell's history: days → boots → program runs → motion executions, with faults.

Everything random is drawn from one seeded generator in a fixed order, so that a seed always
gives the same history. The result holds what the controller logs (operation records, in file
order) and what really happened (trajectories, payload, pump state, faults) for the sensing model
and the truth file.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import date, datetime, timedelta

import numpy as np

from pmwatch.sim import robot
from pmwatch.sim.programs import MAT_MASS, Program, home_q, joint_text, program
from pmwatch.sim.trajectory import Execution, quintic
from pmwatch.timebase import zone

FAULT_KINDS = ("overload", "interrupted", "vibration", "position_error", "rushed", "stretched", "stop_and_go")
#: Further families of one execution, drawn only when named in ``SimOptions.faults``.
EXECUTION_FAULTS = FAULT_KINDS + ("start_offset", "collision_spike", "sensor_dropout")
#: Families that change a program run from some iteration to its end (``SimOptions.run_fault_rate``).
RUN_FAULTS = ("payload_loss", "tool_change", "drift")
ALL_FAULTS = EXECUTION_FAULTS + RUN_FAULTS
#: Families that can strike a command that holds the arm still (a dwell).
STILL_FAULTS = ("vibration", "collision_spike", "sensor_dropout")
# Probability that the controller logs an event for a fault of this kind, and at which level.
FAULT_LOGGING = {
    "overload": (0.4, "WARN", "Overcurrent warning on J{joint}: {value:.2f} A"),
    "interrupted": (1.0, "ERROR", "Protective stop: collision detected near J{joint}, motion aborted"),
    "vibration": (0.25, "WARN", "Vibration level high on J{joint}"),
    "position_error": (0.3, "WARN", "Start position deviates from plan on J{joint} by {value:.3f} rad"),
    "rushed": (0.0, "WARN", ""),
    "stretched": (0.0, "WARN", ""),
    "stop_and_go": (0.5, "WARN", "Motion paused: obstacle in safety zone"),
    "start_offset": (0.0, "WARN", ""),
    "collision_spike": (0.3, "WARN", "Torque spike on J{joint}"),
    "sensor_dropout": (0.5, "ERROR", "Encoder communication lost on J{joint}"),
}
SPURIOUS_WARN_RATE = 0.003
SPURIOUS_WARNINGS = ("Communication latency {value:.0f} ms", "Gripper sensor reading unstable")
INFO_EVENTS = ("Glue reservoir at {value:.0f} %", "Cell door closed", "Operator login")
#: A trajectory piece: times in ms → joint positions (n, 6).
Joints = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class SimOptions:
    """Everything that shapes a simulated log directory; the same options give the same bytes."""

    seed: int = 1
    days: int = 1
    programs: int = 5
    fault_rate: float = 0.03
    style: str = "A"
    shape: str = "frame"
    device: str = "1"
    start: str = "2020-05-19"
    timezone: str = "UTC"
    tick_unit_ms: int = 10
    boots_per_day: tuple[int, int] = (3, 10)
    runs_per_boot: tuple[int, int] = (2, 4)
    iterations: tuple[int, int] = (3, 8)
    power_loss_rate: float = 0.1
    overload_run_rate: float = 0.0
    wear_per_day: float = 0.0  # growth of one joint's friction per day (a fraction), 0 if none
    wear_joint: int = 2
    revision_rate: float = 0.1
    quirks: bool = True
    gzip_archives: bool = False
    #: The fault families in the mix: execution faults drawn at ``fault_rate`` among those named,
    #: run faults (``RUN_FAULTS``) in a share ``run_fault_rate`` of the program runs.
    faults: tuple[str, ...] = FAULT_KINDS
    run_fault_rate: float = 0.1
    robot: str = "niryo"  # a name of ``robot.MODELS``


@dataclass
class Fault:
    """A labelled fault of one motion execution."""

    kind: str
    joints: list[int]
    params: dict[str, float]
    logged: str | None = None
    cause: str | None = None


@dataclass
class Motion:
    """One executed motion command (a PMI once indexed)."""

    position: int  # index of the command in its program
    iteration: int
    execution: Execution
    start_ms: int
    end_ms: int
    fault: Fault | None = None
    payload: float = 0.0  # kg carried during the motion (mat and overload)
    cut: bool = False  # power was lost during this motion: no END was logged


@dataclass
class ProgramRun:
    program: Program
    run_in_boot: int
    iterations: int
    on_ms: int
    off_ms: int = 0
    motions: list[Motion] = field(default_factory=list)
    overloaded: float = 0.0  # extra payload (kg) from iteration ``overload_from`` on, 0 if none
    overload_from: int = 0
    cut: bool = False
    #: A run fault (``RUN_FAULTS``) from iteration ``fault_from`` to the run's end, "" if none.
    run_fault: str = ""
    fault_from: int = 0
    fault_params: dict[str, float] = field(default_factory=dict)


@dataclass
class Boot:
    on_ms: int
    off_ms: int  # Boot:OFF time, or the instant power was lost
    runs: list[ProgramRun] = field(default_factory=list)
    power_loss: bool = False
    #: Slice of ``History.records`` logged during this boot (up to the next Boot:ON).
    records: slice = field(default_factory=lambda: slice(0, 0))
    #: Pieces covering the boot: (t0, t1, joints of absolute ms).
    pieces: list[tuple[float, float, Joints]] = field(default_factory=list)
    #: Intervals with extra physics: ("lag", t0, t1, tau_ms), ("vibration", t0, t1, joint, amp, hz, phase),
    #: ("drift", t0, t1, joint, rad_per_ms), ("spike", t0, t1, joint, factor, m0, m1) and
    #: ("dropout", t0, t1, joint, frozen); see ``sensing``.
    effects: list[tuple] = field(default_factory=list)
    #: Payload changes (t_ms, kg), tool inertia changes (t_ms, kg m^2) and pump state changes (t_ms, on).
    payload_steps: list[tuple[float, float]] = field(default_factory=list)
    inertia_steps: list[tuple[float, float]] = field(default_factory=list)
    pump_steps: list[tuple[float, bool]] = field(default_factory=list)
    #: Friction per joint over the new robot's (wear grows it slowly, boot after boot).
    friction: np.ndarray = field(default_factory=lambda: np.ones(6))


@dataclass
class OpRecord:
    """One operation-log record as written: time, level, identifier, message."""

    t_ms: int
    level: str
    identifier: str
    message: str


@dataclass
class History:
    options: SimOptions
    boots: list[Boot]
    records: list[OpRecord]
    days: list[date]
    orphan_ends: int = 0


def _hold(q: np.ndarray) -> Joints:
    q = q.copy()
    return lambda t: np.broadcast_to(q, (len(t), 6)).copy()


def _blend(qa: np.ndarray, qb: np.ndarray, t0: float, t1: float) -> Joints:
    def f(t: np.ndarray) -> np.ndarray:
        s = quintic((np.asarray(t) - t0) / (t1 - t0))[:, None]
        return qa + (qb - qa) * s

    return f


def _moving(execution: Execution, t0: float) -> Joints:
    return lambda t: execution.joints(np.asarray(t) - t0)


class _Builder:
    """Draws one history; every random choice goes through ``self.rng`` in a fixed order."""

    def __init__(self, options: SimOptions) -> None:
        self.o = options
        self.m = robot.MODELS[options.robot]
        self.rng = np.random.default_rng(options.seed)
        self.tz = zone(options.timezone)
        self.revisions = [0] * options.programs
        self.records: list[OpRecord] = []
        self.style = options.style
        self.booted = False  # operators edit programs between boots, never before the first
        self.orphans: list[OpRecord] = []

    # --- records -----------------------------------------------------------------------
    def _level(self, level: str) -> str:
        if self.o.quirks and self.rng.random() < 0.05:
            return {"INFO": "1", "WARN": "2", "ERROR": "3"}[level]
        return level

    def log(self, t_ms: int, level: str, identifier: str, message: str) -> None:
        self.records.append(OpRecord(int(t_ms), self._level(level), identifier, message))

    def _boot_msg(self, on: bool) -> str:
        if self.style == "A":
            return "Boot:ON" if on else "Boot:OFF"
        return "ON" if on else "OFF"

    # --- history ------------------------------------------------------------------------
    def build(self) -> History:
        first = date.fromisoformat(self.o.start)
        days = [first + timedelta(days=d) for d in range(self.o.days)]
        boots: list[Boot] = []
        for day in days:
            n_boots = int(self.rng.integers(self.o.boots_per_day[0], self.o.boots_per_day[1] + 1))
            day_start = datetime(day.year, day.month, day.day, 6, 0, tzinfo=self.tz)
            slot = 16 * 3600 * 1000 // n_boots
            base = int(day_start.timestamp() * 1000)
            for b in range(n_boots):
                on = base + b * slot + int(self.rng.integers(0, slot // 4))
                boots.append(self._boot(on, last=(day == days[-1] and b == n_boots - 1)))
        for boot, nxt in zip(boots, boots[1:] + [None]):
            boot.records = slice(boot.records.start, nxt.records.start if nxt else len(self.records))
        kept = {id(r) for r in self.records}
        orphan_ends = sum(id(r) in kept for r in self.orphans)
        return History(self.o, boots, self.records, days, orphan_ends)

    def _boot(self, on_ms: int, last: bool) -> Boot:
        boot = Boot(on_ms, on_ms, records=slice(len(self.records), len(self.records)))
        if self.o.wear_per_day:
            first = datetime.fromisoformat(self.o.start).replace(hour=6, tzinfo=self.tz)
            days = (on_ms - first.timestamp() * 1000) / 86_400_000
            boot.friction[self.o.wear_joint - 1] += self.o.wear_per_day * max(days, 0.0)
        self.log(on_ms, "INFO", "#BOOT", self._boot_msg(True))
        if self.booted and self.rng.random() < self.o.revision_rate:
            edited = int(self.rng.integers(0, self.o.programs))
            self.revisions[edited] += 1
        q = np.asarray(home_q(self.m))
        t = float(on_ms + self.rng.integers(2000, 5000))
        boot.pieces.append((float(on_ms), t, _hold(q)))
        boot.payload_steps.append((float(on_ms), 0.0))
        boot.pump_steps.append((float(on_ms), False))
        runs_in_boot: dict[str, int] = {}
        n_runs = int(self.rng.integers(self.o.runs_per_boot[0], self.o.runs_per_boot[1] + 1))
        for _ in range(n_runs):
            idx = int(self.rng.integers(0, self.o.programs))
            prog = program(idx, self.revisions[idx], self.m)
            runs_in_boot[prog.key] = runs_in_boot.get(prog.key, 0) + 1
            iterations = int(self.rng.integers(self.o.iterations[0], self.o.iterations[1] + 1))
            run = ProgramRun(prog, runs_in_boot[prog.key], iterations, int(t))
            if self.o.overload_run_rate > 0 and self.rng.random() < self.o.overload_run_rate:
                # an operator fits a heavier tool during the run: from some iteration on
                run.overloaded = float(self.rng.uniform(0.15, 0.30))
                run.overload_from = int(self.rng.integers(2, iterations + 1)) if iterations > 1 else 1
            run_kinds = [k for k in RUN_FAULTS if k in self.o.faults]
            if run_kinds and self.rng.random() < self.o.run_fault_rate:
                self._draw_run_fault(run, run_kinds)
            t, q = self._run(boot, run, t, q)
            boot.runs.append(run)
            idle = float(self.rng.integers(3000, 20000))
            if self.o.quirks and self.rng.random() < 0.3:
                self.log(
                    int(t + idle / 2),
                    "INFO",
                    "#EVENT",
                    INFO_EVENTS[int(self.rng.integers(0, 3))].format(value=self.rng.uniform(20, 95)),
                )
            boot.pieces.append((t, t + idle, _hold(q)))
            t += idle
        boot.off_ms = int(t)
        self.booted = True
        if not last and self.rng.random() < self.o.power_loss_rate:
            self._power_loss(boot)
        else:
            self.log(boot.off_ms, "INFO", "#BOOT", self._boot_msg(False))
        return boot

    def _program_on(self, run: ProgramRun) -> None:
        p = run.program
        if self.style == "A":
            name = p.name("A")
            msg = (
                f"{name}:ON"
                if not (self.o.quirks and self.rng.random() < 0.5)
                else f"{name}:ON({run.run_in_boot}/{run.iterations})"
            )
            self.log(run.on_ms, "INFO", "#PROGRAM", msg)
            sep = ",\n      " if self.o.quirks and self.rng.random() < 0.3 else ", "
            info = f"{name}:INFO, programName={name}{sep}programVersion={p.version}"
            self.log(run.on_ms + int(self.rng.integers(1, 4)), "INFO", "#PROGRAM", info)
        else:
            self.log(run.on_ms, "INFO", "#PROGRAM", f"ON: {p.name('B')}({run.run_in_boot}) ver_{p.version}")

    def _program_off(self, run: ProgramRun) -> None:
        p = run.program
        if self.style == "A":
            msg = f"{p.name('A')}:OFF"
        else:
            msg = "OFF" if self.o.quirks and self.rng.random() < 0.3 else f"OFF: {p.name('B')}({run.run_in_boot})"
        self.log(run.off_ms, "INFO", "#PROGRAM", msg)

    def _run(self, boot: Boot, run: ProgramRun, t: float, q: np.ndarray) -> tuple[float, np.ndarray]:
        self._program_on(run)
        start = t
        t += float(self.rng.integers(200, 400))
        boot.pieces.append((start, t, _hold(q)))
        commands = run.program.commands
        payload, pumping = 0.0, False
        cause: str | None = None  # an interrupted motion leaves the next move off its start
        drift_t0 = 0.0
        for it in range(1, run.iterations + 1):
            heavy = run.overloaded if run.overloaded and it >= run.overload_from else 0.0
            if run.overloaded and it == run.overload_from:
                boot.payload_steps.append((t, payload + heavy))
            shifted = bool(run.run_fault) and it >= run.fault_from
            if shifted and it == run.fault_from:
                drift_t0 = t
                heavy += run.fault_params.get("payload_change_kg", 0.0)
                boot.payload_steps.append((t, payload + heavy))
                if "tool_inertia_change" in run.fault_params:
                    boot.inertia_steps.append((t, run.fault_params["tool_inertia_change"]))
            elif shifted:
                heavy += run.fault_params.get("payload_change_kg", 0.0)
            for pos, cmd in enumerate(commands):
                nominal_start = np.asarray(commands[pos - 1].q_target if pos else home_q(self.m))
                fault = self._draw_fault(cmd.moves)
                gap = float(self.rng.integers(30, 80))
                if cause is not None and cmd.moves:
                    off = np.abs(q - nominal_start)
                    joints = [j + 1 for j in range(6) if off[j] > 0.02] or [int(np.argmax(off)) + 1]
                    fault = Fault("position_error", joints, {"offset_rad": round(float(off.max()), 4)}, cause=cause)
                    cause = None
                elif fault is None and shifted:  # every motion from the run fault's iteration on
                    fault = Fault(
                        run.run_fault, [], dict(run.fault_params), cause=f"{run.run_fault} from iteration {run.fault_from}"
                    )
                elif fault is None and heavy > 0:  # held still, the heavier tool still loads the joints
                    fault = Fault("overload", [], {"extra_payload_kg": round(heavy, 3)}, cause="overloaded program run")
                if fault is not None and fault.kind in ("position_error", "start_offset") and fault.cause is None:
                    joint = int(self.rng.integers(1, 4))
                    low, high = (0.06, 0.15) if fault.kind == "position_error" else (0.01, 0.05)
                    delta = float(self.rng.choice([-1, 1]) * self.rng.uniform(low, high))
                    nudged = q.copy()
                    nudged[joint - 1] = np.clip(q[joint - 1] + delta, self.m.lower[joint - 1], self.m.upper[joint - 1])
                    fault.joints, fault.params = [joint], {"offset_rad": round(abs(float(nudged[joint - 1] - q[joint - 1])), 4)}
                    gap = max(gap, 200.0)
                    boot.pieces.append((t, t + gap, _blend(q, nudged, t, t + gap)))
                    q = nudged
                else:
                    boot.pieces.append((t, t + gap, _hold(q)))
                t += gap
                ex = Execution.plan(cmd, q, glue=pumping and cmd.kind == "linear", model=self.m)
                motion = Motion(pos, it, ex, int(round(t)), 0, fault)
                extra = heavy
                if fault is not None and fault.cause is None:
                    extra += self._shape_fault(boot, motion, t)
                motion.end_ms = int(round(t + ex.duration_ms))
                boot.pieces.append((t, float(motion.end_ms), _moving(ex, t)))
                if cmd.kind == "grip_close":
                    payload = MAT_MASS
                    boot.payload_steps.append((t + ex.duration_ms * 0.7, payload + heavy))
                elif cmd.kind == "grip_open":
                    payload = 0.0
                    boot.payload_steps.append((t + ex.duration_ms * 0.5, payload + heavy))
                elif cmd.kind in ("pump_on", "pump_off"):
                    pumping = cmd.kind == "pump_on"
                    boot.pump_steps.append((t + ex.duration_ms * 0.5, pumping))
                if extra > heavy:
                    boot.payload_steps.append((t, payload + extra))
                    boot.payload_steps.append((float(motion.end_ms), payload + heavy))
                motion.payload = payload + extra
                self._log_start(motion, q)
                if fault is not None:
                    self._label(motion, extra - heavy if fault.cause is None else extra)
                self._log_end(motion)
                run.motions.append(motion)
                q = ex.end_joints()
                t = float(motion.end_ms)
                if fault is not None and fault.kind == "interrupted":
                    cause = f"interrupted motion (iteration {it}, command {pos + 1})"
            pause = float(self.rng.integers(150, 300))
            boot.pieces.append((t, t + pause, _hold(q)))
            t += pause
        if run.overloaded or run.run_fault:
            boot.payload_steps.append((t, payload))
        if run.run_fault == "tool_change":
            boot.inertia_steps.append((t, 0.0))
        elif run.run_fault == "drift" and t > drift_t0:
            p = run.fault_params
            rate = p["rad_per_iteration"] * (run.iterations - run.fault_from + 1) / (t - drift_t0)
            boot.effects.append(("drift", drift_t0, t, int(p["joint"]), rate))
        run.off_ms = int(t)
        self._program_off(run)
        return t, q

    def _draw_fault(self, moves: bool) -> Fault | None:
        if self.rng.random() >= self.o.fault_rate:
            return None
        if self.o.faults == FAULT_KINDS:
            kinds: tuple[str, ...] = FAULT_KINDS if moves else ("vibration",)
        else:
            kinds = tuple(k for k in self.o.faults if k in EXECUTION_FAULTS and (moves or k in STILL_FAULTS))
            if not kinds:
                return None
        return Fault(kinds[int(self.rng.integers(0, len(kinds)))], [], {})

    def _draw_run_fault(self, run: ProgramRun, kinds: list[str]) -> None:
        """A run fault from some iteration on: a lighter load, another tool, or a joint drifting."""
        rng = self.rng
        run.run_fault = kinds[int(rng.integers(0, len(kinds)))]
        run.fault_from = int(rng.integers(1, run.iterations + 1))
        if run.run_fault == "payload_loss":
            run.fault_params = {"payload_change_kg": -round(float(rng.uniform(0.3, 0.6)) * self.m.mass_tool, 4)}
        elif run.run_fault == "tool_change":
            sign = float(rng.choice([-1, 1]))
            run.fault_params = {
                "payload_change_kg": round(sign * float(rng.uniform(0.3, 0.8)) * self.m.mass_tool, 4),
                "tool_inertia_change": round(sign * float(rng.uniform(0.3, 1.0)) * float(self.m.rotor_inertia[5]), 6),
            }
        else:
            run.fault_params = {"joint": int(rng.integers(1, 4)), "rad_per_iteration": round(float(rng.uniform(0.004, 0.012)), 4)}

    def _shape_fault(self, boot: Boot, motion: Motion, t: float) -> float:
        """Apply the fault to the execution; return the extra payload (kg) it brings."""
        f, ex, rng = motion.fault, motion.execution, self.rng
        assert f is not None
        moving = [j + 1 for j in range(6) if abs(ex.command.q_target[j] - ex.qa[j]) > 0.02] or [2]
        if f.kind == "overload":
            extra = float(rng.uniform(0.15, 0.35))
            ex.scale(1.15)
            f.params = {"extra_payload_kg": round(extra, 3), "lag_ms": 50.0}
            boot.effects.append(("lag", t, t + ex.duration_ms + 300.0, 50.0))
            return extra
        if f.kind == "interrupted":
            frac = float(rng.uniform(0.3, 0.75))
            ex.interrupt(frac)
            f.params, f.joints = {"stopped_at_fraction": round(frac, 3)}, moving
        elif f.kind == "vibration":
            joints = sorted({int(j) for j in rng.integers(1, 7, size=int(rng.integers(1, 3)))})
            hz = float(rng.uniform(6.0, 15.0))
            amp = float(rng.uniform(0.002, 0.006))
            f.joints, f.params = joints, {"hz": round(hz, 2), "amplitude_rad": round(amp, 4)}
            for j in joints:
                boot.effects.append(("vibration", t, t + ex.duration_ms, j, amp, hz, float(rng.uniform(0, 2 * np.pi))))
        elif f.kind in ("rushed", "stretched"):
            factor = float(rng.uniform(0.55, 0.75) if f.kind == "rushed" else rng.uniform(1.35, 1.7))
            ex.scale(factor)
            f.params, f.joints = {"duration_factor": round(factor, 3)}, moving
        elif f.kind == "stop_and_go":
            frac, pause = float(rng.uniform(0.3, 0.7)), float(rng.uniform(400, 1000))
            ex.stop_and_go(frac, pause)
            f.params, f.joints = {"paused_at_fraction": round(frac, 3), "pause_ms": round(pause, 1)}, moving
        elif f.kind == "collision_spike":
            joints = sorted({int(j) for j in rng.integers(1, 7, size=int(rng.integers(1, 3)))})
            at = t + float(rng.uniform(0.15, 0.85)) * ex.duration_ms
            length = float(rng.integers(2, 6)) * self.m.sample_ms
            factor = float(rng.uniform(1.0, 2.0))
            f.joints, f.params = joints, {"samples": round(length / self.m.sample_ms), "relative_amplitude": round(factor, 3)}
            for j in joints:
                sign = float(rng.choice([-1, 1]))
                boot.effects.append(("spike", at, at + length, j, sign * factor, t, t + ex.duration_ms))
        elif f.kind == "sensor_dropout":
            joint = int(rng.integers(1, 7))
            frac, share = float(rng.uniform(0.0, 0.5)), float(rng.uniform(0.3, 0.5))
            frozen = bool(rng.random() < 0.5)
            t0 = t + frac * ex.duration_ms
            f.joints = [joint]
            f.params = {"from_fraction": round(frac, 3), "share": round(share, 3), "frozen": float(frozen)}
            boot.effects.append(("dropout", t0, t0 + share * ex.duration_ms, joint, frozen))
        return 0.0

    def _label(self, motion: Motion, extra: float) -> None:
        """Name the joints an overload loads (from the physics); maybe log the fault as an event."""
        f, rng = motion.fault, self.rng
        assert f is not None
        if f.kind in ("overload", "payload_loss", "tool_change"):
            qs = motion.execution.joints(np.linspace(0, motion.execution.plan_ms, 50))
            base = np.abs(robot.gravity_torque(qs, motion.payload - extra, self.m)).mean(0)
            loaded = np.abs(robot.gravity_torque(qs, motion.payload, self.m)).mean(0)
            change = loaded - base if f.kind == "overload" else np.abs(loaded - base)
            f.joints = [j + 1 for j in range(6) if change[j] > 0.1 * max(base[j], 0.05)] or [2]
        elif f.kind == "drift":
            f.joints = [int(f.params["joint"])]
        if f.cause is not None:
            return
        probability, level, text = FAULT_LOGGING[f.kind]
        if rng.random() < probability:
            f.logged = level
            at = motion.start_ms + int(rng.uniform(0.2, 0.8) * (motion.end_ms - motion.start_ms))
            if f.kind == "interrupted":
                at = motion.start_ms + int(motion.execution.plan_ms * (motion.execution.stop_fraction or 0.5)) + 20
            value = f.params.get("offset_rad", f.params.get("extra_payload_kg", 0.0) * 6.0 + 0.9)
            self.log(min(at, motion.end_ms - 1), level, "#FAULT", text.format(joint=f.joints[0], value=abs(value)))

    def _log_start(self, motion: Motion, q: np.ndarray) -> None:
        cmd = motion.execution.command
        if self.style == "B":
            self.log(motion.start_ms, "INFO", "#MOTION", f"START: {cmd.text('B')}")
            return
        name = f"Motion{motion.position + 1}"
        self.log(motion.start_ms, "INFO", "#MOTION", f"{name}:START")
        info_t = motion.start_ms + int(self.rng.integers(1, 3))
        if self.o.quirks and self.rng.random() < 0.25:
            info_t = motion.start_ms - int(self.rng.integers(1, 5))  # as in the paper's Fig. 14
        info = f"{name}:INFO, motion={cmd.text('A')}, startPos={joint_text(tuple(q))}, targetPos={joint_text(cmd.q_target)}"
        self.log(info_t, "INFO", "#MOTION", info)

    def _log_end(self, motion: Motion) -> None:
        if self.rng.random() < SPURIOUS_WARN_RATE:
            text = SPURIOUS_WARNINGS[int(self.rng.integers(0, 2))].format(value=self.rng.uniform(30, 90))
            self.log((motion.start_ms + motion.end_ms) // 2, "WARN", "#EVENT", text)
        self.log(motion.end_ms, "INFO", "#MOTION", self._end_msg(motion))
        if self.o.quirks and self.rng.random() < 0.002:
            # A controller glitch: the END is logged twice; the second one is an orphan.
            self.log(motion.end_ms, "INFO", "#MOTION", self._end_msg(motion, orphan=True))
            self.orphans.append(self.records[-1])

    def _end_msg(self, motion: Motion, orphan: bool = False) -> str:
        if self.style == "A":
            return f"Motion{motion.position + 1}:END"
        if orphan or (self.o.quirks and self.rng.random() < 0.3):
            return "END"
        return f"END: {motion.execution.command.text('B')}"

    def _power_loss(self, boot: Boot) -> None:
        """Cut power in the middle of a motion of the boot's last run: nothing more is logged."""
        run = boot.runs[-1]
        motion = run.motions[int(self.rng.integers(0, len(run.motions)))]
        cut = motion.start_ms + max(100, int(self.rng.uniform(0.2, 0.8) * (motion.end_ms - motion.start_ms)))
        motion.cut, run.cut, boot.power_loss = True, True, True
        run.motions = run.motions[: run.motions.index(motion) + 1]
        boot.off_ms = cut
        # Every record of this boot written after the cut is later than the cut in time too (an
        # early-stamped INFO follows its START by a few ms, long before any cut).
        self.records[:] = [r for r in self.records if r.t_ms < cut]
        boot.pieces[:] = [p for p in boot.pieces if p[0] < cut]


def build_history(options: SimOptions) -> History:
    """The whole simulated history for ``options`` (deterministic in ``options.seed``)."""
    return _Builder(options).build()
