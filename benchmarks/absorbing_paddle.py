"""Active absorption at the paddle: the incident wave near the paddle while a
reflection comes back, with and without `wavemaker.absorbing`.

    python -m benchmarks.absorbing_paddle wall [--dx 0.01] [--length 1.5] [--t-end 8.4]
        the test flume (h = 0.15 m, T = 0.8 s, H = 0.03 m) with a reflecting far wall
        at 1.5 m instead of its damping zone, 8.4 s; the suite runs the absorbing half
        (session 5's table: --length 2.25 --t-end 10)
    python -m benchmarks.absorbing_paddle box [--dx 0.02] [--periods 20]
        issue 11's check: the breakwater flume with the box fixed (dof = "none") 2 m from
        the flap, reflecting the waves for 20 periods; incident height at one
        wavelength from the two-gauge split (1.18 and 1.43 m)
    --paddle plain|absorbing|both|none  run one half (e.g. two processes side by side),
        both, or only tabulate the runs already in benchmarks/out
    --face F  the absorbing run with wavemaker.absorbing_face = F h (the measured face, below)
    --array  (box) also gauges every 0.05 m over 0.6-1.8 m, into their own files, and the
        incident height fitted over sub-arrays of them: does the two-gauge split read a local field?
    --no-near-field  the absorbing run without the correction's near-field term
        (wavemaker.absorbing_near_field = false; its own file, *_on_no_near_field_*)
    python -m benchmarks.absorbing_paddle trace box|wall [--dx D] [--periods N] [--no-near-field]
        the absorbing run of `box` or `wall` stepped through the Python API, the paddle's
        state (correction X_c, U_c, the surface eta_m at the paddle, its mean estimate and
        the lock-in amplitudes) recorded every T/20 into benchmarks/out/absorbing_trace_*.csv,
        and a table per period of the correction's mean and range and of the surface's mean
        and high-passed mean: whether, when and why the correction leaves the centre

    python -m benchmarks.absorbing_paddle face flap|piston [--dx D] [--boundary dbc|repulsive]
        where the plain paddle's wave comes from: the paddle alone in a flume without
        reflection (flap: the breakwater flume without its box, 6 s; piston: the test
        flume, 4.7 s), gauges every 0.05 m (flap; 0.025 m piston) from 2h beyond the
        paddle's reach to about one wavelength, each gauge's first harmonic over two-period
        windows fitted by linear
        wavemaker theory (near field included) of a paddle whose face is delta ahead of
        the nominal one, A(x) = beta A_theory(x - delta); prints delta (also in units of
        h) and beta, and the fit with delta = 0. The absorbing paddle predicts its own
        wave at its gauge from this theory, so a face the water sees elsewhere than
        the absorber assumes is a residual the absorber acts on

    python -m benchmarks.absorbing_paddle model [--rho 0.8] [--delay 5.9] [--tau 10] [--estimate highpass|lockin]
                                                [--beta 1] [--lead 0]
        no SPH: the absorber's loop (fortran/stepper.f90 absorb_update: its estimate of the
        correction's displacement at the design frequency, from a high-pass at 2 w since
        session 32 or, with --estimate lockin, from the lock-in it had until then, and its
        centring pull, tau = 10 T) in complex envelopes
        at the design frequency, for the breakwater's flap at dx = 0.02, with a perfect
        steady transfer (the paddle's own wave exactly what the absorber assumes) and a
        reflector that sends back rho of the outgoing wave after a round trip `delay`
        at a phase phi; the outgoing wave's height over two-period windows for eight
        phases: what the absorber's transient alone does to the incident wave. A
        narrowband model to zeroth order in the envelopes' rate of change (the paddle's
        own wave responds to its velocity envelope through the transfer at w); --beta and
        --lead make the paddle's real wave beta e^{i lead} times the one the absorber assumes

    python -m benchmarks.absorbing_paddle own-wave [--dx 0.02] [--face F]
        the absorbing flap alone in the breakwater flume without its box, 6 s: nothing comes
        back, so its correction is its own wave at its gauge misread; from the correction's
        first harmonic against the target's, the real wave against the one the absorber
        assumes (beta and lead, linear theory of the loop), the error `model --lead` weighs

Each of wall and box prints the incident and reflected heights over successive two-period windows,
for both paddles, and the wall time. Tables go to benchmarks/RESULTS.md."""
from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out"


def split_table(path: Path, g1: str, g2: str, H: float, T: float, depth: float, start: float,
                step: float | None = None) -> list[tuple]:
    """Incident and reflected height over two-period windows starting every `step` (T)."""
    from sphflume.wave_analysis import reflection_two_gauges
    from sphflume.waves import wavenumber
    with h5py.File(path) as f:
        x1, x2 = f["gauges"][g1].attrs["x"], f["gauges"][g2].attrs["x"]
        t, e1, e2 = f["gauges"][g1]["time"][:], f["gauges"][g1]["eta"][:], f["gauges"][g2]["eta"][:]
    rows = []
    for lo in np.arange(start, t[-1] - 2 * T + 1e-9, step or T):
        s = (t >= lo) & (t < lo + 2 * T)
        a_i, a_r, _ = reflection_two_gauges(t[s], e1[s], e2[s], x2 - x1, wavenumber(T, depth), T)
        rows.append((float(lo), 2 * a_i / H, 2 * a_r / H))
    return rows


ARRAY_X = np.round(np.arange(0.60, 1.80 + 1e-9, 0.05), 2)   # box --array: gauges 0.6-1.8 m every 0.05 m


def array_table(path: Path, H: float, T: float, depth: float, start: float) -> None:
    """box --array: the incident height in each two-period window from least squares over
    sub-arrays of gauges (incident + reflected progressive waves only, Mansard & Funke),
    against the test's pair: if the flume held only those two waves every sub-array would
    read the same and fit with a small residual; a local (evanescent) field of the paddle
    or of the box shows as a reading that depends on where the gauges are."""
    from sphflume.wave_analysis import harmonics, spatial_components
    from sphflume.waves import wavenumber
    k = wavenumber(T, depth)
    with h5py.File(path) as f:
        names = [n for n in f["gauges"] if n.startswith("array_")]
        x = np.array([float(f["gauges"][n].attrs["x"]) for n in names])
        t = f["gauges"][names[0]]["time"][:]
        eta = np.array([f["gauges"][n]["eta"][:] for n in names])
    subsets = {"0.60-1.20": (x >= 0.6) & (x <= 1.2), "0.90-1.50": (x >= 0.9) & (x <= 1.5),
               "1.20-1.80": (x >= 1.2) & (x <= 1.8), "0.60-1.80": np.ones_like(x, bool),
               "pair 1.20, 1.45": np.isin(x, (1.20, 1.45))}
    print(f"incident H / target by sub-array of gauges (m from the paddle; the box's face at 1.88 m), "
          f"[rms residual / rms]; the pair is the array's 1.20 and 1.45 m (the test's: 1.18 and 1.43, above)")
    print("| window [s] | " + " | ".join(subsets) + " |")
    print("|---|" + "---|" * len(subsets))
    for lo in np.arange(start, t[-1] - 2 * T + 1e-9, T):
        s = (t >= lo) & (t < lo + 2 * T)
        amps = np.array([harmonics(t[s], e[s], T, 1)[0] for e in eta])
        cells = []
        for sel in subsets.values():
            c, resid = spatial_components(x[sel], amps[sel], [k, -k])
            cells.append(f"{2 * abs(c[0]) / H:.3f} [{resid:.3f}]")
        print(f"| {lo:.2f}-{lo + 2 * T:.2f} | " + " | ".join(cells) + " |")


def run_pair(base: list[str], case_file: Path, extra_gauges: list[tuple[str, float]], tag: str, start: float,
             paddles: tuple[bool, ...] = (False, True), step_periods: float = 1.0, near_field: bool = True,
             face: float = 0.0):
    """Run the plain and/or absorbing paddle (each may run in its own process; the
    wall time is stored in the run file), then tabulate whichever files exist."""
    from sphflume.case import Gauge, load_case
    from sphflume.run import run_case
    results = {}
    for absorbing in (False, True):
        extra = ["wavemaker.absorbing_near_field=false"] if absorbing and not near_field else []
        if absorbing and face:
            extra.append(f"wavemaker.absorbing_face={face * load_case(case_file, base).h!r}")   # face in h
        case = load_case(case_file, base + [f"wavemaker.absorbing={'true' if absorbing else 'false'}",
                                             "output.progress=false", *extra])
        case = dataclasses.replace(case, gauges=tuple(Gauge(name=n, x=x) for n, x in extra_gauges))
        kind = ("on" if near_field else "on_no_near_field") if absorbing else "off"
        if absorbing and face:
            kind += f"_face{face:g}h"
        out = OUT / f"absorbing_{tag}_{kind}_dx{case.resolution.dx:g}.h5"
        out.parent.mkdir(parents=True, exist_ok=True)
        if absorbing in paddles:
            t0 = time.perf_counter()
            run_case(case, out, progress=False)
            with h5py.File(out, "a") as f:
                f.attrs["benchmark_wall_s"] = time.perf_counter() - t0
        if not out.exists():
            continue
        try:
            with h5py.File(out) as f:
                wall = float(f.attrs.get("benchmark_wall_s", float("nan")))
                complete = float(f["gauges"][extra_gauges[0][0]]["time"][-1]) >= case.time.t_end - 0.05
        except (OSError, KeyError):  # still being written by the other process, or incomplete
            continue
        if not complete:
            continue
        T, depth, H = case.wavemaker.period, case.still_water_level, case.wave_height
        results[absorbing] = (split_table(out, extra_gauges[0][0], extra_gauges[1][0], H, T, depth, start,
                                          step_periods * T), wall)
    if not results:
        print("no completed run to tabulate")
        return
    kinds = [k for k in (False, True) if k in results]
    names = {False: "plain paddle", True: "absorbing"}
    print("| window [s] | " + " | ".join(f"{names[k]} H_inc/H | H_refl/H" for k in kinds) + " |")
    print("|---|" + "---|---|" * len(kinds))
    for rows in zip(*(results[k][0] for k in kinds)):
        lo = rows[0][0]
        print(f"| {lo:.2f}-{lo + 2 * T:.2f} | " + " | ".join(f"{hi:.3f} | {hr:.3f}" for _, hi, hr in rows) + " |")
    print("wall: " + ", ".join(f"{names[k]} {results[k][1]:.0f} s" for k in kinds))
    if len(kinds) < 2:
        print(f"(no {names[not kinds[0]]} run of this case in {OUT}: run it with --paddle "
              f"{'plain' if kinds[0] else 'absorbing'} for the comparison)")


def face_offset(paddle: str, dx: float | None, boundary: str) -> None:
    """Fit the plain paddle's first-harmonic field along a reflection-free flume by
    linear theory of a paddle face shifted by delta (docs/equations.md, "Absorbing paddle")."""
    from sphflume.case import Gauge, load_case
    from sphflume.run import run_case
    from sphflume.wave_analysis import harmonics, paddle_face_fit
    from sphflume.waves import wavelength
    if paddle == "flap":
        dx = dx or 0.02
        case = load_case(ROOT / "cases" / "floating_breakwater.toml", [
            f"resolution.dx={dx}", f'boundary.model="{boundary}"', "time.t_end=6", "output.snapshot_every=0.5",
            "output.progress=false"]).companion()
        spacing = 0.05
    else:
        dx = dx or 0.005
        case = load_case(ROOT / "cases" / "test_flume.toml", [
            f"resolution.dx={dx}", f'boundary.model="{boundary}"', "time.t_end=4.7", "output.progress=false"])
        spacing = 0.025
    wm, h_depth = case.wavemaker, case.still_water_level
    T, S, H, w = wm.period, case.paddle_stroke, case.wave_height, 2 * np.pi / wm.period
    L = wavelength(T, h_depth)
    xs = np.arange(0.5 * S + 2 * case.h, 1.05 * L, spacing)   # 2h clear of the paddle at full stroke
    case = dataclasses.replace(case, gauges=tuple(Gauge(name=f"g{i:02d}", x=round(float(x), 4)) for i, x in enumerate(xs)),
                               warnings=[])
    out = OUT / f"paddle_face_{paddle}_{boundary}_dx{dx:g}.h5"
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if not out.exists():
        run_case(case, out, progress=False)
    wall = time.perf_counter() - t0
    with h5py.File(out) as f:
        names = sorted(n for n in f["gauges"] if n.startswith("g"))
        x = np.array([f["gauges"][n].attrs["x"] for n in names])
        t = f["gauges"][names[0]]["time"][:]
        eta = np.array([f["gauges"][n]["eta"][:] for n in names])
    offsets = np.arange(-1.0, 3.0, 0.02) * case.h
    offsets = offsets[offsets < x[0]]   # the theory holds in front of the face
    print(f"{paddle} paddle, {boundary}, dx = {dx:g} m, h = {case.h:.4f} m, T = {T:g} s, kh = {2 * np.pi / L * h_depth:.2f}; "
          f"{x.size} gauges {x[0]:.3f}-{x[-1]:.3f} m ({'run ' + format(wall, '.0f') + ' s' if wall > 1 else 'read'})")
    print("| window [s] | gauges | face offset [mm] | offset / h | scale | misfit | offset 0: lead [deg] | misfit |")
    print("|---|---|---|---|---|---|---|---|")
    ramp = wm.ramp_periods * T
    for lo in np.arange(ramp + T, t[-1] - 2 * T + 1e-9, T):
        s = (t >= lo) & (t < lo + 2 * T)
        reach = x <= x[0] + 0.9 * (lo - ramp) * 0.5 * L / T   # where the ramped front has passed (c_g >= c/2)
        a = np.array([harmonics(t[s], e[s], T, 1)[0] for e in eta[reach]])
        fit = paddle_face_fit(x[reach], a, T, h_depth, wm.type, w * S / 2, offsets, wm.hinge_below_bed)
        print(f"| {lo:.2f}-{lo + 2 * T:.2f} | {x[reach][0]:.2f}-{x[reach][-1]:.2f} m | {fit.offset * 1e3:.1f} | "
              f"{fit.offset / case.h:.2f} | {fit.scale:.3f} | {fit.misfit:.3f} | {np.degrees(fit.lead_unshifted):+.1f} | "
              f"{fit.misfit_unshifted:.3f} |")


def envelope_model(rho: float, delay: float, tau_periods: float, estimate: str = "highpass",
                   beta: float = 1.0, lead_deg: float = 0.0,
                   t_end: float = 22 * 0.87, dt: float = 0.002) -> list[tuple[float, float]]:
    """The absorber's loop in complex envelopes (X_c = Re(Xi e^{iwt}); see `model` above).
    From absorb_update: U_c = -(X_c - X_w)/T_c - G (eta - c_u U_t - c_x (X_t + X_w)) / (2cos - G c_u),
    T_c = tau/10, and the correction's displacement at w, X_w, estimated
      highpass (the solver since session 32): X_w = (1 + r^2) X_hp - (r/w) U_c, X_hp the
        displacement high-passed at r w (r = waves.ABSORB_HIGH_PASS), U_c solved for;
      lockin (until session 31): X_w from a lock-in of U_c with time constant tau/5.
    The surface at the gauge eta = b T(w) (U_t + U_c) + 2cos R, T = c_u + c_x/(iw), with
    b = beta e^{i lead}: the paddle's own wave, everywhere, beta times what the absorber
    assumes and leading it by `lead` (1 and 0: exactly what it assumes). Outgoing wave
    O = b (U_t + U_c)/G + R, returning R(t) = rho e^{-i phi} O(t - delay). Returns (min, max)
    outgoing H / target per phase."""
    from sphflume.case import load_case
    from sphflume.waves import ABSORB_HIGH_PASS, absorption_coefficients
    case = load_case(ROOT / "cases" / "floating_breakwater.toml", ["wavemaker.absorbing=true"])
    T, S, H = case.wavemaker.period, case.paddle_stroke, case.wave_height
    w = 2 * np.pi / T
    co = absorption_coefficients(T, case.still_water_level, "flap", 2 * case.h)
    G, cu, cx, c2 = co["gain"], co["c_u"], co["c_x"], co["two_cos_kd"]
    tau_l, tau_c, ramp = tau_periods * T / 5, tau_periods * T / 10, case.wavemaker.ramp_periods * T
    r, den = ABSORB_HIGH_PASS, c2 - G * cu
    transfer = cu + cx / (1j * w)
    b = beta * np.exp(1j * np.radians(lead_deg))   # the paddle's real wave against the assumed one
    n, lag = int(t_end / dt), int(round(delay / dt))
    t = np.arange(n + 1) * dt
    print(f"breakwater flap, dx = 0.02 (G = {G:.3f} 1/s, c_u = {cu:.4f}, c_x = {cx:.4f} 1/s, 2 cos kd = {c2:.3f}); "
          f"reflector rho = {rho:g} after {delay:g} s; tau = {tau_periods:g} T; the paddle's wave {beta:g} "
          f"times the assumed, leading by {lead_deg:g} deg; X_w by "
          + (f"high-pass at {r:g} w" if estimate == "highpass" else f"lock-in over {tau_l / T:g} T"))
    print("| phase phi [deg] | outgoing H / target, two-period windows from 5.1 s, every T | range |")
    print("|---|---|---|")
    ranges = []
    for phi in np.radians(np.arange(0, 360, 45)):
        out = np.zeros(n + 1, complex)
        xi, state = 0j, 0j   # X_c's envelope; the lock-in amplitude A or X_hp's envelope
        for i in range(n + 1):
            ramp_factor = 0.5 * (1 - np.cos(np.pi * t[i] / ramp)) if t[i] < ramp else 1.0
            u_t = ramp_factor * 0.5 * S * w
            back = rho * np.exp(-1j * phi) * out[i - lag] if i >= lag else 0j
            if estimate == "highpass":
                # X_w = p - (r/w) u_c, p = (1 + r^2) X_hp: the terms in u_c moved to the left
                # (the target's own wave is subtracted as assumed: (b - 1) T u_t is left)
                p = (1 + r * r) * state
                lhs = 1 + (G / den) * (b * transfer + cx * r / w) + r / (w * tau_c)
                u_c = (-(xi - p) / tau_c - (G / den) * ((b - 1) * transfer * u_t + c2 * back - cx * p)) / lhs
                state += (u_c - (1j * w + r * w) * state) * dt
            else:
                x_w = state / (1j * w)
                u_c = ((-(xi - x_w) / tau_c - (G / den) * ((b - 1) * transfer * u_t + c2 * back - cx * x_w))
                       / (1 + (G / den) * b * transfer))
                state += (u_c - state) * dt / tau_l
            out[i] = b * (u_t + u_c) / G + back
            xi += (u_c - 1j * w * xi) * dt
        heights = [2 * np.abs(out[(t >= lo) & (t < lo + 2 * T)]).mean() / H for lo in np.arange(5.1, t[-1] - 2 * T, T)]
        ranges.append((min(heights), max(heights)))
        print(f"| {np.degrees(phi):.0f} | {' '.join(f'{x:.3f}' for x in heights)} | {min(heights):.3f}-{max(heights):.3f} |")
    print(f"over all phases: {min(r[0] for r in ranges):.3f}-{max(r[1] for r in ranges):.3f} H")
    return ranges


def own_wave(dx: float, face: float) -> None:
    """The absorbing flap alone in the breakwater flume without its box (nothing comes
    back): whatever correction it makes is its own wave at its gauge read wrongly. In
    steady state, with the real wave b = beta e^{i lead} times the assumed one, the
    correction's velocity against the target's is kappa = -G (b - 1) T_g / (2 cos kd + G (b - 1) T_g)
    (T_g = c_u + c_x/(iw), the assumed transfer to the gauge; docs/equations.md), so the
    measured kappa gives b: the error the model above says the box tolerates to ~3 degrees."""
    from sphflume import layout as L
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    from sphflume.wave_analysis import harmonics
    from sphflume.waves import absorption_coefficients
    base = load_case(ROOT / "cases" / "floating_breakwater.toml", [f"resolution.dx={dx}"])
    case = load_case(ROOT / "cases" / "floating_breakwater.toml", [
        f"resolution.dx={dx}", "time.t_end=6", "wavemaker.absorbing=true", "output.progress=false",
        f"wavemaker.absorbing_face={face * base.h!r}"]).companion()
    T, S = case.wavemaker.period, case.paddle_stroke
    w = 2 * np.pi / T
    co = absorption_coefficients(T, case.still_water_level, "flap", 2 * case.h - case.wavemaker.absorbing_face)
    G, c2 = co["gain"], co["two_cos_kd"]
    t_g = co["c_u"] + co["c_x"] / (1j * w)
    sim = Simulation(build_scene(case))
    t, xc = [], []
    t0 = time.perf_counter()
    while sim.t < case.time.t_end - 1e-9:
        report = sim.advance(min(sim.t + T / 40, case.time.t_end))
        if report.failed:
            raise SystemExit(sim.failure_message(report))
        t.append(sim.t)
        xc.append(sim.paddle[L.PS_XC])
    t, xc = np.asarray(t), np.asarray(xc)
    print(f"absorbing flap alone, dx = {dx:g}, absorbing_face = {face:g} h ({time.perf_counter() - t0:.0f} s wall); "
          f"target X_t = (S/2) sin(wt), S = {S * 1e3:.1f} mm")
    print("| window [s] | correction / target (kappa) | phase [deg] | the real wave against the assumed: beta | lead [deg] |")
    print("|---|---|---|---|---|")
    for lo in np.arange(case.wavemaker.ramp_periods * T + T, t[-1] - 2 * T + 1e-9, T / 2):
        sel = (t >= lo) & (t < lo + 2 * T)
        kappa = harmonics(t[sel], xc[sel], T, 1)[0] / (-0.5j * S)
        b = 1 - c2 * kappa / ((1 + kappa) * G * t_g)
        print(f"| {lo:.2f}-{lo + 2 * T:.2f} | {abs(kappa):.3f} | {np.degrees(np.angle(kappa)):+.0f} | "
              f"{abs(b):.3f} | {np.degrees(np.angle(b)):+.1f} |")


def trace(base: list[str], case_file: Path, tag: str, near_field: bool) -> None:
    """Step the absorbing case in T/20 chunks and record the paddle state (layout.PS_*)."""
    from sphflume import layout as L
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    extra = [] if near_field else ["wavemaker.absorbing_near_field=false"]
    case = load_case(case_file, base + ["wavemaker.absorbing=true", "output.progress=false", *extra])
    T, S, H = case.wavemaker.period, case.paddle_stroke, case.wave_height
    sim = Simulation(build_scene(case))
    rows = []
    t0 = time.perf_counter()
    while sim.t < case.time.t_end - 1e-9:
        report = sim.advance(min(sim.t + T / 20, case.time.t_end))
        if report.failed:
            raise SystemExit(sim.failure_message(report))
        ps = sim.paddle
        rows.append((sim.t, ps[L.PS_XC], ps[L.PS_UC], ps[L.PS_ETA], ps[L.PS_ETA_MEAN], ps[L.PS_XC_HP], ps[L.PS_XC_W],
                     ps[L.PS_ETA_RE], ps[L.PS_ETA_IM], ps[L.PS_ETA_MEAN2]))
    out = OUT / f"absorbing_trace_{tag}{'' if near_field else '_no_near_field'}_dx{case.resolution.dx:g}.csv"
    a = np.array(rows)
    np.savetxt(out, a, delimiter=",", header="t_s,x_correction_m,u_correction_m_s,eta_m,eta_mean_m,x_correction_highpass_m,x_correction_w_m,eta_re_m,eta_im_m,eta_mean2_m",
               comments="")
    print(f"wrote {out} ({time.perf_counter() - t0:.0f} s wall); stroke S = {S * 1e3:.1f} mm, H = {H * 1e3:.1f} mm")
    print("| period | t [s] | mean X_c / S | min X_c / S | max X_c / S | mean eta_m / H | mean eta_m - mean estimate / H |")
    print("|---|---|---|---|---|---|---|")
    for n in range(int(a[-1, 0] / T)):
        s = (a[:, 0] > n * T) & (a[:, 0] <= (n + 1) * T)
        print(f"| {n + 1} | {(n + 1) * T:.2f} | {a[s, 1].mean() / S:+.3f} | {a[s, 1].min() / S:+.3f} | "
              f"{a[s, 1].max() / S:+.3f} | {a[s, 3].mean() / H:+.3f} | {(a[s, 3] - 2 * a[s, 4] + a[s, 9]).mean() / H:+.3f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("which", choices=("wall", "box", "trace", "face", "model", "own-wave"))
    ap.add_argument("trace_of", nargs="?", choices=("wall", "box", "flap", "piston"),
                    help="trace: which absorbing run (wall, box); face: which paddle (flap, piston)")
    ap.add_argument("--boundary", choices=("dbc", "repulsive"), default="dbc", help="face: the wall model")
    ap.add_argument("--face", type=float, default=0.0,
                    help="wall, box: the absorbing run with wavemaker.absorbing_face = FACE smoothing lengths "
                         "(its own file, *_on_face*h_*)")
    ap.add_argument("--rho", type=float, default=0.8, help="model: the reflector's reflection coefficient")
    ap.add_argument("--delay", type=float, default=5.9, help="model: the round trip paddle-reflector-paddle, s")
    ap.add_argument("--tau", type=float, default=10.0, help="model: the absorber's tau in periods (10 in the solver)")
    ap.add_argument("--estimate", choices=("highpass", "lockin"), default="highpass",
                    help="model: how the absorber estimates its correction's displacement at the design "
                         "frequency (highpass: the solver since session 32; lockin: until session 31)")
    ap.add_argument("--beta", type=float, default=1.0,
                    help="model: the paddle's real wave, beta times the one the absorber assumes")
    ap.add_argument("--lead", type=float, default=0.0,
                    help="model: ... and leading it by this many degrees (session 31 measured 9-11 at dx = 0.02 "
                         "for the nominal face)")
    ap.add_argument("--dx", type=float)
    ap.add_argument("--periods", type=float, default=20.0)
    ap.add_argument("--length", type=float, default=1.5, help="wall: flume length, m")
    ap.add_argument("--t-end", type=float, default=8.4, help="wall: simulated time, s")
    ap.add_argument("--paddle", choices=("plain", "absorbing", "both", "none"), default="both",
                    help="which paddle to run now (two processes with OMP_NUM_THREADS=1 use both cores "
                         "better than one after the other); 'none' only tabulates existing runs")
    ap.add_argument("--array", action="store_true",
                    help="box: also gauges every 0.05 m from 0.6 to 1.8 m (own file, absorbing_box_array_*), and "
                         "the incident height from least squares over sub-arrays of them: whether the split reads "
                         "a local field of the paddle or the box")
    ap.add_argument("--no-near-field", action="store_true",
                    help="the absorbing paddle without its correction's near-field term "
                         "(wavemaker.absorbing_near_field = false, the absorber before session 15)")
    args = ap.parse_args()
    if args.which == "model":
        envelope_model(args.rho, args.delay, args.tau, args.estimate, args.beta, args.lead)
        return
    if args.which == "own-wave":
        own_wave(args.dx or 0.02, args.face)
        return
    if args.which == "face":
        if args.trace_of not in ("flap", "piston"):
            ap.error("face: say which paddle, flap or piston")
        face_offset(args.trace_of, args.dx, args.boundary)
        return
    if args.which == "trace":
        if args.trace_of not in ("wall", "box"):
            ap.error("trace: say which run, box or wall")
        if args.trace_of == "wall":
            trace([f"resolution.dx={args.dx or 0.01}", 'absorber.type="none"', f"time.t_end={args.t_end}",
                   f"tank.length={args.length}", f"water[0].width={args.length}"],
                  ROOT / "cases" / "test_flume.toml", f"wall_{args.length:g}", not args.no_near_field)
        else:
            trace([f"resolution.dx={args.dx or 0.02}", 'body[0].dof="none"',
                   f"time.t_end={2 * 0.87 + args.periods * 0.87}"],
                  ROOT / "cases" / "floating_breakwater.toml", "box", not args.no_near_field)
        return
    paddles = {"plain": (False,), "absorbing": (True,), "both": (False, True), "none": ()}[args.paddle]
    if args.which == "wall":
        dx = args.dx or 0.01
        run_pair([f"resolution.dx={dx}", 'absorber.type="none"', f"time.t_end={args.t_end}",
                  f"tank.length={args.length}", f"water[0].width={args.length}"],
                 ROOT / "cases" / "test_flume.toml", [("g1", 0.5), ("g2", 0.65)], f"wall_{args.length:g}", 2.4, paddles,
                 step_periods=0.5, near_field=not args.no_near_field, face=args.face)
    else:
        dx = args.dx or 0.02
        t_end = 2 * 0.87 + args.periods * 0.87
        gauges = [("one_wavelength", 1.18), ("pair", 1.43)]
        if args.array:
            gauges += [(f"array_{x:.2f}", float(x)) for x in ARRAY_X]
        tag = "box_array" if args.array else "box"
        run_pair([f"resolution.dx={dx}", 'body[0].dof="none"', f"time.t_end={t_end}", "output.snapshot_every=0.5"],
                 ROOT / "cases" / "floating_breakwater.toml", gauges, tag, 2.5, paddles,
                 near_field=not args.no_near_field, face=args.face)
        if args.array:
            from sphflume.case import load_case
            case = load_case(ROOT / "cases" / "floating_breakwater.toml", [f"resolution.dx={dx}"])
            kinds = ["off", f"on_face{args.face:g}h" if args.face else "on"]
            for kind in kinds:
                path = OUT / f"absorbing_{tag}_{kind}_dx{dx:g}.h5"
                if path.exists():
                    print(f"\n{path.name}:")
                    array_table(path, case.wave_height, case.wavemaker.period, case.still_water_level, 5.1)


if __name__ == "__main__":
    main()
