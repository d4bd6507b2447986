"""Bad input to every command that reads a file other than a case, or takes options:
generated corrupt, truncated and foreign files (hypothesis), run files of another
layout version, paths that are not files, and impossible option values. Each must
give exit status 2, exactly one message line ("error: ...") naming the input, no
traceback, and leave the directory as it was (nothing created or changed).
The case-file path has its own suite (test_bad_input.py)."""
from __future__ import annotations

import contextlib
import hashlib
import io
import shutil
import tempfile
from pathlib import Path

import h5py
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphflume.cli import main
from sphflume.run import run_case

from conftest import ROOT, make_case

RUN_COMMANDS = [["plot"], ["analyse"], ["solve"]]


@pytest.fixture(scope="module")
def good_run(tmp_path_factory) -> Path:
    """A real, completed (tiny) run file to corrupt."""
    d = tmp_path_factory.mktemp("good")
    case = make_case(tank={"length": 0.3, "height": 0.3}, water=[{"width": 0.3, "height": 0.1}],
                     time={"t_end": 0.004}, output={"snapshot_every": 0.002, "progress": False})
    return run_case(case, d / "good.h5", progress=False).path


def run_cli(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue()


def tree(d: Path) -> dict:
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in d.iterdir() if p.is_file()}


def assert_rejected(argv: list[str], d: Path, names: str) -> str:
    before = tree(d)
    code, err = run_cli(argv)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2, (argv, err)
    assert len(lines) == 1 and lines[0].startswith("error: "), (argv, err)
    assert "Traceback" not in err
    assert names in lines[0], (names, lines[0])
    assert tree(d) == before, f"{argv}: files changed"
    return lines[0]


ALL_COMMANDS = ["run", "check", "prepare", "kernels", "sweep", "plot", "analyse", "solve"]
GARBAGE_EXAMPLES = 25     # per command
TRUNCATION_EXAMPLES = 20  # per command that reads a run file


@pytest.mark.parametrize("command", ALL_COMMANDS)
def test_garbage_file_rejected(command):
    # random bytes, or an HDF5 signature with nothing behind it, given as the command's input file
    @settings(max_examples=GARBAGE_EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow],
              database=None)
    @given(content=st.one_of(st.binary(max_size=300), st.just(b"\x89HDF\r\n\x1a\n" + b"\0" * 40)))
    def check(content):
        with tempfile.TemporaryDirectory() as d:
            d = Path(d)
            reads_run = [command] in RUN_COMMANDS
            p = d / ("x.h5" if reads_run else "x.toml")
            p.write_bytes(content)
            argv = [command, str(p)] + (["-o", str(d / "out.h5")] if command in ("run", "prepare") else []) \
                + (["-o", str(d / "k")] if command == "kernels" else []) \
                + (["--vary", "physics.alpha=0.1,0.2", "-o", str(d / "k")] if command == "sweep" else [])
            before = tree(d)
            code, err = run_cli(argv)
            lines = [ln for ln in err.splitlines() if ln.strip()]
            # (a few short byte strings are valid TOML, e.g. empty: then the message names a missing field)
            assert code == 2, (argv, content, err)
            assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err, err
            assert tree(d) == before and not (d / "out.h5").exists() and not (d / "k").exists()
    check()


@pytest.mark.parametrize("command", [c[0] for c in RUN_COMMANDS])
def test_truncated_run_file_rejected(good_run, command):
    # a run file cut short at any point (a disk that filled up, a copy interrupted)
    @settings(max_examples=TRUNCATION_EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow],
              database=None)
    @given(fraction=st.floats(0.0, 0.95))
    def check(fraction):
        with tempfile.TemporaryDirectory() as d:
            d = Path(d)
            data = good_run.read_bytes()
            p = d / "cut.h5"
            p.write_bytes(data[: int(fraction * len(data))])
            assert_rejected([command, str(p)], d, "run_file")
    check()


@pytest.mark.parametrize("command", RUN_COMMANDS)
@pytest.mark.parametrize("variant", ["foreign_hdf5", "toml", "missing", "directory", "old_layout",
                                     "new_layout", "no_snapshots"])
def test_wrong_run_file_rejected(good_run, command, variant, tmp_path):
    p = tmp_path / "x.h5"
    if variant == "foreign_hdf5":
        with h5py.File(p, "w") as f:
            f["data"] = [1, 2, 3]
    elif variant == "toml":
        p = tmp_path / "case.toml"
        shutil.copy(ROOT / "cases" / "dam_break.toml", p)
    elif variant == "directory":
        p.mkdir()
    elif variant in ("old_layout", "new_layout"):
        shutil.copy(good_run, p)
        with h5py.File(p, "r+") as f:
            if variant == "old_layout":
                del f.attrs["layout_version"]
            else:
                f.attrs["layout_version"] = 99
    elif variant == "no_snapshots":
        shutil.copy(good_run, p)
        with h5py.File(p, "r+") as f:
            f["snapshots/time"].resize(0, axis=0)
    msg = assert_rejected(command + [str(p)], tmp_path, "run_file")
    if variant == "new_layout":
        assert "99" in msg and "newer" in msg


def test_analyse_without_body_and_solve_without_solver_input(good_run, tmp_path):
    p = tmp_path / "good.h5"
    shutil.copy(good_run, p)
    assert "no floating body" in assert_rejected(["analyse", str(p)], tmp_path, "run_file")
    assert "prepare" in assert_rejected(["solve", str(p)], tmp_path, "run_file")


@pytest.mark.parametrize("argv,names", [
    (["run", "CASE", "--threads", "0"], "--threads"),
    (["run", "CASE", "--threads", "-3"], "--threads"),
    (["solve", "RUN", "--threads", "0"], "--threads"),
    (["run", "CASE", "--checkpoint-every", "-1"], "--checkpoint-every"),
    (["run", "CASE", "--set", "physics.no_such_field=1"], "physics.no_such_field"),
    (["check", "CASE", "--set", "nosection.x=1"], "nosection"),
    (["run", "CASE", "-o", "FILE/out.h5"], "--output"),
    (["prepare", "CASE", "-o", "FILE/out.h5"], "--output"),
    (["kernels", "CASE", "-o", "FILE/k"], "--output-dir"),
    (["kernels", "CASE", "--kernels", ",", "-o", "DIR/k"], "--kernels"),
    (["kernels", "CASE", "--kernels", "spline", "-o", "DIR/k"], "physics.kernel"),
    (["plot", "RUN", "--count", "0"], "--count"),
    (["run", "CASE", "--incident", "DIR/none.h5", "-o", "DIR/o.h5"], "--incident"),
    (["analyse", "RUN", "--incident", "CASE"], "--incident"),
    (["sweep", "CASE", "-o", "DIR/s"], "--vary"),
    (["sweep", "CASE", "--vary", "physics.alphax=0.1,0.2", "-o", "DIR/s"], "physics.alphax"),
    (["sweep", "CASE", "--vary", "physics.alpha=a,b", "-o", "DIR/s"], "physics.alpha"),
    (["sweep", "CASE", "--vary", "physics.alpha=-1,0.1", "-o", "DIR/s"], "physics.alpha"),
    (["sweep", "CASE", "--vary", "physics.alpha=0.1:0.2:0", "-o", "DIR/s"], "--vary"),
    (["sweep", "CASE", "--vary", "physics.alpha", "-o", "DIR/s"], "--vary"),
    (["sweep", "CASE", "--vary", "physics.alpha=0.1", "--workers", "0", "-o", "DIR/s"], "--workers"),
    (["sweep", "CASE", "--vary", "physics.alpha=0.1", "--threads", "0", "-o", "DIR/s"], "--threads"),
    (["sweep", "CASE", "--vary", "physics.alpha=0.1", "-o", "FILE/s"], "--output"),
])
def test_bad_option_rejected(good_run, tmp_path, argv, names):
    case = tmp_path / "case.toml"
    shutil.copy(ROOT / "cases" / "dam_break.toml", case)
    run = tmp_path / "run.h5"
    shutil.copy(good_run, run)
    blocker = tmp_path / "blocker"
    blocker.write_text("a file where a directory should be")
    subs = {"CASE": str(case), "RUN": str(run), "FILE": str(blocker), "DIR": str(tmp_path)}
    argv = [next((a.replace(k, v) for k, v in subs.items() if a.startswith(k)), a) for a in argv]
    assert_rejected(argv, tmp_path, names)


def test_failed_run_is_plotted_with_a_note(good_run, tmp_path, capsys):
    # a run that failed: plot what is there, and say so (exit 0)
    p = tmp_path / "failed.h5"
    shutil.copy(good_run, p)
    with h5py.File(p, "r+") as f:
        f.attrs["status"] = "failed"
        f.attrs["message"] = "non-finite values: particle 3"
    assert main(["plot", str(p), "--count", "1"]) == 0
    err = capsys.readouterr().err
    assert "failed" in err and "non-finite values" in err
    assert (tmp_path / "failed_snapshots_p.png").exists()


def test_solver_written_status_is_read(good_run, tmp_path):
    # the standalone solver stores its status as a fixed-length byte string
    import numpy as np
    from sphflume.runfile import check_run_file
    p = tmp_path / "solver.h5"
    shutil.copy(good_run, p)
    with h5py.File(p, "r+") as f:
        f.attrs["status"] = np.bytes_(b"interrupted")
        f.attrs["message"] = np.bytes_(b"interrupted by SIGTERM")
    attrs = check_run_file(p)
    assert attrs["status"] == "interrupted" and attrs["message"] == "interrupted by SIGTERM"


def test_resume_of_a_completed_run_is_refused(good_run, tmp_path):
    # a completed run has no checkpoint any more: --resume must not start it again from t = 0
    p = tmp_path / "done.h5"
    shutil.copy(good_run, p)
    case = tmp_path / "case.toml"
    with h5py.File(p) as f:
        case.write_text(f.attrs["case_toml"])
    msg = assert_rejected(["run", str(case), "-o", str(p), "--resume"], tmp_path, "--resume")
    assert "already completed" in msg


def test_layout_1_is_read_but_not_solved(good_run, tmp_path):
    # layout 2 only added the density-filter slot to /solver/ip: a layout-1 run's records
    # are still read (plot), but its solver input is refused with the remedy
    p = tmp_path / "old.h5"
    shutil.copy(good_run, p)
    with h5py.File(p, "r+") as f:
        f.attrs["layout_version"] = 1
    code, err = run_cli(["plot", str(p)])
    assert code == 0, err
    msg = assert_rejected(["solve", str(p)], tmp_path, "run_file")
    assert "prepare it again" in msg, msg


def test_output_open_in_another_process_is_a_clear_error(tmp_path):
    """Two runs to one -o: HDF5 locks the file the first one writes, and the second stops with
    a message naming the file (exit 2), not h5py's BlockingIOError from deep inside."""
    import subprocess
    import sys
    out = tmp_path / "busy.h5"
    holder = subprocess.Popen([sys.executable, "-c", "import h5py, sys, time; f = h5py.File(sys.argv[1], 'w'); "
                               "print('open', flush=True); time.sleep(120)", str(out)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "open"
        code, err = run_cli(["run", str(ROOT / "cases" / "still_water.toml"), "-o", str(out), "--overwrite",
                             "--no-progress", "--set", "time.t_end=0.01"])
    finally:
        holder.kill()
        holder.wait()
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("error: -o: ") and "another process" in lines[0], err
    assert str(out) in lines[0], err
