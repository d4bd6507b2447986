"""Repulsive (Monaghan-Kos) wall: constant force along a straight wall, and the
reaction to penetration."""
import numpy as np

from sphflume import layout as L
from sphflume.core import Simulation
from sphflume.scene import build_scene

from conftest import make_case


def probe_force_along_floor(offsets_x, psi, spacing=0.5):
    """Acceleration (minus gravity) of lone fluid particles at height psi above the
    floor's wall line, at several x; other fluid is removed so only the wall acts.
    The paper's force (range 2h, no pressure ghosts)."""
    length = max(4.0, float(np.max(offsets_x)) + 0.5)   # the probes stay 0.5 m from the far corner
    case = make_case(tank={"length": length, "height": 0.5},
                     water=[{"x": 0.0, "z": 0.0, "width": length, "height": 0.4}],
                     boundary={"model": "repulsive", "spacing": spacing, "pressure_ghosts": False})
    scene = build_scene(case)
    floor = scene.boundary[np.isclose(scene.boundary[:, L.BNZ], 1.0)]
    z_line = floor[0, L.BZ]
    n = len(offsets_x)
    fluid = np.zeros((n, L.N_FLUID_COLS), order="F")
    fluid[:, L.FX] = offsets_x
    fluid[:, L.FZ] = z_line + psi
    fluid[:, L.FRHO] = case.physics.rho0  # p = 0: no pressure force between probes
    scene.fluid = fluid
    sim = Simulation(scene)
    r = sim.rates()
    return r["ax"] - sim.rp[L.R_GX], r["az"] - sim.rp[L.R_GZ], case


def test_force_constant_while_sliding_parallel_to_wall():
    # Probes 5 h apart (beyond the 2h reach: no mutual interaction) scan one wall spacing, away from the corners.
    case = make_case()
    db = 0.5 * case.resolution.dx
    xs = 0.5 + np.linspace(0.0, 1.0, 21) * db + np.arange(21) * 5 * case.h
    for psi_over_h in (0.5, 1.0, 1.5):
        ax, az, _ = probe_force_along_floor(xs, psi_over_h * case.h)
        assert np.all(az > 0)
        variation = (az.max() - az.min()) / az.mean()
        assert variation < 0.01, (psi_over_h, variation)
        assert np.max(np.abs(ax)) < 1e-9 * az.mean()


def test_force_grows_toward_the_wall_and_vanishes_beyond_2h():
    case = make_case()
    xs = np.array([1.0])
    forces = [probe_force_along_floor(xs, f * case.h)[1][0] for f in (0.2, 0.6, 1.2, 1.8, 2.05)]
    assert all(a > b for a, b in zip(forces[:-2], forces[1:-1]))
    assert forces[-1] == 0.0


def test_staggered_dbc_layout_is_two_offset_rows_outside_the_faces():
    # boundary.dbc_layout = "staggered" (SPHysics 2D's box): rows dx/2 and dx outside each
    # face, the outer one shifted by dx/2 along it; nothing inside the tank
    case = make_case(tank={"length": 0.4, "height": 0.3}, water=[{"width": 0.4, "height": 0.2}],
                     boundary={"dbc_layout": "staggered"})
    dx = case.resolution.dx
    b = build_scene(case).boundary
    x, z = b[:, L.BX], b[:, L.BZ]
    floor = (z < 0) & (x > 2 * dx) & (x < 0.4 - 2 * dx)
    assert sorted(set(np.round(z[floor] / dx, 9))) == [-1.0, -0.5]
    for depth, phase in ((-0.5, 0.5), (-1.0, 0.0)):          # x/dx mod 1 of each floor row
        row = floor & np.isclose(z, depth * dx)
        assert np.allclose(np.mod(x[row] / dx - phase + 0.5, 1.0), 0.5)
        assert np.allclose(np.diff(np.sort(x[row])), dx)
    left = (x < 0) & (z > 2 * dx)
    assert sorted(set(np.round(x[left] / dx, 9))) == [-1.0, -0.5]
    inside = (x > 0) & (x < 0.4) & (z > 0)
    assert not inside.any()


def test_dbc_update_every_n_steps_changes_wall_densities_only_on_those_steps():
    # boundary.dbc_update_every = N (Hughes & Graham 2010): the wall densities advance on
    # steps 0, N, 2N, ... and are left exactly as they are on the others; N = 1 is the
    # plain DBC (every step). A small dam break, one step per call.
    def wall_history(every: int, steps: int = 12):
        case = make_case(tank={"length": 0.4, "height": 0.4}, water=[{"width": 0.2, "height": 0.3}],
                         boundary={"dbc_update_every": every})
        sim = Simulation(build_scene(case))
        rho = [sim.boundary[:, L.BRHO].copy()]
        for _ in range(steps):
            sim.advance(1.0, max_steps=1)
            rho.append(sim.boundary[:, L.BRHO].copy())
        return [not np.array_equal(a, b) for a, b in zip(rho[:-1], rho[1:])]
    changed = wall_history(4)
    assert changed == [k % 4 == 0 for k in range(12)], changed
    assert all(wall_history(1))


def test_pressure_ghosts_fill_2h_behind_every_repulsive_wall():
    # tank walls and a beach: ghost points (db = 0) on the fluid lattice, none inside the
    # water, reaching at least 2h behind each wall line
    from sphflume.scene import beach_height
    case = make_case(tank={"length": 2.0, "height": 0.5}, water=[{"width": 2.0, "height": 0.3}],
                     boundary={"model": "repulsive"}, absorber={"type": "beach", "slope": 0.25})
    sc = build_scene(case)
    b, dx, h = sc.boundary, case.resolution.dx, case.h
    g = b[:, L.BDB] <= 0
    assert np.all(sc.boundary_kind[g] == L.KIND_GHOST) and not np.any(sc.boundary_kind[~g] == L.KIND_GHOST)
    x, z = b[g, L.BX], b[g, L.BZ]
    # (the water keeps half a spacing of clearance above the slope, as the ghosts may reach)
    inside = (x > 0) & (x < 2.0) & (z > 0) & (z > beach_height(case, x) + 0.5 * dx)
    assert not inside.any()
    assert z.min() <= -(2 * h - 0.5 * dx) and x.min() <= -(2 * h - 0.5 * dx)   # floor and left wall
    assert np.any((z > 0) & (z < beach_height(case, x) - (2 * h - dx)))       # under the slope
