"""The dam break's convergence with resolution at numerics not tuned to the experiment
(issue 12, item 4), and the a/200 front history the suite compares its a/100 run with:

    python -m benchmarks.dam_break_convergence [--dx 0.02 0.01 0.005] [--write-reference] [--set F=V --tag NAME]

(threads: OMP_NUM_THREADS)

cases/dam_break.toml with the settings below (SETTINGS, also used by
tests/test_dam_break.py): the engine's default artificial viscosity (alpha = 0.01, the
wave cases' until session 14, chosen on the generated waves, not on this experiment) instead of the case's alpha = 0.3 (SPHysics's dam-break value), Verlet time
stepping (the same front as symplectic within 0.002 in Z at a/100, session 7, at half the
cost). For each dx: the front's RMS error in Z = x_front/a against Koshizuka & Oka
(1996) for T <= 3.3, the share of the released potential energy dissipated by then, the
wall time; then the RMS difference of the front histories of successive resolutions
(200 points, T in [0, 3.3]).

--write-reference writes the finest run's front history to
tests/reference/dam_break_front_convergence.csv with the commit and settings in its header:
the suite's convergence test compares a/100 with it. Rerun it (and commit the file) when
a change moves the dam break. Runs go to benchmarks/out/convergence/; a completed run
is read, not rerun (delete it after a code change)."""
from __future__ import annotations

import argparse
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "tests" / "reference" / "dambreak_front_koshizuka_oka_1996.csv"
REFERENCE = ROOT / "tests" / "reference" / "dam_break_front_convergence.csv"
OUT = ROOT / "benchmarks" / "out" / "convergence"
T_MAX = 3.3
T_END = T_MAX / np.sqrt(2 * 9.81) + 0.01
SETTINGS = ["physics.alpha=0.01", 'time.scheme="verlet"', f"time.t_end={T_END:.4f}",
            "output.progress=false", "output.snapshot_every=0.25", "output.sample_every=0.005"]
HISTORY_T = np.linspace(0.0, T_MAX, 200)


def case_at(dx: float, overrides: list[str] | None = None):
    from sphflume.case import load_case
    return load_case(ROOT / "cases" / "dam_break.toml", SETTINGS + list(overrides or []) + [f"resolution.dx={dx}"])


def front_history(run_file: Path) -> np.ndarray:
    """Z at HISTORY_T from a run file's sampled front."""
    from sphflume.diagnostics import surge_front
    return np.interp(HISTORY_T, *surge_front(run_file, 1.0))


def read_reference() -> tuple[float, np.ndarray]:
    """(dx, Z at HISTORY_T) from the committed reference file."""
    dx, rows = None, []
    for line in REFERENCE.read_text().splitlines():
        if line.startswith("# dx ="):
            dx = float(line.split("=")[1])
        elif line[:1].isdigit():
            rows.append([float(v) for v in line.split(",")])
    data = np.array(rows)
    if dx is None or data.shape != (HISTORY_T.size, 2) or not np.allclose(data[:, 0], HISTORY_T, atol=5e-5):
        raise ValueError(f"{REFERENCE}: not a front history written by benchmarks.dam_break_convergence")
    return dx, data[:, 1]


def main() -> None:
    from benchmarks.dam_break_diagnosis import case_fluid, run_or_read
    from sphflume.diagnostics import front_rms_error

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02, 0.01, 0.005])
    ap.add_argument("--write-reference", action="store_true",
                    help=f"write the finest run's front history to {REFERENCE.relative_to(ROOT)}")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="change a field of the settings (repeatable; needs --tag, not with --write-reference)")
    ap.add_argument("--tag", default="", help="name of the variant in its run files")
    args = ap.parse_args()
    if bool(args.overrides) != bool(args.tag) or (args.overrides and args.write_reference):
        raise SystemExit("dam_break_convergence: --set and --tag go together, and not with --write-reference")
    OUT.mkdir(parents=True, exist_ok=True)
    dxs = sorted(args.dx, reverse=True)
    print("Settings: cases/dam_break.toml with " + ", ".join(s for s in SETTINGS + args.overrides
                                                          if "output" not in s) + "\n")
    print("| dx | fluid N | front RMS(Z) vs experiment, T <= 3.3 | energy dissipated / potential released | wall [s] |")
    print("|---|---|---|---|---|")
    runs = {}
    for dx in dxs:
        case = case_at(dx, args.overrides)
        out = OUT / (f"dam_break_{args.tag}_{dx:g}.h5" if args.tag else f"dam_break_{dx:g}.h5")
        wall, lost = run_or_read(case, out)
        rms = front_rms_error(out, EXPERIMENT, 1.0, T_MAX)
        print(f"| a/{1 / dx:.0f} | {case_fluid(case)} | {rms:.3f} | {lost:.3f} | {wall:.0f} |", flush=True)
        runs[dx] = out
    print("\n| resolutions | RMS difference of the front histories, Z, T <= 3.3 |\n|---|---|")
    for coarse, fine in zip(dxs, dxs[1:]):
        d = float(np.sqrt(np.mean((front_history(runs[coarse]) - front_history(runs[fine])) ** 2)))
        print(f"| a/{1 / coarse:.0f} to a/{1 / fine:.0f} | {d:.3f} |")
    if args.write_reference:
        fine = dxs[-1]
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                text=True).stdout.strip() or "unknown"
        z = front_history(runs[fine])
        lines = ["# Dam-break surge front history computed by sphflume (not an experiment): the finest run",
                 "# of python -m benchmarks.dam_break_convergence --write-reference, at commit " + commit + ".",
                 "# cases/dam_break.toml with " + ", ".join(s for s in SETTINGS if "output" not in s) + ".",
                 f"# dx = {fine:g}",
                 "# T = t sqrt(2 g / a), Z = largest fluid x / a (a = 1 m), interpolated from the 0.005 s samples.",
                 "T,Z"] + [f"{t:.5f},{v:.5f}" for t, v in zip(HISTORY_T, z)]
        REFERENCE.write_text("\n".join(lines) + "\n")
        print(f"\nwrote {REFERENCE.relative_to(ROOT)} (a/{1 / fine:.0f})")


if __name__ == "__main__":
    main()
