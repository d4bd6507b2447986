"""Which smoothing lengths hold still water on the square start lattice: 1 m of
water (cases/still_water.toml, DBC, alpha = 0.1), 2 s, for each kernel and coef_h
(h = coef_h * sqrt(2) * dx). Reports the peak speed over the run against the
still-water test's 2% of sqrt(gH) and the worst layer pressure error against its 3%
(below the top three layers) at the end of the run — a single instant, which the column's
acoustic ringing moves by several per cent; --as-tested, --wave-alpha and --paper-numerics
average the layers over 1.5-2 s as the test does. The tables behind the default
`resolution.coef_h` and the validator's warnings.

    python -m benchmarks.smoothing_length [--dx 0.02] [--coef-h 0.92 1.0 1.1 1.2 1.4]
        [--kernels wendland cubic] [--set physics.alpha=0.01 ...]
    python -m benchmarks.smoothing_length --paper-numerics [--coef-h 1.0 1.2] [--dx 0.02]
        the same still water with the paper case's numerics (cases/floating_breakwater_paper.toml:
        Monaghan-Kos walls, laminar viscosity, XSPH, Shepard; and with DBC walls), as
        tests/test_still_water.py measures it (layer errors averaged over 1.5-2 s)
    python -m benchmarks.smoothing_length --wave-alpha [--coef-h 1.0 1.2] [--dx 0.02]
    python -m benchmarks.smoothing_length --as-tested [--coef-h 1.2 1.4]
        cases/still_water.toml itself (alpha = 0.1), both wall models, as the test measures it
        the same at the wave and body cases' alpha = 0.01, both wall models
    python -m benchmarks.smoothing_length --moments
        the compiled kernels' lattice sums instead (no run): sum V W (partition of unity,
        1) and the first moment sum V x dW/dx (-1 for an exact linear gradient)"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
G = 9.81


def still_water(kernel: str, coef_h: float, dx: float, t_end: float = 2.0, extra: tuple[str, ...] = ()) -> dict:
    from sphflume import layout as L
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.diagnostics import layer_pressure_errors
    from sphflume.scene import build_scene
    case = load_case(ROOT / "cases" / "still_water.toml", [
        f'physics.kernel="{kernel}"', f"resolution.coef_h={coef_h}", f"resolution.dx={dx}", *extra])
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


def rows_as_tested(coef_hs: list[float], numerics: str, dx: float = 0.02, extra: tuple[str, ...] = ()) -> None:
    """numerics "paper": the paper case's (Monaghan-Kos walls as in its file, and DBC);
    "wave_case": cases/floating_breakwater.toml's (the wave and body cases'), both wall models;
    "wave_alpha": still_water.toml at alpha = 0.01 (the wave cases' until session 14), both walls;
    "case": still_water.toml as it is (alpha = 0.1), both wall models. extra: overrides applied
    to every row after the numerics'."""
    import sys
    sys.path.insert(0, str(ROOT / "tests"))
    from test_still_water import case_numerics, run_still_water
    if numerics == "paper":
        rows = (("Monaghan-Kos (the paper case's)", "paper", ()), ("DBC", "paper", ('boundary.model="dbc"',)))
    elif numerics == "case":
        rows = (("DBC", "dbc", ()), ("Monaghan-Kos", "repulsive", ()))
    elif numerics == "wave_case":
        rows = (("DBC (the wave case's)", "wave_case", ()), ("Monaghan-Kos", "wave_case", ('boundary.model="repulsive"',)))
    else:
        alpha = ("physics.alpha=0.01",)
        rows = (("DBC", "dbc", alpha), ("Monaghan-Kos", "repulsive", alpha))
    rows = tuple((w, m, e + tuple(extra)) for w, m, e in rows)
    print(f"still water 1 m deep, dx = {dx:g}, 2 s, {numerics} numerics {' '.join(extra)}; bounds: peak < 0.02 sqrt(gH), "
          "worst layer (mean over 1.5-2 s) < 0.03")
    print("| walls | coef_h | h/dx | peak speed / sqrt(gH) | worst layer error | holds | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    for c in coef_hs:
        for walls, model, extra in rows:
            t0 = time.perf_counter()
            r = run_still_water(model, extra + (f"resolution.coef_h={c}",), dx=dx)
            peak, worst = r["peak"] / np.sqrt(G * 1.0), float(np.max(np.abs(r["errs"])))
            print(f"| {walls} | {c:g} | {c * np.sqrt(2):.2f} | {peak:.4f} | {worst:.4f} | "
                  f"{'yes' if peak < 0.02 and worst < 0.03 else 'no'} | {time.perf_counter() - t0:.0f} |", flush=True)


def lattice_moments(coef_hs: list[float]) -> None:
    from sphflume import _core
    from sphflume.layout import KERNELS
    dx = 1.0
    i = np.arange(-8, 9)
    X, Z = np.meshgrid(i * dx, i * dx)
    x, z = X.ravel(), Z.ravel()
    print("| kernel | " + " | ".join(f"h = {c * np.sqrt(2):.2f} dx" for c in coef_hs) + " |")
    print("|---|" + "---|" * len(coef_hs))
    for name in KERNELS:
        cells = []
        for c in coef_hs:
            w, f = _core.sph_kernel(KERNELS[name], c * np.sqrt(2) * dx, np.hypot(x, z))
            m1 = dx * dx * np.sum(f * x * x)
            cells.append(f"{dx * dx * w.sum():.4f} / {m1:.4f} / x{-1.0 / m1:.4f}")
        print(f"| {name} | " + " | ".join(cells) + " |")
    print("(each cell: sum V W / sum V x dW/dx on the square lattice with the analytic normalisation / the\n"
          " factor physics.kernel_gradient = \"lattice\" (the default) puts on every gradient, which makes that\n"
          " first moment -1)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--coef-h", type=float, nargs="+", default=[0.92, 1.0, 1.1, 1.2, 1.4])
    ap.add_argument("--kernels", nargs="+", default=["wendland", "cubic"])
    ap.add_argument("--moments", action="store_true", help="print the kernels' lattice sums and stop")
    ap.add_argument("--paper-numerics", action="store_true", help="the paper case's numerics, both wall models")
    ap.add_argument("--wave-alpha", action="store_true", help="alpha = 0.01 (the wave cases' until session 14), "
                    "both wall models")
    ap.add_argument("--wave-case", action="store_true",
                    help="cases/floating_breakwater.toml's numerics (the wave and body cases'), both wall models")
    ap.add_argument("--as-tested", action="store_true",
                    help="cases/still_water.toml as tests/test_still_water.py runs it (layer errors averaged "
                         "over 1.5-2 s), both wall models")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="a case override for every row, e.g. physics.alpha=0.01 (repeatable)")
    args = ap.parse_args()
    if args.paper_numerics or args.wave_alpha or args.wave_case or args.as_tested:
        numerics = ("paper" if args.paper_numerics else "wave_alpha" if args.wave_alpha
                    else "wave_case" if args.wave_case else "case")
        rows_as_tested(args.coef_h, numerics, args.dx, tuple(args.set))
        return
    if args.moments:
        lattice_moments(args.coef_h)
        return
    print(f"still water 1 m deep, dx = {args.dx:g}, 2 s, cases/still_water.toml (DBC, alpha = 0.1) with "
          f"{' '.join(args.set) or 'no overrides'}; bounds: peak < 0.02 sqrt(gH), worst layer < 0.03")
    print("| kernel | coef_h | h/dx | peak speed / sqrt(gH) | worst layer error | holds | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    for kernel in args.kernels:
        for c in args.coef_h:
            r = still_water(kernel, c, args.dx, extra=tuple(args.set))
            ok = not r["failed"] and r["peak"] < 0.02 and r["worst"] < 0.03
            print(f"| {kernel} | {c:g} | {r['h_over_dx']:.2f} | {r['peak']:.4f} | {r['worst']:.4f} | "
                  f"{'yes' if ok else 'no' + (' (stopped)' if r['failed'] else '')} | {r['wall']:.0f} |", flush=True)


if __name__ == "__main__":
    main()
