"""Wall time of the paper's full floating-breakwater case (dx = 0.004 m, 10 s) with
the standalone solver, measured over a short stretch and extrapolated.

    python -m benchmarks.full_case [--t-sim 0.25] [--dx 0.004] [--set physics.coef_sound=5]

The case is cases/floating_breakwater.toml at the paper's spacing. The solver runs
--t-sim seconds of simulated time on all cores (OMP_NUM_THREADS); the wall time per
step and the mean dt give the time for the full 10 s (dt hardly changes: it is set
by the sound speed, and the flow stays slow). The figure is also scaled to the
paper's 216,000 particles (its flume is shorter than our 4 m, which keeps a
one-wavelength damping zone behind the body)."""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER_PARTICLES = 216_000
PAPER_T_END = 10.0


def measure(dx: float, t_sim: float, overrides: list[str], keep: Path | None = None) -> dict:
    import h5py
    import numpy as np

    with tempfile.TemporaryDirectory() as tmp:
        run = keep or Path(tmp) / "full_case.h5"
        sets = [a for o in overrides for a in ("--set", o)]
        subprocess.run([sys.executable, "-m", "sphflume", "prepare", str(ROOT / "cases" / "floating_breakwater.toml"),
                        "--dx", str(dx), "--t-end", str(t_sim), "-o", str(run), "--overwrite", *sets],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run([sys.executable, "-m", "sphflume", "solve", str(run)], check=True, stdout=subprocess.DEVNULL)
        with h5py.File(run, "r") as f:
            steps = int(f.attrs["steps"])
            wall = float(f.attrs["wall_seconds"])
            n_fluid = int(f.attrs["n_fluid"])
            dt = np.asarray(f["series/dt"][:])
    per_step = wall / steps
    steps_full = PAPER_T_END / float(np.mean(dt))
    full = per_step * steps_full
    return dict(dx=dx, n_fluid=n_fluid, steps=steps, wall=wall, ms_per_step=1e3 * per_step,
                ns_per_particle_step=1e9 * per_step / n_fluid, mean_dt=float(np.mean(dt)),
                steps_full=steps_full, full_hours=full / 3600.0,
                paper_particles_hours=full * PAPER_PARTICLES / n_fluid / 3600.0,
                threads=os.environ.get("OMP_NUM_THREADS", "all cores"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.004, help="particle spacing [m] (paper: 0.004)")
    ap.add_argument("--t-sim", type=float, default=0.25, help="simulated time to measure [s]")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="case override, as for sphflume run (repeatable)")
    ap.add_argument("--keep", type=Path, help="keep the run file here")
    args = ap.parse_args()
    r = measure(args.dx, args.t_sim, args.set, args.keep)
    label = ", ".join(args.set) or "case defaults"
    print(f"| settings | fluid N | steps measured | ms/step | ns/particle-step | mean dt [s] | steps for 10 s "
          f"| 10 s [h] | at 216k particles [h] |")
    print("|---|---|---|---|---|---|---|---|---|")
    print(f"| {label} | {r['n_fluid']:,} | {r['steps']:,} | {r['ms_per_step']:.1f} | {r['ns_per_particle_step']:.0f} "
          f"| {r['mean_dt']:.3g} | {r['steps_full']:,.0f} | {r['full_hours']:.2f} | {r['paper_particles_hours']:.2f} |")
    print(f"(threads: {r['threads']})")


if __name__ == "__main__":
    main()
