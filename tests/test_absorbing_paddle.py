"""Active absorption at the paddle (docs/equations.md, "Absorbing paddle").

The near-field transfer against the closed-form first-order transfer functions
(far from the paddle), its shallow-water limit against the Riemann-invariant
absorber U = (c/h)(2 eta_target - eta), and, in a flume whose far end is a
reflecting wall, the incident wave that an absorbing paddle keeps at its height
while the plain paddle's grows with the re-reflected wave."""
import dataclasses
import math

import h5py
import numpy as np
import pytest

from sphflume import waves
from sphflume.case import Gauge, load_case
from sphflume.run import run_case
from sphflume.wave_analysis import reflection_two_gauges

from conftest import ROOT


@pytest.mark.parametrize("paddle,hinge", [("piston", 0.0), ("flap", 0.0), ("flap_offset", 0.3)])
@pytest.mark.parametrize("period,depth", [(0.87, 1.17), (1.0, 0.25), (3.0, 0.2)])
def test_far_field_transfer_is_the_wavemaker_formula(paddle, hinge, period, depth):
    k = waves.wavenumber(period, depth)
    w = 2 * math.pi / period
    far = waves.paddle_surface_transfer(40 * depth + 20 / k, period, depth, paddle, hinge)
    # |eta/U| w = H/S: the mode sum (60 local modes, 400-point quadrature) against the
    # closed form of Dean & Dalrymple to 1e-9 (quadrature error only)
    assert abs(far) * w == pytest.approx(waves.height_to_stroke(k * depth, paddle, hinge / depth), rel=1e-9)
    # and it is a progressive wave in phase with the paddle velocity at x = 0
    x = 5.0 / k + 40 * depth
    t = waves.paddle_surface_transfer(x, period, depth, paddle, hinge)
    assert np.angle(t * np.exp(1j * k * x)) == pytest.approx(0.0, abs=1e-9)


def test_shallow_water_limit_is_the_riemann_absorber():
    # kh = 0.05: G -> sqrt(g/h), c_u -> 1/G, c_x -> 0 (a piston has no local field in
    # shallow water), so U = U_t + U_c = 2 U_t - G eta_m = (c/h)(2 eta_t - eta_m)
    depth = 0.1
    period = 2 * math.pi / (0.05 / depth * math.sqrt(9.81 * depth))   # kh ~ 0.05
    co = waves.absorption_coefficients(period, depth, "piston", 0.0)
    assert co["gain"] == pytest.approx(math.sqrt(9.81 / depth), rel=2e-3)
    assert co["gain"] * co["c_u"] == pytest.approx(1.0, rel=1e-9)
    assert abs(co["c_x"]) * depth / (co["c_u"] * math.sqrt(9.81 * depth)) < 2e-3
    assert co["two_cos_kd"] == pytest.approx(2.0)


FLUME = 1.5     # m, the far wall: the wall's wave is back at the paddle at ~4 s (c_g = 0.75 m/s)
T_END = 8.4     # s: two two-period windows after the paddle's re-reflection has reached the gauges


def test_absorber_theory_is_that_of_the_face_it_is_given():
    """The absorbing paddle's own-wave coefficients are first-order theory at the gauge's
    distance from the face wavemaker.absorbing_face ahead of the nominal one (0 by
    default), while the gauge itself stays 2h ahead of the nominal face. Exact (the
    same function, the same arguments)."""
    from sphflume import layout as L
    from sphflume.case import CaseError
    from sphflume.scene import build_scene
    path = ROOT / "cases" / "floating_breakwater.toml"
    for extra, delta in (([], 0.0), (["wavemaker.absorbing_face=0.01"], 0.01)):
        case = load_case(path, ["wavemaker.absorbing=true", *extra]).companion()
        rp = build_scene(case).rp
        co = waves.absorption_coefficients(case.wavemaker.period, case.still_water_level, "flap", 2 * case.h - delta)
        assert (rp[L.R_ABSORB_CU], rp[L.R_ABSORB_CX], rp[L.R_ABSORB_TWO_COS]) == (co["c_u"], co["c_x"], co["two_cos_kd"])
        assert rp[L.R_ABSORB_GAP] == 2 * case.h
    with pytest.raises(CaseError, match=r"^wavemaker.absorbing_face: 0.01 is for an absorbing paddle"):
        load_case(path, ["wavemaker.absorbing_face=0.01"])
    with pytest.raises(CaseError, match=r"^wavemaker.absorbing_face: 0.08 m puts the face at or beyond"):
        load_case(path, ["wavemaker.absorbing=true", "wavemaker.absorbing_face=0.08"])


def test_dbc_flap_wave_comes_from_a_face_about_one_smoothing_length_ahead(tmp_path):
    """Where the water sees a DBC paddle (docs/equations.md, "Absorbing paddle"): a plain
    flap in the test flume (h = 0.15 m, T = 0.8 s, kh = 1.15, dx = 0.01), gauges every
    0.025 m from 2h ahead of the paddle's furthest reach to 0.4 m, the first harmonic over
    two periods from 2.4 s (the ramp and a period) fitted by linear theory of a face
    shifted by delta (wave_analysis.paddle_face_fit). `benchmarks.absorbing_paddle face`
    measured, session 31: the breakwater's flap 1.00-1.08 h (dx = 0.02), the test flume's
    piston 0.74 h (dx = 0.005) and 0.72 h (dx = 0.01); this flap 0.78 h. Bound: delta
    within 0.6-1.4 h, the spread of those (an absorber given absorbing_face = h would then
    leave, in linear theory, under 4% of a returning wave for the face); and the shifted
    theory must fit within 2% rms (the two-period harmonic fits' scatter; measured 1.2%).
    At kh = 1.15 a plain phase lead (7 degrees, k delta) fits about as well: the flap's
    near field is weak here; the deep-water breakwater flume is where the two differ."""
    from sphflume.wave_analysis import harmonics, paddle_face_fit
    case = load_case(ROOT / "cases" / "test_flume.toml", [
        "output.progress=false", "resolution.dx=0.01", 'wavemaker.type="flap"', "time.t_end=4.0",
        "output.snapshot_every=4.0"])
    x = np.arange(0.5 * case.paddle_stroke + 2 * case.h, 0.4001, 0.025)   # 2h clear of the paddle at full stroke
    case = dataclasses.replace(case, gauges=tuple(Gauge(name=f"g{i:02d}", x=float(xx)) for i, xx in enumerate(x)))
    out = run_case(case, tmp_path / "flap.h5", progress=False).path
    T, depth, S = case.wavemaker.period, case.still_water_level, case.paddle_stroke
    with h5py.File(out) as f:
        t = f["gauges/g00/time"][:]
        s = (t >= 2.4) & (t < 2.4 + 2 * T)
        a = np.array([harmonics(t[s], f[f"gauges/g{i:02d}/eta"][s], T, 1)[0] for i in range(x.size)])
    fit = paddle_face_fit(x, a, T, depth, "flap", math.pi * S / T, np.arange(-1.0, 1.98, 0.02) * case.h)
    assert 0.6 <= fit.offset / case.h <= 1.4, fit
    assert fit.misfit < 0.02, fit


@pytest.mark.slow
def test_absorber_estimates_its_correction_displacement_at_the_wave_frequency():
    """The absorber's estimate X_w of its correction's displacement at the design frequency
    (high-pass at 2 w made exact at w; fortran/stepper.f90 absorb_update), recorded in
    the paddle state, against the first harmonic of the correction's displacement itself
    (least squares over the last two periods: the independent reference), in the
    reflecting-wall flume at dx = 0.02 once the wall's wave has been back for 3 s. For
    a steady sinusoid the estimate is exact at w; what is left is the correction's
    build-up (about 3% per period here, against the estimate's group delay of 0.13 T),
    hence 5% in amplitude and 5 degrees in phase. Measured (session 32): 1.020 and +0.1
    degrees over this test's 6.7-8.4 s (1.011, -0.6 over 6.3-8.0 s; 1.034, -2.3 over
    5.5-7.2 s, while the correction grew from 0.65 to 0.8 of the target's half stroke)."""
    from sphflume import layout as L
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    from sphflume.wave_analysis import harmonics
    case = load_case(ROOT / "cases" / "test_flume.toml", [
        "output.progress=false", "resolution.dx=0.02", 'absorber.type="none"', f"time.t_end={T_END}",
        f"tank.length={FLUME}", f"water[0].width={FLUME}", "wavemaker.absorbing=true"])
    T = case.wavemaker.period
    sim = Simulation(build_scene(case))
    t, xc, xw = [], [], []
    while sim.t < case.time.t_end - 1e-9:
        report = sim.advance(min(sim.t + T / 40, case.time.t_end))
        assert not report.failed, sim.failure_message(report)
        t.append(sim.t)
        xc.append(sim.paddle[L.PS_XC])
        xw.append(sim.paddle[L.PS_XC_W])
    t, xc, xw = map(np.asarray, (t, xc, xw))
    last = t >= t[-1] - 2 * T
    a_c = harmonics(t[last], xc[last], T, 2)[0]
    a_w = harmonics(t[last], xw[last], T, 2)[0]
    assert abs(a_c) > 0.3 * case.paddle_stroke / 2, f"correction {abs(a_c):.2e} m: too little came back to test"
    ratio, phase = abs(a_w) / abs(a_c), math.degrees(np.angle(a_w / a_c))
    assert abs(ratio - 1) <= 0.05 and abs(phase) <= 5.0, (
        f"X_w's first harmonic against X_c's: {ratio:.3f}, {phase:+.1f} deg (bound 5%, 5 deg)")


def incident_heights(absorbing: bool, tmp_path):
    """Test flume (h = 0.15 m, T = 0.8 s, H = 0.03 m) at dx = 0.01, shortened to 1.5 m
    with a reflecting far wall instead of the damping zone; incident height from the
    two-gauge split at 0.5 and 0.65 m in two-period windows every half period."""
    case = load_case(ROOT / "cases" / "test_flume.toml", [
        "output.progress=false", "resolution.dx=0.01", 'absorber.type="none"', f"time.t_end={T_END}",
        f"tank.length={FLUME}", f"water[0].width={FLUME}",
        f"wavemaker.absorbing={'true' if absorbing else 'false'}", 'gauge[0].name="g1"', "gauge[0].x=0.5"])
    case = dataclasses.replace(case, gauges=(*case.gauges, Gauge(name="g2", x=0.65)))
    out = run_case(case, tmp_path / f"absorbing_{absorbing}.h5", progress=False).path
    T, h, H = case.wavemaker.period, case.still_water_level, case.wave_height
    with h5py.File(out) as f:
        t, e1, e2 = f["gauges/g1/time"][:], f["gauges/g1/eta"][:], f["gauges/g2/eta"][:]
    k = waves.wavenumber(T, h)
    rows = []
    for lo in np.arange(2.4, T_END - 2 * T + 1e-9, T / 2):
        s = (t >= lo) & (t < lo + 2 * T)
        a_i, a_r, _ = reflection_two_gauges(t[s], e1[s], e2[s], 0.15, k, T)
        rows.append((lo, 2 * a_i / H, 2 * a_r / H))
    return rows


# a long validation run (~100 s on a 2-core machine): python -m benchmarks.validation
@pytest.mark.validation
def test_absorbing_paddle_keeps_the_incident_wave(tmp_path):
    """Linear group speed 0.75 m/s: the ramped wave (2 periods) is at the gauges by
    ~2.4 s, off the wall at 2 s, back at the paddle at 4 s and, re-reflected by a
    plain paddle, at the gauges from ~4.7 s. "Before" is the windows that end by 4.7 s
    (incident height that of the paddle); "after" the windows from 5.6 s on. An
    absorbing paddle keeps the incident wave within 10% of "before"; a plain paddle
    re-reflects the wall's wave and the incident height swings away from it
    (`python -m benchmarks.absorbing_paddle wall` runs both; measured at the wave cases'
    numerics, session 32, before / after: absorbing 1.028-1.037 / 1.013-1.037 H, i.e.
    after / before 0.98-1.00 (1.04-1.07 with the lock-in estimate before it); plain
    (session 15) 1.022-1.041 / 0.668-0.730 H). 10% is the split's
    noise on two periods plus what a first-order absorber tuned to one frequency leaves
    of a wave that is not linear (H/h = 0.2 here) and of the SPH paddle's own wave
    where it differs from theory; until session 15 the correction's own near field was
    left out, which alone leaves 17% of the returning wave unabsorbed here
    (docs/equations.md, "Absorbing paddle"), and this test was a strict xfail at 1.17."""
    rows = incident_heights(True, tmp_path)
    before = [h for lo, h, _ in rows if lo + 1.6 <= 4.7]
    after = [h for lo, h, _ in rows if lo >= 5.6]
    assert len(before) >= 2 and len(after) >= 2, rows
    ref = float(np.mean(before))
    lo, hi = min(after) / ref, max(after) / ref
    assert 0.9 <= lo and hi <= 1.1, f"incident height after / before the wall's wave: {lo:.3f}-{hi:.3f} (bound 0.9-1.1)"


BOX_PERIOD = 0.87   # s, the breakwater case's wave (cases/floating_breakwater.toml)
BOX_PERIODS = 20    # the reflection time: 20 periods after the 2-period ramp
BOX_SETTLED = 5.1   # s: the first window whose wave at 1 L has the paddle's full height
                    # (front at c_g = 0.68 m/s plus the ramp), as in benchmarks/RESULTS.md


# a long validation run (~10 min on one core at dx = 0.02): python -m benchmarks.validation
@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason="issue 11, not met: with a fixed box 2 m from the absorbing flap the "
                   "incident wave at 1 L stays within 0.85-0.98 H at dx = 0.02 (this test, session 32's high-passed "
                   "estimate of the correction's displacement; 0.81-1.02 H with the lock-in before it) against "
                   "0.95-1.05; with wavemaker.absorbing_face = h, the face the water sees, 0.91-1.05 H (session 32)")
def test_absorbing_flap_holds_the_wave_against_a_fixed_box(tmp_path):
    """Issue 11's check: the breakwater flume (dx = 0.02, the quick-start numerics) with
    the box held (dof = "none"), reflecting for 20 periods. The incident height at one
    wavelength (two-gauge split, 1.18 and 1.43 m, two-period windows every period)
    must stay within 5% of the target from the first settled window to the end: 5% is
    the issue's bound; at dx = 0.02 the wave also loses ~1% on its way to 1 L
    (cases/floating_breakwater.toml), well inside it."""
    t_end = (2 + BOX_PERIODS) * BOX_PERIOD
    case = load_case(ROOT / "cases" / "floating_breakwater.toml", [
        "output.progress=false", 'body[0].dof="none"', f"time.t_end={t_end}", "wavemaker.absorbing=true",
        "output.snapshot_every=5"])
    case = dataclasses.replace(case, gauges=(Gauge(name="g1", x=1.18), Gauge(name="g2", x=1.43)))
    out = run_case(case, tmp_path / "box.h5", progress=False).path
    T, h, H = case.wavemaker.period, case.still_water_level, case.wave_height
    assert T == pytest.approx(BOX_PERIOD)
    with h5py.File(out) as f:
        t, e1, e2 = f["gauges/g1/time"][:], f["gauges/g1/eta"][:], f["gauges/g2/eta"][:]
    k = waves.wavenumber(T, h)
    heights = []
    for lo in np.arange(BOX_SETTLED, t[-1] - 2 * T + 1e-9, T):
        s = (t >= lo) & (t < lo + 2 * T)
        a_i, _, _ = reflection_two_gauges(t[s], e1[s], e2[s], 0.25, k, T)
        heights.append(2 * a_i / H)
    assert len(heights) >= 15, heights
    lo, hi = min(heights), max(heights)
    assert 0.95 <= lo and hi <= 1.05, (f"incident height at 1 L over {len(heights)} windows: {lo:.3f}-{hi:.3f} H "
                                       f"(bound 0.95-1.05): {' '.join(f'{x:.3f}' for x in heights)}")
