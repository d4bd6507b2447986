"""Still water, 1 m deep, dx = 0.02 m, each boundary model, 2 s (the issue's case):
hydrostatic pressure (the mean over the last half second) within 3% below the top three layers, peak speed under
2% of sqrt(gH), no fluid particle outside the tank."""
import numpy as np
import pytest

from sphflume import layout as L
from sphflume.case import load_case
from sphflume.core import Simulation
from sphflume.diagnostics import layer_pressure_errors
from sphflume.scene import build_scene

from conftest import ROOT

H, DX, G = 1.0, 0.02, 9.81
MEAN_FROM = 1.5   # the layer pressures are averaged over 1.5-2 s (every 0.02 s)


def case_numerics(name: str) -> list[str]:
    """The numerics of cases/NAME.toml (walls, kernel, viscosity, XSPH, delta-SPH, density
    filter, h) as overrides, read from the case file, so that this test follows the case."""
    case = load_case(ROOT / "cases" / f"{name}.toml")
    ph, bd = case.physics, case.boundary
    return [f'boundary.model="{bd.model}"', f"boundary.k_perp={bd.k_perp}",
            f'physics.viscosity="{ph.viscosity}"', f"physics.nu={ph.nu}", f"physics.alpha={ph.alpha}",
            f"physics.xsph={ph.xsph}", f"physics.density_diffusion={ph.density_diffusion}",
            f"physics.shepard_every={ph.shepard_every}",
            f'physics.density_filter="{ph.density_filter}"', f'physics.kernel="{ph.kernel}"',
            f"resolution.coef_h={case.resolution.coef_h}"]


def run_still_water(model: str, extra: tuple[str, ...] = (), dx: float = DX):
    # "repulsive": Monaghan-Kos walls, ghost pressures interpolated (the default);
    # "repulsive_extrapolated": with boundary.ghost_pressure = "extrapolated";
    # "paper": the paper case's numerics; "wave_case": the breakwater case's (case_numerics)
    if model == "paper":
        over = case_numerics("floating_breakwater_paper")
    elif model == "wave_case":
        over = case_numerics("floating_breakwater")
    else:
        over = [f'boundary.model="{model.split("_")[0]}"']
    if model.endswith("_extrapolated"):
        over.append('boundary.ghost_pressure="extrapolated"')
    case = load_case(ROOT / "cases" / "still_water.toml", over + list(extra) + [f"resolution.dx={dx}"])
    sim = Simulation(build_scene(case))
    peak = 0.0
    layers = (np.arange(int(round(H / dx))) + 0.5) * dx
    samples = []
    while sim.t < 2.0:
        rep = sim.advance(min(sim.t + 0.02, 2.0))
        assert not rep.failed, sim.failure_message(rep)
        f = sim.fluid
        peak = max(peak, float(np.hypot(f[:, L.FU], f[:, L.FW]).max()))
        if sim.t >= MEAN_FROM - 1e-9:
            fs = sim.fluid_state()
            samples.append(layer_pressure_errors(fs[:, L.FZ], sim.eos(fs[:, L.FRHO])[0], layers[:-3], H,
                                                 case.physics.rho0, G, dx))
    f = sim.fluid_state()
    # the layers' pressure errors averaged over the last half second: the column rings
    # acoustically (period 4H/c0 ~ 0.13 s), and a single instant's worst layer swings between
    # 2.3% and 9.6% for every wall model (benchmarks/RESULTS.md, session 8); hydrostatics is
    # the mean state
    errs = np.mean(samples, axis=0)
    return dict(errs=errs, peak=peak, x=f[:, L.FX], z=f[:, L.FZ], length=case.tank.length)


# Monaghan-Kos walls hold still water with their pressure ghosts (boundary.pressure_ghosts,
# the default): measured worst layer 2.3%, peak 0.027 m/s. The paper's walls without them
# (pressure_ghosts = false) do not: the kernel-truncated columns along the walls lack
# pressure support (worst layer 24%, peak 0.68 m/s; benchmarks/RESULTS.md, session 6).
# The older "extrapolated" ghost pressure (an option since session 9) holds it too (2.3%;
# `python -m benchmarks.wall_density layers`); it is left out here for the suite's time,
# and checked against the brute-force rates and for action = reaction instead.
MODELS = ["dbc", "repulsive"]
# The paper's numerics (cases/floating_breakwater_paper.toml: Monaghan-Kos walls with their
# ghosts, laminar viscosity nu = 1e-6, XSPH 0.5, Shepard every 30) and "wave_case" (the
# numerics of every wave and body case, read from cases/floating_breakwater.toml, instead
# of still_water.toml's SPHysics-like alpha = 0.1) are weakly damped: whether the square
# start lattice stays put then depends on h. At the default h = 1.98 dx (coef_h = 1.4) both
# hold it; at h = 1.56-1.70 dx (coef_h 1.1-1.2, the default until session 13) the lattice
# rearranges (peak 2.4-5.4% of sqrt(gH)), and with laminar viscosity also at 1.84-1.91 dx
# (benchmarks.smoothing_length --wave-alpha / --paper-numerics / --wave-case, RESULTS
# sessions 13-14). Both read their numerics from their case files, so this test follows them.


@pytest.fixture(scope="module")
def still_runs():
    cache = {}

    def get(model):
        # ("riemann", wall model): the wall model with physics.viscosity = "riemann"
        if model not in cache:
            cache[model] = (run_still_water(model[1], ('physics.viscosity="riemann"',)) if isinstance(model, tuple)
                            else run_still_water(model))
        return cache[model]
    return get


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS + ["paper", "wave_case"])
def test_hydrostatic_pressure(still_runs, model):
    # 3% of rho0 g d, per layer, below the top three layers (the criterion), for the
    # layer pressures averaged over 1.5-2 s; measured 2.7% (dbc), 2.4% (repulsive,
    # interpolated ghost pressure)
    r = still_runs(model)
    worst = float(np.max(np.abs(r["errs"])))
    assert worst < 0.03, f"{model}: worst layer pressure error {worst:.3f} of rho0 g d (bound 0.03)"


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS + ["paper", "wave_case"])
def test_peak_speed_small(still_runs, model):
    # peak speed over the 2 s under 2% of sqrt(gH) (the criterion)
    r = still_runs(model)
    bound = 0.02 * np.sqrt(G * H)
    assert r["peak"] < bound, f"{model}: peak speed {r['peak']:.3f} m/s (bound {bound:.3f})"


# The Riemann solver (physics.viscosity = "riemann": no viscosity; its limiter dissipates in
# proportion to the approach speed squared, so the column's acoustic ringing from the start is
# hardly damped) on still_water.toml otherwise; a validation run (about 50 s each on one core).
RIEMANN_DBC_LAYER = pytest.mark.xfail(strict=True, reason="Riemann solver, DBC: the layer four rows below "
                                      "the surface reads 3.6% of rho0 g d off hydrostatic (measured; bound 3%; "
                                      "alpha = 0.1: 2.2%; Monaghan-Kos walls with the solver and their hydrostatic filter: 2.97%)")


@pytest.mark.validation
@pytest.mark.parametrize("model", [pytest.param("dbc", marks=RIEMANN_DBC_LAYER), "repulsive"])
def test_riemann_solver_hydrostatic_pressure(still_runs, model):
    r = still_runs(("riemann", model))
    worst = float(np.max(np.abs(r["errs"])))
    assert worst < 0.03, f"riemann, {model}: worst layer pressure error {worst:.4f} of rho0 g d (bound 0.03)"


@pytest.mark.validation
@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_riemann_solver_peak_speed_small(still_runs, model):
    # measured 0.019 m/s (dbc), 0.016 m/s (repulsive, session 25): 0.6% / 0.5% of sqrt(gH)
    r = still_runs(("riemann", model))
    bound = 0.02 * np.sqrt(G * H)
    assert r["peak"] < bound, f"riemann, {model}: peak speed {r['peak']:.3f} m/s (bound {bound:.3f})"


@pytest.mark.slow
@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_no_particle_leaves_tank(still_runs, model):
    # the wall particle lines (first DBC layer, repulsive wall) are dx/2 outside the faces
    r = still_runs(model)
    half = 0.5 * DX
    assert r["x"].min() > -half and r["x"].max() < r["length"] + half and r["z"].min() > -half, model
