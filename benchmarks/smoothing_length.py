"""Which smoothing lengths hold still water on the square start lattice: 1 m of
water (cases/still_water.toml, DBC, alpha = 0.1), 2 s, for each kernel and coef_h
(h = coef_h * sqrt(2) * dx). Reports the peak speed over the run against the
still-water test's 2% of sqrt(gH) and the worst layer pressure error against its 3%
(below the top three layers). The table behind the default `resolution.coef_h` and the
validator's warning for smaller values.

    python -m benchmarks.smoothing_length [--dx 0.02] [--coef-h 0.92 1.0 1.1 1.2 1.4]
        [--kernels wendland cubic]"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
G = 9.81


def still_water(kernel: str, coef_h: float, dx: float, t_end: float = 2.0) -> dict:
    from sphflume import layout as L
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.diagnostics import layer_pressure_errors
    from sphflume.scene import build_scene
    case = load_case(ROOT / "cases" / "still_water.toml", [
        f'physics.kernel="{kernel}"', f"resolution.coef_h={coef_h}", f"resolution.dx={dx}"])
    depth = case.still_water_level
    sim = Simulation(build_scene(case))
    peak, t0, failed = 0.0, time.perf_counter(), ""
    while sim.t < t_end - 1e-12:
        rep = sim.advance(min(sim.t + 0.02, t_end))
        if rep.failed:
            failed = sim.failure_message(rep)
            break
        f = sim.fluid
        peak = max(peak, float(np.hypot(f[:, L.FU], f[:, L.FW]).max()))
    f = sim.fluid_state()
    p = sim.eos(f[:, L.FRHO])[0]
    layers = (np.arange(int(round(depth / dx))) + 0.5) * dx
    errs = layer_pressure_errors(f[:, L.FZ], p, layers[:-3], depth, case.physics.rho0, G, dx)
    return dict(kernel=kernel, coef_h=coef_h, h_over_dx=coef_h * np.sqrt(2), peak=peak / np.sqrt(G * depth),
                worst=float(np.max(np.abs(errs))), wall=time.perf_counter() - t0, failed=failed)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--coef-h", type=float, nargs="+", default=[0.92, 1.0, 1.1, 1.2, 1.4])
    ap.add_argument("--kernels", nargs="+", default=["wendland", "cubic"])
    args = ap.parse_args()
    print(f"still water 1 m deep, dx = {args.dx:g}, DBC, alpha = 0.1, 2 s; bounds: peak < 0.02 sqrt(gH), "
          "worst layer < 0.03")
    print("| kernel | coef_h | h/dx | peak speed / sqrt(gH) | worst layer error | holds | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    for kernel in args.kernels:
        for c in args.coef_h:
            r = still_water(kernel, c, args.dx)
            ok = not r["failed"] and r["peak"] < 0.02 and r["worst"] < 0.03
            print(f"| {kernel} | {c:g} | {r['h_over_dx']:.2f} | {r['peak']:.4f} | {r['worst']:.4f} | "
                  f"{'yes' if ok else 'no' + (' (stopped)' if r['failed'] else '')} | {r['wall']:.0f} |", flush=True)


if __name__ == "__main__":
    main()
