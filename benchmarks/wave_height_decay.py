"""Where the generated wave loses its height: the test flume (h = 0.15 m, T = 0.8 s,
H = 0.03 m, L = 0.818 m) with gauges every quarter wavelength up to one wavelength,
for a setting given by --set overrides. A deficit that grows with distance is
dissipation on the way; one already there at the paddle is generation.

    python -m benchmarks.wave_height_decay [--dx 0.0075] [--set physics.alpha=0.001] [--tag NAME]

Prints the height (zero crossings and first harmonic) over target at each gauge,
in the window from one period after the fully ramped wave arrives to the end, and an
estimate of the part of a deficit that first-order theory itself leaves out (Stokes's
third-order amplitude dispersion in the transfer function)."""
from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out"


def third_order_stroke_change(height: float, period: float, depth: float, paddle: str, g: float = 9.81) -> tuple[float, float]:
    """An estimate of what first-order theory leaves out: Stokes's third-order amplitude
    dispersion, omega^2 = g k tanh(kh) (1 + (ka)^2 D), D = (9 - 10 t^2 + 9 t^4) / (8 t^4),
    t = tanh kh, a = H/2, lengthens the wave at the paddle's frequency, and the
    first-order H/S at that kh is lower. Returns (kh with dispersion, relative change of H/S)."""
    import math
    from sphflume.waves import height_to_stroke, wavenumber
    k0 = wavenumber(period, depth, g)
    omega, k = 2 * math.pi / period, k0
    for _ in range(100):   # fixed point: converges in a few steps for ka << 1
        t = math.tanh(k * depth)
        k = omega ** 2 / (g * t * (1 + (k * height / 2) ** 2 * (9 - 10 * t * t + 9 * t ** 4) / (8 * t ** 4)))
    return k * depth, height_to_stroke(k * depth, paddle) / height_to_stroke(k0 * depth, paddle) - 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.0075)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="base")
    args = ap.parse_args()
    from sphflume.case import Gauge, load_case
    from sphflume.run import run_case
    from sphflume.wave_analysis import harmonic_fit, zero_crossing_stats
    from sphflume.waves import group_speed
    case = load_case(ROOT / "cases" / "test_flume.toml", [f"resolution.dx={args.dx}", "output.progress=false"]
                     + args.set)
    L, T, H, h = case.wavelength, case.wavemaker.period, case.wave_height, case.still_water_level
    case = dataclasses.replace(case, gauges=tuple(Gauge(name=f"q{i}", x=i * 0.25 * L) for i in (1, 2, 3, 4)))
    out = OUT / f"wave_height_decay_{args.tag}_dx{args.dx:g}.h5"
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    run_case(case, out, progress=False)
    wall = time.perf_counter() - t0
    cg = group_speed(T, h)
    print(f"{args.tag}: dx = {args.dx:g} (H/dx = {H / args.dx:.3g}), {' '.join(args.set) or 'case defaults'}; "
          f"wall {wall:.0f} s")
    kh3, dm = third_order_stroke_change(H, T, h, case.wavemaker.type, case.physics.gravity)
    print(f"estimate: third-order Stokes dispersion moves kh from {2 * np.pi / L * h:.4f} "
          f"to {kh3:.4f} and H/S of first-order theory by {dm:+.2%}")
    print("| x / L | window [s] | H zero-crossing / target | H first harmonic / target |")
    print("|---|---|---|---|")
    with h5py.File(out) as f:
        for g in case.gauges:
            t, eta = f["gauges"][g.name]["time"][:], f["gauges"][g.name]["eta"][:]
            lo = case.wavemaker.ramp_periods * T + g.x / cg + T
            s = t >= lo
            zc = zero_crossing_stats(t[s], eta[s]).height
            a1 = 2 * abs(harmonic_fit(t[s], eta[s], T))
            print(f"| {g.x / L:.2f} | {lo:.2f}-{t[-1]:.2f} | {zc / H:.3f} | {a1 / H:.3f} |")


if __name__ == "__main__":
    main()
