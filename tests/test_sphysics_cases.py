"""The published SPHysics 2D demonstration cases, run here and compared with SPHysics's own
run of the same input (issue 19). The references are SPHysics's numbers
(tests/reference/sphysics_caseN.csv, how they were made in each header); the case files
(cases/sphysics/caseN.toml) translate the inputs field by field and list what differs.
Cases 1 to 4, 6 and 7.

Case 1, dam break in a box (column 1 x 2 m, box 4 x 4 m, its resolution: 4,418 fluid
particles here, 4,322 there): the front and the column's height at the left wall at
SPHysics's output times (every 0.02 s) until the front reaches the right wall (0.66 s).

Tolerance, code to code: both codes discretise the same equations at the same particle
volume and h, but on different start lattices (its BCC, our square one) and with the wall
rows at different stand-offs (case file header). Such differences are of the size of the
discretisation error at this resolution; our own dam-break front moves by 0.042 a (RMS)
when dx is halved from a/50 (benchmarks/RESULTS.md, session 6), first order in dx, so at
a/47 about 0.045 a. Bound: RMS difference <= 0.05 m (a = 1 m) for the front and for the
column height. Measured (python -m benchmarks.sphysics_cases compare --dx-factor 1 0.5,
benchmarks/tables/sphysics_case1.csv): front 0.024 m, height 0.050 m at this dx; our own
front moves 0.061 m RMS (height 0.020 m) when dx is halved, so the front agrees with
SPHysics to within our discretisation error and the height sits at the bound (ours
stands up to 0.10 m higher at 0.3-0.5 s, a difference that halving dx does not remove:
0.045 m at dx/2; benchmarks/RESULTS.md, session 17).
Case 1 is also Koshizuka & Oka's (1996) experiment at a = 1 m: its front is compared with
theirs too (test_case1_front_as_close_to_the_experiment_as_sphysics).
"""
import numpy as np
import pytest

from sphflume.case import load_case
from sphflume.run import run_case

from conftest import ROOT
from sphysics_reference import COMPARED_UNTIL, differences, front_against_experiment, stoker_bore

BOUND = 0.05      # m, RMS, see the module docstring


def best_lag(case: int, run_file, figure: str) -> float:
    """The lag [s] of our record of `figure` behind SPHysics's that correlates best, in steps
    of 0.01 s within +-0.5 s (over SPHysics's outputs where it has a value)."""
    from sphysics_reference import our_figures, read_reference
    t_ref, ref, _ = read_reference(case)
    t, ours = our_figures(case, run_file)
    ok = np.isfinite(ref[figure])
    v = ref[figure][ok] - ref[figure][ok].mean()
    lags = np.arange(-0.5, 0.5001, 0.01)
    corr = []
    for lag in lags:
        w = np.interp(t_ref[ok] + lag, t, ours[figure])
        corr.append(np.sum((w - w.mean()) * v))
    return float(lags[int(np.argmax(corr))])


def assert_within(case: int, run_file, figure: str, bound: float, min_outputs: int, where: str = "") -> None:
    """Our figure's RMS difference from SPHysics's within `bound` [m], over at least
    `min_outputs` of its output times (the message gives the measured value)."""
    d = differences(case, run_file)[figure]
    assert d["n"] >= min_outputs
    assert d["rms"] <= bound, f"case {case}{where}, {figure}: RMS difference {d['rms']:.4f} m (bound {bound:.4f} m)"


def assert_in_phase(case: int, run_file, figure: str, lag: float) -> None:
    """The best lag of our record behind SPHysics's within `lag` [s]."""
    best = best_lag(case, run_file, figure)
    assert abs(best) <= lag + 1e-9, f"case {case} {figure}: ours lags SPHysics's by {best:.2f} s"


@pytest.fixture(scope="module")
def case1_run(tmp_path_factory):
    case = load_case(ROOT / "cases" / "sphysics" / "case1.toml",
                     [f"time.t_end={COMPARED_UNTIL[1] + 0.04}", "output.progress=false"])
    return run_case(case, tmp_path_factory.mktemp("sphysics") / "case1.h5", progress=False).path


@pytest.mark.slow
@pytest.mark.parametrize("figure", ["front_x", "wall_height"])
def test_case1_against_sphysics(case1_run, figure):
    assert_within(1, case1_run, figure, BOUND, 30)


# Case 1 against the experiment it reproduces: Koshizuka & Oka's (1996) column, a = 1 m wide and
# 2a high in a tank 4a long. The front Z = x / a at their times up to its arrival at the right
# wall (t <= 0.66 s, 12 of their points), no time shift. We have no measure of the experiment's
# own spread; the independent yardstick is SPHysics's error against it at the same particle
# volume. Both codes solve the same model (the column released at once, no bed friction, no
# air), whose departure from the experiment is the bulk of either error, so ours may exceed
# SPHysics's by the discretisation error we carry at this dx: our front's RMS change when dx is
# halved (CASE1_DX_CHANGE; python -m benchmarks.sphysics_cases compare --case 1 --dx-factor 1 0.5).
# Measured (python -m benchmarks.sphysics_cases experiment RUN.h5 ..., benchmarks/RESULTS.md session
# 24): SPHysics 0.065, ours 0.077 at this dx and 0.127 at dx / 2: the front leads the experiment
# more as dx shrinks, as our own dam break does (tests/test_dam_break.py), so this is not a
# convergence to the experiment but a check that we are as close to it as SPHysics.
CASE1_DX_CHANGE = 0.061   # m (a = 1 m)


@pytest.mark.slow
def test_case1_front_as_close_to_the_experiment_as_sphysics(case1_run):
    from sphysics_reference import our_figures, read_reference
    t_ref, ref, _ = read_reference(1)
    theirs, n_theirs = front_against_experiment(t_ref, ref["front_x"], COMPARED_UNTIL[1])
    t, ours_fig = our_figures(1, case1_run)
    ours, n_ours = front_against_experiment(t, ours_fig["front_x"], COMPARED_UNTIL[1])
    assert n_theirs == n_ours >= 10
    assert ours <= theirs + CASE1_DX_CHANGE, (f"case 1 front against Koshizuka & Oka: RMS of Z {ours:.4f} (SPHysics "
                                             f"{theirs:.4f}; bound {theirs + CASE1_DX_CHANGE:.4f})")


# Case 2, dam break over a wet bed released by a gate lifted at 1.5 m/s (7,206 fluid particles
# here at SPHysics's particle volume, 7,026 there): the bore's front and the depth at x = 0.6,
# 0.9 and 1.2 m at its outputs over the whole 1.2 s.
# The timed suite runs it at twice that spacing (1,812 fluid, ~30 s). Tolerance, code to code,
# from our own convergence and not from SPHysics, as for cases 3 and 4: twice our RMS change
# from 2 dx to dx (the Richardson estimate of our error at 2 dx, first order). Changes over
# the 1.2 s: front 0.0782, depth 0.6 m 0.0076, 0.9 m 0.0052, 1.2 m 0.0075 m (python -m
# benchmarks.sphysics_cases compare --case 2 --dx-factor 2 1, benchmarks/RESULTS.md session
# 19). Measured at 2 dx: 0.108 / 0.0103 / 0.0089 / 0.0087 m; at dx: 0.032 / 0.0066 / 0.0046 /
# 0.0028 m.
CASE2_FIGURES = ["bore_front_x", "depth_0.6", "depth_0.9", "depth_1.2"]
CASE2_BOUND = {"bore_front_x": 2 * 0.0782, "depth_0.6": 2 * 0.0076, "depth_0.9": 2 * 0.0052,
               "depth_1.2": 2 * 0.0075}   # m, RMS


def case2_at(factor: float, t_end: float | None = None):
    """Case 2 at factor x its spacing, the gate still two spacings wide."""
    path = ROOT / "cases" / "sphysics" / "case2.toml"
    base = load_case(path)
    sets = ["output.progress=false"] + ([f"time.t_end={t_end}"] if t_end is not None else [])
    if factor != 1:
        sets += [f"resolution.dx={factor * base.resolution.dx}", f"body[0].width={factor * base.bodies[0].width}"]
    return load_case(path, sets)


@pytest.fixture(scope="module")
def case2_coarse(tmp_path_factory):
    return run_case(case2_at(2), tmp_path_factory.mktemp("sphysics2") / "2dx.h5", progress=False).path


@pytest.mark.slow
@pytest.mark.parametrize("figure", CASE2_FIGURES)
def test_case2_against_sphysics(case2_coarse, figure):
    assert_within(2, case2_coarse, figure, CASE2_BOUND[figure], 115, " at 2 dx")


@pytest.mark.slow
def test_case2_gate_moves_as_prescribed(case2_coarse):
    # the driven body keeps its velocity whatever the water pushes: z(t) = z0 + w t exactly
    import h5py
    with h5py.File(case2_coarse, "r") as f:
        g = f["bodies/gate"]
        t, x, z, fz = g["time"][:], g["x"][:], g["z"][:], g["fz"][:]
    assert t[-1] == pytest.approx(1.2)
    assert np.allclose(z, 0.08 + 1.5 * t, rtol=0, atol=1e-12)
    assert np.allclose(x, 0.3893, rtol=0, atol=1e-12)
    assert np.max(np.abs(fz)) > 0   # the water does push on it



@pytest.mark.parametrize("h_tail", [0.02, 0.005, 0.1])
def test_stoker_bore_conserves_mass_and_momentum(h_tail):
    # the analytic reference of `benchmarks.sphysics_cases bore` (case 2's bore against
    # Stoker's ideal-fluid dam break over a wet bed), checked against its defining equations
    # in their conservation form, in the bore's frame: mass h0 S = h2 (S - u2), momentum
    # h0 S^2 + g h0^2 / 2 = h2 (S - u2)^2 + g h2^2 / 2, and the rarefaction's invariant
    # u2 + 2 sqrt(g h2) = 2 sqrt(g h1), each to 1e-9 of its terms; the bore is slower than the
    # dry-bed front 2 sqrt(g h1) and faster than a small wave on the bed
    g, h1 = 9.81, 0.15
    s, h2, u2 = stoker_bore(h1, h_tail, g)
    assert h_tail < h2 < h1
    assert h_tail * s == pytest.approx(h2 * (s - u2), rel=1e-9)
    assert h_tail * s ** 2 + 0.5 * g * h_tail ** 2 == pytest.approx(h2 * (s - u2) ** 2 + 0.5 * g * h2 ** 2, rel=1e-9)
    assert u2 + 2 * (g * h2) ** 0.5 == pytest.approx(2 * (g * h1) ** 0.5, rel=1e-9)
    assert (g * h_tail) ** 0.5 < s < 2 * (g * h1) ** 0.5
    with pytest.raises(ValueError, match="h_tail"):
        stoker_bore(h1, h1)

# At SPHysics's own resolution (a long validation run, ~2.5 min on 2 cores; python -m
# benchmarks.validation), until t = 0.6 s: the difference from SPHysics within our own RMS change
# from 2 dx to dx over the same outputs, measured in the test itself (the discretisation error
# at dx for a first-order method).
CASE2_FINE_UNTIL = 0.6


@pytest.fixture(scope="module")
def case2_runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("sphysics2_fine")
    return tuple(run_case(case2_at(f, CASE2_FINE_UNTIL), d / f"{f}dx.h5", progress=False).path for f in (1, 2))


@pytest.mark.validation
@pytest.mark.parametrize("figure", CASE2_FIGURES[:3])
def test_case2_at_sphysics_resolution(case2_runs, figure):
    from sphysics_reference import our_figures, read_reference
    fine, coarse = case2_runs
    t_ref = read_reference(2)[0]
    t_ref = t_ref[t_ref <= CASE2_FINE_UNTIL]
    (ta, a), (tb, b) = our_figures(2, fine), our_figures(2, coarse)
    change = np.interp(t_ref, tb, b[figure]) - np.interp(t_ref, ta, a[figure])
    bound = float(np.sqrt(np.mean(change ** 2)))
    d = differences(2, fine, CASE2_FINE_UNTIL)[figure]
    assert d["n"] >= 55
    assert d["rms"] <= bound, (f"case 2 {figure}: RMS difference from SPHysics {d['rms']:.4f} m, more than our "
                               f"own change from 2 dx to dx ({bound:.4f} m)")


# Case 3, waves from a flap hinged below the bed running up a 4.24 deg beach (SPHysics's
# input at dx = 0.01 m; 826 fluid particles here at dx = 0.02 m, 3,645 there at 0.01 m): the
# surface at x = 0.5, 1, 1.5, 2 and 2.5 m (SPHysics's frame) at its outputs over the whole
# 5 s, three waves. Run here at twice SPHysics's spacing (the suite's budget: ~40 s).
# Tolerance, code to code, from our own convergence and not from SPHysics: for each gauge
# twice our RMS change from 2 dx to dx (the Richardson estimate of our error at 2 dx, first
# order; per gauge since session 20, as cases 2 and 4): 0.0067 / 0.0120 / 0.0160 / 0.0172 /
# 0.0136 m (python -m benchmarks.sphysics_cases compare --case 3 --dx-factor 2 1, one thread,
# benchmarks/RESULTS.md session 20, after the repulsive paddle and beach fixes). Measured at
# 2 dx: 0.0094 / 0.0124 / 0.0184 / 0.0213 / 0.0175 m; at dx: 0.0081 / 0.0059 / 0.0102 / 0.0092 /
# 0.0091 m. The surface is the top particle within one spacing of the gauge plus half a
# spacing, read the same way from both codes' particles (tests/sphysics_reference.py).
# Phase: the paddle starts at full stroke as SPHysics's does; over the flat bed and at the
# beach's toe (0.5 and 1 m: no shoaling or breaking yet) the records' best lag is within
# one output interval (0.05 s; measured 0.00 s at 2 dx and at dx). A paddle started at rest
# instead would lag by a quarter period, 0.35 s.
CASE3_BOUND = {"surface_0.5": 2 * 0.0067, "surface_1": 2 * 0.0120, "surface_1.5": 2 * 0.0160,
               "surface_2": 2 * 0.0172, "surface_2.5": 2 * 0.0136}   # m, RMS, see above
CASE3_LAG = 0.05     # s


@pytest.fixture(scope="module")
def case3_run(tmp_path_factory):
    case = load_case(ROOT / "cases" / "sphysics" / "case3.toml", ["resolution.dx=0.02", "output.progress=false"])
    return run_case(case, tmp_path_factory.mktemp("sphysics3") / "case3.h5", progress=False).path


@pytest.mark.slow
@pytest.mark.parametrize("figure", [f"surface_{x:g}" for x in (0.5, 1.0, 1.5, 2.0, 2.5)])
def test_case3_against_sphysics(case3_run, figure):
    assert_within(3, case3_run, figure, CASE3_BOUND[figure], 95, " at 2 dx")


@pytest.mark.slow
@pytest.mark.parametrize("figure", ["surface_0.5", "surface_1"])
def test_case3_waves_in_phase_with_sphysics(case3_run, figure):
    assert_in_phase(3, case3_run, figure, CASE3_LAG)


# Case 4, a wedge sliding down a 1:2 slope into 3 m of water (a driven box on SPHysics's
# measured path, body.path; 6,234 fluid particles here at SPHysics's dx = 0.05 m, 6,291 there):
# the surface at x = 1.5, 3, 4.5 and 6 m (SPHysics's frame) over the whole 3 s, the wave the
# wedge makes running to the left wall. Run here at twice SPHysics's spacing (~2 min on 2 cores).
# Tolerance, code to code, from our own convergence: for each gauge twice our RMS change from
# 2 dx to dx (the Richardson estimate of our error at 2 dx, first order): changes 0.0170 /
# 0.0159 / 0.0239 / 0.0556 m (python -m benchmarks.sphysics_cases compare --case 4
# --dx-factor 2 1, benchmarks/RESULTS.md session 20, after the beach fix: no floor row left
# under the beach's). Measured at 2 dx: 0.0182 / 0.0316 / 0.0299 / 0.0661 m; at dx: 0.0240 /
# 0.0245 / 0.0203 / 0.0221 m. (Before the fix the 1.5 m gauge missed its bound at 2 dx, 0.0248
# m against 0.0246 m, a strict xfail; at dx it was 0.0285 m.)
CASE4_BOUND = {"surface_1.5": 2 * 0.0170, "surface_3": 2 * 0.0159, "surface_4.5": 2 * 0.0239,
               "surface_6": 2 * 0.0556}   # m, RMS


@pytest.fixture(scope="module")
def case4_run(tmp_path_factory):
    case = load_case(ROOT / "cases" / "sphysics" / "case4.toml", ["resolution.dx=0.1", "output.progress=false"])
    return run_case(case, tmp_path_factory.mktemp("sphysics4") / "case4.h5", progress=False).path


@pytest.mark.slow
@pytest.mark.parametrize("figure", ["surface_1.5", "surface_3", "surface_4.5", "surface_6"])
def test_case4_against_sphysics(case4_run, figure):
    assert_within(4, case4_run, figure, CASE4_BOUND[figure], 195, " at 2 dx")


@pytest.mark.slow
def test_case4_wedge_follows_the_measured_path(case4_run):
    # the wedge's centre on SPHysics's path at every body sample: x0 - s(t), z0 - s(t) / 2
    import h5py
    data = np.loadtxt(ROOT / "cases" / "sphysics" / "case4_wedge_path.csv", delimiter=",", comments="#")
    with h5py.File(case4_run, "r") as f:
        g = f["bodies/wedge"]
        t, x, z = g["time"][:], g["x"][:], g["z"][:]
    assert t[-1] == pytest.approx(3.0)
    np.testing.assert_allclose(x, 8.43 + np.interp(t, data[:, 0], data[:, 1]), rtol=0, atol=1e-9)
    np.testing.assert_allclose(z, 3.08 + np.interp(t, data[:, 0], data[:, 2]), rtol=0, atol=1e-9)


# Case 7, a focused wave group from a piston with prescribed motion running up a 1:20 beach onto
# a trapezoid (7,520 fluid particles here at SPHysics's dx = 0.02 m, 7,851 there): the surface at
# x = 1, 4, 7, 9 and 9.7 m (the last on the trapezoid's face) and the run-up on the trapezoid, at
# its outputs (every 0.04 s) over the whole 12 s. Our numerics differ from its input where ours
# differ from SPHysics's (cases/sphysics/case7.toml, "What differs and why": our Riemann solver
# in place of its Vila solver, pressure ghosts, its paddle's second record from t = 0, on our
# lattice), each checked on still water and for stability (python -m benchmarks.case7_numerics),
# not chosen by this comparison.
# A long validation run (python -m benchmarks.validation: ~13 min on one thread) at 1.25 x
# SPHysics's spacing, dx = 0.025 m (the coarsest at which 0.5 m is a whole number of rows and
# the paddle's face can be put on the lattice; at 2 dx the block would be filled to 0.48 m).
# Tolerance, code to code, from our own convergence: for each figure five times our RMS change
# from 1.25 dx to dx (the Richardson estimate of our error at 1.25 dx for a first-order method:
# r / (r - 1) = 5 at r = 1.25), CASE7_CHANGE (python -m benchmarks.sphysics_cases compare
# --case 7 --dx-factor 1.25 1, benchmarks/tables/sphysics_case7.csv, RESULTS session 23).
# The changes are kept to three significant figures: the table prints four decimals, 0.0028 m
# at x = 7 m, and five times that (0.0140 m) would fail a difference of 0.01401 m that five
# times the unrounded 0.002845 m (0.01422 m) passes. Measured at 1.25 dx: 0.0125 / 0.0095 /
# 0.0140 / 0.0109 / 0.0123 m at the five gauges, 0.0140 m for the run-up; at dx 0.0128 / 0.0094
# / 0.0128 / 0.0100 / 0.0113 / 0.0155 m. At x = 7 and 9 m the difference is within 2% of its
# bound (0.01401 against 0.01425 m, 0.01087 against 0.0111 m), close enough that a different
# thread count or compiler, which changes the order of a few sums, may move it across.
# At x = 1 m the criterion is not met (strict xfail): the difference there is the paddles'
# (SPHysics's first 0.4 s of its first record and its 6.4 mm jump to the second, and its
# stepped motion), which our convergence does not measure; it is the same at dx. Up the beach
# SPHysics's jump shows as a 1-2 cm precursor ahead of the group, within the bounds.
# (With delta-SPH 0.1 + alpha = 0.01 in place of the Riemann solver, the case's numerics until
# session 23, x = 1 m missed too, and the rest passed by more: our change was 1.4-3 times this
# one; benchmarks/tables/sphysics_case7_delta_alpha.csv.)
CASE7_FIGURES = ["surface_1", "surface_4", "surface_7", "surface_9", "surface_9.7", "runup_z"]
CASE7_CHANGE = {"surface_1": 0.00146, "surface_4": 0.00223, "surface_7": 0.00285, "surface_9": 0.00222,
                "surface_9.7": 0.00309, "runup_z": 0.00592}   # m, RMS
CASE7_LAG = 0.04    # s: one output interval


@pytest.fixture(scope="module")
def case7_coarse(tmp_path_factory):
    case = load_case(ROOT / "cases" / "sphysics" / "case7.toml",
                     ["resolution.dx=0.025", "wavemaker.signal_offset=0.01", "output.progress=false"])
    assert not [w for w in case.warnings if w.startswith("wavemaker: the piston starts")]
    return run_case(case, tmp_path_factory.mktemp("sphysics7") / "case7.h5", progress=False).path


@pytest.mark.validation
@pytest.mark.parametrize("figure", [
    pytest.param("surface_1", marks=pytest.mark.xfail(
        strict=True, reason="case 7 at x = 1 m: RMS difference 0.0125 m at 1.25 dx, bound 0.0073 m (5 x our "
                            "change 0.00146 m); the paddles' motions differ there (the case file's header)")),
    *CASE7_FIGURES[1:]])
def test_case7_against_sphysics(case7_coarse, figure):
    assert_within(7, case7_coarse, figure, 5 * CASE7_CHANGE[figure], 250, " at 1.25 dx")


# With our Riemann solver the group falls behind SPHysics's as it runs up the beach: best lag 0 /
# 0.04 / 0.08 / 0.12 / 0.12 s at x = 1, 4, 7, 9, 9.7 m at dx (0 / 0 / 0.08 / 0.12 / 0.16 s at 1.25
# dx), and it is lower (the record's standard deviation at 7 m 0.0239 m against SPHysics's
# 0.0306 m at dx, -22%; at 4 m -10%). With delta-SPH + alpha (the variant's runs) the group
# is in phase at every gauge (lags -0.04 to 0.04 s) and loses less (-13% at 7 m). Our solver's
# limiter dissipates the waves more (as in our own flume: benchmarks.wave_height_decay, RESULTS
# session 22), and a lower wave in shallow water travels more slowly: the likely cause of the
# lag (an estimate: 0.02 m lower crests in ~0.3 m of water slow sqrt(g (d + a)) by ~3%, 0.05 s
# over the 1.7 s from 4 to 7 m; RESULTS session 23). A strict xfail at 7 m with that lag.
CASE7_PHASE_XFAIL = pytest.mark.xfail(strict=True, reason="case 7 at x = 7 m: our group lags SPHysics's by 0.08 s "
                                                          "at 1.25 dx (and at dx), more than one output interval "
                                                          "(0.04 s); lower and slower with our Riemann solver")


@pytest.mark.validation
@pytest.mark.parametrize("figure", ["surface_4", pytest.param("surface_7", marks=CASE7_PHASE_XFAIL)])
def test_case7_group_in_phase_with_sphysics(case7_coarse, figure):
    # the group's arrival up the beach, before it breaks: the best lag within one output
    # interval (our paddle's 3.2 mm shift is 1.4 ms of travel; SPHysics's stepped paddle, which
    # holds still for each 0.01 s of its record and then jumps, is within 0.01 s of it)
    assert_in_phase(7, case7_coarse, figure, CASE7_LAG)


# Case 6, three 0.06 m squares of specific weight 1.0 in waves from case 3's paddle on a beach
# (5,042 fluid particles here at SPHysics's dx = 0.01 m, 5,254 there; cases/sphysics/case6.toml):
# the surface at x = 1 and 2 m and the squares' centres at its outputs (every 0.05 s) over the
# whole 7 s. Its Riemann solver is ours, as in case 7 (with pressure ghosts at the walls); its
# bodies' contact with the beach and each other is ours (body.friction = 0.2).
# A validation run (~2.5 min on one thread) at twice SPHysics's spacing. Tolerance, code to
# code, from our own convergence as for cases 3 and 4: twice our RMS change from 2 dx to dx,
# CASE6_CHANGE (python -m benchmarks.sphysics_cases compare --case 6 --dx-factor 2 1,
# benchmarks/tables/sphysics_case6.csv, RESULTS session 23; to three significant figures, as
# case 7's). Measured at 2 dx (at dx): surface 0.0092 (0.0094) and 0.0110 (0.0097) m; bodies' x
# 0.063 (0.067), 0.072 (0.081), 0.122 (0.110) m and z 0.060 (0.020), 0.022 (0.022), 0.020
# (0.021) m. The surface at x = 2 m passes at its bound (0.01099 against 0.01106 m).
# Where the criterion is not met (strict xfails): for the surface at 1 m and the second square
# the difference is a mean offset that halving dx does not remove, and about that mean it is
# within the bound (compare prints both); the third square rests on the beach:
# - surface at x = 1 m: 0.0092 m against 0.0087 m, 0.0094 m at dx; our mean level there is
#   7-8 mm below SPHysics's over the 7 s (-0.0074 m at 2 dx, -0.0079 at dx), 0.0055 m RMS
#   about it; the waves' height agrees. At x = 2 m the level differs by 6 mm too (-0.0063 m),
#   there within the bound. The water is up the beach: over 0.5-2 m both start with 2,700
#   particles and from 2 s on ours holds 81 fewer than SPHysics's (5.4 mm of level) while
#   beyond 3 m ours gains 20 where SPHysics's loses 65 (python -m benchmarks.sphysics_cases
#   water-budget, at dx; RESULTS session 23; with delta-SPH + alpha 94 and +49, session 21).
# - the squares float lower here. In still water before the waves arrive (0.35-1.05 s)
#   SPHysics's first two squares ride with their centres at 0.170 and 0.172 m, 1.5 cm above the
#   still surface less half their height (bottom 0.140 m, the surface 0.185 m in its frame: 75%
#   submerged, as a body of density 750 would), ours at 0.159 and 0.160 m at 2 dx, 0.154 and
#   0.155 m at dx (fully submerged, neutrally buoyant, as density 1000 is). The second square's
#   z is then that offset (-0.0183 m at 2 dx, -0.0186 at dx; 0.0119 m RMS about it) and its x a
#   drift 3.9 cm (6.2 cm at dx) further shoreward on average than SPHysics's (0.060 m RMS about
#   it). The third, dropped in from above the water, bobs back up there but settles onto the
#   beach here (test_case6_third_square_lands_on_the_beach), 2 cm lower and no longer carried
#   shoreward by the waves.
# (With delta-SPH 0.1 + alpha = 0.01, the case's numerics until session 23, our change from 2 dx
# to dx was larger, so were the bounds, and the second square passed: benchmarks/tables/
# sphysics_case6_delta_alpha.csv.)
CASE6_CHANGE = {"surface_1": 0.00434, "surface_2": 0.00553, "body1_x": 0.0406, "body1_z": 0.0462,
                "body2_x": 0.0344, "body2_z": 0.00755, "body3_x": 0.0162, "body3_z": 0.00243}   # m, RMS
_FLOATS_LOWER = "our neutrally buoyant square rides fully submerged, SPHysics's 75% (the comment above)"
CASE6_XFAIL = {
    "surface_1": "RMS difference 0.0092 m at 2 dx, bound 0.0087 m (2 x our change 0.00434 m); 0.0094 m at dx: "
                 "our mean level is 7 mm lower (-0.0074 m; 0.0055 m RMS about it): more of our water runs up the beach",
    "body2_x": "RMS difference 0.0716 m at 2 dx, bound 0.0688 m: ours drifts 3.9 cm further shoreward on average "
               "(0.060 m RMS about it); " + _FLOATS_LOWER,
    "body2_z": "RMS difference 0.0218 m at 2 dx, bound 0.0151 m: ours rides 1.8 cm lower (0.0119 m RMS about it); "
               + _FLOATS_LOWER,
    "body3_x": "RMS difference 0.122 m at 2 dx, bound 0.032 m: our neutrally buoyant square rests on the beach, "
               "SPHysics's floats (it rides 75% submerged)",
    "body3_z": "RMS difference 0.0202 m at 2 dx, bound 0.0049 m: our square rests on the beach, SPHysics's floats "
               "(it rides 75% submerged)"}
CASE6_LAG = 0.05    # s: one output interval


@pytest.fixture(scope="module")
def case6_coarse(tmp_path_factory):
    case = load_case(ROOT / "cases" / "sphysics" / "case6.toml", ["resolution.dx=0.02", "output.progress=false"])
    return run_case(case, tmp_path_factory.mktemp("sphysics6") / "case6.h5", progress=False).path


@pytest.mark.validation
@pytest.mark.parametrize("figure", [
    pytest.param(k, marks=pytest.mark.xfail(strict=True, reason=f"case 6 {k}: {CASE6_XFAIL[k]}"))
    if k in CASE6_XFAIL else k for k in CASE6_CHANGE])
def test_case6_against_sphysics(case6_coarse, figure):
    assert_within(6, case6_coarse, figure, 2 * CASE6_CHANGE[figure], 135, " at 2 dx")


@pytest.mark.validation
@pytest.mark.parametrize("figure", ["surface_1", "surface_2"])
def test_case6_waves_in_phase_with_sphysics(case6_coarse, figure):
    # as case 3's: the paddle starts at full stroke in both codes; measured 0.00 and 0.05 s at 2 dx
    assert_in_phase(6, case6_coarse, figure, CASE6_LAG)


def _lowest_corner_above_beach(case, x, z, theta, width, height):
    """Height of a box's lowest corner above the bed under it (the flat bed, then the beach)."""
    c, s = np.cos(theta), np.sin(theta)
    gaps = []
    for sx in (-0.5, 0.5):
        for sz in (-0.5, 0.5):
            px = x + c * sx * width - s * sz * height
            pz = z + s * sx * width + c * sz * height
            gaps.append(pz - np.maximum(0.0, case.absorber.slope * (px - case.beach_toe)))
    return np.min(gaps, axis=0)


def test_case6_third_square_lands_on_the_beach(tmp_path):
    # the third square (density 1000, neutrally buoyant) is dropped in turning from above the
    # water and sinks onto the beach (above); contact then holds it there: no corner ever below
    # the slope by more than the contact's resting overlap under its weight in air (0.01 dx:
    # docs/equations.md, "Body contact") and a tenth of dx for landing on a corner, and at rest
    # on it once landed (by 0.6 s). 0.9 s at 2 dx (the waves reach it later), ~20 s.
    case = load_case(ROOT / "cases" / "sphysics" / "case6.toml",
                     ["resolution.dx=0.02", "time.t_end=0.9", "output.progress=false"])
    run = run_case(case, tmp_path / "case6.h5", progress=False).path
    import h5py
    with h5py.File(run, "r") as f:
        g = f["bodies/square3"]
        t, x, z, th, w, cfz = (g[k][:] for k in ("time", "x", "z", "theta", "w", "contact_fz"))
    b = case.bodies[2]
    gap = _lowest_corner_above_beach(case, x, z, th, b.width, b.height)
    assert gap.min() > -0.1 * case.resolution.dx, f"a corner {-gap.min():.4f} m under the beach"
    landed = t >= 0.7
    assert np.abs(gap[landed]).max() < 0.1 * case.resolution.dx   # on it, not above
    assert np.abs(w[landed]).max() < 0.01                          # m/s: at rest
    assert cfz[landed].min() > 0                                   # the beach carries it
