"""Floating rigid bodies: mass properties against closed forms, rigid motion,
action and reaction between fluid and body, buoyancy against Archimedes, and
the degree-of-freedom constraints."""
import math

import numpy as np
import pytest

from sphflume import _core
from sphflume import layout as L
from sphflume.case import Body, load_case
from sphflume.core import Simulation
from sphflume.diagnostics import settled_draft
from sphflume.scene import archimedes_draft, body_particles, body_state_row, build_scene

from conftest import ROOT

BOX_CASE = ROOT / "cases" / "floating_box.toml"
# the settling runs of the buoyancy tests (also benchmarks/buoyancy.py)
BUOYANCY = ("water[0].height=0.3", "time.t_end=3.0")


def box_case(*overrides):
    return load_case(BOX_CASE, ["output.progress=false", *overrides])


# ---------------------------------------------------------------- geometry
def test_mass_properties_of_a_rectangle():
    # closed forms: m = rho w h, I = m (w^2 + h^2) / 12; the sampled integral is
    # good to O(1/n^2) with n = 600 samples a side, so 1e-5 relative is ample
    case = box_case()
    b = case.bodies[0]
    row = body_state_row(case, b)
    m = 500.0 * 0.2 * 0.1
    assert row[L.YMASS] == pytest.approx(m, rel=1e-12)
    assert row[L.YINERTIA] == pytest.approx(m * (0.2 ** 2 + 0.1 ** 2) / 12, rel=1e-5)
    assert (row[L.YSURGE], row[L.YHEAVE], row[L.YPITCH]) == (0.0, 1.0, 0.0)


def test_archimedes_draft_of_rounded_box():
    # a box of half the water's density floats at half its height (sharp corners,
    # by symmetry also with rounded ones); 300 kg/m^3 and sharp corners: 0.3 h.
    # Resolution of the sampled draft: height / 600.
    b = Body(name="b", x=0.5, width=0.2, height=0.1, density=500.0)
    assert archimedes_draft(b, 1000.0) == pytest.approx(0.05, abs=0.1 / 600)
    b = Body(name="b", x=0.5, width=0.2, height=0.1, density=500.0, corner_radius=0.03)
    assert archimedes_draft(b, 1000.0) == pytest.approx(0.05, abs=0.1 / 600)
    b = Body(name="b", x=0.5, width=0.2, height=0.1, density=300.0)
    assert archimedes_draft(b, 1000.0) == pytest.approx(0.03, abs=0.1 / 600)


@pytest.mark.parametrize("model", ["dbc", "repulsive"])
@pytest.mark.parametrize("radius", [0.0, 0.03])
def test_body_particles_lie_inside_the_outline(model, radius):
    # every body particle sits dx/2 (repulsive: exactly; DBC: at least) inside the outline,
    # and repulsive normals are unit vectors pointing out of the body; repulsive pressure
    # ghosts (db = 0) fill the body's lattice from dx/2 to 2h inside
    case = box_case(f'boundary.model="{model}"', f"body[0].corner_radius={radius}")
    b, dx = case.bodies[0], case.resolution.dx
    from sphflume.scene import box_distance
    rows = body_particles(case, b, 1)
    d = box_distance(rows[:, L.BX0], rows[:, L.BZ0], b)
    if model == "repulsive":
        ghost = rows[:, L.BDB] == 0
        assert ghost.any() and np.all(d[ghost] <= -0.45 * dx)
        assert np.all(d[ghost] >= -np.ceil(2 * case.h / dx) * dx - 1e-12)
        rows, d = rows[~ghost], d[~ghost]
        assert np.allclose(d, -0.5 * dx, atol=1e-12)
        n = rows[:, [L.BNX0, L.BNZ0]]
        assert np.allclose(np.hypot(n[:, 0], n[:, 1]), 1.0)
        # outward: moving along the normal increases the distance to the outline
        d2 = box_distance(rows[:, L.BX0] + 1e-4 * n[:, 0], rows[:, L.BZ0] + 1e-4 * n[:, 1], b)
        assert np.all(d2 > d)
    else:
        assert np.all(d <= -0.45 * dx) and np.all(d >= -case.boundary.layers * dx - 1e-12)
    assert np.all(rows[:, L.BMOVE] == 2.0)


def test_ballasted_body_mass_properties():
    # a centre of mass offset by d from the centroid: the state row's position is the
    # centroid plus d, the body-frame offsets are measured from it, and the default
    # inertia (uniform density about that point) is the parallel-axis value I_c + m |d|^2;
    # a given inertia is used as given (sampled integrals: 1e-5 relative, as above)
    d = (0.03, -0.02)
    case = box_case(f"body[0].centre_of_mass=[{d[0]}, {d[1]}]")
    b = case.bodies[0]
    row = body_state_row(case, b)
    m = 500.0 * 0.2 * 0.1
    assert (row[L.YX], row[L.YZ]) == pytest.approx((b.x + d[0], case.body_centre_z(b) + d[1]), abs=1e-15)
    assert row[L.YINERTIA] == pytest.approx(m * (0.2 ** 2 + 0.1 ** 2) / 12 + m * (d[0] ** 2 + d[1] ** 2), rel=1e-5)
    rows = body_particles(case, b, 1)
    centred = body_particles(box_case(), box_case().bodies[0], 1)
    assert np.allclose(rows[:, L.BX0], centred[:, L.BX0] - d[0]) and np.allclose(rows[:, L.BZ0], centred[:, L.BZ0] - d[1])
    assert np.allclose(rows[:, L.BX], centred[:, L.BX]) and np.allclose(rows[:, L.BZ], centred[:, L.BZ])
    given = box_case(f"body[0].centre_of_mass=[{d[0]}, {d[1]}]", "body[0].inertia=0.05", 'body[0].dof="pitch"')
    assert body_state_row(given, given.bodies[0])[L.YINERTIA] == 0.05


def test_roll_hydrostatics_of_a_box():
    # wall-sided box at its Archimedes draft d: KB = d/2, BM = B^2 / (12 d), KG = H/2 + dz
    from sphflume.geometry import roll_hydrostatics
    B, H, m, dz = 0.24, 0.12, 14.4, -0.02
    d = m / (1000.0 * B)
    gm, c = roll_hydrostatics(B, H, 0.0, m, 1000.0, dz)
    assert gm == pytest.approx(d / 2 + B ** 2 / (12 * d) - (H / 2 + dz), abs=H / 600)
    assert c == pytest.approx(m * gm, rel=1e-12)


def test_tilted_start_pose():
    # a body released at 10 degrees about its centre of mass: its particles are the
    # body-frame offsets turned by the tilt (the same placement the solver applies
    # every step), and no fluid particle is left inside the turned outline
    from sphflume.scene import box_distance
    case = box_case("body[0].tilt=10", "body[0].centre_of_mass=[0.0, -0.02]", "body[0].inertia=0.02",
                    'body[0].dof="pitch"')
    scene = build_scene(case)
    b, dx, th = case.bodies[0], case.resolution.dx, math.radians(10.0)
    assert scene.bodies[0, L.YTH] == pytest.approx(th, abs=1e-15)
    rows = scene.boundary[scene.boundary_kind == L.KIND_BODY]
    X, Z = scene.bodies[0, L.YX], scene.bodies[0, L.YZ]
    c, s = math.cos(th), math.sin(th)
    assert np.allclose(rows[:, L.BX], X + c * rows[:, L.BX0] - s * rows[:, L.BZ0], atol=1e-14)
    assert np.allclose(rows[:, L.BZ], Z + s * rows[:, L.BX0] + c * rows[:, L.BZ0], atol=1e-14)
    # fluid in the body frame, relative to the box's centre (the centre of mass is 2 cm below it)
    rx, rz = scene.fluid[:, L.FX] - X, scene.fluid[:, L.FZ] - Z
    bx, bz = c * rx + s * rz, -s * rx + c * rz + (-0.02)
    assert np.all(box_distance(bx, bz, b) > 0.45 * dx)
    sim = Simulation(scene)
    rep = sim.advance(1e-4)
    assert not rep.failed and sim.bodies[0, L.YTH] == pytest.approx(th, abs=1e-3)


# ---------------------------------------------------------------- action and reaction
@pytest.mark.parametrize("model", ["dbc", "repulsive", "repulsive_extrapolated"])
@pytest.mark.parametrize("viscosity", ["artificial", "laminar", "riemann"])
@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland"])
def test_action_equals_reaction(kernel, viscosity, model):
    # The force the fluid applies to the body (summed over body particles in the
    # body loop) must equal minus the force the body applies to the fluid: the
    # change in sum(m a) over the fluid when the body particles are removed.
    # Compared at several states of a moving run; the two sums differ only in
    # the order of additions, so the tolerance is round-off: 1e-9 of the body's weight.
    case = box_case("resolution.dx=0.02", f'physics.kernel="{kernel}"', f'physics.viscosity="{viscosity}"',
                    f'boundary.model="{model.split("_")[0]}"', "physics.nu=1e-3", "body[0].dof=\"surge heave pitch\"",
                    "body[0].draft=0.02",
                    # repulsive: each ghost's pressure interpolated from the fluid around it (the
                    # default); repulsive_extrapolated: each ghost at its fluid neighbour's pressure
                    *(['boundary.ghost_pressure="extrapolated"'] if model.endswith("_extrapolated") else []))
    sim = Simulation(build_scene(case))
    weight = sim.bodies[0, L.YMASS] * 9.81
    # every particle that moves with the body: its wall particles and (repulsive) its pressure ghosts
    not_body = sim.boundary_state()[:, L.BMOVE] < 1.5
    for t in (0.02, 0.05, 0.1):
        rep = sim.advance(t)
        assert not rep.failed, sim.failure_message(rep)
        r = sim.rates()
        f_body = r["body_force"][0]
        walls_only = np.asfortranarray(sim.boundary_state()[not_body])
        ax0, az0, *_ = _core.sph_rates(sim.fluid_state(), walls_only, np.zeros((0, L.N_BODY_COLS), order="F"),
                                       sim.rp, sim.ip, 1)
        m = sim.mass
        fx_on_fluid = m * float(np.sum(r["ax"] - ax0))
        fz_on_fluid = m * float(np.sum(r["az"] - az0))
        assert abs(f_body[1]) > 0.1 * weight    # the body is loaded
        assert f_body[0] == pytest.approx(-fx_on_fluid, abs=1e-9 * weight)
        assert f_body[1] == pytest.approx(-fz_on_fluid, abs=1e-9 * weight)


# ---------------------------------------------------------------- buoyancy
def settle(density: float, start_draft: float, model: str = "dbc", dx: float = 0.02):
    """The box released at rest at start_draft (on a lattice line, so the first fluid
    row sits dx/2 below it) in 0.3 m of water for 3 s (the draft from the last second;
    python -m benchmarks.buoyancy gives both dx for both wall models). At dx = 0.01 the
    tank is 0.6 m long instead of 1 m, to halve the cost: the box's faces stay 0.2 m
    (12 h) from the walls and the gauges 0.11 m from the box."""
    narrow = ["tank.length=0.6", "water[0].width=0.6", "body[0].x=0.3"] if dx < 0.015 else []
    return settled_draft(box_case(*BUOYANCY, f"resolution.dx={dx}", *narrow, f"body[0].density={density}",
                                  f"body[0].draft={start_draft}", f'boundary.model="{model}"'))


# Monaghan-Kos walls at dx = 0.01 (0.6 m tank, h = 1.98 dx). Their particles are not in the
# density filter's sums, so the plain Shepard average is one-sided next to every wall and
# under the body, and lifts it: held at Archimedes' draft, the box's fluid force rose from
# 0.97 to 1.037 Mg in 6 s with the plain filter, against 0.998 Mg, steady, with none and with
# the hydrostatic one (benchmarks/RESULTS.md, session 25), and the free box settled -3.4%
# off. The filter is therefore shepard_hydrostatic for these walls ("auto"); with the plain
# filter this row was a strict xfail at -3.2%.


SETTLE_RUNS = {"rho500": (500.0, 0.04, "dbc", 0.02), "rho300": (300.0, 0.02, "dbc", 0.02),
               "rho500-repulsive-dx0.01": (500.0, 0.04, "repulsive", 0.01)}
_settled_cache: dict = {}


def settled_run(name: str):
    """Each settling run once per session, shared by the tests below."""
    if name not in _settled_cache:
        density, start, model, dx = SETTLE_RUNS[name]
        _settled_cache[name] = density, settle(density, start, model=model, dx=dx)
    return _settled_cache[name]


# the dx = 0.01 run (about a minute on a 2-core machine) is a long validation run, outside the
# timed suite: python -m benchmarks.validation
AT_DX_001 = [pytest.mark.validation]


@pytest.mark.slow
@pytest.mark.parametrize("name", [pytest.param(n, marks=AT_DX_001) if "repulsive" in n else n for n in SETTLE_RUNS])
def test_buoyancy_draft_matches_archimedes(name):
    # the issue's criterion: the settled draft within 3% of Archimedes', for both wall models
    # (python -m benchmarks.buoyancy, 1 m tank, h = 1.98 dx, at dx = 0.02 / 0.01: DBC -1.2 /
    # -0.2% at density 500, -2.2 / -0.5% at 300; Monaghan-Kos walls (interpolated ghost
    # pressure, hydrostatic Shepard filter) -0.8 / +0.3% at 500, +0.2 / +1.0% at 300, and
    # -1.1% at 500 in this test's 0.6 m tank at dx = 0.01 (session 25); the paper's walls
    # without ghosts float the box at 0.043 m instead of 0.050 m, -14%)
    density, r = settled_run(name)
    assert r["draft"] == pytest.approx(r["archimedes"], rel=0.03), (density, r["draft"], r["archimedes"])


@pytest.mark.slow
@pytest.mark.parametrize("density_filter", ["auto", pytest.param("shepard", marks=pytest.mark.xfail(
    strict=True, reason="Monaghan-Kos walls, plain Shepard filter: its one-sided sums under the body "
    "raise the held box's force from 0.96 to 1.04 M g in 3 s (dx = 0.02; 0.97 to 1.04 M g in 6 s at "
    "dx = 0.01): the reason the walls' default filter is the hydrostatic one"))])
def test_held_box_carries_its_weight_steadily(density_filter):
    # Archimedes: a box held at the draft where its weight is the displaced water's carries
    # exactly M g, and nothing changes in still water. Monaghan-Kos walls with the default
    # filter, dx = 0.02, density 400 (draft 0.04 m = 2 dx, on a lattice line), 3 s. Bounds:
    # 3% on the force (a force error dF shifts a free box's draft by dF / M g of itself:
    # the buoyancy test's 3% on the draft), and at most 1% change from the 0.5-1 s window
    # to the last (measured 0.17% with "auto"; 1% leaves the acoustic settling room).
    from benchmarks.held_box import force_history, held_box_case
    t, fz = force_history(held_box_case("repulsive", 0.02, 3.0, density_filter, density=400.0))
    windows = [fz[(t > a) & (t <= a + 0.5)].mean() for a in np.arange(0.5, 3.0, 0.5)]
    assert all(abs(w - 1) <= 0.03 for w in windows), windows
    assert abs(windows[-1] - windows[0]) <= 0.01, windows


@pytest.mark.slow
@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.validation) if "repulsive" in n else n
                                  for n in SETTLE_RUNS])
def test_heave_only_keeps_x_and_theta_exactly(name):
    # with heave alone, surge and pitch never change: bit-for-bit equal to the start
    _, r = settled_run(name)
    assert np.all(r["x"] == r["x0"]) and np.all(r["theta"] == r["theta0"])


def test_pitch_keeps_the_body_rigid():
    # a body free in all three modes, released tilted-off: distances between its
    # particles stay what they were (rigid placement), to round-off
    case = box_case("resolution.dx=0.02", 'body[0].dof="surge heave pitch"', "body[0].draft=0.02",
                    "body[0].corner_radius=0.02")
    sim = Simulation(build_scene(case))
    sim.bodies[0, L.YOM] = 0.5
    body = sim.boundary_kind == L.KIND_BODY

    def pair_distances():
        b = sim.boundary_state()[body]
        return np.hypot(b[:, None, L.BX] - b[None, :, L.BX], b[:, None, L.BZ] - b[None, :, L.BZ])

    d0 = pair_distances()
    rep = sim.advance(0.2)
    assert not rep.failed, sim.failure_message(rep)
    assert abs(sim.bodies[0, L.YTH]) > 1e-3   # it did turn
    assert np.allclose(pair_distances(), d0, atol=1e-12)
    b = sim.boundary_state()[body]
    c, s = math.cos(sim.bodies[0, L.YTH]), math.sin(sim.bodies[0, L.YTH])
    ox, oz = b[:, L.BX0], b[:, L.BZ0]
    assert np.allclose(b[:, L.BX], sim.bodies[0, L.YX] + c * ox - s * oz, atol=1e-12)
    assert np.allclose(b[:, L.BZ], sim.bodies[0, L.YZ] + s * ox + c * oz, atol=1e-12)


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize("change, fragment", [
    (["body[0].x=0.05"], "body[0].x"),                       # through the left wall
    (["body[0].x=0.97"], "body[0].x"),                       # through the right wall
    (["body[0].draft=0.39", "body[0].height=0.5"], "body[0].z"),   # bottom on the bed
    (["body[0].mass=10.0"], "body[0].density"),              # both density and mass
    (['body[0].dof="heave roll"'], "body[0].dof"),
    (["body[0].corner_radius=0.06"], "body[0].corner_radius"),
    (["body[0].z=0.4"], "body[0].draft"),                    # z and draft both
    (["body[0].draft=0.2"], "body[0].draft"),                # draft >= height
    (["resolution.dx=0.06"], "resolution.dx"),               # box under 2 dx
    (["body[0].width=-0.2"], "body[0].width"),
    (["body[0].centre_of_mass=[0.0, 0.06]"], "body[0].centre_of_mass"),   # on the lid, not inside
    (["body[0].centre_of_mass=[0.0]"], "body[0].centre_of_mass"),
    (["body[0].centre_of_mass=[0.0, -0.02]", 'body[0].dof="heave pitch"'], "body[0].inertia"),
    (["body[0].inertia=0.2"], "body[0].inertia"),            # > m r_max^2 = 10 * 0.1118^2 = 0.125
    (["body[0].inertia=0.0"], "body[0].inertia"),
    (["body[0].tilt=50"], "body[0].tilt"),
    (["body[0].spin=0.5"], "body[0].spin"),                  # heave only: it cannot turn
    (["body[0].tilt=40", "body[0].x=0.125"], "body[0].x"),   # upright it keeps 2.5 dx; turned, 1.6 dx
])
def test_body_input_errors(change, fragment):
    from sphflume.errors import CaseError
    with pytest.raises(CaseError) as err:
        box_case(*change)
    assert fragment in str(err.value), str(err.value)


def test_two_bodies_must_not_overlap(tmp_path):
    from sphflume.errors import CaseError
    text = BOX_CASE.read_text() + '\n[[body]]\nname = "second"\nx = 0.6\nwidth = 0.2\nheight = 0.1\ndensity = 500.0\n'
    p = tmp_path / "two.toml"
    p.write_text(text)
    with pytest.raises(CaseError) as err:
        load_case(p)
    assert "overlaps body 'box'" in str(err.value)
    p.write_text(text.replace("x = 0.6", "x = 0.8").replace("width = 0.2\nheight = 0.1\ndensity = 500.0\n",
                                                            "width = 0.1\nheight = 0.1\ndensity = 500.0\n"))
    case = load_case(p, ["body[0].x=0.3"])
    scene = build_scene(case)
    assert scene.bodies.shape == (2, L.N_BODY_COLS)
    moves = set(scene.boundary[scene.boundary_kind == L.KIND_BODY, L.BMOVE])
    assert moves == {2.0, 3.0}


def test_scene_without_bodies_has_no_body_rows():
    case = load_case(ROOT / "cases" / "still_water.toml")
    scene = build_scene(case)
    assert scene.bodies.shape == (0, L.N_BODY_COLS)
    assert not np.any(scene.boundary_kind == L.KIND_BODY) and not np.any(scene.boundary[:, L.BMOVE] > 1.5)


@pytest.mark.parametrize("change, field", [
    (["body[0].velocity=[0.0, 1.0]"], "body[0].velocity"),                     # dof is heave: driven and free
    (['body[0].dof="none"', "body[0].velocity=[0.0, 1.0]"], "body[0].z"),      # a driven body needs its z
    (['body[0].dof="none"', "body[0].velocity=[0.0, 1.0]", "body[0].z=0.5", "body[0].draft=0.01"],
     "body[0].draft"),
])
def test_driven_body_input_errors(change, field):
    # a prescribed velocity (a gate, SPHysics's case 2) is refused with the field named
    from sphflume.errors import CaseError
    with pytest.raises(CaseError) as err:
        box_case(*change)
    assert str(err.value).startswith(field), str(err.value)


# ---------------------------------------------------------------- prescribed paths
def write_path(tmp_path, rows, name="path.csv"):
    p = tmp_path / name
    p.write_text("# t [s], dx [m], dz [m]\n" + "\n".join(",".join(f"{v:.10g}" for v in r) for r in rows) + "\n")
    return p


PATH_ROWS = [(0.0, 0.0, 0.0), (0.05, 0.01, -0.005), (0.12, 0.04, -0.02), (0.2, 0.05, -0.02)]


def path_case(tmp_path, body_lines, *overrides):
    """The floating-box case with its body's draft and dof replaced by body_lines."""
    text = BOX_CASE.read_text().replace('draft = 0.03\ndof = "heave"\n', body_lines)
    assert body_lines in text
    p = tmp_path / "path_case.toml"
    p.write_text(text)
    return load_case(p, ["output.progress=false", *overrides])


@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_body_follows_its_path(tmp_path, model):
    # body.path (SPHysics's sliding wedge, case 4): the centre on the piecewise-linear path
    # through the file's rows at every step, moving at each segment's slope, at rest at the
    # last point; checked against np.interp of the same rows (dx = 0.02 box in water)
    p = write_path(tmp_path, PATH_ROWS)
    case = path_case(tmp_path, f'dof = "none"\nz = 0.35\npath = "{p.name}"\n', "resolution.dx=0.02",
                     f'boundary.model="{model}"')
    sim = Simulation(build_scene(case))
    x0, z0 = sim.bodies[0, L.YX], sim.bodies[0, L.YZ]
    t_rows, dx_rows, dz_rows = np.array(PATH_ROWS).T
    for t in (0.02, 0.05, 0.0837, 0.15, 0.2, 0.26):
        sim.advance(t)
        assert sim.t == pytest.approx(t, abs=1e-12)
        y = sim.bodies[0]
        assert y[L.YX] == pytest.approx(x0 + np.interp(t, t_rows, dx_rows), abs=1e-12)
        assert y[L.YZ] == pytest.approx(z0 + np.interp(t, t_rows, dz_rows), abs=1e-12)
        k = min(np.searchsorted(t_rows, t, side="right") - 1, len(t_rows) - 1)
        slope = ((dx_rows[k + 1] - dx_rows[k]) / (t_rows[k + 1] - t_rows[k]),
                 (dz_rows[k + 1] - dz_rows[k]) / (t_rows[k + 1] - t_rows[k])) if k < len(t_rows) - 1 else (0.0, 0.0)
        assert (y[L.YU], y[L.YW]) == pytest.approx(slope, abs=1e-12)
        assert y[L.YTH] == 0.0
        # its particles go with it, rigidly
        bs = sim.boundary_state()
        parts = bs[bs[:, L.BMOVE] > 1.5]
        np.testing.assert_allclose(parts[:, L.BX] - y[L.YX], parts[:, L.BX0], atol=1e-12)
        np.testing.assert_allclose(parts[:, L.BZ] - y[L.YZ], parts[:, L.BZ0], atol=1e-12)


@pytest.mark.parametrize("rows, fragment", [
    ([(0.0, 0.0, 0.0)], "needs two or more rows"),
    ([(0.0, 0.01, 0.0), (0.1, 0.02, 0.0)], "the first row must be t = 0 with dx = dz = 0"),
    ([(0.0, 0.0, 0.0), (0.1, 0.01, 0.0), (0.1, 0.02, 0.0)], "t must increase strictly, but row 3"),
    ([(0.0, 0.0, 0.0), (0.1, 0.0, -1.0)], "outside the tank"),
])
def test_body_path_errors(tmp_path, rows, fragment):
    from sphflume.errors import CaseError
    p = write_path(tmp_path, rows)
    with pytest.raises(CaseError) as err:
        path_case(tmp_path, f'dof = "none"\nz = 0.35\npath = "{p.name}"\n')
    assert str(err.value).startswith("body[0].path") and fragment in str(err.value), str(err.value)


def test_body_path_needs_dof_none_and_one_motion(tmp_path):
    from sphflume.errors import CaseError
    p = write_path(tmp_path, PATH_ROWS)
    for lines, field in ((f'z = 0.35\ndof = "heave"\npath = "{p.name}"\n', "body[0].path"),   # free and driven
                         (f'dof = "none"\npath = "{p.name}"\n', "body[0].z"),                   # no z
                         (f'dof = "none"\nz = 0.35\nvelocity = [0.0, 1.0]\npath = "{p.name}"\n', "body[0].path")):
        with pytest.raises(CaseError) as err:
            path_case(tmp_path, lines)
        assert str(err.value).startswith(field), str(err.value)
    with pytest.raises(CaseError, match=r"body\[0\]\.path: .* cannot be read"):
        path_case(tmp_path, 'dof = "none"\nz = 0.35\npath = "no_such_file.csv"\n')
