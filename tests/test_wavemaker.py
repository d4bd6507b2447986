"""Wavemaker input checks and the paddle kinematics of the core against the
first-order motion written out independently here."""
import math

import numpy as np
import pytest

from sphflume import layout as L
from sphflume.case import case_from_dict
from sphflume.core import Simulation
from sphflume.errors import CaseError
from sphflume.scene import build_scene

from conftest import ROOT, base_case_dict


def flume(**wavemaker):
    raw = base_case_dict(tank={"length": 3.0, "height": 0.5},
                         water=[{"x": 0.0, "z": 0.0, "width": 3.0, "height": 0.25}],
                         resolution={"dx": 0.025})
    raw["wavemaker"] = {"type": "piston", "height": 0.04, "period": 1.0, **wavemaker}
    raw["gauge"] = [{"name": "g1", "x": 1.3}]
    return raw


@pytest.mark.parametrize("change,fragment", [
    ({"height": 0.16}, "wavemaker.height: H = 0.16 m breaks (Miche limit"),
    ({"height": None, "stroke": 0.4}, "wavemaker.stroke: S = 0.4 m is more than the flume allows"),
    ({"stroke": 0.02}, "give exactly one of wavemaker.height and wavemaker.stroke"),
    ({"type": "wedge"}, "wavemaker.type: must be one of"),
])
def test_wavemaker_input_errors(change, fragment):
    raw = flume(**change)
    raw["wavemaker"] = {k: v for k, v in raw["wavemaker"].items() if v is not None}
    with pytest.raises(CaseError, match=fragment.replace("(", r"\(").replace(".", r"\.")):
        case_from_dict(raw)


def test_gauge_outside_flume():
    raw = flume()
    raw["gauge"] = [{"name": "far", "x": 3.5}]
    with pytest.raises(CaseError, match=r"gauge\[0\]\.x: 3\.5 m is outside the flume"):
        case_from_dict(raw)


def test_coarse_dx_warns():
    case = case_from_dict(flume())  # H/dx = 1.6
    assert any("H/dx = 1.6 < 4" in w for w in case.warnings)


@pytest.mark.parametrize("kind", ["piston", "flap", "flap_offset"])
def test_paddle_follows_first_order_motion(kind):
    raw = flume(type=kind, hinge_below_bed=0.1) if kind == "flap_offset" else flume(type=kind)
    # only the paddle matters here: a little water far from it keeps the run cheap, and
    # still_water_level keeps the flume's depth for the motion
    raw["water"] = [{"x": 2.5, "z": 0.0, "width": 0.25, "height": 0.1}]
    raw["physics"] = {"still_water_level": 0.25}
    case = case_from_dict(raw)
    sim = Simulation(build_scene(case))
    S, T, ramp = case.paddle_stroke, 1.0, 2.0
    h0 = case.still_water_level
    hinge_z = -0.1 if kind == "flap_offset" else 0.0
    rest = sim.boundary_state()[sim.boundary_kind == L.KIND_PADDLE]
    for t in (0.3, 1.7, 2.25):
        sim.advance(t)
        b = sim.boundary_state()[sim.boundary_kind == L.KIND_PADDLE]
        r = 0.5 * (1 - math.cos(math.pi * t / ramp)) if t < ramp else 1.0
        X = r * 0.5 * S * math.sin(2 * math.pi * t / T)
        if kind == "piston":
            np.testing.assert_allclose(b[:, L.BX], rest[:, L.BX] + X, atol=1e-12)
            np.testing.assert_allclose(b[:, L.BZ], rest[:, L.BZ], atol=1e-12)
        else:
            th = math.atan(X / (h0 - hinge_z))
            rx, rz = rest[:, L.BX], rest[:, L.BZ] - hinge_z
            np.testing.assert_allclose(b[:, L.BX], math.cos(th) * rx + math.sin(th) * rz, atol=1e-12)
            np.testing.assert_allclose(b[:, L.BZ], hinge_z - math.sin(th) * rx + math.cos(th) * rz, atol=1e-12)
            # the face point at the still-water level moves by X / sqrt(1 + tan^2 th): X to within th^2 / 2
            assert abs(math.sin(th) * (h0 - hinge_z) - X) <= 0.51 * th ** 2 * abs(X) + 1e-15


@pytest.mark.parametrize("kind", ["piston", "flap_offset"])
def test_paddle_starting_at_full_stroke(kind):
    # wavemaker.start = "full_stroke" (SPHysics 2D's piston-flap): X = S/2 cos(w t) from t = 0,
    # no ramp. The scene places the paddle there and fills the water behind it; the motion
    # is checked against the formula written out here, the fill against the lattice.
    extra = {"hinge_below_bed": 0.1} if kind == "flap_offset" else {}
    raw = flume(type=kind, start="full_stroke", ramp_periods=0.0, **extra)
    raw["water"] = [{"x": 0.0, "z": 0.0, "width": 3.0, "height": 0.25}]
    case = case_from_dict(raw)
    scene = build_scene(case)
    S, h0, dx = case.paddle_stroke, case.still_water_level, case.resolution.dx
    hinge_z = -0.1 if kind == "flap_offset" else 0.0
    paddle = scene.boundary[scene.boundary_kind == L.KIND_PADDLE]

    def placed(rest, X):
        if kind == "piston":
            return rest[:, L.BX0] + X, rest[:, L.BZ0]
        th = math.atan(X / (h0 - hinge_z))
        rx, rz = rest[:, L.BX0], rest[:, L.BZ0] - hinge_z
        return math.cos(th) * rx + math.sin(th) * rz, hinge_z - math.sin(th) * rx + math.cos(th) * rz

    x0, z0 = placed(paddle, 0.5 * S)
    np.testing.assert_allclose(paddle[:, L.BX], x0, atol=1e-12)
    np.testing.assert_allclose(paddle[:, L.BZ], z0, atol=1e-12)
    # the water: every lattice point at least dx/2 in front of the displaced face, and no other
    if kind == "piston":
        dist = lambda x, z: x - 0.5 * S
    else:
        th = math.atan(0.5 * S / (h0 - hinge_z))
        dist = lambda x, z: math.cos(th) * x - math.sin(th) * (z - hinge_z)
    xs = (np.arange(int(round(3.0 / dx))) + 0.5) * dx
    zs = (np.arange(int(round(0.25 / dx))) + 0.5) * dx
    X, Z = np.meshgrid(xs, zs)
    want = np.sort((X + 1000 * Z)[dist(X, Z) >= 0.5 * dx - 1e-12])
    f = scene.fluid
    np.testing.assert_allclose(np.sort(f[:, L.FX] + 1000 * f[:, L.FZ]), want, atol=1e-9)
    # one advance: the motion goes on as S/2 cos(w t)
    sim = Simulation(scene)
    for t in (0.3, 0.8):
        sim.advance(t)
        b = sim.boundary_state()[sim.boundary_kind == L.KIND_PADDLE]
        bx, bz = placed(paddle, 0.5 * S * math.cos(2 * math.pi * t / 1.0))
        np.testing.assert_allclose(b[:, L.BX], bx, atol=1e-12)
        np.testing.assert_allclose(b[:, L.BZ], bz, atol=1e-12)


@pytest.mark.parametrize("change,fragment", [
    ({"start": "full_stroke"}, "wavemaker.ramp_periods: a paddle that starts at full stroke"),
    ({"start": "full_stroke", "ramp_periods": 0.0, "spectrum": "jonswap"},
     "wavemaker.start: 'full_stroke' is for regular waves"),
    ({"type": "flap", "height": None, "stroke": 0.32}, "the flap's tilt atan(S/2 / 0.25 m) = 32.6 deg"),
])
def test_paddle_start_and_tilt_errors(change, fragment):
    raw = flume(**change)
    raw["wavemaker"] = {k: v for k, v in raw["wavemaker"].items() if v is not None}
    with pytest.raises(CaseError, match=fragment.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        case_from_dict(raw)


@pytest.mark.parametrize("name", ["piston_flume", "flap_flume", "wave_flume_paper"])
def test_flume_cases_valid(name):
    from sphflume.case import load_case
    case = load_case(ROOT / "cases" / f"{name}.toml")
    assert case.wavemaker.type != "none" and case.gauges and case.wave_height / case.resolution.dx >= 4


@pytest.mark.parametrize("model", ["dbc", "repulsive"])
def test_beach_geometry(model):
    raw = flume()
    raw["absorber"] = {"type": "beach", "slope": 0.2}
    raw["boundary"] = {"model": model}
    case = case_from_dict(raw)
    scene = build_scene(case)
    toe, s = case.beach_toe, 0.2
    # default toe: the slope meets the right wall 2H above still water
    assert s * (3.0 - toe) == pytest.approx(case.still_water_level + 2 * case.wave_height)
    x, z = scene.fluid[:, L.FX], scene.fluid[:, L.FZ]
    dx = case.resolution.dx
    assert np.all(z > s * np.maximum(x - toe, 0) + 0.5 * dx - 1e-12)
    # over the flat bed every column holds its water from the bed to the declared level
    # (the first row dx/2 up was dropped by a strict comparison before session 18)
    flat = x < toe - dx
    columns = np.unique(np.round(x[flat] / dx, 6)).size
    assert flat.sum() == columns * round(case.still_water_level / dx)
    assert z.min() == pytest.approx(0.5 * dx, abs=1e-12)
    b = scene.boundary
    on_beach = b[:, L.BX] > toe + case.resolution.dx
    if model == "repulsive":  # normals into the water, perpendicular to the slope
        n = b[on_beach & (b[:, L.BNZ] > 0.9) & (b[:, L.BNZ] < 0.999), :]
        assert len(n) > 0.5 * (3.0 - toe) / (0.5 * case.resolution.dx)
        np.testing.assert_allclose(n[:, L.BNX] / n[:, L.BNZ], -s, rtol=1e-12)
        # one wall row under the water: no floor (or right-wall foot) left buried under the
        # beach's row, and no floor particle doubling the beach's first at the toe (each
        # repelled the water a second time: a 1 m/s jet at SPHysics's case 7 before session 20)
        walls = b[scene.boundary_kind != L.KIND_GHOST]
        bed = s * np.maximum(walls[:, L.BX] - toe, 0)
        assert np.all(walls[:, L.BZ] >= bed - 0.5 * dx * math.hypot(1, s) * (1 + 1e-9))   # dx/2 normal to it
        d = np.hypot(walls[:, None, L.BX] - walls[None, :, L.BX], walls[:, None, L.BZ] - walls[None, :, L.BZ])
        np.fill_diagonal(d, np.inf)
        assert d.min() >= 0.45 * dx


@pytest.mark.parametrize("kind", ["piston", "flap"])
def test_repulsive_paddle_reaches_the_floor(kind):
    # the paddle's chain ends one spacing above the floor's row, as a fixed corner does: a
    # chain a row shorter left a slot of two spacings under the paddle (water ran out under it and off
    # the floor behind, SPHysics's case 7 at dx = 0.04 m, before session 20)
    raw = flume(type=kind)
    raw["boundary"] = {"model": "repulsive", "pressure_ghosts": False, "spacing": 1.0}   # SPHysics's
    case = case_from_dict(raw)
    scene = build_scene(case)
    b, k = scene.boundary, scene.boundary_kind
    paddle_bottom = b[k == L.KIND_PADDLE, L.BZ].min()
    floor = b[(k == L.KIND_WALL) & (b[:, L.BX] < 0.5), L.BZ].max()
    dx = case.resolution.dx
    assert floor == pytest.approx(-0.5 * dx)
    assert paddle_bottom - floor <= 1.05 * dx


def test_displaced_piston_start_off_the_lattice_warns(tmp_path):
    # a piston starting at X(0) keeps the water dx/2 from its face only when the face lies
    # on the lattice (faces at k dx here); off it the validator says so and by how much to shift
    dx = 0.025
    (tmp_path / "off.csv").write_text("0,0.0375\n1,0.05\n")   # 1.5 dx: the worst, a dx/2 slot
    case = case_from_dict(flume(ramp_periods=0.0, signal=str(tmp_path / "off.csv")))
    msg = [w for w in case.warnings if w.startswith("wavemaker: the piston starts")]
    assert len(msg) == 1 and "0.0125 m further" in msg[0] and "-0.0125 m" in msg[0]
    # the shift it names, as wavemaker.signal_offset, puts the face on the lattice: X + offset
    shifted = case_from_dict(flume(ramp_periods=0.0, signal=str(tmp_path / "off.csv"), signal_offset=-0.0125))
    assert not [w for w in shifted.warnings if w.startswith("wavemaker: the piston starts")]
    np.testing.assert_allclose(shifted.paddle_signal()[1], [0.025, 0.0375], rtol=0, atol=1e-15)
    with pytest.raises(CaseError, match=r"wavemaker\.signal_offset: 0\.01 m shifts wavemaker\.signal"):
        case_from_dict(flume(signal_offset=0.01))
    (tmp_path / "on.csv").write_text("0,0.05\n1,0.0625\n")    # 2 dx: on the lattice
    case = case_from_dict(flume(ramp_periods=0.0, signal=str(tmp_path / "on.csv")))
    assert not [w for w in case.warnings if w.startswith("wavemaker: the piston starts")]
    x = build_scene(case).fluid[:, L.FX]
    assert x.min() == pytest.approx(0.05 + 0.5 * dx, abs=1e-12)


def test_beach_must_reach_above_still_water():
    raw = flume()
    raw["absorber"] = {"type": "beach", "slope": 0.05, "toe": 2.0}
    with pytest.raises(CaseError, match=r"absorber\.toe: the beach rises only to z = 0\.05 m"):
        case_from_dict(raw)


@pytest.mark.parametrize("kind", ["piston", "flap"])
def test_paddle_follows_its_signal(tmp_path, kind):
    # wavemaker.signal (SPHysics's prescribed-motion piston, case 7): X(t) piecewise-linear
    # through the file's rows and held after the last; X(0) != 0 starts the paddle there
    # with the water filled in front. Against np.interp of the same rows and the kinematics
    # written out here.
    rows = np.array([[0.0, 0.02], [0.2, 0.05], [0.5, -0.03], [0.9, 0.0]])
    (tmp_path / "signal.csv").write_text("# t, X\n" + "\n".join(f"{t},{x}" for t, x in rows) + "\n")
    raw = flume(type=kind, ramp_periods=0.0, signal=str(tmp_path / "signal.csv"))
    raw["water"] = [{"x": 0.0, "z": 0.0, "width": 3.0, "height": 0.25}]
    case = case_from_dict(raw)
    assert case.paddle_stroke == pytest.approx(2 * 0.05)
    scene = build_scene(case)
    h0 = case.still_water_level
    rest = scene.boundary[scene.boundary_kind == L.KIND_PADDLE]

    def placed(X):
        if kind == "piston":
            return rest[:, L.BX0] + X, rest[:, L.BZ0]
        th = math.atan(X / h0)
        rx, rz = rest[:, L.BX0], rest[:, L.BZ0]
        return math.cos(th) * rx + math.sin(th) * rz, -math.sin(th) * rx + math.cos(th) * rz

    bx, bz = placed(0.02)
    np.testing.assert_allclose(rest[:, L.BX], bx, atol=1e-12)
    np.testing.assert_allclose(rest[:, L.BZ], bz, atol=1e-12)
    assert scene.fluid[:, L.FX].min() >= (0.02 if kind == "piston" else 0.0) + 0.5 * case.resolution.dx - 1e-9
    sim = Simulation(scene)
    for t in (0.1, 0.2, 0.37, 0.9, 1.1):
        sim.advance(t)
        b = sim.boundary_state()[sim.boundary_kind == L.KIND_PADDLE]
        bx, bz = placed(float(np.interp(t, rows[:, 0], rows[:, 1])))
        np.testing.assert_allclose(b[:, L.BX], bx, atol=1e-12)
        np.testing.assert_allclose(b[:, L.BZ], bz, atol=1e-12)
        # the velocity is the segment's slope (zero after the last row)
        k = np.searchsorted(rows[:, 0], t, side="right") - 1
        slope = 0.0 if k >= len(rows) - 1 else (rows[k + 1, 1] - rows[k, 1]) / (rows[k + 1, 0] - rows[k, 0])
        if kind == "piston":
            np.testing.assert_allclose(b[:, L.BU], slope, atol=1e-12)


@pytest.mark.parametrize("change,fragment", [
    ({"stroke": 0.02, "height": None}, "wavemaker.height: a paddle driven by wavemaker.signal"),
    ({"ramp_periods": 2.0}, "wavemaker.ramp_periods: a paddle driven by wavemaker.signal"),
    ({"order": 2}, "wavemaker.order: a paddle driven by wavemaker.signal"),
    ({"signal": "missing.csv"}, "wavemaker.signal: "),
])
def test_paddle_signal_errors(tmp_path, change, fragment):
    (tmp_path / "signal.csv").write_text("0,0\n0.5,0.01\n")
    raw = flume(**{"ramp_periods": 0.0, "signal": str(tmp_path / "signal.csv"), **change})
    raw["wavemaker"] = {k: v for k, v in raw["wavemaker"].items() if v is not None}
    with pytest.raises(CaseError) as err:
        case_from_dict(raw)
    assert str(err.value).startswith(fragment), str(err.value)


def test_signal_stroke_is_bounded_by_the_tank_only(tmp_path):
    # a regular wave's stroke is held to half the depth (first-order theory's range); a
    # signal is the motion itself: SPHysics's case 7 moves its piston 0.3 m in 0.5 m of water
    (tmp_path / "far.csv").write_text("0,0\n1,0.2\n2,0\n")       # 0.2 m in 0.25 m of water
    case = case_from_dict(flume(ramp_periods=0.0, signal=str(tmp_path / "far.csv")))
    assert case.paddle_stroke == pytest.approx(0.4)
    (tmp_path / "too_far.csv").write_text("0,0\n1,0.8\n")         # more than a quarter of 3 m
    with pytest.raises(CaseError, match=r"wavemaker\.signal: the paddle moves 0\.8 m"):
        case_from_dict(flume(ramp_periods=0.0, signal=str(tmp_path / "too_far.csv")))
