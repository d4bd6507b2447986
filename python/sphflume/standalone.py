"""The bridge to the standalone solver (fortran/standalone.f90): `prepare_case`
writes a run file exactly as the Python driver starts one (skeleton, the t = 0
records) plus a /solver group with the initial state and the output schedule;
`sphflume-solve RUN.h5` then runs it with no Python at run time."""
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
    for name, arr in with_rows.items():
        # C-order numpy (cols, rows) is (rows, cols) for Fortran
        solver[name] = np.ascontiguousarray(arr)
    solver.attrs.update(dict(
        t=sim.t, dt=sim.dt, step=np.int32(sim.step), t_end=case.time.t_end,
        snapshot_every=o.snapshot_every, sample_every=o.sample_every, gauge_every=o.gauge_every,
        body_every=o.body_every, next_snapshot=o.snapshot_every, next_sample=o.sample_every,
        next_gauge=o.gauge_every, next_body=o.body_every))
    writer.finish("prepared", f"run it with: {SOLVER_NAME} {out}")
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
    # SIGINT from the terminal reaches the solver too (same process group); SIGTERM sent to
    # this wrapper is passed on. Either way the solver stops at a record boundary with a
    # checkpoint, and this waits for it to finish writing.
    previous = {}
    if threading.current_thread() is threading.main_thread():
        def forward(signum, frame):
            if signum == signal.SIGTERM and proc.poll() is None:
                proc.send_signal(signum)
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, forward)
    try:
        return proc.wait()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def read_status(run_file: str | Path) -> str:
    """The run file's status attribute (h5py gives bytes for the solver's fixed-length strings)."""
    with h5py.File(run_file, "r") as f:
        s = f.attrs.get("status", "")
    return s.decode() if isinstance(s, bytes) else str(s)
