"""Floating-body benchmarks.

    python -m benchmarks.floating_body decay [--dx 0.01] [--lift 0.02] [--section box|breakwater]
        free heave decay: a box (density 500) released `lift` above its
        equilibrium in still water; the measured natural period and the decay
        of the peaks, against a strip-theory estimate (--section breakwater: the
        breakwater's own section, whose damping ratio against dx says whether the
        heave RAO's rise with resolution is the damping's fall).
    python -m benchmarks.floating_body roll [--dx 0.01] [--inertia 0.06 0.15] [--tilt 10] [--start spin|tilt]
        free roll decay: the breakwater's section, ballasted (centre of mass 2 cm below
        its centre), pitch only, started upright with an angular velocity (or released
        at `tilt` degrees) in still water; the measured
        roll period for each given inertia against 2 pi sqrt(I / (m g GM)) from the
        hydrostatics, and the added inertia the difference implies.
    python -m benchmarks.floating_body heel [--dx 0.02 0.01] [--tilt 1 10] [--models dbc repulsive]
        the same body held at `tilt`: the fluid's moment about the centre of mass
        against the hydrostatic moment of the submerged outline.
    python -m benchmarks.floating_body breakwater RUN.h5[:COMPANION.h5] ...
        the paper's figures of merit from floating-breakwater runs: heave RAO
        against the target wave and the wave that reaches the body (companion
        run without the body; two-gauge split), peak heave speed, peak water
        speed near the box and where, wall time.

Writes its table to stdout (paste into benchmarks/RESULTS.md)."""
from __future__ import annotations

import itertools
import math
from pathlib import Path

import h5py
import numpy as np

from benchmarks import subcommand_parser

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out"


def damped_oscillator_fit(t: np.ndarray, s: np.ndarray, t_max: float,
                          periods: tuple[float, float] = (0.3, 2.0), t_min: float = -np.inf) -> tuple[float, float, float]:
    """(damped period, damping ratio, undamped natural period) of
    s = exp(-sigma t) (a cos wt + b sin wt) + c fitted by least squares over t_min <= t <= t_max
    (grid over w and sigma, linear in a, b, c)."""
    fit = (t <= t_max) & (t >= t_min)
    tf, sf = t[fit] - t[fit][0], s[fit]

    def best_on(ws, sigmas_of, best):
        for w in ws:
            for sigma in sigmas_of(w):
                e = np.exp(-sigma * tf)
                M = np.column_stack([e * np.cos(w * tf), e * np.sin(w * tf), np.ones(tf.size)])
                coef, *_ = np.linalg.lstsq(M, sf, rcond=None)
                r = float(np.sum((M @ coef - sf) ** 2))
                if r < best[0]:
                    best = (r, w, sigma)
        return best

    best = best_on(np.linspace(2 * math.pi / periods[1], 2 * math.pi / periods[0], 400),
                   lambda w: np.linspace(0.0, 3 * w, 200), (np.inf, 0.0, 0.0))
    # a second, finer grid around the best point: the first one's step in the damping
    # ratio (0.015) is as large as the changes between resolutions it is used to compare
    _, w0, s0 = best
    dw, ds = (2 * math.pi / periods[0] - 2 * math.pi / periods[1]) / 399, 3 * w0 / 199
    best = best_on(np.linspace(w0 - dw, w0 + dw, 41), lambda w: np.linspace(max(0.0, s0 - ds), s0 + ds, 41), best)
    _, w_d, sigma = best
    return 2 * math.pi / w_d, sigma / math.hypot(w_d, sigma), 2 * math.pi / math.hypot(w_d, sigma)


def _run_once(case, out: Path, reuse: bool):
    """Run the case into out, or with reuse read a completed run of it."""
    from sphflume.run import run_case
    if reuse and out.exists():
        with h5py.File(out) as f:
            if f.attrs.get("status", "") == "completed":
                return None
    return run_case(case, out, progress=False)


ROLL_BOX = dict(width=0.24, height=0.12, density=500.0)   # the paper's breakwater section


# the heave-decay boxes: the default one (session 2), and the breakwater's section
# (cases/floating_breakwater.toml: 0.24 x 0.12 m, density 500, 6 cm draft, its numerics) in 0.5 m of
# water (kh = 3.3 at its natural period: deep water, as in the 1.17 m flume; 6 m tank)
DECAY_BOXES = {
    "box": dict(tank=4.0, depth=0.4, overrides=["body[0].draft=0.05"], draft=0.05, tag="", fit_from_trough=False),
    # 6 m: the release's long waves (sqrt(g h) = 2.2 m/s) are back from the end walls at
    # 2.6 s; the fit starts at the first trough, after the lattice's gap under the lifted
    # box has closed (the first half period changes with dx: a gap of up to one dx)
    "breakwater": dict(tank=6.0, depth=0.5, draft=0.06, tag="_breakwater", fit_from_trough=True, overrides=[
        f"body[0].width={ROLL_BOX['width']}", f"body[0].height={ROLL_BOX['height']}",
        f"body[0].density={ROLL_BOX['density']}", "body[0].draft=0.06",
        # and the breakwater case's numerics (laminar viscosity, delta-SPH, no XSPH), not
        # the floating box's alpha = 0.1, whose damping would hide the one that matters
        'physics.viscosity="laminar"', "physics.nu=1e-6", "physics.xsph=0.0", "physics.density_diffusion=0.1"]),
}


def decay(dx: float, lift: float, t_end: float, reuse: bool = False, section: str = "box",
          settings: tuple[str, ...] = ()) -> list[str]:
    from sphflume.case import load_case

    box = DECAY_BOXES[section]
    case = load_case(ROOT / "cases" / "floating_box.toml", [
        f"resolution.dx={dx}", f"tank.length={box['tank']}", f"water[0].width={box['tank']}",
        f"water[0].height={box['depth']}", f"body[0].x={box['tank'] / 2}", *box["overrides"],
        f"body[0].lift={lift}", f"time.t_end={t_end}", "output.progress=false", "output.snapshot_every=0.5",
        *settings])
    tag = "".join("_" + "".join(c if c.isalnum() or c in ".-" else "_" for c in kv) for kv in settings)
    out = OUT / f"heave_decay{box['tag']}_dx{dx:g}{tag}.h5"
    _run_once(case, out, reuse)
    with h5py.File(out) as f:
        g = f["bodies/box"]
        t, z = g["time"][:], g["z"][:]
        n_fluid, steps = int((f["particles/kind"][:] == 0).sum()), f["series/dt"].shape[0]
        wall = float(f.attrs.get("wall_seconds", float("nan")))
    b = case.bodies[0]
    d = box["draft"]
    z_eq = case.still_water_level - d + 0.5 * b.height
    s = z - z_eq
    # damped-oscillator fit until the radiated waves come back from the end walls (the
    # default box: its first 1.1 s, as since session 2; the breakwater section: until the
    # release's long waves are back, 0.9 of their return time at sqrt(g h))
    fit_end = 1.1
    if box["fit_from_trough"]:
        fit_end = 0.9 * (box["tank"] - b.width) / math.sqrt(case.physics.gravity * box["depth"])
    ext = [0] + [i for i in range(1, len(s) - 1) if (s[i] - s[i - 1]) * (s[i + 1] - s[i]) < 0 and t[i] <= fit_end]
    fit_start = t[ext[1]] if box["fit_from_trough"] and len(ext) > 1 else -np.inf
    T_d, zeta, T_n = damped_oscillator_fit(t, s, fit_end, t_min=fit_start)
    # strip-theory estimate: m + a33 with the low-frequency added mass of a floating
    # rectangle ~ rho pi B^2 / 8 (half the flat-plate value), restoring rho g B
    rho, g, B = case.physics.rho0, case.physics.gravity, b.width
    m = rho * B * d
    a33 = rho * math.pi * B * B / 8
    t_est = 2 * math.pi * math.sqrt((m + a33) / (rho * g * B))
    rows = [f"box {B:g} m x {b.height:g} m, density 500, draft {d:g} m, released {lift * 100:g} cm above "
            f"equilibrium in {box['depth']:g} m of water ({box['tank']:g} m tank), dx = {dx:g} m: {n_fluid} fluid particles, "
            f"{steps} steps, {wall:.0f} s wall",
            "| extremum | t [s] | displacement from Archimedes equilibrium [mm] |", "|---|---|---|"]
    rows += [f"| {k} | {t[i]:.3f} | {s[i] * 1000:+.2f} |" for k, i in enumerate(ext)]
    window = f"{fit_start:.3f} <= t <= {fit_end:.2f} s" if np.isfinite(fit_start) else f"t <= {fit_end:.2f} s"
    rows.append(f"damped-oscillator fit ({window}): damped period {T_d:.3f} s, damping ratio {zeta:.3f}, "
                f"undamped natural period {T_n:.3f} s; strip-theory estimate {t_est:.3f} s. "
                f"Largest |displacement| over the last second: {np.max(np.abs(s[t > t[-1] - 1.0])) * 1000:.2f} mm "
                f"(the tank's sloshing; start {lift * 1000:.0f} mm)")
    return rows


ROLL_COM_Z = -0.02                                         # ballast: centre of mass 2 cm below the centre


def roll_case(dx: float, inertia: float, tilt: float, t_end: float, spin: float = 0.0):
    """The breakwater's section rolling freely (pitch only) about a centre of mass 2 cm
    below its centre in 0.5 m of still water, 3 m tank, released at `tilt` degrees or
    started upright with angular velocity `spin`: the radiated waves come back from the
    end walls after about 7 s (group speed of the 0.5-0.8 s waves it makes), well after
    the fitted part of the decay."""
    from sphflume.case import load_case
    return load_case(ROOT / "cases" / "floating_box.toml", [f"body[0].spin={spin}",
        f"resolution.dx={dx}", "tank.length=3.0", "tank.height=0.8", "water[0].width=3.0", "water[0].height=0.5",
        "body[0].x=1.5", f"body[0].width={ROLL_BOX['width']}", f"body[0].height={ROLL_BOX['height']}",
        f"body[0].density={ROLL_BOX['density']}", "body[0].draft=0.06",
        f"body[0].centre_of_mass=[0.0, {ROLL_COM_Z}]", f"body[0].inertia={inertia}", f"body[0].tilt={tilt}",
        'body[0].dof="pitch"', f"time.t_end={t_end}", "output.progress=false", "output.snapshot_every=0.5"])


def roll_period_estimate(case) -> tuple[float, float, float]:
    """(GM [m], restoring moment per radian [N m/rad per m], undamped roll period without
    added inertia [s]) of the case's first body: T = 2 pi sqrt(I / (m g GM))."""
    from sphflume.geometry import roll_hydrostatics
    b, g = case.bodies[0], case.physics.gravity
    gm, c = roll_hydrostatics(b.width, b.height, b.corner_radius, b.body_mass(), case.physics.rho0,
                              b.centre_of_mass[1] if b.centre_of_mass else 0.0)
    return gm, g * c, 2 * math.pi * math.sqrt(b.inertia / (g * c))


def roll(dx: float, inertias: list[float], tilt: float, t_end: float, reuse: bool = False,
         start: str = "spin") -> list[str]:
    """Free-roll decay for each inertia: the measured natural period against the
    hydrostatic estimate, and the added inertia that the difference implies. start
    "tilt" releases the box turned by `tilt` degrees (the water starts level around it,
    with the lattice's gaps along the turned faces); "spin" starts it upright with the
    angular velocity that would reach `tilt` degrees without added inertia or damping."""
    how = (f"released at {tilt:g} deg" if start == "tilt" else
           f"started upright spinning (amplitude {tilt:g} deg without added inertia)")
    rows = [f"box {ROLL_BOX['width']:g} m x {ROLL_BOX['height']:g} m, density {ROLL_BOX['density']:g}, draft "
            f"0.06 m, centre of mass {-100 * ROLL_COM_Z:g} cm below the box centre, pitch only, {how} "
            f"in 0.5 m of water (3 m tank), dx = {dx:g} m",
            "| inertia [kg m^2/m] | GM [m] | estimate 2 pi sqrt(I/(m g GM)) [s] | damped period [s] | damping "
            "ratio | undamped period [s] | / estimate | implied added inertia [kg m^2/m] | fluid N | steps | "
            "wall [s] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for inertia in inertias:
        case = roll_case(dx, inertia, tilt, t_end)
        if start == "spin":
            _, _, t_est = roll_period_estimate(case)
            case = roll_case(dx, inertia, 0.0, t_end, spin=math.radians(tilt) * 2 * math.pi / t_est)
        out = OUT / f"roll_decay_{start}_dx{dx:g}_I{inertia:g}.h5"
        _run_once(case, out, reuse)
        with h5py.File(out) as f:
            t, th = f["bodies/box/time"][:], f["bodies/box/theta"][:]
            n_fluid, steps = int((f["particles/kind"][:] == 0).sum()), f["series/dt"].shape[0]
            wall = float(f.attrs.get("wall_seconds", float("nan")))
        gm, c, t_est = roll_period_estimate(case)
        T_d, zeta, T_n = damped_oscillator_fit(t, th, min(t_end, 4 * t_est + 0.5))
        added = (T_n / (2 * math.pi)) ** 2 * c - inertia
        rows.append(f"| {inertia:g} | {gm:.4f} | {t_est:.3f} | {T_d:.3f} | {zeta:.3f} | {T_n:.3f} | "
                    f"{T_n / t_est:.3f} | {added:.4f} | {n_fluid} | {steps} | {wall:.0f} |")
    return rows


def heel(dxs: list[float], tilts: list[float], models: list[str], reuse: bool = False) -> list[str]:
    """The roll case's body held fixed (dof none) at each tilt [deg] in still water for 2 s:
    the fluid's vertical force and moment about the centre of mass, averaged over
    1-2 s, against the buoyancy of the submerged outline (geometry.hydrostatic_load):
    the restoring moment that the roll period rests on, without the added inertia."""
    import dataclasses
    from sphflume.geometry import hydrostatic_load
    rows = [f"the roll case's box held turned (centre of mass {-100 * ROLL_COM_Z:g} cm below its centre), "
            "still water, mean over 1-2 s",
            "| dx [m] | tilt [deg] | walls | F_z / buoyancy - 1 | moment [N m/m] | hydrostatic moment [N m/m] | "
            "ratio | wall [s] |", "|---|---|---|---|---|---|---|---|"]
    for dx, tilt, model in itertools.product(dxs, tilts, models):
        case = roll_case(dx, 0.15, tilt, 2.0)
        b = dataclasses.replace(case.bodies[0], dof="none")
        case = dataclasses.replace(case, bodies=[b], boundary=dataclasses.replace(case.boundary, model=model),
                                   warnings=[])
        case.check()
        out = OUT / f"heel_dx{dx:g}_tilt{tilt:g}_{model}.h5"
        _run_once(case, out, reuse)
        with h5py.File(out) as f:
            t, fz, mo = f["bodies/box/time"][:], f["bodies/box/fz"][:], f["bodies/box/moment"][:]
            wall = float(f.attrs.get("wall_seconds", float("nan")))
        com = case.body_centre_of_mass(b)
        th, (ox, oz) = math.radians(tilt), b.centre_of_mass
        centre = (com[0] - math.cos(th) * ox + math.sin(th) * oz, com[1] - math.sin(th) * ox - math.cos(th) * oz)
        fz0, m0 = hydrostatic_load(b.width, b.height, b.corner_radius, centre, th, com, case.still_water_level,
                                   case.physics.rho0, case.physics.gravity)
        sel = t >= 1.0
        rows.append(f"| {dx:g} | {tilt:g} | {model} | {fz[sel].mean() / fz0 - 1:+.3f} | {mo[sel].mean():.3f} | "
                    f"{m0:.3f} | {format(mo[sel].mean() / m0, '.2f') if abs(m0) > 1e-9 else '-'} | {wall:.0f} |")
    return rows


def breakwater(paths: list[Path]) -> list[str]:
    """Each RUN.h5 (optionally RUN.h5:COMPANION.h5, the flume without the body): the
    heave RAO against the target and the incident wave, and the peak speeds."""
    from sphflume.body_analysis import analyse_body, peak_water_speed
    rows = ["| run | dx [m] | window [s] | heave (1st harmonic) [cm] | / target H | H_inc companion [cm] | RAO "
            "(companion) | H_inc split [cm] | RAO (split) | K_r | peak heave speed [m/s] | peak water speed "
            "within 3 dx [m/s] | where | wall [s] |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for spec in paths:
        run, _, comp = str(spec).partition(":")
        res = analyse_body(run, comp or None)
        r = res.response
        inc = {w.method: w for w in res.incident}
        c, sp = inc.get("companion"), inc.get("two-gauge split")
        with h5py.File(run) as f:
            dx, wall = f.attrs["dx"], f.attrs.get("wall_seconds", float("nan"))
        w = peak_water_speed(run, reach=3 * dx)
        cell = lambda v, fmt: format(v, fmt) if v is not None else "-"  # noqa: E731
        rows.append(f"| {Path(run).name} | {dx:g} | {r.window[0]:.2f}-{r.window[1]:.2f} | "
                    f"{200 * r.heave_amplitude:.2f} | {res.rao_target:.3f} | "
                    f"{cell(c and 100 * c.height, '.2f')} | {cell(c and res.rao(c), '.3f')} | "
                    f"{cell(sp and 100 * sp.height, '.2f')} | {cell(sp and res.rao(sp), '.3f')} | "
                    f"{cell(sp and sp.reflection, '.3f')} | {r.peak_heave_speed:.3f} | {w.speed:.3f} | {w.where} | "
                    f"{wall:.0f} |")
    return rows


def main() -> None:
    ap, sub = subcommand_parser(__doc__)
    d = sub.add_parser("decay", help="free heave decay of a box")
    d.add_argument("--dx", type=float, default=0.01)
    d.add_argument("--lift", type=float, default=0.02)
    d.add_argument("--t-end", type=float, default=4.0)
    d.add_argument("--reuse", action="store_true", help="analyse an existing run of the same dx")
    d.add_argument("--section", choices=tuple(DECAY_BOXES), default="box",
                   help="box: 0.2 x 0.1 m in 0.4 m of water; breakwater: the breakwater's 0.24 x 0.12 m section "
                        "(6 cm draft) in 0.5 m of a 6 m tank")
    d.add_argument("--set", dest="settings", action="append", default=[], metavar="FIELD=VALUE",
                   help="a case override on top (repeatable), e.g. physics.density_diffusion=0.05: what the damping "
                        "depends on")
    r = sub.add_parser("roll", help="free roll decay of a ballasted box for given inertias")
    r.add_argument("--dx", type=float, default=0.01)
    r.add_argument("--inertia", type=float, nargs="+", default=[0.06, 0.15],
                   help="moments of inertia about the centre of mass [kg m^2/m]")
    r.add_argument("--tilt", type=float, default=10.0, help="release angle, or the amplitude the spin aims at [deg]")
    r.add_argument("--start", choices=("spin", "tilt"), default="spin",
                   help="start upright with an angular velocity (default), or released turned")
    r.add_argument("--t-end", type=float, default=3.0)
    r.add_argument("--reuse", action="store_true", help="analyse existing completed runs of the same dx")
    h = sub.add_parser("heel", help="the roll case's body held tilted: its hydrostatic moment")
    h.add_argument("--dx", type=float, nargs="+", default=[0.02, 0.01])
    h.add_argument("--tilt", type=float, nargs="+", default=[1.0, 10.0])
    h.add_argument("--models", nargs="+", default=["dbc", "repulsive"])
    h.add_argument("--reuse", action="store_true")
    b = sub.add_parser("breakwater", help="figures of merit of floating-breakwater runs")
    b.add_argument("runs", nargs="+", type=Path, help="RUN.h5 or RUN.h5:COMPANION.h5 (the flume without the body)")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.what == "decay":
        rows = decay(args.dx, args.lift, args.t_end, args.reuse, args.section, tuple(args.settings))
    elif args.what == "roll":
        rows = roll(args.dx, args.inertia, args.tilt, args.t_end, args.reuse, args.start)
    elif args.what == "heel":
        rows = heel(args.dx, args.tilt, args.models, args.reuse)
    else:
        rows = breakwater(args.runs)
    print("\n".join(rows))


if __name__ == "__main__":
    main()
