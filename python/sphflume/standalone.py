"""The bridge to the standalone solver (fortran/standalone.f90): `prepare_case`
writes a run file exactly as the Python driver starts one (skeleton, the t = 0
records) plus a /solver group with the initial state and the output schedule;
`sphflume-solve RUN.h5` then runs it with no Python at run time. The solver writes
numbers; `run_solver` (what `sphflume solve` calls) cuts the records back before a
resume and afterwards writes the words (the failure or interruption message) and the
XDMF sidecar, with the same code as the Python driver."""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import threading
from pathlib import Path

import h5py
import numpy as np

from . import _core
from . import layout as L
from .case import Case
from .core import Simulation
from .errors import CaseError
from .output import RunWriter
from .scene import build_scene

SOLVER_NAME = "sphflume-solve"


def prepare_case(case: Case, out: str | Path) -> Path:
    out = Path(out)
    sim = Simulation(build_scene(case))
    writer = RunWriter(out, case, sim)
    writer.snapshot(sim)
    writer.sample(sim)
    writer.gauges(sim)
    writer.bodies(sim)
    o = case.output
    with_rows = dict(
        fluid=sim.fluid.T, fluid_id=sim.fluid_id, boundary=sim.boundary.T, boundary_id=sim.boundary_id,
        bodies=sim.bodies.T, paddle=sim.paddle, rp=sim.rp, ip=sim.ip)
    solver = writer.file.create_group("solver")
    from .output import record_counts
    # where the records start: a resume without a checkpoint cuts them back to this
    solver["prepared_counts"] = np.asarray(record_counts(writer.file), np.int32)
    for name, arr in with_rows.items():
        # C-order numpy (cols, rows) is (rows, cols) for Fortran
        solver[name] = np.ascontiguousarray(arr)
    solver.attrs.update(dict(
        t=sim.t, dt=sim.dt, step=np.int32(sim.step), t_end=case.time.t_end,
        snapshot_every=o.snapshot_every, sample_every=o.sample_every, gauge_every=o.gauge_every,
        body_every=o.body_every, next_snapshot=o.snapshot_every, next_sample=o.sample_every,
        next_gauge=o.gauge_every, next_body=o.body_every))
    writer.finish("prepared", f"run it with: sphflume solve {out}")
    return out


def solver_path() -> Path:
    """The compiled solver: installed beside the extension module (also in an
    editable build's directory), else on PATH."""
    here = Path(_core.__file__).resolve().parent / SOLVER_NAME
    if here.is_file():
        return here
    found = shutil.which(SOLVER_NAME)
    if found:
        return Path(found)
    raise CaseError(f"{SOLVER_NAME}: not built. It needs HDF5's Fortran library (Debian: apt-get install "
                    "libhdf5-dev; ./quickstart.sh setup installs it), then reinstall sphflume")


def run_solver(run_file: str | Path, resume: bool = False, checkpoint_every: float | None = None,
               threads: int | None = None, quiet: bool = False) -> int:
    """Run the standalone solver on a prepared file; returns its exit status."""
    if resume:
        _cut_records_to_checkpoint(run_file)
    cmd = [str(solver_path()), str(run_file)]
    if resume:
        cmd.append("--resume")
    if checkpoint_every is not None:
        cmd += ["--checkpoint-every", repr(float(checkpoint_every))]
    if quiet:
        cmd.append("--quiet")
    env = dict(os.environ)
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    proc = subprocess.Popen(cmd, env=env)
    # A signal sent to this wrapper is passed on (SIGINT from a terminal reaches the solver
    # too, through the process group: a second one only sets its flag again). Either way
    # the solver stops at a record boundary with a checkpoint, and this waits for it to
    # finish writing.
    previous = {}
    if threading.current_thread() is threading.main_thread():
        def forward(signum, frame):
            if proc.poll() is None:
                proc.send_signal(signum)
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, forward)
    try:
        code = proc.wait()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    message = finish_solver_run(run_file)
    if message and not quiet:
        import sys
        print(message, file=sys.stderr)
    return code


def _cut_records_to_checkpoint(run_file: str | Path) -> None:
    """Before a resume: every record back to where the checkpoint was taken (or to the
    prepared file's first records if there is none), and the last failure's numbers
    dropped; the solver checks that the records end there."""
    from .output import checkpoint_path, read_checkpoint, record_counts, truncate_records
    with h5py.File(run_file, "r+") as f:
        if checkpoint_path(run_file).exists():
            counts = read_checkpoint(run_file)["counts"]
        else:
            counts = [int(c) for c in f["solver/prepared_counts"][:]] if "solver/prepared_counts" in f \
                else [1, 0, 1, int(len(f["gauges"]) > 0), int(len(f["bodies"]) > 0)]
        if record_counts(f) != counts:
            truncate_records(f, counts)
        if "solver/failure" in f:
            del f["solver/failure"]


def finish_solver_run(run_file: str | Path) -> str:
    """After the solver: the words for the numbers it wrote (the failure's message from
    advance()'s status and info, or the signal that stopped it) and the XDMF sidecar for
    ParaView; returns the message ('' for a completed run)."""
    from .core import failure_text
    from .output import interruption_message, write_xdmf
    try:
        with h5py.File(run_file, "r+") as f:
            if "solver" not in f:   # not a prepared file: the solver refused it and said why
                return ""
            status, stored, shown = _text(f.attrs.get("status", "")), "", ""
            if status == "failed" and "solver/failure" in f:
                numbers = f["solver/failure"][:]
                stored = failure_text(int(numbers[0]), numbers[1:], float(f["solver/rp"][L.R_DT_MIN]))
                shown = f"simulation failed: {stored}"
            elif status == "interrupted" and "stop_signal" in f.attrs:
                stored = interruption_message(int(f.attrs["stop_signal"]), float(f["snapshots/time"][-1]))
                shown = f"stopped: {stored}; continue it with sphflume solve --resume"
            if stored:
                f.attrs["message"] = stored
    except OSError:   # no HDF5 file the solver could open: it has said so itself
        return ""
    write_xdmf(run_file)
    return shown


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def read_status(run_file: str | Path) -> str:
    """The run file's status attribute (h5py gives bytes for the solver's fixed-length strings)."""
    with h5py.File(run_file, "r") as f:
        return _text(f.attrs.get("status", ""))
