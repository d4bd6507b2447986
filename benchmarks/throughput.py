"""Throughput on the dam break: particle-steps/s and pair interactions/s.

    python -m benchmarks.throughput [--dx 0.01] [--t-end 0.05] [--threads 1 2]

Each thread count runs in a fresh process (OpenMP reads OMP_NUM_THREADS at
start-up). Pair interactions are counted as ordered fluid-fluid and
fluid-boundary pairs within 2h, two neighbour loops per step (the rates at n and
at n+1/2), measured on the final state."""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def fluid_pairs(sim, h: float) -> float:
    """Ordered pairs (fluid a, any particle b) within 2h, self excluded, at the current state."""
    import numpy as np

    from sphflume import _core
    from sphflume import layout as L
    f, b = sim.fluid, sim.boundary
    x = np.concatenate([f[:, L.FX], b[:, L.BX]])
    z = np.concatenate([f[:, L.FZ], b[:, L.BZ]])
    counts, _ = _core.sph_neighbours(x, z, 2 * h, x.min(), x.max(), z.min(), z.max(), 1, 1)
    return float(counts[:f.shape[0]].sum() - f.shape[0])


def measure(dx: float, t_end: float) -> dict:
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.scene import build_scene

    case = load_case(ROOT / "cases" / "dam_break.toml", [f"resolution.dx={dx}", f"time.t_end={t_end}"])
    sim = Simulation(build_scene(case))
    sim.advance(0.2 * t_end)  # warm-up (first-touch, caches)
    steps0, t0 = sim.step, time.perf_counter()
    sim.advance(t_end)
    wall = time.perf_counter() - t0
    steps = sim.step - steps0
    f, b = sim.fluid, sim.boundary
    nf = f.shape[0]
    pairs_per_loop = fluid_pairs(sim, case.h)
    return dict(dx=dx, n_fluid=nf, n_boundary=b.shape[0], steps=steps, wall=wall,
                particle_steps_per_s=steps * nf / wall,
                pairs_per_s=2 * pairs_per_loop * steps / wall,
                neighbours_per_particle=pairs_per_loop / nf,
                threads=int(os.environ.get("OMP_NUM_THREADS", "0")))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.01, help="particle spacing (a = 1 m; 0.01 = a/100)")
    ap.add_argument("--t-end", type=float, default=0.05, help="simulated time per measurement [s]")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(measure(args.dx, args.t_end)))
        return
    rows = []
    for n in args.threads:
        env = {**os.environ, "OMP_NUM_THREADS": str(n)}
        out = subprocess.run([sys.executable, "-m", "benchmarks.throughput", "--worker", "--dx", str(args.dx),
                              "--t-end", str(args.t_end)], env=env, cwd=ROOT, check=True,
                             capture_output=True, text=True).stdout
        rows.append(json.loads(out.strip().splitlines()[-1]))
    print("| threads | fluid N | steps | wall [s] | particle-steps/s | pair interactions/s | neighbours |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['threads']} | {r['n_fluid']} | {r['steps']} | {r['wall']:.2f} | {r['particle_steps_per_s']:.3g} "
              f"| {r['pairs_per_s']:.3g} | {r['neighbours_per_particle']:.1f} |")
    if len(rows) > 1:
        print(f"\nspeed-up {rows[-1]['threads']} vs {rows[0]['threads']} threads: "
              f"{rows[-1]['particle_steps_per_s'] / rows[0]['particle_steps_per_s']:.2f}x")


if __name__ == "__main__":
    main()
