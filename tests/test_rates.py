"""The compiled pair loops against a brute-force numpy implementation of the same
equations, for every kernel x viscosity x boundary model x density diffusion, and
both loop variants (with the XSPH sums, used at step n, and without, used at n+1/2),
on a disordered block of water with random velocities and densities next to a wall."""
import numpy as np
import pytest

from sphflume import layout as L
from sphflume.core import Simulation
from sphflume.scene import build_scene

from conftest import make_case
from sph_reference import rates as reference_rates


def disordered_simulation(kernel, viscosity, bc, delta=0.0, kgc=False, seed=0, ghost_pressure="extrapolated"):
    case = make_case(tank={"length": 0.3, "height": 0.3},
                     water=[{"x": 0.0, "z": 0.0, "width": 0.2, "height": 0.16}],
                     physics={"kernel": kernel, "viscosity": viscosity, "nu": 1e-3, "density_diffusion": delta,
                              "kernel_correction": kgc},
                     boundary={"model": bc, "wall_viscosity": 0.01, "ghost_pressure": ghost_pressure})
    sim = Simulation(build_scene(case))
    rng = np.random.default_rng(seed)
    f = sim.fluid
    n = f.shape[0]
    dx = case.resolution.dx
    f[:, L.FX] += rng.uniform(-0.2, 0.2, n) * dx
    f[:, L.FZ] += rng.uniform(-0.2, 0.2, n) * dx
    f[:, L.FU] = rng.normal(0, 0.3, n)
    f[:, L.FW] = rng.normal(0, 0.3, n)
    f[:, L.FRHO] *= 1 + rng.normal(0, 0.003, n)
    if bc == "dbc":
        sim.boundary[:, L.BRHO] *= 1 + np.abs(rng.normal(0, 0.003, sim.boundary.shape[0]))
    return sim


@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland", "quadratic"])
@pytest.mark.parametrize("viscosity", ["artificial", "laminar"])
@pytest.mark.parametrize("bc", ["dbc", "repulsive"])
@pytest.mark.parametrize("delta", [0.0, 0.1])
@pytest.mark.parametrize("xsph", [True, False], ids=["xsph", "no_xsph"])
def test_rates_equal_brute_force(kernel, viscosity, bc, delta, xsph):
    sim = disordered_simulation(kernel, viscosity, bc, delta)
    _compare(sim, kernel, viscosity, bc, xsph)


@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland", "quadratic"])
@pytest.mark.parametrize("bc", ["dbc", "repulsive"])
@pytest.mark.parametrize("xsph", [True, False], ids=["xsph", "no_xsph"])
def test_riemann_rates_equal_brute_force(kernel, bc, xsph):
    # the Riemann solver's loops (no delta-SPH: the validator refuses it with them) against
    # sph_reference.riemann_pair, which builds v* and P* from vectors along e, not from the
    # loops' scalar shortcut; the extrapolated pressure ghosts with repulsive walls
    sim = disordered_simulation(kernel, "riemann", bc)
    _compare(sim, kernel, "riemann", bc, xsph)


@pytest.mark.parametrize("kernel", ["cubic", "wendland"])
@pytest.mark.parametrize("ghosts", ["interpolated", "kgc"])
def test_riemann_ghost_and_corrected_rates_equal_brute_force(kernel, ghosts):
    sim = disordered_simulation(kernel, "riemann", "repulsive", kgc=ghosts == "kgc",
                                ghost_pressure="interpolated" if ghosts == "interpolated" else "extrapolated")
    _compare(sim, kernel, "riemann", "repulsive", True)


@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland", "quadratic"])
@pytest.mark.parametrize("viscosity", ["artificial", "laminar"])
@pytest.mark.parametrize("xsph", [True, False], ids=["xsph", "no_xsph"])
def test_interpolated_ghost_pressure_rates_equal_brute_force(kernel, viscosity, xsph):
    # boundary.ghost_pressure = "interpolated": one pressure per ghost from the fluid around it
    sim = disordered_simulation(kernel, viscosity, "repulsive", ghost_pressure="interpolated")
    assert sim.ip[L.I_WALL_GHOSTS] == 2
    _compare(sim, kernel, viscosity, "repulsive", xsph)


@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland", "quadratic"])
@pytest.mark.parametrize("delta", [0.0, 0.1])
@pytest.mark.parametrize("xsph", [True, False], ids=["xsph", "no_xsph"])
def test_corrected_gradient_rates_equal_brute_force(kernel, delta, xsph):
    sim = disordered_simulation(kernel, "laminar", "repulsive", delta, kgc=True)
    _compare(sim, kernel, "laminar", "repulsive", xsph)


def _compare(sim, kernel, viscosity, bc, xsph=True):
    got = sim.rates(xsph=xsph)
    want = reference_rates(sim.fluid_state(), sim.boundary_state(), sim.rp, sim.ip, kernel, viscosity, bc)
    if not xsph:
        # the variant without XSPH leaves its sums at zero and must agree on everything else
        assert not got["xsph_x"].any() and not got["xsph_z"].any()
        assert np.abs(want["xsph_x"]).max() > 0  # (the random velocities give XSPH sums that would show)
    keys = ("ax", "az", "drho", "drho_boundary") + (("xsph_x", "xsph_z") if xsph else ())
    # Same sums in another order: agreement to ~1e-12 of each field's magnitude.
    for key in keys:
        scale = max(np.abs(want[key]).max(), 1e-30)
        np.testing.assert_allclose(got[key], want[key], atol=1e-10 * scale, err_msg=key)


@pytest.mark.parametrize("kernel", ["cubic", "wendland"])
@pytest.mark.parametrize("viscosity", ["artificial", "laminar", "riemann"])
def test_fluid_pair_forces_cancel(kernel, viscosity):
    # A disordered drop in mid-air, out of every wall's reach: the pair loop evaluates each
    # pair once and gives b the opposite share, so the internal forces (pressure, viscosity)
    # and the XSPH corrections must sum to zero and the total force be the weight.
    # Tolerance 1e-10 of the summed magnitudes: round-off of ~40 pairs per particle.
    case = make_case(tank={"length": 1.0, "height": 1.0},
                     water=[{"x": 0.35, "z": 0.4, "width": 0.3, "height": 0.2}],
                     physics={"kernel": kernel, "viscosity": viscosity, "nu": 1e-3})
    sim = Simulation(build_scene(case))
    rng = np.random.default_rng(3)
    f = sim.fluid
    n = f.shape[0]
    f[:, L.FX] += rng.uniform(-0.2, 0.2, n) * case.resolution.dx
    f[:, L.FZ] += rng.uniform(-0.2, 0.2, n) * case.resolution.dx
    f[:, L.FU] = rng.normal(0, 0.3, n)
    f[:, L.FW] = rng.normal(0, 0.3, n)
    f[:, L.FRHO] *= 1 + rng.normal(0, 0.003, n)
    r = sim.rates()
    g = case.physics.gravity
    internal_z = r["az"] + g
    scale = np.abs(r["ax"]).sum() + np.abs(internal_z).sum()
    assert abs(r["ax"].sum()) < 1e-10 * scale
    assert abs(internal_z.sum()) < 1e-10 * scale
    assert abs(r["xsph_x"].sum()) + abs(r["xsph_z"].sum()) < 1e-10 * (np.abs(r["xsph_x"]).sum() + np.abs(r["xsph_z"]).sum())
    assert scale > g * n  # far from equilibrium (mean internal acceleration above g): not trivially zero
