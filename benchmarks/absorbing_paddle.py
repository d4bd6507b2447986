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
    --no-near-field  the absorbing run without the correction's near-field term
        (wavemaker.absorbing_near_field = false; its own file, *_on_no_near_field_*)
    python -m benchmarks.absorbing_paddle trace box|wall [--dx D] [--periods N] [--no-near-field]
        the absorbing run of `box` or `wall` stepped through the Python API, the paddle's
        state (correction X_c, U_c, the surface eta_m at the paddle, its mean estimate and
        the lock-in amplitudes) recorded every T/20 into benchmarks/out/absorbing_trace_*.csv,
        and a table per period of the correction's mean and range and of the surface's mean
        and high-passed mean: whether, when and why the correction leaves the centre

Each prints the incident and reflected heights over successive two-period windows,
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


def run_pair(base: list[str], case_file: Path, extra_gauges: list[tuple[str, float]], tag: str, start: float,
             paddles: tuple[bool, ...] = (False, True), step_periods: float = 1.0, near_field: bool = True):
    """Run the plain and/or absorbing paddle (each may run in its own process; the
    wall time is stored in the run file), then tabulate whichever files exist."""
    from sphflume.case import Gauge, load_case
    from sphflume.run import run_case
    results = {}
    for absorbing in (False, True):
        extra = ["wavemaker.absorbing_near_field=false"] if absorbing and not near_field else []
        case = load_case(case_file, base + [f"wavemaker.absorbing={'true' if absorbing else 'false'}",
                                             "output.progress=false", *extra])
        case = dataclasses.replace(case, gauges=tuple(Gauge(name=n, x=x) for n, x in extra_gauges))
        kind = ("on" if near_field else "on_no_near_field") if absorbing else "off"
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
        rows.append((sim.t, ps[L.PS_XC], ps[L.PS_UC], ps[L.PS_ETA], ps[L.PS_ETA_MEAN], ps[L.PS_UC_RE], ps[L.PS_UC_IM],
                     ps[L.PS_ETA_RE], ps[L.PS_ETA_IM], ps[L.PS_ETA_MEAN2]))
    out = OUT / f"absorbing_trace_{tag}{'' if near_field else '_no_near_field'}_dx{case.resolution.dx:g}.csv"
    a = np.array(rows)
    np.savetxt(out, a, delimiter=",", header="t_s,x_correction_m,u_correction_m_s,eta_m,eta_mean_m,uc_re,uc_im,eta_re_m,eta_im_m,eta_mean2_m",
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
    ap.add_argument("which", choices=("wall", "box", "trace"))
    ap.add_argument("trace_of", nargs="?", choices=("wall", "box"), help="trace: which absorbing run")
    ap.add_argument("--dx", type=float)
    ap.add_argument("--periods", type=float, default=20.0)
    ap.add_argument("--length", type=float, default=1.5, help="wall: flume length, m")
    ap.add_argument("--t-end", type=float, default=8.4, help="wall: simulated time, s")
    ap.add_argument("--paddle", choices=("plain", "absorbing", "both", "none"), default="both",
                    help="which paddle to run now (two processes with OMP_NUM_THREADS=1 use both cores "
                         "better than one after the other); 'none' only tabulates existing runs")
    ap.add_argument("--no-near-field", action="store_true",
                    help="the absorbing paddle without its correction's near-field term "
                         "(wavemaker.absorbing_near_field = false, the absorber before session 15)")
    args = ap.parse_args()
    if args.which == "trace":
        if args.trace_of is None:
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
                 step_periods=0.5, near_field=not args.no_near_field)
    else:
        dx = args.dx or 0.02
        t_end = 2 * 0.87 + args.periods * 0.87
        run_pair([f"resolution.dx={dx}", 'body[0].dof="none"', f"time.t_end={t_end}", "output.snapshot_every=0.5"],
                 ROOT / "cases" / "floating_breakwater.toml", [("one_wavelength", 1.18), ("pair", 1.43)], "box", 2.5, paddles,
                 near_field=not args.no_near_field)


if __name__ == "__main__":
    main()
