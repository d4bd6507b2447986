"""A floating box's settled draft against Archimedes, for both wall models, both
densities of the suite and two resolutions (tests/test_bodies.py runs DBC at dx = 0.02, Monaghan-Kos at 0.01 in a 0.6 m tank).

    python -m benchmarks.buoyancy [--dx 0.02 0.01] [--models dbc repulsive] [--tank-length 1.0]

The box (cases/floating_box.toml, 0.2 x 0.1 m, heave only) is released at rest in 0.3 m
of water and run 3 s; the draft is the mean over the last second, from the free surface
at two gauges (a quarter tank from each end; the box stays in the middle of the tank,
whose length --tank-length sets: the suite's Monaghan-Kos row at dx = 0.01 uses 0.6 m).
Prints a markdown table with the wall time of each run."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
START = {500.0: 0.04, 300.0: 0.02}   # start drafts, on lattice lines (as the test)


def main() -> None:
    from sphflume.case import load_case
    from sphflume.diagnostics import settled_draft

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02, 0.01])
    ap.add_argument("--models", nargs="+", default=["dbc", "repulsive"], choices=("dbc", "repulsive"))
    ap.add_argument("--tank-length", type=float, default=1.0, help="tank (and water) length [m]")
    args = ap.parse_args()
    length = args.tank_length
    tank = [f"tank.length={length}", f"water[0].width={length}", f"body[0].x={length / 2}"]
    print(f"Tank {length:g} m long\n")
    print("| walls | dx | density | draft [m] | Archimedes [m] | error | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    for model in args.models:
        for dx in args.dx:
            for density, start in START.items():
                case = load_case(ROOT / "cases" / "floating_box.toml", [
                    "output.progress=false", "water[0].height=0.3", f"resolution.dx={dx}", "time.t_end=3.0",
                    f"body[0].density={density}", f"body[0].draft={start}", f'boundary.model="{model}"', *tank])
                t0 = time.perf_counter()
                r = settled_draft(case)
                err = r["draft"] / r["archimedes"] - 1
                print(f"| {model} | {dx:g} | {density:g} | {r['draft']:.4f} | {r['archimedes']:.4f} | {100 * err:+.1f}% "
                      f"| {time.perf_counter() - t0:.0f} |", flush=True)


if __name__ == "__main__":
    main()
