"""The driver: builds the scene, calls the Fortran stepper in chunks between
output times, writes snapshots and samples, shows progress, and stops cleanly
(keeping everything written so far) when the numerics fail or on SIGINT/SIGTERM."""
from __future__ import annotations

import dataclasses
import math
import signal
import sys
import time as wallclock
from dataclasses import dataclass
from pathlib import Path

from .case import Case
from .core import Simulation
from .errors import CaseError, RunInterrupted, SimulationError
from .output import RunWriter, checkpoint_path, interruption_message, read_checkpoint, write_checkpoint
from .scene import build_scene
from .stop_signals import StopRequest


@dataclass
class RunResult:
    path: Path
    steps: int
    wall_seconds: float
    n_fluid: int
    n_boundary: int

    @property
    def particle_steps_per_second(self) -> float:
        return self.steps * self.n_fluid / max(self.wall_seconds, 1e-12)


def _first_records(writer: RunWriter, sim: Simulation) -> None:
    writer.snapshot(sim)
    writer.sample(sim)
    writer.gauges(sim)
    writer.bodies(sim)


class Progress:
    """One-line progress bar with ETA on a terminal; a line per 10% otherwise."""

    def __init__(self, t_end: float, enabled: bool, stream=sys.stderr, t_start: float = 0.0):
        self.t_end, self.enabled, self.stream, self.t_start = t_end, enabled, stream, t_start
        self.start = wallclock.perf_counter()
        self.tty = enabled and hasattr(stream, "isatty") and stream.isatty()
        self.last_decile = -1

    def update(self, t: float, steps: int, dt: float) -> None:
        if not self.enabled:
            return
        frac = min(max(t / self.t_end, 0.0), 1.0)
        el = wallclock.perf_counter() - self.start
        # from the rate since this run (or resume) started
        done = t - self.t_start
        eta = el * (self.t_end - t) / done if done > 0 else math.nan
        eta_s = "--:--" if not math.isfinite(eta) else f"{int(eta) // 60:d}:{int(eta) % 60:02d}"
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        line = f"[{bar}] {100 * frac:5.1f}%  t = {t:.4g}/{self.t_end:.4g} s  steps {steps}  dt {dt:.2e}  ETA {eta_s}"
        if self.tty:
            self.stream.write("\r" + line)
            self.stream.flush()
        elif int(10 * frac) > self.last_decile:
            self.last_decile = int(10 * frac)
            self.stream.write(line + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _flatten(d: dict, prefix: str = "") -> dict:
    flat = {}
    for k, v in d.items():
        if isinstance(v, dict):
            flat.update(_flatten(v, f"{prefix}{k}."))
        elif isinstance(v, list) and v and all(isinstance(e, dict) for e in v):
            for i, e in enumerate(v):
                flat.update(_flatten(e, f"{prefix}{k}[{i}]."))
        else:
            flat[f"{prefix}{k}"] = v
    return flat


def _field_default(key: str):
    """The declared default of a flattened case key ("body[0].friction"), or a marker
    that equals nothing when the key names no field with a default."""
    from .case import SECTIONS, Body, Gauge, Obstacle, WaterBlock
    section, _, name = key.partition(".")
    cls = {**SECTIONS, "body": Body, "gauge": Gauge, "obstacle": Obstacle, "water": WaterBlock}.get(
        section.split("[")[0])
    field = {f.name: f for f in dataclasses.fields(cls)}.get(name) if cls is not None else None
    if field is None or field.default is dataclasses.MISSING:
        return object()
    return field.default


# fields a resumed run may change: how long it runs and how it reports
RESUMABLE_CHANGES = ("time.t_end", "output.progress")
# fields added with a default that differs from how runs behaved before them: a run
# started without the field ran as given here
BEHAVIOUR_BEFORE_FIELD = {"physics.kernel_gradient": "analytic"}


def _check_same_case(out: Path, case: Case) -> None:
    """A run resumes only with the case it was started with (up to RESUMABLE_CHANGES):
    continuing other numerics from its state would give an answer no case describes."""
    import tomllib
    import h5py
    try:
        with h5py.File(out, "r") as f:
            stored = f.attrs.get("case_toml")
    except OSError:
        return          # unreadable: the caller's own checks say so
    if stored is None:
        return
    stored = stored.decode() if isinstance(stored, bytes) else str(stored)
    was, now = _flatten(tomllib.loads(stored)), _flatten(tomllib.loads(case.to_toml()))
    for key in sorted(set(was) | set(now)):
        if key in RESUMABLE_CHANGES or was.get(key) == now.get(key):
            continue
        if key not in was and now[key] == BEHAVIOUR_BEFORE_FIELD.get(key, _field_default(key)):
            continue    # a field added since the run was started, set as the run behaved
        if key not in was and key in BEHAVIOUR_BEFORE_FIELD:
            raise CaseError(f"--resume: {str(out)!r} was started before {key} existed and ran as "
                            f"{BEHAVIOUR_BEFORE_FIELD[key]!r}, this case has {now[key]!r}; resume it with "
                            f"--set '{key}=\"{BEHAVIOUR_BEFORE_FIELD[key]}\"', or start again with --overwrite")
        raise CaseError(f"--resume: {str(out)!r} was started with {key} = {was.get(key, '(unset)')!r}, this case "
                        f"has {now.get(key, '(unset)')!r}; resume it with the case it was started with "
                        "(e.g. --set), or start again with --overwrite")


def run_case(case: Case, out: str | Path, progress: bool | None = None, resume: bool = False,
             checkpoint_every: float = 60.0, keep_checkpoint: bool = False,
             stop_file: Path | None = None) -> RunResult:
    """Run a case into `out`. After a snapshot, once checkpoint_every wall seconds have
    passed (0 = every snapshot), the full state goes to OUT.checkpoint; resume=True
    continues from it (written by this driver or by sphflume-solve), cutting every
    record back to the checkpoint, so the result equals an uninterrupted run. A run that
    completes removes its checkpoint unless keep_checkpoint. If stop_file exists at a
    record boundary, the run stops there as on SIGINT (a sweep's runs sit in worker
    threads, where no signal handler can be installed)."""
    sim = Simulation(build_scene(case))
    out = Path(out)
    snap_dt, sample_dt, gauge_dt = case.output.snapshot_every, case.output.sample_every, case.output.gauge_every
    body_dt = case.output.body_every
    next_snap, next_sample, next_gauge, next_body = snap_dt, sample_dt, gauge_dt, body_dt
    has_gauges, has_bodies = bool(case.gauges), bool(case.bodies)
    wall_before = 0.0
    if resume and out.is_file():
        _check_same_case(out, case)
    if resume and checkpoint_path(out).is_file():
        ck = read_checkpoint(out)
        if ck["fluid"].shape != sim.fluid.shape or ck["boundary"].shape != sim.boundary.shape:
            raise CaseError(f"--resume: the checkpoint {str(checkpoint_path(out))!r} does not belong to this case "
                            f"({ck['fluid'].shape[0]} fluid particles there, {sim.fluid.shape[0]} here)")
        sim.restore(ck)
        next_snap, next_sample, next_gauge, next_body = ck["next_times"]
        wall_before = ck["wall_seconds"]
        writer = RunWriter(out, case, sim, resume_counts=ck["counts"])
    elif resume and out.is_file():
        # killed before its first checkpoint: start again from t = 0 in the same file
        writer = RunWriter(out, case, sim, resume_counts=[0, 0, 0, 0, 0])
        _first_records(writer, sim)
    else:
        writer = RunWriter(out, case, sim)
        _first_records(writer, sim)
    t_end = case.time.t_end
    show = case.output.progress if progress is None else progress
    bar = Progress(t_end, show, t_start=sim.t)
    start = wallclock.perf_counter()
    last_checkpoint = start
    # SIGINT/SIGTERM set a flag that the loop reads between advance() calls, so a run stops
    # at a record boundary with a checkpoint, never half-way through a record
    stop = StopRequest()
    try:
        stop.install()
        while sim.t < t_end:
            if stop.signum is None and stop_file is not None and stop_file.exists():
                text = stop_file.read_text().strip()   # the signal the sweep got, by number
                stop.signum = int(text) if text.isdigit() else int(signal.SIGINT)
            if stop.signum is not None:
                # at a record boundary: everything for the last target is written, so the
                # checkpoint (taken before the extra snapshot) resumes bit for bit
                write_checkpoint(writer, sim, (next_snap, next_sample, next_gauge, next_body),
                                 wall_before + wallclock.perf_counter() - start)
                writer.snapshot(sim)
                message = interruption_message(stop.signum, sim.t)
                writer.finish("interrupted", message)
                bar.close()
                raise RunInterrupted(f"{message}; continue it with --resume", stop.signum)
            target = min(next_snap, next_sample, next_gauge if has_gauges else t_end,
                         next_body if has_bodies else t_end, t_end)
            t0 = sim.t
            report = sim.advance(target)
            writer.steps(t0, report.dts)
            if report.failed:
                message = sim.failure_message(report)
                writer.snapshot(sim)  # the last good state
                write_checkpoint(writer, sim, (next_snap, next_sample, next_gauge, next_body),
                                 wall_before + wallclock.perf_counter() - start)
                writer.finish("failed", message)
                bar.close()
                raise SimulationError(message, time=sim.t)
            eps = 1e-12 * max(1.0, t_end)
            if sim.t >= next_sample - eps:
                writer.sample(sim)
                next_sample += sample_dt
            if has_gauges and sim.t >= next_gauge - eps:
                writer.gauges(sim)
                next_gauge += gauge_dt
            if has_bodies and sim.t >= next_body - eps:
                writer.bodies(sim)
                next_body += body_dt
            if sim.t >= next_snap - eps or sim.t >= t_end:
                writer.snapshot(sim)
                next_snap += snap_dt
                now = wallclock.perf_counter()
                if now - last_checkpoint >= checkpoint_every and sim.t < t_end:
                    write_checkpoint(writer, sim, (next_snap, next_sample, next_gauge, next_body),
                                     wall_before + now - start)
                    last_checkpoint = now
            bar.update(sim.t, sim.step, sim.dt)
    except KeyboardInterrupt:  # only when the handler could not be installed (not the main thread)
        writer.snapshot(sim)
        writer.finish("interrupted", f"interrupted at t = {sim.t:.6g} s")
        bar.close()
        raise
    finally:
        stop.restore()
    wall = wallclock.perf_counter() - start + wall_before
    bar.close()
    writer.finish("completed", wall_seconds=wall, steps=sim.step)
    if not keep_checkpoint:  # a completed run needs none; a failed or interrupted one keeps it
        checkpoint_path(out).unlink(missing_ok=True)
    return RunResult(out, sim.step, wall, sim.fluid.shape[0], sim.boundary.shape[0])
