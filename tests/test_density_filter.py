"""The density filters (docs/equations.md, "Density filters"): the compiled Shepard,
hydrostatic Shepard and MLS filters against a brute-force numpy implementation, for
every kernel and both boundary models, on a disordered block of water next to a wall;
the property that sets MLS apart: a density field linear in x and z comes back
unchanged (first-order consistency), at the free surface and the walls too, where
Shepard's zeroth-order sum does not; and the one that sets the hydrostatic Shepard
apart: a hydrostatic density field comes back unchanged."""
import numpy as np
import pytest

from sphflume import layout as L
from sphflume.core import Simulation
from sphflume.scene import build_scene

from conftest import make_case
from sph_reference import density_filter as reference_filter


def block(kernel: str, bc: str, method: str, seed: int = 0, jitter: float = 0.2) -> Simulation:
    case = make_case(tank={"length": 0.3, "height": 0.3},
                     water=[{"x": 0.0, "z": 0.0, "width": 0.2, "height": 0.16}],
                     physics={"kernel": kernel, "density_filter": method}, boundary={"model": bc})
    sim = Simulation(build_scene(case))
    rng = np.random.default_rng(seed)
    f = sim.fluid
    n, dx = f.shape[0], case.resolution.dx
    f[:, L.FX] += rng.uniform(-jitter, jitter, n) * dx
    f[:, L.FZ] += rng.uniform(-jitter, jitter, n) * dx
    f[:, L.FRHO] *= 1 + rng.normal(0, 0.003, n)
    if bc == "dbc":
        sim.boundary[:, L.BRHO] *= 1 + np.abs(rng.normal(0, 0.003, sim.boundary.shape[0]))
    return sim


@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland"])
@pytest.mark.parametrize("bc", ["dbc", "repulsive"])
@pytest.mark.parametrize("method", ["shepard", "mls", "shepard_hydrostatic"])
def test_filter_equals_brute_force(kernel, bc, method):
    sim = block(kernel, bc, method)
    got = sim.filtered_density()
    want = reference_filter(sim.fluid_state(), sim.boundary_state(), sim.rp, kernel, bc, method)
    # round-off only: sums of ~40 terms of O(rho0), and (MLS) a 3x3 solve by cofactors
    # against numpy's LU; 1e-10 relative is many orders above double-precision round-off
    # and many below any formula error (a wrong term moves rho by > 1e-4)
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=0)


@pytest.mark.parametrize("bc", ["dbc", "repulsive"])
def test_mls_keeps_a_linear_density_field(bc):
    sim = block("wendland", bc, "mls", jitter=0.2)
    f = sim.fluid
    # rho = rho0 (1 + 0.01 x/L + 0.02 z/L) on fluid and (DBC) boundary particles alike
    lin = lambda x, z: 1000.0 * (1 + 0.01 * x / 0.3 + 0.02 * z / 0.3)
    f[:, L.FRHO] = lin(f[:, L.FX], f[:, L.FZ])
    sim.boundary[:, L.BRHO] = lin(sim.boundary[:, L.BX], sim.boundary[:, L.BZ])
    exact = lin(f[:, L.FX], f[:, L.FZ])
    mls = sim.filtered_density()
    # exact to round-off where the moment matrix is regular (every particle here: a
    # full block, ~25 neighbours even at a corner); 1e-9 relative covers the cofactor solve
    np.testing.assert_allclose(mls, exact, rtol=1e-9)
    # Shepard (the same state, the zeroth-order filter) is off by a first-order error at
    # the free surface and the walls: the sum is one-sided there. Its worst error is of
    # order h |grad rho| / rho (measured 7.9e-4 with DBC, 8.9e-4 with repulsive walls);
    # require > 1e-4, so the test shows the difference the first-order filter makes
    shepard = reference_filter(sim.fluid_state(), sim.boundary_state(), sim.rp, "wendland", bc, "shepard")
    assert np.max(np.abs(shepard / exact - 1)) > 1e-4


@pytest.mark.parametrize("bc", ["dbc", "repulsive"])
def test_hydrostatic_shepard_keeps_a_hydrostatic_field(bc):
    sim = block("wendland", bc, "shepard_hydrostatic", jitter=0.2)
    f, rp = sim.fluid, sim.rp
    # rho linear in depth with the filter's own gradient rho0 |g| / c0^2 (the linearised
    # Tait column), on fluid and (DBC) wall particles alike
    slope = rp[L.R_RHO0] * abs(rp[L.R_GZ]) / rp[L.R_C0] ** 2
    column = lambda z: rp[L.R_RHO0] + slope * (0.16 - z)
    f[:, L.FRHO] = column(f[:, L.FZ])
    sim.boundary[:, L.BRHO] = column(sim.boundary[:, L.BZ])
    exact = column(f[:, L.FZ])
    # exact up to round-off for any neighbour set (each carried rho_b equals rho_a);
    # 1e-12 relative is round-off in sums of ~40 terms of O(rho0)
    np.testing.assert_allclose(sim.filtered_density(), exact, rtol=1e-12)
    # the plain filter, on the same state, lifts the top row's density: its one-sided
    # average takes in the denser water below (of order h |grad rho|: slope 0.6 kg/m^3
    # per cm here); require the effect to be at least 1e-6 relative, a hundred times
    # round-off, so the test shows what the correction removes
    top = f[:, L.FZ] > f[:, L.FZ].max() - 0.5 * rp[L.R_DX]
    shepard = reference_filter(sim.fluid_state(), sim.boundary_state(), rp, "wendland", bc, "shepard")
    assert np.min(shepard[top] / exact[top] - 1) > 1e-6


def test_mls_falls_back_to_shepard_for_a_lone_particle():
    # a particle with no neighbour but itself: A is singular (rank 1); the filter
    # returns its own density (the Shepard value) rather than a division by zero
    sim = block("wendland", "repulsive", "mls")
    f = sim.fluid
    f[0, L.FX], f[0, L.FZ] = 0.27, 0.28   # far from the block and the walls
    rho = sim.filtered_density()
    assert rho[0] == pytest.approx(f[0, L.FRHO], rel=1e-12)
    assert np.all(np.isfinite(rho))


def test_filter_choice_reaches_the_stepper():
    # one filtered step differs between Shepard and MLS, and "none" equals a period of 0
    def step(method, every=1):
        case = make_case(tank={"length": 0.3, "height": 0.3}, water=[{"width": 0.2, "height": 0.16}],
                         physics={"density_filter": method, "shepard_every": every})
        sim = Simulation(build_scene(case))
        sim.fluid[:, L.FRHO] *= 1 + np.random.default_rng(1).normal(0, 0.003, sim.fluid.shape[0])
        for _ in range(3):
            sim.advance(sim.t + 1e-4)
        return sim.fluid_state()[:, L.FRHO].copy()
    shep, mls, none, zero = step("shepard"), step("mls"), step("none"), step("shepard", 0)
    assert not np.array_equal(shep, mls)
    assert np.array_equal(none, zero)
