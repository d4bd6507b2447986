"""Wave flume against first-order wavemaker theory: measured wave height and
period at each gauge after ramp-in, decay along the flume, reflection from the
gauge pair (Goda & Suzuki), and wall time.

    python -m benchmarks.wave_flume [--case cases/piston_flume.toml] [--dx 0.00625] [--set K=V ...]
    python -m benchmarks.wave_flume --analyse benchmarks/out/piston_flume_H6.h5
    python -m benchmarks.wave_flume --case cases/beach_flume.toml --window-start 17

The analysis window starts one period after the fully ramped wave reaches the
gauge (travelling at the linear group speed) and ends at the end of the run.
The reflection comes from the two gauges furthest along the flume."""
from __future__ import annotations

import argparse
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def windowed_gauges(path: Path, window_start: float | None = None):
    """The run's wave attributes and, per gauge (by x), (x, window start, t, eta, stats) over
    the analysis window: from one period after the ramped wave reaches the gauge at the
    group speed (or from window_start) to the end of the run."""
    from sphflume.wave_analysis import zero_crossing_stats
    from sphflume.waves import group_speed
    with h5py.File(path) as f:
        attrs = {k: f.attrs[k] for k in ("wave_height", "wave_period", "still_water_level", "wavelength",
                                          "ramp_time")}
        attrs["wall_seconds"] = float(f.attrs.get("wall_seconds", float("nan")))
        attrs["t_end"] = float(f["snapshots/time"][-1])
        gauges = {name: (f["gauges"][name].attrs["x"], f["gauges"][name]["time"][:], f["gauges"][name]["eta"][:])
                  for name in f["gauges"]}
    T, cg = attrs["wave_period"], group_speed(attrs["wave_period"], attrs["still_water_level"])
    out = {}
    for name, (x, t, eta) in sorted(gauges.items(), key=lambda kv: kv[1][0]):
        t0 = attrs["ramp_time"] + x / cg + T if window_start is None else window_start
        sel = t >= t0
        out[name] = (x, t0, t[sel], eta[sel], zero_crossing_stats(t[sel], eta[sel]))
    return attrs, out


def analyse(path: Path, window_start: float | None = None) -> list[str]:
    from sphflume.wave_analysis import reflection_two_gauges
    from sphflume.waves import wavenumber

    attrs, gauges = windowed_gauges(path, window_start)
    H, T, depth, L = attrs["wave_height"], attrs["wave_period"], attrs["still_water_level"], attrs["wavelength"]
    t_end, wall = attrs["t_end"], attrs["wall_seconds"]
    rows = [f"target H = {H:.4g} m, T = {T:g} s, L = {L:.4g} m, depth {depth:g} m; wall time {wall:.0f} s",
            "| gauge | x [m] | x/L | window [s] | H measured [m] | H / target | T measured [s] | T error |",
            "|---|---|---|---|---|---|---|---|"]
    stats = {}
    for name, (x, t0, t, eta, s) in gauges.items():
        stats[name] = (x, t, eta, s)
        rows.append(f"| {name} | {x:g} | {x / L:.2f} | {t0:.2f}-{t_end:.2f} | {s.height:.4g} | "
                    f"{s.height / H:.3f} | {s.period:.4g} | {100 * (s.period / T - 1):+.2f}% |")
    # the two gauges furthest along (ahead of the absorber) give the reflection
    pair = sorted(stats.values(), key=lambda v: v[0])[-2:]
    if len(pair) == 2:
        (x1, t1, e1, _), (x2, t2, e2, _) = pair
        n = min(len(t1), len(t2))
        try:
            a_i, a_r, kr = reflection_two_gauges(t2[-n:], e1[-n:], e2[-n:], x2 - x1, wavenumber(T, depth), T)
            rows.append(f"\nreflection (gauges at {x1:g} and {x2:g} m): incident amplitude {a_i:.4g} m, "
                        f"reflected {a_r:.4g} m, K_r = {kr:.3f}")
        except ValueError as exc:
            rows.append(f"\nreflection: {exc}")
    return rows


def gauge_heights(path: Path, window_start: float | None = None) -> tuple[dict[str, float], float]:
    """({gauge: zero-crossing height / target}, wall seconds per simulated second) of a run,
    with analyse()'s windows."""
    attrs, gauges = windowed_gauges(path, window_start)
    heights = {name: g[4].height / attrs["wave_height"] for name, g in gauges.items()}
    return heights, attrs["wall_seconds"] / attrs["t_end"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=str(ROOT / "cases" / "piston_flume.toml"))
    ap.add_argument("--dx", type=float)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--analyse", help="only analyse an existing run file")
    ap.add_argument("--window-start", type=float, help="start the analysis window here [s] (default: one "
                    "period after the ramped wave reaches each gauge); for a beach, after the reflection is back")
    args = ap.parse_args()
    if args.analyse:
        print("\n".join(analyse(Path(args.analyse), args.window_start)))
        return
    from sphflume.case import load_case
    from sphflume.run import run_case
    ov = list(args.set) + ["output.progress=false"] + ([f"resolution.dx={args.dx}"] if args.dx else [])
    case = load_case(args.case, ov)
    out = ROOT / "benchmarks" / "out" / f"{case.case.name}_dx{case.resolution.dx:g}.h5"
    out.parent.mkdir(parents=True, exist_ok=True)
    res = run_case(case, out)
    print(f"{res.n_fluid} fluid particles, {res.steps} steps")
    print("\n".join(analyse(out, args.window_start)))


if __name__ == "__main__":
    main()
