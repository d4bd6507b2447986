"""The fast part of the stability stress suite (the long part, 100 s of still
water and 30 wave periods of the breakwater, is benchmarks/stability.py), and
the guards: a run forced to blow up stops with a clear message and leaves a
readable file with every snapshot before the failure plus a checkpoint."""
import contextlib
import io

import h5py
import numpy as np
import pytest

from sphflume.cli import main
from sphflume.output import checkpoint_path
from sphflume.stress import stress_run

from conftest import ROOT

import sys
sys.path.insert(0, str(ROOT))
from benchmarks.stability import dam, drop  # noqa: E402

DX = 0.04   # a/25: coarse, so that the grid fits the suite's time budget


@pytest.mark.parametrize("shepard", [30, 0])
@pytest.mark.parametrize("model", ["dbc", "repulsive"])
@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland"])
def test_dam_break_grid_is_stable(kernel, model, shepard):
    # every kernel x boundary model x filter on/off: no stop, nobody through a wall,
    # peak speed under 3 sqrt(gH) (the front runs at 2), total energy never more than
    # 0.5% of the released potential energy above its start (issue 12's bound; measured:
    # DBC ~0.03%, Monaghan-Kos walls with pressure ghosts <= 0.005%; the paper's walls,
    # whose force depends on depth and approach speed, gain ~3.7%: benchmarks/RESULTS.md)
    r = stress_run(dam([f'physics.kernel="{kernel}"', f'boundary.model="{model}"',
                        f"physics.shepard_every={shepard}", "time.t_end=0.45"], DX), "grid")
    assert r.stable, r.reason
    assert r.energy_rise < 0.005, r.energy_rise


@pytest.mark.parametrize("override", ["time.cfl=0.5", "physics.coef_sound=5.0", "physics.coef_sound=30.0",
                                      'time.scheme="predictor_corrector"',
                                      'physics.density_filter="mls"', "boundary.dbc_update_every=15"])
def test_dam_break_extremes_are_stable(override):
    # the ends of the ranges (CFL up to 0.5, coef_sound 5 to 30), and the SPHysics
    # options (predictor-corrector, MLS filter, Hughes-Graham wall update): the energy bound
    # is the grid's DBC one
    r = stress_run(dam([override, "time.t_end=0.45"], DX), override)
    assert r.stable, r.reason
    assert r.energy_rise < 0.005, r.energy_rise


@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_dam_break_riemann_solver_is_stable_and_dissipative(model):
    # physics.viscosity = "riemann": no viscosity, the solver's limiter dissipates only where
    # pairs approach, so the total energy may only fall (the same 0.5% bound; measured: never
    # above its start at a/25 with either wall model), and the collapse runs as with the grid's
    r = stress_run(dam(['physics.viscosity="riemann"', f'boundary.model="{model}"', "time.t_end=0.45"], DX),
                   "riemann")
    assert r.stable, r.reason
    assert r.energy_rise < 0.005, r.energy_rise


@pytest.mark.slow
def test_box_dropped_onto_the_surface_settles():
    # a box falling 0.1 m onto still water: the run survives the impact, no fluid goes
    # through the walls, and after 2 s the box floats (heave speed small again)
    from sphflume import layout as L
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    case = drop([], dx=0.02, t_end=2.0)
    sim = Simulation(build_scene(case))
    z0 = sim.bodies[0, L.YZ]
    w_peak = 0.0
    while sim.t < 2.0 - 1e-12:
        rep = sim.advance(min(sim.t + 0.02, 2.0))
        assert not rep.failed, sim.failure_message(rep)
        w_peak = max(w_peak, abs(sim.bodies[0, L.YW]))
    # it fell: the free-fall speed at the surface is sqrt(2 g 0.1) = 1.4 m/s
    assert w_peak > 0.7
    assert sim.bodies[0, L.YZ] < z0 - 0.08
    assert abs(sim.bodies[0, L.YW]) < 0.1 * w_peak
    f = sim.fluid
    assert np.all(f[:, L.FZ] > -0.5 * case.resolution.dx)


def test_forced_blow_up_stops_clearly_and_keeps_the_file(tmp_path):
    # coef_sound = 1 makes the water 100 times too compressible: the column falls through
    # the bed. (A large CFL alone does not do it: above ~0.5 the skin limit sets dt.)
    out = tmp_path / "blow.h5"
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["run", str(ROOT / "cases" / "dam_break.toml"), "--dx", "0.04", "--cfl", "2.0",
                     "--t-end", "0.75", "--set", "physics.coef_sound=1.0", "--set", "output.snapshot_every=0.05",
                     "-o", str(out), "--no-progress"])
    msg = err.getvalue()
    assert code == 3, msg
    assert "simulation failed: too many particles left the domain" in msg
    assert "at t = " in msg and "particle" in msg and "Try:" in msg
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "failed"
        assert "left the domain" in f.attrs["message"]
        times = f["snapshots/time"][:]
        t_fail = float(msg.split("at t = ")[1].split(" s")[0])
        # every scheduled snapshot before the failure, then the last good state
        expected = np.arange(0.0, t_fail - 1e-9, 0.05)
        assert times.size == expected.size + 1
        np.testing.assert_allclose(times[:-1], expected, atol=1e-9)
        # the message prints t to 6 significant digits (rounded, so up to 5e-6 of t either way)
        assert times[-1] <= t_fail * (1.0 + 5e-6)
        assert np.all(np.isfinite(f["snapshots/x"][-1]))
    assert checkpoint_path(out).exists()


@pytest.mark.parametrize("override, field", [
    ("physics.coef_sound=2.0", "physics.coef_sound"), ("time.cfl=0.8", "time.cfl"),
    ('physics.kernel="gaussian"', "physics.kernel"),
    ('boundary.model="repulsive", boundary.pressure_ghosts=false', "boundary.pressure_ghosts")])
def test_validator_warns_outside_the_stable_range(override, field):
    # the combinations the stress suite found unstable or out of range give a warning naming the field
    from sphflume.case import load_case
    case = load_case(ROOT / "cases" / "dam_break.toml", override.split(", "))
    assert any(w.startswith(field) for w in case.warnings), case.warnings
    assert not load_case(ROOT / "cases" / "dam_break.toml").warnings
