"""Does a change keep the output to the bit? Short runs of many option combinations, then a
dataset-by-dataset comparison of two such sets (for refactoring: run it on a checkout of
the old revision and of the new, then compare).

    python -m benchmarks.same_output run OUT_DIR [--threads 1]   # this checkout's build
    python -m benchmarks.same_output compare OLD_DIR NEW_DIR

Each run is a fresh `sphflume run` process with OMP_NUM_THREADS=1, or --threads N (the
per-thread sums are added in thread order, so compare runs of the same thread count). Compared: every numeric dataset the two files share,
outside /solver (wall times); equal means numpy.array_equal, NaNs equal. Exit 1 if any
file differs."""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DAM = "cases/dam_break.toml"
SHORT = ["resolution.dx=0.04", "time.t_end=0.1"]
# name -> (case, --set overrides): each option axis of the pair loops at least once
RUNS = {
    "dam_dbc": (DAM, SHORT),
    "dam_rep_lam": (DAM, SHORT + ['boundary.model="repulsive"', 'physics.viscosity="laminar"']),
    "dam_rep_kgc": (DAM, SHORT + ['boundary.model="repulsive"', "physics.kernel_correction=true",
                                 'physics.kernel="cubic"']),
    "dam_rie": (DAM, SHORT + ['physics.viscosity="riemann"', "physics.density_diffusion=0"]),
    "dam_delta_mls": (DAM, SHORT + ["physics.density_diffusion=0.1", 'physics.density_filter="mls"',
                                   "physics.shepard_every=10", 'physics.kernel="gaussian"']),
    "dam_verlet": (DAM, SHORT + ['time.scheme="verlet"', "boundary.dbc_update_every=2"]),
    "dam_pc": (DAM, SHORT + ['time.scheme="predictor_corrector"', 'physics.kernel="quadratic"']),
    "breakwater": ("cases/floating_breakwater.toml", ["resolution.dx=0.04", "time.t_end=0.3"]),
    "breakwater_rep": ("cases/floating_breakwater.toml", ["resolution.dx=0.04", "time.t_end=0.3",
                                                         'boundary.model="repulsive"',
                                                         'physics.viscosity="laminar"']),
    "box": ("cases/floating_box.toml", ["resolution.dx=0.04", "time.t_end=0.2"]),
    "wedge_path": ("cases/sphysics/case4.toml", ["resolution.dx=0.04", "time.t_end=0.2"]),
}


def run(out: Path, threads: int = 1) -> None:
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    for name, (case, sets) in RUNS.items():
        cmd = [sys.executable, "-m", "sphflume", "run", str(ROOT / case), "-o", str(out / f"{name}.h5"),
               "--no-progress", "--overwrite"]
        for s in sets:
            cmd += ["--set", s]
        done = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True)
        print(f"{name}: {'ok' if done.returncode == 0 else 'FAILED: ' + done.stderr.strip()[-300:]}")


def differing(a_path: Path, b_path: Path) -> tuple[int, list[str]]:
    """(datasets compared, names of those that differ)."""
    import h5py
    import numpy as np
    bad: list[str] = []
    count = 0
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        def visit(name, obj):
            nonlocal count
            if not isinstance(obj, h5py.Dataset) or name.startswith("solver") or name not in b:
                return
            x, y = obj[()], b[name][()]
            if getattr(x, "dtype", None) is None or x.dtype.kind not in "fiub":
                return
            count += 1
            if x.shape != y.shape or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                bad.append(name)
        a.visititems(visit)
    return count, bad


def compare(old: Path, new: Path) -> int:
    failed = 0
    for name in RUNS:
        a, b = old / f"{name}.h5", new / f"{name}.h5"
        if not (a.exists() and b.exists()):
            print(f"{name}: missing in {'old' if not a.exists() else 'new'}")
            failed += 1
            continue
        n, bad = differing(a, b)
        print(f"{name}: {n} datasets, " + ("all equal" if not bad else f"{len(bad)} differ: {', '.join(bad[:6])}"))
        failed += bool(bad)
    return 1 if failed else 0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    r = sub.add_parser("run", help="the short runs with this checkout's build")
    r.add_argument("out", type=Path)
    r.add_argument("--threads", type=int, default=1, help="OpenMP threads per run (default 1)")
    c = sub.add_parser("compare", help="two directories of such runs, dataset by dataset")
    c.add_argument("old", type=Path)
    c.add_argument("new", type=Path)
    args = ap.parse_args()
    if args.what == "run":
        run(args.out, args.threads)
    else:
        sys.exit(compare(args.old, args.new))


if __name__ == "__main__":
    main()
