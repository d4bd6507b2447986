"""Floating-body benchmarks.

    python -m benchmarks.floating_body decay [--dx 0.01] [--lift 0.02]
        free heave decay: a box (density 500) released `lift` above its
        equilibrium in still water; the measured natural period and the decay
        of the peaks, against a strip-theory estimate.
    python -m benchmarks.floating_body breakwater RUN.h5[:COMPANION.h5] ...
        the paper's figures of merit from floating-breakwater runs: heave RAO
        against the target wave and the wave that reaches the body (companion
        run without the body; two-gauge split), peak heave speed, peak water
        speed near the box and where, wall time.

Writes its table to stdout (paste into benchmarks/RESULTS.md)."""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out"


def decay(dx: float, lift: float, t_end: float, reuse: bool = False) -> list[str]:
    from sphflume.case import load_case
    from sphflume.run import run_case

    case = load_case(ROOT / "cases" / "floating_box.toml", [
        f"resolution.dx={dx}", "tank.length=4.0", "water[0].width=4.0", "water[0].height=0.4",
        "body[0].x=2.0", "body[0].draft=0.05", f"body[0].lift={lift}", f"time.t_end={t_end}",
        "output.progress=false", "output.snapshot_every=0.5"])
    out = OUT / f"heave_decay_dx{dx:g}.h5"
    res = run_case(case, out, progress=False)
    with h5py.File(out) as f:
        g = f["bodies/box"]
        t, z = g["time"][:], g["z"][:]
    b = case.bodies[0]
    z_eq = case.still_water_level - 0.05 + 0.5 * b.height
    s = z - z_eq
    # damped-oscillator fit over the first second (before the radiated waves come back
    # from the end walls): s = exp(-sigma t) (a cos wt + b sin wt) + c, grid over (w, sigma)
    fit = t <= 1.1
    best = (np.inf, 0.0, 0.0)
    for w in np.linspace(2 * math.pi / 2.0, 2 * math.pi / 0.3, 400):
        for sigma in np.linspace(0.0, 3 * w, 200):
            e = np.exp(-sigma * t[fit])
            M = np.column_stack([e * np.cos(w * t[fit]), e * np.sin(w * t[fit]), np.ones(fit.sum())])
            coef, *_ = np.linalg.lstsq(M, s[fit], rcond=None)
            r = float(np.sum((M @ coef - s[fit]) ** 2))
            if r < best[0]:
                best = (r, w, sigma)
    _, w_d, sigma = best
    zeta = sigma / math.hypot(w_d, sigma)
    T_d = 2 * math.pi / w_d
    T_n = 2 * math.pi / math.hypot(w_d, sigma)
    ext = [0] + [i for i in range(1, len(s) - 1) if (s[i] - s[i - 1]) * (s[i + 1] - s[i]) < 0 and t[i] <= 1.1]
    # strip-theory estimate: m + a33 with the low-frequency added mass of a floating
    # rectangle ~ rho pi B^2 / 8 (half the flat-plate value), restoring rho g B
    rho, g, B, d = case.physics.rho0, case.physics.gravity, b.width, 0.05
    m = rho * B * d
    a33 = rho * math.pi * B * B / 8
    t_est = 2 * math.pi * math.sqrt((m + a33) / (rho * g * B))
    rows = [f"box {B:g} m x {b.height:g} m, density 500, draft 0.05 m, released {lift * 100:g} cm above "
            f"equilibrium in 0.4 m of water (4 m tank), dx = {dx:g} m: {res.n_fluid} fluid particles, "
            f"{res.steps} steps, {res.wall_seconds:.0f} s wall",
            "| extremum | t [s] | displacement from Archimedes equilibrium [mm] |", "|---|---|---|"]
    rows += [f"| {k} | {t[i]:.3f} | {s[i] * 1000:+.2f} |" for k, i in enumerate(ext)]
    rows.append(f"damped-oscillator fit (t <= 1.1 s): damped period {T_d:.3f} s, damping ratio {zeta:.2f}, "
                f"undamped natural period {T_n:.3f} s; strip-theory estimate {t_est:.3f} s. "
                f"Largest |displacement| over the last second: {np.max(np.abs(s[t > t[-1] - 1.0])) * 1000:.2f} mm "
                f"(the tank's sloshing; start {lift * 1000:.0f} mm)")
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
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    d = sub.add_parser("decay", help="free heave decay of a box")
    d.add_argument("--dx", type=float, default=0.01)
    d.add_argument("--lift", type=float, default=0.02)
    d.add_argument("--t-end", type=float, default=4.0)
    d.add_argument("--reuse", action="store_true", help="analyse an existing run of the same dx")
    b = sub.add_parser("breakwater", help="figures of merit of floating-breakwater runs")
    b.add_argument("runs", nargs="+", type=Path, help="RUN.h5 or RUN.h5:COMPANION.h5 (the flume without the body)")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    rows = decay(args.dx, args.lift, args.t_end, args.reuse) if args.what == "decay" else breakwater(args.runs)
    print("\n".join(rows))


if __name__ == "__main__":
    main()
