"""Contact of floating bodies with the walls and with each other (fortran/bodies.f90
contact_forces, docs/equations.md "Body contact"): the force law against its definition
(a resting box carries its weight at the stated overlap), rigid-body motion under it
against closed forms (sliding and sticking on an incline with Coulomb friction, a drop
that comes to rest), action and reaction between two bodies, and a heavy box in water
that lands on the bed instead of falling through it."""
import math

import numpy as np
import pytest

from sphflume import _core
from sphflume import layout as L
from sphflume.case import load_case
from sphflume.core import Simulation
from sphflume.scene import build_scene, contact_segments

from conftest import ROOT

G = 9.81
DX = 0.01
OVERLAP = 0.01 * DX      # bodies.f90 CONTACT_OVERLAP: a resting box's overlap under its weight
SLIP = 0.01 * math.sqrt(G * DX)   # CONTACT_SLIP: friction's regularisation speed


def segments(*rows, velocity=(0.0, 0.0, 0.0, 0.0)):
    """Contact segment rows (L.SEG_*) from (x1, z1, x2, z2, corner) and the end points' velocities."""
    out = np.zeros((len(rows), L.N_SEGMENT_COLS))
    for i, (x1, z1, x2, z2, corner) in enumerate(rows):
        out[i, [L.SEG_X1, L.SEG_Z1, L.SEG_X2, L.SEG_Z2, L.SEG_CORNER]] = x1, z1, x2, z2, corner
        out[i, [L.SEG_U1, L.SEG_W1, L.SEG_U2, L.SEG_W2]] = velocity
    return out


BED = segments((-1.0, 0.0, 1.0, 0.0, 0.0))   # the bed z = 0 walked rightwards (solid below)


def body(x, z, theta=0.0, u=0.0, w=0.0, om=0.0, width=0.1, height=0.05, mass=1.0, radius=0.0, mu=0.0,
         free=True):
    row = np.zeros(L.N_BODY_COLS)
    row[L.YX], row[L.YZ], row[L.YTH], row[L.YU], row[L.YW], row[L.YOM] = x, z, theta, u, w, om
    row[L.YMASS] = mass
    row[L.YINERTIA] = mass * (width ** 2 + height ** 2) / 12
    row[L.YHALF_W], row[L.YHALF_H], row[L.YRADIUS] = width / 2, height / 2, radius
    row[L.YFRICTION] = mu
    row[L.YSURGE] = row[L.YHEAVE] = row[L.YPITCH] = L.DOF_FREE if free else L.DOF_FIXED
    return row


def forces(rows, seg=BED):
    ys = np.asfortranarray(np.atleast_2d(np.array(rows, dtype=float)))
    _core.sph_contact_forces(ys, np.asfortranarray(np.atleast_2d(seg).astype(float)), DX, G)
    return ys


def integrate(rows, seg, t_end, dt=2e-5, gravity=(0.0, -G)):
    """Rigid bodies under gravity and contact alone (semi-implicit Euler, dt well
    under the contact's period 2 pi sqrt(OVERLAP / g) = 6.3 ms)."""
    ys = np.asfortranarray(np.atleast_2d(np.array(rows, dtype=float)))
    seg = np.asfortranarray(np.atleast_2d(seg).astype(float))
    for _ in range(int(round(t_end / dt))):
        _core.sph_contact_forces(ys, seg, DX, G)
        ys[:, L.YU] += dt * (ys[:, L.YCFX] / ys[:, L.YMASS] + gravity[0])
        ys[:, L.YW] += dt * (ys[:, L.YCFZ] / ys[:, L.YMASS] + gravity[1])
        ys[:, L.YOM] += dt * ys[:, L.YCMOM] / ys[:, L.YINERTIA]
        ys[:, L.YX] += dt * ys[:, L.YU]
        ys[:, L.YZ] += dt * ys[:, L.YW]
        ys[:, L.YTH] += dt * ys[:, L.YOM]
    return ys


# ---------------------------------------------------------------- the force law
def test_a_resting_box_carries_its_weight_at_the_stated_overlap():
    # by definition of the stiffness: two corners, each k = m g / 2 / OVERLAP; exact to rounding
    ys = forces([body(0.0, 0.025 - OVERLAP, mass=2.5)])
    assert ys[0, L.YCFZ] == pytest.approx(2.5 * G, rel=1e-12)
    assert ys[0, L.YCFX] == 0.0
    assert ys[0, L.YCMOM] == pytest.approx(0.0, abs=1e-12)
    # clear of the bed by a hair: no force; a body with no free degree of freedom: none either
    assert forces([body(0.0, 0.025 + 1e-9)])[0, L.YCFZ] == 0.0
    assert forces([body(0.0, 0.025 - OVERLAP, free=False)])[0, L.YCFZ] == 0.0


def test_a_rounded_corner_touches_where_its_arc_does():
    # a box with corner radius r tilted by 30 degrees: its lowest point is on an arc, at
    # z_c - (r + the rotated half-diagonal of the inner box); place that point OVERLAP deep
    r, th = 0.01, math.radians(30.0)
    a, c = 0.05 - r, 0.025 - r
    low = max(abs(a * math.sin(th) + c * math.cos(th)), abs(-a * math.sin(th) + c * math.cos(th))) + r
    ys = forces([body(0.0, low - OVERLAP, theta=th, radius=r, mass=1.0)])
    # one contact: k OVERLAP = m g / 2, straight up (no friction)
    assert ys[0, L.YCFZ] == pytest.approx(0.5 * G, rel=1e-9)
    assert abs(ys[0, L.YCFX]) < 1e-9


def test_two_bodies_push_each_other_equally_and_oppositely():
    # overlapping tilted boxes: internal forces, so the total force is zero and so is the
    # total moment about the origin (each body's moment plus r_com x F), to rounding
    a = body(0.0, 0.0, theta=0.3, u=0.2, om=1.0, mass=1.0, mu=0.3)
    b = body(0.095, 0.02, theta=-0.2, w=-0.1, mass=3.0, mu=0.1)
    ys = forces([a, b], seg=np.zeros((0, L.N_SEGMENT_COLS)))
    f = ys[:, [L.YCFX, L.YCFZ]]
    assert np.abs(f).max() > 1.0   # they do overlap
    assert np.abs(f.sum(axis=0)).max() < 1e-9 * np.abs(f).max()
    torque = ys[:, L.YCMOM] + ys[:, L.YX] * f[:, 1] - ys[:, L.YZ] * f[:, 0]
    assert abs(torque.sum()) < 1e-9 * np.abs(f).max()


def test_an_obstacle_corner_pushes_into_the_box_face():
    # a triangle's apex (0, 0) just inside a box's bottom face: a convex corner (clockwise
    # walk, corner flag 1) pushes the box up by k * depth (one contact)
    tri = segments((-0.2, -0.1, 0.0, 0.0, 0.0), (0.0, 0.0, 0.2, -0.1, 1.0), (0.2, -0.1, -0.2, -0.1, 0.0))
    ys = forces([body(0.0, 0.025 - OVERLAP, mass=1.0)], seg=tri)
    assert ys[0, L.YCFZ] == pytest.approx(0.5 * G, rel=1e-9)


def test_a_moving_face_pushes_and_drags_by_the_relative_velocity():
    # a face moving with the body damps nothing: the push is k p alone; a bed sliding under a
    # box at rest drags it by Coulomb's mu F_n (0.5 m/s = 160 SLIP: the regularisation gives
    # 1 - 2e-5 of it)
    rest = body(0.0, 0.025 - OVERLAP, w=-0.3, mass=1.0, mu=0.4)
    still = forces([rest])
    moving = forces([rest], seg=segments((-1.0, 0.0, 1.0, 0.0, 0.0), velocity=(0.0, -0.3, 0.0, -0.3)))
    assert moving[0, L.YCFZ] == pytest.approx(G, rel=1e-12)          # k p with k p = m g
    assert still[0, L.YCFZ] > 2 * G                                    # there the approach is damped
    belt = forces([body(0.0, 0.025 - OVERLAP, mass=1.0, mu=0.4)],
                  seg=segments((-1.0, 0.0, 1.0, 0.0, 0.0), velocity=(0.5, 0.0, 0.5, 0.0)))
    assert belt[0, L.YCFX] == pytest.approx(0.4 * G, rel=1e-4)


@pytest.mark.parametrize("t", [0.0, 0.3])
def test_the_paddle_face_is_dx_over_2_in_front_of_its_particles(t):
    # the flap of the wave flume, turned at t = 0.3 s: the face the core builds
    # (bodies.f90 paddle_face) runs from the front chain's top to its bottom, dx/2 in front
    # of every front particle (to 1e-12 m), with the water on its left
    from sphflume.scene import build_scene
    case = load_case(ROOT / "cases" / "floating_breakwater.toml", ["resolution.dx=0.05"])
    scene = build_scene(case)
    bs = np.asfortranarray(scene.boundary.copy())
    _core.sph_place_paddle(bs, scene.rp, scene.ip, t)
    row = _core.sph_paddle_face(bs, case.resolution.dx, L.N_SEGMENT_COLS)
    paddle = np.abs(bs[:, L.BMOVE] - 1.0) < 0.5
    front = paddle & (bs[:, L.BX0] >= bs[paddle, L.BX0].max() - 1e-9)
    p1, p2 = row[[L.SEG_X1, L.SEG_Z1]], row[[L.SEG_X2, L.SEG_Z2]]
    e = (p2 - p1) / np.linalg.norm(p2 - p1)
    pts = bs[front][:, [L.BX, L.BZ]]
    signed = e[0] * (pts[:, 1] - p1[1]) - e[1] * (pts[:, 0] - p1[0])   # > 0: on the water's side
    np.testing.assert_allclose(signed, -0.5 * case.resolution.dx, atol=1e-12)
    assert -e[1] > 0.9      # the water (left of the walk) is in +x: the face walked downwards
    if t > 0:
        assert abs(row[L.SEG_U1]) > 0   # it moves with its particles


# ---------------------------------------------------------------- motion under contact
@pytest.mark.parametrize("mu", [0.1, 0.5])
def test_a_box_on_an_incline_slides_or_sticks_as_coulomb_says(mu):
    # a 10 degree incline through the origin, walked up-slope (solid below); the box starts
    # resting on it. mu < tan(10 deg) = 0.176: it slides with a = g (sin - mu cos); mu above:
    # it sticks, creeping at the regularisation's speed SLIP tan / sqrt(mu^2 - tan^2)
    th = math.radians(10.0)
    seg = segments((-math.cos(th), -math.sin(th), math.cos(th), math.sin(th), 0.0))
    # centre 0.025 m (half height) along the normal, less the resting overlap
    n = 0.025 - OVERLAP * math.cos(th)
    start = body(-n * math.sin(th), n * math.cos(th), theta=th, mu=mu)
    early = integrate([start], seg, 0.1)
    ys = integrate(early, seg, 0.2)
    along = (ys[0, L.YU] * math.cos(th) + ys[0, L.YW] * math.sin(th))
    if mu < math.tan(th):
        # the acceleration from 0.1 to 0.3 s, sliding at >= 25 SLIP (where the regularised
        # friction is within 0.1% of mu F_n); the integrator's first-order error is ~1e-4
        before = early[0, L.YU] * math.cos(th) + early[0, L.YW] * math.sin(th)
        assert (along - before) / 0.2 == pytest.approx(-G * (math.sin(th) - mu * math.cos(th)), rel=0.005)
    else:
        creep = SLIP * math.tan(th) / math.sqrt(mu ** 2 - math.tan(th) ** 2)
        assert along == pytest.approx(-creep, rel=0.02)
    assert abs(ys[0, L.YTH] - th) < 1e-3   # it stays flat on the incline


def test_a_dropped_box_comes_to_rest_on_the_bed():
    # dropped 5 cm in air, tilted 5 degrees: it lands corner first and settles flat at the
    # resting overlap, without bouncing off (critical damping) or passing through
    ys = integrate([body(0.0, 0.075, theta=math.radians(5.0), mass=1.0)], BED, 0.6)
    assert ys[0, L.YZ] == pytest.approx(0.025 - OVERLAP, abs=0.1 * OVERLAP)
    assert abs(ys[0, L.YTH]) < 1e-3
    assert math.hypot(ys[0, L.YU], ys[0, L.YW]) < 1e-3


# ---------------------------------------------------------------- in the flume
def test_contact_segments_have_the_water_on_their_left():
    case = load_case(ROOT / "cases" / "sphysics" / "case6.toml")
    seg = contact_segments(case)
    p1, p2 = seg[:, [L.SEG_X1, L.SEG_Z1]], seg[:, [L.SEG_X2, L.SEG_Z2]]
    mid, e = 0.5 * (p1 + p2), p2 - p1
    left = mid + 0.01 * np.c_[-e[:, 1], e[:, 0]] / np.hypot(e[:, 0], e[:, 1])[:, None]
    toe, slope = case.beach_toe, case.absorber.slope
    bed = np.where(left[:, 0] > toe, slope * (left[:, 0] - toe), 0.0)
    assert np.all(left[:, 1] > bed) and np.all(left[:, 0] < case.tank.length)


HEAVY_BOX = """
[tank]
length = 0.6
height = 0.4
[[water]]
width = 0.6
height = 0.2
[resolution]
dx = 0.02
coef_h = 1.4
[physics]
kernel = "wendland"
alpha = 0.1
[boundary]
model = "dbc"
[time]
t_end = 1.5
[output]
progress = false
[[body]]
name = "box"
x = 0.3
z = 0.10
width = 0.2
height = 0.1
density = 2000.0
dof = "surge heave pitch"
friction = 0.5
"""


def test_a_heavy_box_in_water_lands_on_the_bed(tmp_path):
    # density 2000 released 2.5 dx above the bed of 0.2 m of still water: without contact
    # it sinks through the bed (its particles do not meet the walls'; at z = -7.5 m after
    # 1.5 s); with it, it comes to rest flat on the bed, its overlap the contact law's for
    # the load it carries: 0.01 dx times that load over its weight in air (two corners),
    # to 1% (the rest of its settling). The load is more than its weight in water,
    # (2000 - 1000) g V: no water gets under it to hold it up.
    (tmp_path / "heavy.toml").write_text(HEAVY_BOX)
    case = load_case(tmp_path / "heavy.toml")
    sim = Simulation(build_scene(case))
    report = sim.advance(1.5)
    assert not report.failed
    b = sim.bodies[0]
    weight = b[L.YMASS] * G
    overlap = 0.05 - b[L.YZ]
    assert overlap == pytest.approx(0.01 * 0.02 * b[L.YCFZ] / weight, rel=0.01)
    assert abs(b[L.YW]) < 1e-3 and abs(b[L.YTH]) < 1e-3
    assert b[L.YCFZ] > (2000 - 1000) * 0.2 * 0.1 * G


def test_the_run_says_when_a_body_touched(tmp_path, capsys):
    # sphflume run reports contact: the heavy box lands on the bed within its first second
    from sphflume.cli import main
    (tmp_path / "heavy.toml").write_text(HEAVY_BOX.replace("t_end = 1.5", "t_end = 0.6"))
    assert main(["run", str(tmp_path / "heavy.toml"), "-o", str(tmp_path / "heavy.h5"), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "body 'box' touched the bed, a wall or another body at t = " in out
