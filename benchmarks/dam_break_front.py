"""Dam-break surge front against Koshizuka & Oka (1996) for each kernel and
resolution: RMS error in Z for T <= 3.3 and wall time.

    python -m benchmarks.dam_break_front [--dx 0.02 0.01] [--kernels wendland cubic gaussian]

Writes benchmarks/out/dam_break_<kernel>_<dx>.h5 and prints a markdown table."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "reference" / "dambreak_front_koshizuka_oka_1996.csv"


def main() -> None:
    from sphflume.case import load_case
    from sphflume.diagnostics import front_rms_error
    from sphflume.run import run_case

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02, 0.01])
    ap.add_argument("--kernels", nargs="+", default=["wendland", "cubic", "gaussian"])
    ap.add_argument("--reference", default=str(REFERENCE))
    args = ap.parse_args()
    out_dir = ROOT / "benchmarks" / "out"
    out_dir.mkdir(parents=True, exist_ok=True)
    t_end = 3.3 / np.sqrt(2 * 9.81) + 0.01
    print("| kernel | dx | fluid N | RMS(Z), T<=3.3 | wall [s] |")
    print("|---|---|---|---|---|")
    for dx in args.dx:
        for k in args.kernels:
            case = load_case(ROOT / "cases" / "dam_break.toml",
                             [f"resolution.dx={dx}", f'physics.kernel="{k}"', f"time.t_end={t_end}",
                              "output.progress=false", "output.snapshot_every=0.1"])
            res = run_case(case, out_dir / f"dam_break_{k}_{dx:g}.h5")
            rms = front_rms_error(res.path, args.reference, 1.0, 3.3)
            print(f"| {k} | a/{1 / dx:.0f} | {res.n_fluid} | {rms:.3f} | {res.wall_seconds:.1f} |", flush=True)


if __name__ == "__main__":
    main()
