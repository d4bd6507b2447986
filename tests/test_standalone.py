"""The standalone solver (sphflume-solve) against the Python driver, and a run
killed with SIGKILL then resumed against an uninterrupted one. Both compare the
records bit for bit: the two drivers call the same stepper with the same
chunks, and a checkpoint holds the full state in double precision in the
stepper's own particle order, so any difference is a bug, not round-off."""
import os
import signal
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from sphflume.case import load_case
from sphflume.errors import CaseError
from sphflume.run import run_case
from sphflume.standalone import prepare_case, read_status, solver_path

from conftest import ROOT

try:
    SOLVER = solver_path()
    _MISSING = ""
except CaseError as err:  # built without HDF5's Fortran library
    SOLVER = None
    _MISSING = str(err)


def needs_solver(test):
    """The setup installs HDF5's Fortran library, so a missing solver is a broken build:
    these tests fail. Only someone who builds without HDF5 on purpose says so
    (SPHFLUME_WITHOUT_SOLVER=1) and gets them skipped, with the reason."""
    if SOLVER is not None:
        return test
    if os.environ.get("SPHFLUME_WITHOUT_SOLVER") == "1":
        return pytest.mark.skip(reason=f"SPHFLUME_WITHOUT_SOLVER=1: {_MISSING}")(test)

    def fails(*args, **kwargs):
        pytest.fail(f"{_MISSING} (set SPHFLUME_WITHOUT_SOLVER=1 only for a build made without HDF5 on purpose)")
    fails.__name__, fails.__doc__ = test.__name__, test.__doc__
    return fails

# the floating breakwater, coarse and short: paddle, damping zone, gauges and a body all take part
OVERRIDES = ["resolution.dx=0.05", "output.progress=false", "output.snapshot_every=0.1"]


# the stopped-and-resumed runs: long enough that a stop after the second checkpoint (0.2 s)
# lands mid-run, short enough for the timed suite (about 4 s of run on a 2-core machine)
T_STOPPED = 0.6


def small_case(t_end: float):
    return load_case(ROOT / "cases" / "floating_breakwater.toml", OVERRIDES + [f"time.t_end={t_end}"])


def records(path):
    """Every appendable record of a run file (snapshots, series, gauges, bodies)."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name.split("/")[0] in ("snapshots", "series", "gauges", "bodies"):
                out[name] = obj[()]
        f.visititems(visit)
    return out


def signal_mid_run(proc: subprocess.Popen, run_file: Path, sig: int = signal.SIGKILL) -> None:
    """Send sig (default SIGKILL) once the run has written its second checkpoint, i.e.
    mid-run, then wait for the process to end."""
    ckpt = run_file.with_name(run_file.name + ".checkpoint")
    first, deadline = None, time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if ckpt.exists():
            first = first or ckpt.stat().st_mtime_ns
            if ckpt.stat().st_mtime_ns != first:
                break
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be stopped; lengthen the case"
    proc.send_signal(sig)
    proc.wait(timeout=120)


def solve(path, *extra, **popen):
    """The bare solver binary."""
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    return subprocess.Popen([str(SOLVER), str(path), "--quiet", *extra], env=env, **popen)


def solve_command(path, *extra):
    """`sphflume solve`: the solver with the words around its numbers (messages, XDMF) and
    the records cut back before a resume."""
    import sys
    return [sys.executable, "-m", "sphflume", "solve", str(path), *extra]


@needs_solver
@pytest.mark.parametrize("scheme, flume", [("symplectic", "floating_breakwater"), ("verlet", "floating_breakwater"),
                                           ("verlet", "irregular_piston"), ("symplectic", "absorbing_piston"),
                                           ("symplectic", "body_on_a_path"), ("verlet", "signal_piston")])
def test_solver_matches_python_driver(tmp_path, scheme, flume):
    # irregular_piston: a JONSWAP sea, so the paddle's modes travel in the parameter array;
    # absorbing_piston: the absorbing paddle's state (correction, running means) in both drivers;
    # body_on_a_path: the breakwater driven along a prescribed path (after the modes, the
    # path's rows travel in the parameter array too)
    extra = {"floating_breakwater": [], "absorbing_piston": ["wavemaker.absorbing=true"],
             "irregular_piston": ['wavemaker.spectrum="jonswap"', "wavemaker.components=50",
                                  "wavemaker.ramp_periods=0.5"], "body_on_a_path": [],
             # a paddle driven by a signal: its rows travel after the modes too
             "signal_piston": [f'wavemaker.signal="{tmp_path / "signal.csv"}"', "wavemaker.ramp_periods=0"]}[flume]
    (tmp_path / "signal.csv").write_text("0,0\n0.3,0.02\n0.6,-0.01\n")
    source = ROOT / "cases" / ("piston_flume.toml" if flume.endswith("piston") else "floating_breakwater.toml")
    # irregular_piston, absorbing_piston, signal_piston: the piston flume
    if flume == "body_on_a_path":
        (tmp_path / "path.csv").write_text("0,0,0\n0.2,-0.05,0.02\n0.5,-0.1,0.0\n")
        text = source.read_text().replace('draft = 0.06\ndensity = 500.0\ndof = "heave"',
                                          'z = 1.15\ndensity = 500.0\ndof = "none"\npath = "path.csv"')
        assert 'path = "path.csv"' in text
        source = tmp_path / "body_on_a_path.toml"
        source.write_text(text)
    case = load_case(source, OVERRIDES + ["time.t_end=0.6", f'time.scheme="{scheme}"', *extra])
    py = run_case(case, tmp_path / "python.h5", progress=False).path
    prepared = prepare_case(case, tmp_path / "solver.h5")
    assert solve(prepared).wait() == 0
    assert read_status(prepared) == "completed"
    a, b = records(py), records(prepared)
    assert set(a) == set(b)
    assert any(k.startswith("gauges/") for k in a)
    assert any(k.startswith("bodies/") for k in a) == (flume in ("floating_breakwater", "body_on_a_path"))
    for name in a:
        if name.startswith("series/") and name.split("/")[1] in ("kinetic", "potential", "elastic", "total"):
            # energies are sums in a different order (numpy's pairwise vs a loop): round-off
            np.testing.assert_allclose(b[name], a[name], rtol=1e-12, err_msg=name)
        else:
            np.testing.assert_array_equal(b[name], a[name], err_msg=name)


@needs_solver
def test_killed_run_resumes_to_the_same_state(tmp_path):
    case = small_case(T_STOPPED)
    whole = prepare_case(case, tmp_path / "whole.h5")
    assert solve(whole).wait() == 0
    killed = prepare_case(case, tmp_path / "killed.h5")
    proc = solve(killed, "--checkpoint-every", "0")
    signal_mid_run(proc, killed)
    # what was written before the kill is readable
    with h5py.File(killed, "r") as f:
        n_before = f["snapshots/time"].shape[0]
    assert n_before >= 2
    with h5py.File(killed.with_name(killed.name + ".checkpoint"), "r") as ck:
        wall_before = float(ck["clock"][-1])
    # the bare solver does not cut records: records that run past the checkpoint (here one
    # gauge sample more, as a kill between a record and the next checkpoint leaves) are refused
    import shutil
    past = tmp_path / "past.h5"
    shutil.copy(killed, past)
    shutil.copy(killed.with_name(killed.name + ".checkpoint"), past.with_name(past.name + ".checkpoint"))
    with h5py.File(past, "r+") as f:
        for ds in f["gauges"][next(iter(f["gauges"]))].values():
            ds.resize(ds.shape[0] + 1, axis=0)
    p = solve(past, "--resume", stderr=subprocess.PIPE, text=True)
    _, err = p.communicate()
    assert p.returncode == 2 and "sphflume solve --resume" in err, err
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    res = subprocess.run(solve_command(killed, "--resume"), env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert read_status(killed) == "completed"
    with h5py.File(killed, "r") as f:   # the wall time spent before the kill is counted
        assert float(f.attrs["wall_seconds"]) >= wall_before > 0
    a, b = records(whole), records(killed)
    for name in a:
        np.testing.assert_array_equal(b[name], a[name], err_msg=name)


@needs_solver
def test_solver_rejects_bad_arguments(tmp_path):
    # a missing file and a run file that was not prepared: exit status 2 and a message
    # exactly one line, no Fortran "Error termination" backtrace
    p = solve(tmp_path / "missing.h5", stderr=subprocess.PIPE, text=True)
    _, err = p.communicate()
    assert p.returncode == 2 and "cannot open" in err
    assert len(err.strip().splitlines()) == 1 and "Backtrace" not in err, err
    plain = run_case(small_case(0.05), tmp_path / "plain.h5", progress=False).path
    p = solve(plain, stderr=subprocess.PIPE, text=True)
    _, err = p.communicate()
    assert p.returncode == 2 and "sphflume prepare" in err
    assert len(err.strip().splitlines()) == 1 and "Backtrace" not in err, err
    p = subprocess.run([str(SOLVER), "--no-such-option"], capture_output=True, text=True)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "Backtrace" not in p.stderr


def test_python_run_killed_and_resumed(tmp_path):
    # the Python driver: SIGKILL mid-run (after its second checkpoint), then
    # `sphflume run --resume`; every record equals an uninterrupted run's
    import sys
    case_args = [str(ROOT / "cases" / "floating_breakwater.toml"), "--no-progress"] + \
        [a for o in OVERRIDES + [f"time.t_end={T_STOPPED}"] for a in ("--set", o)]
    whole = tmp_path / "whole.h5"
    run_case(small_case(T_STOPPED), whole, progress=False)
    killed = tmp_path / "killed.h5"
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    cmd = [sys.executable, "-m", "sphflume", "run", *case_args, "-o", str(killed), "--checkpoint-every", "0"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    signal_mid_run(proc, killed)
    with h5py.File(killed, "r") as f:
        assert f["snapshots/time"].shape[0] >= 2
    res = subprocess.run(cmd[:-2] + ["--resume"], env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    a, b = records(whole), records(killed)
    for name in a:
        np.testing.assert_array_equal(b[name], a[name], err_msg=name)


@needs_solver
def test_solver_resumes_a_python_checkpoint(tmp_path):
    # the checkpoint format is shared: the Python driver stops (here: a short first run
    # whose checkpoint is kept), the solver continues it and matches an uninterrupted run
    case = small_case(T_STOPPED)
    whole = run_case(case, tmp_path / "whole.h5", progress=False).path
    prepared = prepare_case(case, tmp_path / "mixed.h5")
    # the python driver runs the same file from t = 0 with a checkpoint after every snapshot,
    # then we roll the file back to its fourth snapshot's checkpoint by stopping early
    half = small_case(0.3)
    run_case(half, tmp_path / "first.h5", progress=False, checkpoint_every=0.0, keep_checkpoint=True)
    ck = tmp_path / "first.h5.checkpoint"
    assert ck.exists()
    import shutil
    shutil.copy(ck, prepared.with_name(prepared.name + ".checkpoint"))
    # the checkpoint's record counts refer to first.h5, whose records equal the first rows of mixed.h5's
    # would-be records; give mixed.h5 those rows by copying first.h5's records in
    with h5py.File(tmp_path / "first.h5", "r") as src, h5py.File(prepared, "r+") as dst:
        for name, data in records(tmp_path / "first.h5").items():
            ds = dst[name]
            ds.resize(data.shape[0], axis=0)
            ds[...] = data
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    res = subprocess.run(solve_command(prepared, "--resume"), env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    a, b = records(whole), records(prepared)
    for name in a:
        if name.startswith("series/") and name.split("/")[1] in ("kinetic", "potential", "elastic", "total"):
            np.testing.assert_allclose(b[name], a[name], rtol=1e-12, err_msg=name)
        else:
            np.testing.assert_array_equal(b[name], a[name], err_msg=name)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """The reference records of the stopped runs' case, uninterrupted, from each driver."""
    d = tmp_path_factory.mktemp("whole")
    py = run_case(small_case(T_STOPPED), d / "python.h5", progress=False).path
    out = {"python": records(py)}
    if SOLVER is not None:
        prepared = prepare_case(small_case(T_STOPPED), d / "solver.h5")
        assert solve(prepared).wait() == 0
        out["solver"] = records(prepared)
    return out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("driver", ["python", "solver"])
def test_signal_stops_cleanly_and_resumes_bit_for_bit(uninterrupted, tmp_path, driver, sig):
    # SIGINT / SIGTERM mid-run: exit 128 + signal, one "stopped:" line, status
    # "interrupted", a checkpoint kept; --resume then gives every record of the
    # uninterrupted run, bit for bit (energies of the solver to round-off as above)
    import sys
    if driver == "solver":
        needs_solver(lambda: None)()   # fails (or skips when built without HDF5 on purpose)
    run = tmp_path / "stopped.h5"
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    if driver == "python":
        cmd = [sys.executable, "-m", "sphflume", "run", str(ROOT / "cases" / "floating_breakwater.toml"),
               "--no-progress", *[a for o in OVERRIDES + [f"time.t_end={T_STOPPED}"] for a in ("--set", o)],
               "-o", str(run), "--checkpoint-every", "0"]
        resume = cmd[:-2] + ["--resume"]
    else:
        prepare_case(small_case(T_STOPPED), run)
        cmd = solve_command(run, "--checkpoint-every", "0")
        resume = solve_command(run, "--resume")
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    signal_mid_run(proc, run, sig)
    err = proc.stderr.read()
    assert proc.returncode == 128 + sig, (proc.returncode, err)
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("warning: ")]
    assert len(lines) == 1 and lines[0].startswith("stopped: interrupted by " + signal.Signals(sig).name), err
    assert read_status(run) == "interrupted"
    assert run.with_name(run.name + ".checkpoint").exists()
    res = subprocess.run(resume, env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert read_status(run) == "completed"
    assert not run.with_name(run.name + ".checkpoint").exists()   # a completed run removes it
    a, b = uninterrupted[driver], records(run)
    assert set(a) == set(b)
    for name in a:
        np.testing.assert_array_equal(b[name], a[name], err_msg=name)


@needs_solver
def test_solver_failure_has_the_python_drivers_words(tmp_path):
    # the forced blow-up of test_stability through both drivers: the same state, so the
    # same failure, and one wording of it (the solver records advance()'s numbers,
    # `sphflume solve` writes the message with the Python driver's code); the XDMF
    # sidecar comes from the same writer and lists the same snapshots
    import contextlib
    import io
    from sphflume.cli import main
    sets = ["resolution.dx=0.04", "time.cfl=2.0", "time.t_end=0.75", "physics.coef_sound=1.0",
            "output.snapshot_every=0.05", "output.progress=false"]
    case = load_case(ROOT / "cases" / "dam_break.toml", sets)
    with contextlib.redirect_stderr(io.StringIO()):
        with pytest.raises(Exception):
            run_case(case, tmp_path / "python.h5", progress=False)
    prepared = prepare_case(case, tmp_path / "solver.h5")
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["solve", str(prepared)])
    assert code == 3, err.getvalue()
    assert "simulation failed: too many particles left the domain" in err.getvalue()
    with h5py.File(tmp_path / "python.h5", "r") as a, h5py.File(prepared, "r") as b:
        assert read_status(tmp_path / "python.h5") == read_status(prepared) == "failed"
        assert a.attrs["message"] == b.attrs["message"]
        assert "Try:" in b.attrs["message"]
    xa = (tmp_path / "python.xdmf").read_text()
    assert (tmp_path / "solver.xdmf").read_text() == xa.replace("python.h5", "solver.h5")


@needs_solver
def test_solver_refuses_bodies_of_another_layout(tmp_path):
    # a body state with another column count is another build's layout: exit 2 and a
    # one-line message, not a run without the body
    prepared = prepare_case(small_case(0.05), tmp_path / "other.h5")
    with h5py.File(prepared, "r+") as f:
        a = f["solver/bodies"][:]          # (columns, bodies) as stored
        del f["solver/bodies"]
        f["solver/bodies"] = np.vstack([a, np.zeros((1, a.shape[1]))])
    p = solve(prepared, stderr=subprocess.PIPE, text=True)
    _, err = p.communicate()
    assert p.returncode == 2 and "/solver/bodies" in err and "prepare it again" in err, err
    assert len(err.strip().splitlines()) == 1


@needs_solver
@pytest.mark.parametrize("version", [4, 5])
def test_older_solver_input_is_brought_up_to_date_and_solved_alike(tmp_path, version):
    # layout 5 only removed the tensile slot (index 6) from /solver/ip, layout 6 only added
    # GRAD_SCALE to /solver/rp (files before it ran with the analytic normalisation, 1.0):
    # `sphflume solve` rewrites an older file's input in place and solves it, and the records
    # are those of the same case with kernel_gradient = "analytic" prepared at this layout,
    # bit for bit (any slot misread moves them)
    import contextlib
    import io
    import tomllib
    from sphflume import layout as L
    from sphflume.cli import main
    from sphflume.runfile import LAYOUT_VERSION, TENSILE_SLOT_OF_LAYOUT_4
    case = load_case(ROOT / "cases" / "floating_breakwater.toml",
                     OVERRIDES + ["time.t_end=0.1", 'physics.kernel_gradient="analytic"'])
    current = prepare_case(case, tmp_path / "current.h5")
    old = prepare_case(case, tmp_path / "old.h5")
    with h5py.File(old, "r+") as f:
        rp = f["solver/rp"][:]
        del f["solver/rp"]
        f["solver"].create_dataset("rp", data=np.delete(rp, L.R_GRAD_SCALE))
        f.attrs["case_toml"] = "\n".join(line for line in f.attrs["case_toml"].splitlines()
                                         if not line.startswith("kernel_gradient"))
        if version == 4:
            ip = f["solver/ip"][:]
            del f["solver/ip"]
            f["solver"].create_dataset("ip", data=np.insert(ip, TENSILE_SLOT_OF_LAYOUT_4, 1).astype(ip.dtype))
        f.attrs["layout_version"] = version
    assert "kernel_gradient" not in h5py.File(old, "r").attrs["case_toml"]
    for path in (current, old):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            assert main(["solve", str(path)]) == 0, err.getvalue()
        assert ("brought to layout" in err.getvalue()) == (path == old), err.getvalue()
    with h5py.File(old, "r") as f, h5py.File(current, "r") as g:
        assert int(f.attrs["layout_version"]) == LAYOUT_VERSION
        assert np.array_equal(f["solver/ip"][:], g["solver/ip"][:])
        assert np.array_equal(f["solver/rp"][:], g["solver/rp"][:])
        assert tomllib.loads(f.attrs["case_toml"])["physics"]["kernel_gradient"] == "analytic"
    a, b = records(current), records(old)
    assert a.keys() == b.keys() and len(a) > 10
    for name in a:
        assert np.array_equal(a[name], b[name]), name
