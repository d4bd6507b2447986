"""The water's force on a box held at its Archimedes draft in still water, against time,
for each wall model and density filter: in equilibrium it is the box's weight M g, and a
filter that changes the hydrostatic state where its sum is cut (the free surface, a wall,
the body) shows up as a force that drifts away from M g while nothing moves.

    python -m benchmarks.held_box [--dx 0.01] [--t-end 6] [--models dbc repulsive]
                                  [--filters shepard shepard_hydrostatic none] [--density 500]

The box (cases/floating_box.toml, 0.2 x 0.1 m, density 500 unless --density, `dof = "none"`)
is placed at its Archimedes draft (0.05 m at density 500) in 0.3 m of water in a 0.6 m
tank (the suite's Monaghan-Kos buoyancy tank). Prints, per run, F_z / M g averaged over half-second windows, and the
wall time."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def held_box_case(model: str, dx: float, t_end: float, density_filter: str, length: float = 0.6,
                  density: float = 500.0):
    """The box held at its Archimedes draft (density / 1000 of its 0.1 m height): keep that
    on a lattice line (a whole number of dx below the surface), as the fluid is filled around
    the box's outline."""
    from sphflume.case import load_case
    return load_case(ROOT / "cases" / "floating_box.toml", [
        "output.progress=false", "water[0].height=0.3", f"time.t_end={t_end}", f"resolution.dx={dx}",
        f"body[0].density={density}", f"body[0].draft={0.1 * density / 1000.0}", 'body[0].dof="none"',
        f'boundary.model="{model}"',
        f'physics.density_filter="{density_filter}"', f"tank.length={length}", f"water[0].width={length}",
        f"body[0].x={length / 2}"])


def force_history(case, every: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Times and F_z / M g of the case's first body, every `every` seconds to t_end."""
    from sphflume import layout as L
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    sim = Simulation(build_scene(case))
    weight = sim.bodies[0, L.YMASS] * case.physics.gravity
    t, fz = [], []
    while sim.t < case.time.t_end - 1e-12:
        rep = sim.advance(min(sim.t + every, case.time.t_end))
        if rep.failed:
            raise RuntimeError(sim.failure_message(rep))
        t.append(sim.t)
        fz.append(sim.bodies[0, L.YFZ] / weight)
    return np.array(t), np.array(fz)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--t-end", type=float, default=6.0)
    ap.add_argument("--density", type=float, default=500.0, help="the box's density [kg/m^3]; its draft is "
                    "density / 1000 of its 0.1 m height, to be kept a whole number of dx")
    ap.add_argument("--models", nargs="+", default=["dbc", "repulsive"], choices=("dbc", "repulsive"))
    ap.add_argument("--filters", nargs="+", default=["shepard", "shepard_hydrostatic", "none"],
                    choices=("auto", "shepard", "mls", "shepard_hydrostatic", "none"))
    args = ap.parse_args()
    edges = np.arange(0.0, args.t_end + 1e-9, 0.5)
    print(f"dx = {args.dx:g}, density {args.density:g} kg/m^3, box held at its Archimedes draft; F_z / M g per half second\n")
    print("| walls | filter | " + " | ".join(f"{a:g}-{b:g} s" for a, b in zip(edges, edges[1:])) + " | wall [s] |")
    print("|---|---|" + "---|" * (len(edges) - 1) + "---|")
    for model in args.models:
        for flt in args.filters:
            t0 = time.perf_counter()
            t, fz = force_history(held_box_case(model, args.dx, args.t_end, flt, density=args.density))
            cells = [f"{fz[(t > a) & (t <= b)].mean():.4f}" for a, b in zip(edges, edges[1:])]
            print(f"| {model} | {flt} | " + " | ".join(cells) + f" | {time.perf_counter() - t0:.0f} |", flush=True)


if __name__ == "__main__":
    main()
