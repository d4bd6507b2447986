"""Waves that keep their height (issue 11, item 4): generated wave height at 1, 2, 3
and 4 wavelengths from the paddle, per candidate numerical setting, paddle and
resolution, with the wall time per simulated second.

The flume is the test flume's water (h = 0.15 m, T = 0.8 s, H = 0.03 m, L = 0.818 m,
kh = 1.15) made long enough for four wavelengths plus a one-wavelength damping zone
(4.1 m). Heights are zero-crossing means (and first harmonics) in the window from one
period after the fully ramped wave reaches the gauge at the linear group speed to the
end of the run (three periods later at 4 L).

    python -m benchmarks.wave_height_study run --candidate base --paddle piston --H-over-dx 8
    python -m benchmarks.wave_height_study report      # tables of every run in benchmarks/out/waves/
    python -m benchmarks.wave_height_study plot        # height error at 3 L against wall time
    python -m benchmarks.wave_height_study waves RUN.h5  # each wave's height at each gauge

Candidates (chosen from physics, not fitted to the target; the comparison decides):
    base          artificial viscosity alpha = 0.01 (the wave cases' setting), Wendland, h = 1.98 dx
                  (coef_h = 1.4, the test flume's; runs before session 13 had h = 1.7 dx: the
                  report's h/dx column says which)
    alpha_scaled  alpha = 0.01 * dx / dx_4, dx_4 = H/4: vanishes with the resolution (the
                  artificial viscosity's effective nu ~ alpha h c0 / 8 then falls as dx^2)
    laminar_delta laminar viscosity nu = 1e-6 (water) with delta-SPH density diffusion 0.1
    laminar_delta_noxsph  the same without XSPH (the least height lost at H/dx = 4 in
                  benchmarks.wave_height_decay, RESULTS session 12)
    cubic         the cubic spline instead of Wendland (alpha = 0.01)
    h141          h = 1.41 dx (coef_h = 1.0) instead of 1.98 dx (alpha = 0.01)
    h170          h = 1.70 dx (coef_h = 1.2, the default before session 13; alpha = 0.01)
Each run is one process (run them side by side with OMP_NUM_THREADS=1 each)."""
from __future__ import annotations

import json
import time
from pathlib import Path

import h5py
import numpy as np

from benchmarks import subcommand_parser

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out" / "waves"
H, T, DEPTH = 0.03, 0.8, 0.15
DISTANCES = (1, 2, 3, 4)   # wavelengths from the paddle

CANDIDATES: dict[str, list[str]] = {
    "base": [],
    "alpha_scaled": ["ALPHA_SCALED"],
    "laminar_delta": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1"],
    "laminar_delta_noxsph": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1",
                             "physics.xsph=0"],
    "cubic": ['physics.kernel="cubic"'],
    "h141": ["resolution.coef_h=1.0"],
    "h170": ["resolution.coef_h=1.2"],
}


def flume_case(candidate: str, paddle: str, h_over_dx: float):
    from sphflume.case import Gauge, load_case
    from sphflume.waves import wavenumber
    L = 2 * np.pi / wavenumber(T, DEPTH)
    length = round((max(DISTANCES) + 1.0) * L + 0.2 * L, 3)
    dx = H / h_over_dx
    overrides = [f"resolution.dx={dx}", f'wavemaker.type="{paddle}"', f"tank.length={length}",
                 f"water[0].width={length}", "output.progress=false", "output.snapshot_every=1.0",
                 "physics.alpha=0.01"]
    for o in CANDIDATES[candidate]:
        overrides.append(f"physics.alpha={0.01 * dx / (H / 4):.6g}" if o == "ALPHA_SCALED" else o)
    from sphflume.waves import group_speed
    cg = group_speed(T, DEPTH)
    t_end = 2 * T + max(DISTANCES) * L / cg + 4 * T
    case = load_case(ROOT / "cases" / "test_flume.toml", overrides + [f"time.t_end={t_end:.3f}"])
    case.gauges[:] = [Gauge(name=f"L{n}", x=n * L) for n in DISTANCES]
    return case


def run_file(candidate: str, paddle: str, h_over_dx: float) -> Path:
    return OUT / f"{candidate}_{paddle}_H{h_over_dx:g}dx.h5"


def run(candidate: str, paddle: str, h_over_dx: float) -> None:
    from sphflume.run import run_case
    case = flume_case(candidate, paddle, h_over_dx)
    out = run_file(candidate, paddle, h_over_dx)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    res = run_case(case, out, progress=True)
    with h5py.File(out, "a") as f:
        f.attrs["benchmark"] = json.dumps(dict(candidate=candidate, paddle=paddle, h_over_dx=h_over_dx,
                                               wall=time.perf_counter() - t0, steps=res.steps,
                                               n_fluid=res.n_fluid, t_end=case.time.t_end))
    print(f"wrote {out}")


def heights(path: Path) -> dict:
    from sphflume.wave_analysis import harmonic_fit, zero_crossing_stats
    from sphflume.waves import group_speed
    with h5py.File(path) as f:
        meta = json.loads(f.attrs["benchmark"])
        ramp, target = float(f.attrs["ramp_time"]), float(f.attrs["wave_height"])
        meta["h_over_dx_kernel"] = float(f.attrs["h"]) / float(f.attrs["dx"])
        cg = group_speed(float(f.attrs["wave_period"]), float(f.attrs["still_water_level"]))
        rows = {}
        for n in DISTANCES:
            g = f["gauges"][f"L{n}"]
            t, eta, x = g["time"][:], g["eta"][:], float(g.attrs["x"])
            s = t >= ramp + x / cg + T
            rows[n] = (zero_crossing_stats(t[s], eta[s]).height / target, 2 * abs(harmonic_fit(t[s], eta[s], T)) / target)
    meta["heights"] = rows
    meta["wall_per_sim_s"] = meta["wall"] / meta["t_end"]
    return meta


def report() -> None:
    runs = sorted(OUT.glob("*_H*dx.h5"))
    if not runs:
        print(f"no runs in {OUT}; start one with: python -m benchmarks.wave_height_study run ...")
        return
    print("| candidate | paddle | H/dx | h/dx | fluid N | " + " | ".join(f"H/target at {n} L" for n in DISTANCES)
          + " | worst error 1-4 L | first harmonic 1-4 L | wall [s] | wall per simulated s |")
    print("|---|---|---|---|---|" + "---|" * len(DISTANCES) + "---|---|---|---|")
    for p in runs:
        try:
            m = heights(p)
        except (KeyError, OSError):
            print(f"| {p.stem}: incomplete |")
            continue
        hs = [m["heights"][n][0] for n in DISTANCES]
        print(f"| {m['candidate']} | {m['paddle']} | {m['h_over_dx']:g} | {m['h_over_dx_kernel']:.2f} | {m['n_fluid']:,} | "
              + " | ".join(f"{h:.3f}" for h in hs)
              + f" | {max(abs(h - 1) for h in hs):.1%} | "
              + " / ".join(f"{m['heights'][n][1]:.3f}" for n in DISTANCES)
              + f" | {m['wall']:.0f} | {m['wall_per_sim_s']:.0f} |")
    print("(zero-crossing heights, and the first harmonic's over the same windows; 5% at every distance "
          "is the issue's criterion)")


def wave_by_wave(path: Path) -> None:
    """Zero-up-crossing height of every wave at each gauge, from the ramped front's arrival
    (at the linear group speed) on: does a gauge's height settle, or keep falling?"""
    from sphflume.waves import group_speed
    with h5py.File(path) as f:
        ramp, target = float(f.attrs["ramp_time"]), float(f.attrs["wave_height"])
        period = float(f.attrs["wave_period"])
        cg = group_speed(period, float(f.attrs["still_water_level"]))
        print(f"{path.name}: H / target of each wave (zero up-crossing start time [s]: height); "
              "* = inside the report's window")
        for n in DISTANCES:
            g = f["gauges"][f"L{n}"]
            t, eta, x = g["time"][:], g["eta"][:], float(g.attrs["x"])
            lo = ramp + x / cg + period
            up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
            cells = [f"{t[a]:.2f}{'*' if t[a] >= lo else ''}: {(eta[a:b].max() - eta[a:b].min()) / target:.3f}"
                     for a, b in zip(up[:-1], up[1:]) if t[a] >= ramp + x / cg - period]
            print(f"  {n} L: " + ", ".join(cells))


def plot() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    series: dict[tuple, list] = {}
    for p in sorted(OUT.glob("*_H*dx.h5")):
        try:
            m = heights(p)
        except (KeyError, OSError):
            continue
        series.setdefault((m["candidate"], m["paddle"]), []).append((m["wall"], abs(m["heights"][3][0] - 1),
                                                                     m["h_over_dx"]))
    for (cand, paddle), pts in sorted(series.items()):
        pts.sort()
        ax.plot([p[0] for p in pts], [100 * p[1] for p in pts], "o-", label=f"{cand}, {paddle}")
        for w, e, r in pts:
            ax.annotate(f"H/dx={r:g}", (w, 100 * e), fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("wall time [s] (2-core machine; see RESULTS for threads)")
    ax.set_ylabel("|H/H_target - 1| at 3 L [%]")
    ax.axhline(5, color="grey", lw=0.8, ls="--")
    ax.legend(fontsize=7)
    fig.tight_layout()
    out = OUT / "height_error_vs_wall_time.png"
    fig.savefig(out, dpi=120)
    print(out)


def main() -> None:
    ap, sub = subcommand_parser(__doc__)
    r = sub.add_parser("run", help="one run")
    r.add_argument("--candidate", choices=sorted(CANDIDATES), default="base")
    r.add_argument("--paddle", choices=("piston", "flap"), default="piston")
    r.add_argument("--H-over-dx", dest="h_over_dx", type=float, default=8.0)
    sub.add_parser("report", help="tabulate the runs in benchmarks/out/waves")
    sub.add_parser("plot", help="height error at 3 L against wall time")
    w = sub.add_parser("waves", help="each wave's height at each gauge of one run")
    w.add_argument("run_file", type=Path)
    args = ap.parse_args()
    if args.what == "run":
        run(args.candidate, args.paddle, args.h_over_dx)
    elif args.what == "report":
        report()
    elif args.what == "waves":
        wave_by_wave(args.run_file)
    else:
        plot()


if __name__ == "__main__":
    main()
