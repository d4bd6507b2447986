"""Parameter sweeps on a 2-worker Dask LocalCluster (sphflume sweep), on the coarse dam
break (a/20, 0.1 s: seconds per case): the summary against each case run on its own by
`sphflume run` (the same numerics and one OpenMP thread each, so the front position at
the end must agree bit for bit), a case forced to fail (its dt limit above its dt)
reported while the others complete, a sweep killed mid-way and rerun giving the same
summary, Ctrl-C stopping the runs with checkpoints from which a rerun finishes bit for
bit, and a bad --vary value refused before anything starts."""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import pytest

from sphflume.cli import main

from conftest import ROOT

CASE = str(ROOT / "cases" / "dam_break.toml")
BASE = ["--dx", "0.05", "--t-end", "0.1"]
ENV = dict(os.environ, OMP_NUM_THREADS="1")


def sweep_cmd(outdir: Path, *vary: str) -> list[str]:
    return [sys.executable, "-m", "sphflume", "sweep", CASE, *BASE, *[a for v in vary for a in ("--vary", v)],
            "-o", str(outdir), "--workers", "2", "--threads", "1"]


def read_summary(outdir: Path) -> list[dict]:
    with open(outdir / "summary.csv") as fh:
        return list(csv.DictReader(fh))


def front_x_end(run_file: Path) -> float:
    with h5py.File(run_file) as f:
        return float(f["series/front_x"][-1])


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    res = subprocess.run(sweep_cmd(out, "physics.alpha=0.1,0.3", "time.dt_min_fraction=0.001,0.99"), env=ENV,
                         capture_output=True, text=True, timeout=600)
    return out, res


def test_summary_equals_each_case_run_alone(swept, tmp_path):
    out, res = swept
    rows = read_summary(out)
    assert [r["index"] for r in rows] == ["0", "1", "2", "3"]
    for r in rows:
        values = json.loads(r["values"])
        if values["time.dt_min_fraction"] != "0.001":
            continue
        alone = tmp_path / f"alone_{r['index']}.h5"
        cmd = [sys.executable, "-m", "sphflume", "run", CASE, *BASE, "--no-progress", "-o", str(alone),
               *[a for k, v in values.items() for a in ("--set", f"{k}={v}")]]
        subprocess.run(cmd, env=ENV, check=True, capture_output=True)
        assert r["status"] == "completed"
        assert float(r["front_x_end"]) == front_x_end(alone)            # bit for bit: same numerics, 1 thread
        assert float(r["front_x_end"]) == front_x_end(Path(r["run_file"]))
    with h5py.File(out / "summary.h5") as f:   # the same table in HDF5
        assert list(f["name"].asstr()[()]) == [r["name"] for r in rows]
        assert list(f["status"].asstr()[()]) == [r["status"] for r in rows]


def test_forced_failure_is_reported_and_the_rest_complete(swept):
    out, res = swept
    assert res.returncode == 3, res.stderr   # some case failed
    rows = read_summary(out)
    failed = [r for r in rows if r["status"] == "failed"]
    assert len(failed) == 2 and all(json.loads(r["values"])["time.dt_min_fraction"] == "0.99" for r in failed)
    assert all("time step collapsed" in r["message"] for r in failed)
    assert sum(r["status"] == "completed" for r in rows) == 2


def test_killed_sweep_rerun_gives_the_same_summary(swept, tmp_path):
    out_ref, _ = swept
    out = tmp_path / "killed"
    proc = subprocess.Popen(sweep_cmd(out, "physics.alpha=0.1,0.3", "time.dt_min_fraction=0.001,0.99"), env=ENV,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None and not list(out.glob("*.h5")):
        time.sleep(0.05)
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGKILL)   # the driver and its Dask workers
    proc.wait()
    assert not (out / "summary.csv").exists()
    res = subprocess.run(sweep_cmd(out, "physics.alpha=0.1,0.3", "time.dt_min_fraction=0.001,0.99"), env=ENV,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 3, res.stderr
    a, b = read_summary(out_ref), read_summary(out)
    for ra, rb in zip(a, b):
        for key in ("index", "name", "status", "values", "front_x_end"):
            assert ra[key] == rb[key], (key, ra[key], rb[key])


def test_ctrl_c_stops_the_runs_with_checkpoints_and_a_rerun_resumes_them(tmp_path):
    # Ctrl-C in a terminal sends SIGINT to the whole process group: the driver and its Dask
    # workers. The runs (3 s of dam break, several seconds of wall each) must stop at a
    # record with a checkpoint, the sweep exit 130 with one line and no summary, and a rerun
    # must finish each run as if it had never stopped: the front at the end equal bit for
    # bit to the same case run alone (same numerics, one thread).
    out = tmp_path / "ctrl_c"
    base = ["--dx", "0.05", "--t-end", "3"]
    cmd = [sys.executable, "-m", "sphflume", "sweep", CASE, *base, "--vary", "physics.alpha=0.3,0.5",
           "-o", str(out), "--workers", "2", "--threads", "1"]
    proc = subprocess.Popen(cmd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, restore_signals=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None and len(list(out.glob("dam_break_*.h5"))) < 2:
        time.sleep(0.05)
    time.sleep(1.0)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGINT, err
    assert "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith("stopped: sweep stopped by SIGINT"), err
    assert not (out / "summary.csv").exists() and not (out / ".sweep_stop").exists()
    runs = sorted(out.glob("dam_break_*.h5"))
    assert len(runs) == 2
    for run in runs:
        with h5py.File(run) as f:
            assert f.attrs["status"] == "interrupted", (run, f.attrs["status"])
            assert 0.0 < float(f["series/time"][-1]) < 3.0
        assert Path(f"{run}.checkpoint").exists()
    res = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    rows = read_summary(out)
    assert [r["status"] for r in rows] == ["completed", "completed"]
    alone = tmp_path / "alone.h5"
    subprocess.run([sys.executable, "-m", "sphflume", "run", CASE, *base, "--no-progress", "-o", str(alone),
                    "--set", "physics.alpha=0.5"], env=ENV, check=True, capture_output=True)
    assert float(rows[1]["front_x_end"]) == front_x_end(alone)


@pytest.mark.parametrize("vary,names", [
    ("physics.alpha=0.1,-5", "physics.alpha"),
    ("physics.no_such=1,2", "physics.no_such"),
    ("physics.alpha=0.1:0.3:x", "--vary"),
    ("physics.alpha", "--vary"),
    ("physics.kernel=wendland,spline", "physics.kernel"),
])
def test_bad_vary_exits_2_with_nothing_started(tmp_path, capsys, vary, names):
    out = tmp_path / "never"
    code = main(["sweep", CASE, *BASE, "--vary", vary, "-o", str(out)])
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("warning: ")]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("error: ") and names in lines[0], err
    assert not out.exists()


def test_response_curves_one_line_per_body_variant(tmp_path):
    # summary rows of a 2 x 2 sweep (period x corner radius): two lines of two points; rows
    # without a body (a dam break) give no figure
    from sphflume.plots import plot_response_curves
    rows = [dict(status="completed", values=json.dumps({"wavemaker.period": T, "body[0].corner_radius": r}),
                 heave_height=0.04, rao_incident=1.0 / T, rao_target=0.9, transmission=0.5, reflection=0.3,
                 wave_period=T, body_width_over_L=0.24 / (1.56 * T * T))
            for T in (0.8, 1.2) for r in (0, 0.02)]
    rows.append(dict(status="failed", values="{}", heave_height=""))
    out = tmp_path / "curves.png"
    assert plot_response_curves(rows, out) == {"body[0].corner_radius = 0": 2, "body[0].corner_radius = 0.02": 2}
    assert out.stat().st_size > 10_000
    assert plot_response_curves([dict(status="completed", values="{}", heave_height="")], tmp_path / "no.png") is None
    assert not (tmp_path / "no.png").exists()
