"""Fixed polygonal obstacles ([[obstacle]] points): SPHysics's rectangle and trapezoid
obstacles on the bed or the beach (its case 7). The scene against the polygon written out
here (no water inside or within dx/2 of it, the wall particles where each wall model puts
them), the validator's refusals, and still water over an obstacle against the same tank
without it."""
import numpy as np
import pytest

from sphflume import layout as L
from sphflume.case import case_from_dict
from sphflume.core import Simulation
from sphflume.errors import CaseError
from sphflume.geometry import polygon_contains, segments_distance
from sphflume.scene import build_scene

from conftest import base_case_dict, make_case

DX = 0.02
TRAPEZOID = [[0.3, 0.0], [0.4, 0.12], [0.5, 0.12], [0.6, 0.0]]   # on the bed, counter-clockwise


def tank_with(obstacles, model="dbc", **sections):
    return make_case(tank={"length": 1.0, "height": 0.4}, water=[{"width": 1.0, "height": 0.2}],
                     obstacle=[{"points": p} for p in obstacles], boundary={"model": model},
                     resolution={"dx": DX}, **sections)


def lattice(case):
    X, Z = np.meshgrid((np.arange(round(case.tank.length / DX)) + 0.5) * DX,
                       (np.arange(round(case.tank.height / DX)) + 0.5) * DX)
    return X.ravel(), Z.ravel()


@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_no_water_in_or_next_to_the_obstacle(model):
    case = tank_with([TRAPEZOID], model)
    f = build_scene(case).fluid
    poly = np.array(TRAPEZOID)
    x, z = f[:, L.FX], f[:, L.FZ]
    assert not polygon_contains(x, z, poly).any()
    assert segments_distance(x, z, poly, np.roll(poly, -1, axis=0)).min() >= 0.5 * DX * (1 - 1e-9)
    # every other lattice point of the water block is still filled
    X, Z = lattice(case)
    water = Z < 0.2
    clear = ~polygon_contains(X, Z, poly) & (segments_distance(X, Z, poly, np.roll(poly, -1, axis=0)) >= 0.5 * DX * (1 - 1e-9))
    assert len(f) == int((water & clear).sum())


def test_dbc_obstacle_particles_fill_the_lattice_the_water_leaves():
    # the lattice points of the block the water does not take, within `layers` spacings of
    # the three exposed edges (the base lies on the bed), are the obstacle's wall particles
    case = tank_with([TRAPEZOID], "dbc")
    b = build_scene(case).boundary
    poly = np.array(TRAPEZOID)
    mine = b[(b[:, L.BZ] > 0) & (b[:, L.BX] > 0) & (b[:, L.BX] < 1.0)]   # not the tank's own walls
    X, Z = lattice(case)
    edges_a, edges_b = poly[:3], poly[1:4]      # left face, top, right face
    solid = polygon_contains(X, Z, poly) | (segments_distance(X, Z, poly, np.roll(poly, -1, axis=0)) < 0.5 * DX * (1 - 1e-9))
    expect = solid & (segments_distance(X, Z, edges_a, edges_b) <= case.boundary.layers * DX)
    got = {(round(x / DX, 6), round(z / DX, 6)) for x, z in mine[:, [L.BX, L.BZ]]}
    want = {(round(x / DX, 6), round(z / DX, 6)) for x, z in zip(X[expect], Z[expect])}
    assert got == want
    # hydrostatic density at their depth, as every DBC wall particle starts
    assert np.all(mine[:, L.BRHO] >= case.physics.rho0)


def test_repulsive_obstacle_walls_sit_inside_each_exposed_edge():
    case = tank_with([TRAPEZOID], "repulsive")
    sc = build_scene(case)
    b = sc.boundary[(sc.boundary_kind == L.KIND_WALL) & (sc.boundary[:, L.BZ] > 0) & (sc.boundary[:, L.BX] > 0.25)
                    & (sc.boundary[:, L.BX] < 0.65)]
    poly = np.array(TRAPEZOID)
    n = b[:, [L.BNX, L.BNZ]]
    np.testing.assert_allclose(np.hypot(n[:, 0], n[:, 1]), 1.0, rtol=1e-12)
    # dx/2 inside the outline, and a step of one spacing along the normal leaves the solid
    assert np.all(polygon_contains(b[:, L.BX], b[:, L.BZ], poly))
    np.testing.assert_allclose(segments_distance(b[:, L.BX], b[:, L.BZ], poly[:3], poly[1:4]), 0.5 * DX, atol=1e-9)
    assert not polygon_contains(b[:, L.BX] + DX * n[:, 0], b[:, L.BZ] + DX * n[:, 1], poly).any()
    # three faces: the slopes' normals and the top's, none along the base on the bed
    faces = {tuple(np.round(v, 6)) for v in n}
    s = np.hypot(0.1, 0.12)
    assert faces == {(round(-0.12 / s, 6), round(0.1 / s, 6)), (0.0, 1.0), (round(0.12 / s, 6), round(0.1 / s, 6))}
    # the pressure ghosts (the default) are ghosts
    assert np.any(sc.boundary_kind == L.KIND_GHOST)


@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_obstacle_on_a_beach_adds_no_particle_twice(model):
    # SPHysics's case 7 in small: a trapezoid whose base lies on a 1:5 beach
    s = 0.2
    raw = base_case_dict(tank={"length": 2.0, "height": 0.5}, water=[{"width": 2.0, "height": 0.24}],
                         absorber={"type": "beach", "slope": s, "toe": 0.4},
                         boundary={"model": model}, resolution={"dx": DX})
    x0, x1 = 1.0, 1.3
    raw["obstacle"] = [{"points": [[x0, s * (x0 - 0.4)], [1.1, 0.22], [1.2, 0.22], [x1, s * (x1 - 0.4)]]}]
    sc = build_scene(case_from_dict(raw))
    b = sc.boundary
    keys = np.round(b[:, [L.BX, L.BZ]] / DX, 6)
    # within each kind (a Monaghan-Kos wall particle and a pressure ghost may share a place)
    for kind in (L.KIND_WALL, L.KIND_GHOST):
        if np.any(sc.boundary_kind == kind):
            _, counts = np.unique(keys[sc.boundary_kind == kind], axis=0, return_counts=True)
            assert counts.max() == 1, kind
    if model == "repulsive":   # the base lies on the beach: no wall row of the obstacle along it
        walls = b[(sc.boundary_kind == L.KIND_WALL) & (b[:, L.BX] > x0) & (b[:, L.BX] < x1)]
        along_beach = np.isclose(walls[:, L.BNX] / walls[:, L.BNZ], -s, atol=1e-9)
        # the beach's own row runs under the obstacle; the obstacle's faces add the rest
        assert along_beach.sum() <= (x1 - x0) / (case_from_dict(raw).boundary.spacing * DX) + 2


@pytest.mark.parametrize("points, fragment", [
    ([[0.3, 0.0], [0.4, 0.1]], "three or more points"),
    ([[0.3, 0.0], [0.4, 0.1], [1.2, 0.0]], "outside the tank"),
    ([[0.3, 0.0], [0.5, 0.1], [0.5, 0.0], [0.3, 0.1]], "crosses itself"),
    ([[0.3, 0.0], [0.31, 0.1], [0.32, 0.0]], "too coarse"),
    ([[0.3, 0.0], [0.4, "high"], [0.5, 0.0]], "three or more points"),
])
def test_bad_obstacle_is_refused_naming_it(points, fragment):
    with pytest.raises(CaseError, match=fragment) as err:
        tank_with([points])
    assert "obstacle[0].points" in str(err.value) or "resolution.dx" in str(err.value)


def test_obstacle_must_clear_the_paddle_and_the_bodies():
    with pytest.raises(CaseError, match=r"obstacle\[0\]\.points: the obstacle reaches x = 0.01"):
        tank_with([[[0.01, 0.0], [0.1, 0.1], [0.2, 0.0]]], wavemaker={"type": "piston", "height": 0.02, "period": 1.0})
    body = [{"name": "box", "x": 0.45, "width": 0.2, "height": 0.1, "draft": 0.05, "density": 500.0}]
    with pytest.raises(CaseError, match="overlaps or touches body 'box'"):
        tank_with([[[0.3, 0.0], [0.4, 0.14], [0.5, 0.14], [0.6, 0.0]]], body=body)


def test_gauge_near_an_obstacle_at_the_surface_is_warned():
    # a block that reaches through the surface cuts a gauge's kernel line; one deep below does not
    emerged = [[0.4, 0.0], [0.4, 0.3], [0.5, 0.3], [0.5, 0.0]]
    case = tank_with([emerged], gauge=[{"name": "near", "x": 0.55}, {"name": "far", "x": 0.8}])
    msgs = [w for w in case.warnings if w.startswith("gauge[")]
    assert len(msgs) == 1 and "'near'" in msgs[0] and "obstacle[0]" in msgs[0], msgs
    deep = [[0.4, 0.0], [0.4, 0.05], [0.5, 0.05], [0.5, 0.0]]
    assert not [w for w in tank_with([deep], gauge=[{"name": "near", "x": 0.55}]).warnings if w.startswith("gauge[")]


def test_obstacle_round_trips_through_toml():
    import tomllib
    case = tank_with([TRAPEZOID])
    again = case_from_dict(tomllib.loads(case.to_toml()))
    assert again.obstacles == case.obstacles


@pytest.mark.slow
@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_still_water_over_an_obstacle_adds_no_motion(model):
    """1 s of still water 0.2 m deep over the trapezoid (its top 8 cm under the surface):
    the peak speed no more than 1.2 times that of the same tank without the obstacle, and no
    particle inside it. The peak in both is the start lattice settling; an obstacle whose
    walls pushed or leaked would add its own. Measured (2 s, session 19): DBC 0.0262 against
    0.0266 m/s, Monaghan-Kos 0.0439 against 0.0501 m/s; 1.2 leaves room for the peak's
    sample-to-sample spread (it is the largest speed of one particle at one of 20 instants)."""
    poly = np.array(TRAPEZOID)
    peaks = []
    for obstacles in ([TRAPEZOID], []):
        sim = Simulation(build_scene(tank_with(obstacles, model)))
        peak = 0.0
        while sim.t < 1.0:
            rep = sim.advance(min(sim.t + 0.05, 1.0))
            assert not rep.failed, sim.failure_message(rep)
            f = sim.fluid
            peak = max(peak, float(np.hypot(f[:, L.FU], f[:, L.FW]).max()))
            if obstacles:
                assert not polygon_contains(f[:, L.FX], f[:, L.FZ], poly).any(), sim.t
        peaks.append(peak)
    assert peaks[0] <= 1.2 * peaks[1], f"{model}: peak {peaks[0]:.4f} m/s with the obstacle, {peaks[1]:.4f} without"
