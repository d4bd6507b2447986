"""Throughput on the dam break: particle-steps/s, pair interactions/s and pair evaluations/s.

    python -m benchmarks.throughput [--dx 0.01] [--t-end 0.05] [--start 0] [--coef-h 1.2] [--threads 1 2]
        [--scheme symplectic] [--append-csv benchmarks/tables/throughput.csv]

Each thread count runs in a fresh process (OpenMP reads OMP_NUM_THREADS at
start-up). With --start S the run first goes (untimed) to t = S, e.g. 0.4 s, when the
column has collapsed and the surge runs along the bed ("mid-flow"), then times S to
S + t-end; without it the timed part follows a warm-up of 0.2 t-end from the start
lattice. --coef-h 0.92 gives SPHysics's h = 1.3 dx (~20 neighbours).
Pair interactions: ordered fluid-fluid and fluid-boundary pairs within 2h (the
sums each particle sees). Pair evaluations: what the loops compute, each fluid-fluid
pair once (the symmetric sweep) and each fluid-boundary pair once. Both for the
neighbour loops of a step (two for symplectic and predictor-corrector: the rates at n and
at n+1/2; one for verlet), counted on the final state. Particle-steps/s is the figure to
compare between schemes; simulated seconds per wall hour are printed too. --append-csv adds
the rows, with the commit, the date and the CPU model, to a table (the committed one is
benchmarks/tables/throughput.csv)."""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def fluid_pairs(sim, h: float) -> tuple[float, float]:
    """Ordered pairs (fluid a, any particle b) within 2h, self excluded, and of those the
    fluid-fluid ones, at the current state."""
    import numpy as np

    from sphflume import _core
    from sphflume import layout as L
    f, b = sim.fluid, sim.boundary
    x = np.concatenate([f[:, L.FX], b[:, L.BX]])
    z = np.concatenate([f[:, L.FZ], b[:, L.BZ]])
    counts, _ = _core.sph_neighbours(x, z, 2 * h, x.min(), x.max(), z.min(), z.max(), 1, 1)
    xf, zf = np.ascontiguousarray(f[:, L.FX]), np.ascontiguousarray(f[:, L.FZ])
    ff, _ = _core.sph_neighbours(xf, zf, 2 * h, x.min(), x.max(), z.min(), z.max(), 1, 1)
    nf = f.shape[0]
    return float(counts[:nf].sum() - nf), float(ff.sum() - nf)


def measure(dx: float, t_end: float, start: float = 0.0, coef_h: float | None = None,
            scheme: str = "symplectic", segments: int = 1) -> dict:
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.scene import build_scene

    extra = ([f"resolution.coef_h={coef_h}"] if coef_h else []) + [f'time.scheme="{scheme}"']
    case = load_case(ROOT / "cases" / "dam_break.toml", [f"resolution.dx={dx}", f"time.t_end={start + t_end}"] + extra)
    sim = Simulation(build_scene(case))
    t_from = start if start > 0 else 0.2 * t_end
    sim.advance(t_from)  # mid-flow, or a warm-up (first-touch, caches)
    steps0, t0 = sim.step, time.perf_counter()
    segment_rates = []
    for k in range(1, segments + 1):
        # consecutive segments: on a VM whose speed swings, the best of them is the machine's,
        # the median what a run sees
        s_k, t_k = sim.step, time.perf_counter()
        sim.advance(t_from + (start + t_end - t_from) * k / segments)
        segment_rates.append((sim.step - s_k) * sim.fluid.shape[0] / (time.perf_counter() - t_k))
    wall = time.perf_counter() - t0
    steps = sim.step - steps0
    f, b = sim.fluid, sim.boundary
    nf = f.shape[0]
    pairs_per_loop, ff_ordered = fluid_pairs(sim, case.h)
    evaluations = 0.5 * ff_ordered + (pairs_per_loop - ff_ordered)
    loops = 1 if scheme == "verlet" else 2
    return dict(dx=dx, n_fluid=nf, n_boundary=b.shape[0], steps=steps, wall=wall, scheme=scheme,
                particle_steps_per_s=steps * nf / wall, sim_s_per_wall_h=3600 * t_end / wall,
                pairs_per_s=loops * pairs_per_loop * steps / wall,
                evaluations_per_s=loops * evaluations * steps / wall,
                neighbours_per_particle=pairs_per_loop / nf, start=start,
                segments=segments, best_segment=max(segment_rates),
                median_segment=float(sorted(segment_rates)[len(segment_rates) // 2]),
                threads=int(os.environ.get("OMP_NUM_THREADS", "0")))


def append_csv(path: Path, rows: list[dict], coef_h: float | None) -> None:
    """The rows with where and when they were measured, appended (header on a new file)."""
    import csv
    import datetime
    import platform
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip() or "unknown"
    cpu = platform.processor() or "unknown"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                   if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    fields = ["commit", "date", "cpu", "scheme", "threads", "coef_h", "start", "n_fluid", "steps", "wall",
              "particle_steps_per_s", "sim_s_per_wall_h", "pairs_per_s", "evaluations_per_s",
              "neighbours_per_particle", "segments", "best_segment", "median_segment"]
    new = not path.exists()
    with path.open("a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        if new:
            w.writeheader()
        for r in rows:
            w.writerow({**r, "commit": commit, "date": datetime.date.today().isoformat(), "cpu": cpu,
                        "coef_h": coef_h if coef_h else "default", "wall": f"{r['wall']:.3f}",
                        "particle_steps_per_s": f"{r['particle_steps_per_s']:.4g}",
                        "sim_s_per_wall_h": f"{r['sim_s_per_wall_h']:.4g}", "pairs_per_s": f"{r['pairs_per_s']:.4g}",
                        "evaluations_per_s": f"{r['evaluations_per_s']:.4g}",
                        "neighbours_per_particle": f"{r['neighbours_per_particle']:.2f}",
                        "best_segment": f"{r['best_segment']:.4g}", "median_segment": f"{r['median_segment']:.4g}"})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.01, help="particle spacing (a = 1 m; 0.01 = a/100)")
    ap.add_argument("--t-end", type=float, default=0.05, help="simulated time per measurement [s]")
    ap.add_argument("--start", type=float, default=0.0, help="untimed run to this time first (0.4: mid-flow)")
    ap.add_argument("--coef-h", type=float, help="resolution.coef_h (0.92: SPHysics's h = 1.3 dx)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--scheme", default="symplectic", choices=("symplectic", "predictor_corrector", "verlet"))
    ap.add_argument("--segments", type=int, default=1,
                    help="time the span in this many consecutive segments and report the best and median")
    ap.add_argument("--append-csv", type=Path, help="append the rows (with commit, date and CPU) to this CSV")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(measure(args.dx, args.t_end, args.start, args.coef_h, args.scheme, args.segments)))
        return
    rows = []
    for n in args.threads:
        env = {**os.environ, "OMP_NUM_THREADS": str(n)}
        out = subprocess.run([sys.executable, "-m", "benchmarks.throughput", "--worker", "--dx", str(args.dx),
                              "--t-end", str(args.t_end), "--start", str(args.start), "--scheme", args.scheme,
                              "--segments", str(args.segments)]
                             + (["--coef-h", str(args.coef_h)] if args.coef_h else []), env=env, cwd=ROOT, check=True,
                             capture_output=True, text=True).stdout
        rows.append(json.loads(out.strip().splitlines()[-1]))
    print("| scheme | threads | from t [s] | fluid N | steps | wall [s] | particle-steps/s | simulated s per wall h "
          "| pair interactions/s | pair evaluations/s | neighbours | segments: best / median particle-steps/s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['scheme']} | {r['threads']} | {r['start']:g} | {r['n_fluid']} | {r['steps']} | {r['wall']:.2f} "
              f"| {r['particle_steps_per_s']:.3g} | {r['sim_s_per_wall_h']:.3g} | {r['pairs_per_s']:.3g} "
              f"| {r['evaluations_per_s']:.3g} | {r['neighbours_per_particle']:.1f} "
              f"| {r['best_segment']:.3g} / {r['median_segment']:.3g} ({r['segments']}) |")
    if args.append_csv:
        append_csv(args.append_csv, rows, args.coef_h)
    if len(rows) > 1:
        print(f"\nspeed-up {rows[-1]['threads']} vs {rows[0]['threads']} threads: "
              f"{rows[-1]['particle_steps_per_s'] / rows[0]['particle_steps_per_s']:.2f}x")


if __name__ == "__main__":
    main()
