"""A floating box's settled draft against Archimedes, for both wall models, both
densities of the suite and two resolutions (tests/test_bodies.py runs dx = 0.02).

    python -m benchmarks.buoyancy [--dx 0.02 0.01] [--models dbc repulsive]

The box (cases/floating_box.toml, 0.2 x 0.1 m, heave only) is released at rest in 0.3 m
of water and run 3 s; the draft is the mean over the last second, from the free surface
at two gauges. Prints a markdown table with the wall time of each run."""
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
    args = ap.parse_args()
    print("| walls | dx | density | draft [m] | Archimedes [m] | error | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    for model in args.models:
        for dx in args.dx:
            for density, start in START.items():
                case = load_case(ROOT / "cases" / "floating_box.toml", [
                    "output.progress=false", "water[0].height=0.3", f"resolution.dx={dx}", "time.t_end=3.0",
                    f"body[0].density={density}", f"body[0].draft={start}", f'boundary.model="{model}"'])
                t0 = time.perf_counter()
                r = settled_draft(case)
                err = r["draft"] / r["archimedes"] - 1
                print(f"| {model} | {dx:g} | {density:g} | {r['draft']:.4f} | {r['archimedes']:.4f} | {100 * err:+.1f}% "
                      f"| {time.perf_counter() - t0:.0f} |", flush=True)


if __name__ == "__main__":
    main()
