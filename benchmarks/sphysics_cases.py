"""The published SPHysics 2D demonstration cases against SPHysics itself (issue 19).

    python -m benchmarks.sphysics_cases extract CASE_DIR --case 1 [--wall-seconds S]
        Read a finished SPHysics 2D v2.2 run (its IPART, PART_nnnn and sph.out in CASE_DIR)
        and write the reference figures to tests/reference/sphysics_caseN.csv with a header
        saying how they were made. SPHysics is built and run outside this repository from
        its public source (gfortran -O3): in its run_directory/Case1, set the compiler line
        of Case1.txt to 1 (gfortran) and run Case1_unix_gfortran.bat.
    python -m benchmarks.sphysics_cases compare [--case 1] [--dx-factor 1 0.5]
        Run cases/sphysics/caseN.toml (at its dx, and at dx times each factor), print our
        figures beside SPHysics's at each of its output times, the RMS differences and both
        wall times; writes benchmarks/tables/sphysics_caseN.csv and .png (overlay). Runs
        already in benchmarks/out/sphysics are read back.

Case 1 (dam break in a box): at each output time the front (the largest x of a fluid
particle) and the column's height at the left wall (the largest z of a fluid particle
within 0.1 m of the wall), both in metres; x is measured from the inner wall row in
SPHysics and from the tank face in ours (the case file's header gives the stand-offs)."""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out" / "sphysics"
TABLES = ROOT / "benchmarks" / "tables"
sys.path.insert(0, str(ROOT / "tests"))
# the figures and their comparison: one copy, shared with tests/test_sphysics_cases.py
from sphysics_reference import (COMPARED_UNTIL, REFERENCE, WALL_STRIP, column_figures,  # noqa: E402
                                differences, our_figures, read_reference)


def read_sphysics_run(case_dir: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Times, fronts and column heights of a SPHysics 2D run, with its number of fluid
    particles. The boundary particles come first in IPART and every PART file; each PART
    file's time is the one sph.out prints after its name."""
    ipart = np.loadtxt(case_dir / "IPART")
    n_total = ipart.shape[0]
    # boundary particles do not move in case 1: they are the rows whose state never changes
    text = (case_dir / "sph.out").read_text()
    times = {int(m.group(1)): float(m.group(2)) for m in re.finditer(
        r"PART_(\d+)\s+In poute_2D, itime =\s+\d+\s+time, dt\s+(\S+)", text)}
    parts = sorted(case_dir.glob("PART_*"), key=lambda p: int(p.name.split("_")[1]))
    first = np.loadtxt(parts[0])
    moved = np.any(np.abs(first[:, :2] - ipart[:, :2]) > 1e-5, axis=1)   # fluid: ~2 mm by the first output
    nb = int(np.argmax(moved))            # the first particle that moved: the boundary ends before it
    if not np.all(~moved[:nb]):
        raise SystemExit(f"{case_dir}: could not tell the boundary particles from the fluid")
    t, front, height = [0.0], [], []
    f0 = column_figures(ipart[nb:, 0], ipart[nb:, 1])
    front.append(f0[0]); height.append(f0[1])
    for p in parts:
        k = int(p.name.split("_")[1])
        if k not in times:
            continue
        a = np.loadtxt(p)[nb:]
        fr, hi = column_figures(a[:, 0], a[:, 1])
        t.append(times[k]); front.append(fr); height.append(hi)
    return np.array(t), np.array(front), np.array(height), n_total - nb


def extract(case_dir: Path, case: int, wall_seconds: float | None) -> Path:
    t, front, height, n_fluid = read_sphysics_run(case_dir)
    out = REFERENCE / f"sphysics_case{case}.csv"
    src = (case_dir / f"Case{case}.txt").read_text().splitlines()
    header = [
        f"# SPHysics 2D v2.2 demonstration case {case} (dam break in a box), run by SPHysics itself:",
        "# public source (github.com/slitvinov/sphysics2d, a copy of the v2.2 release), built with",
        "# gfortran -O3 by its own Case1_unix_gfortran.bat, input run_directory/Case1/Case1.txt unchanged",
        "# but for the compiler line (1 = gfortran): Wendland, predictor-corrector, MLS every 30 steps,",
        "# alpha 0.3, Tait (coefficient of sound 10, h_SWL 2 m), DBC with ndt_DBCPerform 15, box 4 x 4 m,",
        "# dx = dz = 0.03 m on its BCC lattice, h = 0.92 sqrt(dx^2 + dz^2), CFL 0.2, single-precision x, z.",
        f"# {n_fluid} fluid particles. Extracted by python -m benchmarks.sphysics_cases extract (at each",
        "# PART file's time from sph.out): front_x = largest x of a fluid particle, wall_height = largest",
        f"# z of a fluid particle within {WALL_STRIP} m of the leftmost one; x from SPHysics's inner wall row.",
        f"# SPHysics wall time: {wall_seconds:.0f} s for its 3 s on one core of a 2-core Intel Xeon 2.0 GHz VM"
        if wall_seconds else "# SPHysics wall time: not recorded",
        f"# Case{case}.txt first lines: " + " | ".join(ln.split()[0] for ln in src[:16]),
    ]
    with open(out, "w") as fh:
        fh.write("\n".join(header) + "\n")
        fh.write("t_s,front_x_m,wall_height_m\n")
        for row in zip(t, front, height):
            fh.write(f"{row[0]:.6f},{row[1]:.5f},{row[2]:.5f}\n")
    print(f"wrote {out} ({len(t)} rows)")
    return out


def compare(case: int, factors: list[float]) -> None:
    from sphflume.case import load_case
    from sphflume.run import run_case
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    base = load_case(ROOT / "cases" / "sphysics" / f"case{case}.toml")
    t_ref, front_ref, height_ref, meta = read_reference(case)
    OUT.mkdir(parents=True, exist_ok=True)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    ax1.plot(t_ref, front_ref, "k.", label="SPHysics 2D v2.2")
    ax2.plot(t_ref, height_ref, "k.", label="SPHysics 2D v2.2")
    rows = []
    for factor in factors:
        dx = base.resolution.dx * factor
        out = OUT / f"case{case}_dx{dx:.5g}.h5"
        if not out.exists():
            case_ = load_case(ROOT / "cases" / "sphysics" / f"case{case}.toml", [f"resolution.dx={dx}",
                                                                                "output.progress=false"])
            run_case(case_, out, progress=False)
        with h5py.File(out, "r") as f:
            wall, n_fluid = float(f.attrs["wall_seconds"]), int(f.attrs["n_fluid"])
            commit = f.attrs.get("source_commit", "")
            commit = commit.decode() if isinstance(commit, bytes) else str(commit)
        d = differences(case, out, COMPARED_UNTIL[case])
        rows.append((dx, n_fluid, d, wall, commit))
        t, front, height = our_figures(out)
        ax1.plot(t, front, "-", label=f"sphflume dx = {dx:.4g} m")
        ax2.plot(t, height, "-", label=f"sphflume dx = {dx:.4g} m")
    for ax, what in ((ax1, "front x [m]"), (ax2, f"column height within {WALL_STRIP} m of the wall [m]")):
        ax.set_xlabel("t [s]"); ax.set_ylabel(what); ax.grid(alpha=0.3); ax.legend(fontsize=8)
    fig.suptitle(f"SPHysics 2D case {case} against sphflume")
    TABLES.mkdir(parents=True, exist_ok=True)
    png = TABLES / f"sphysics_case{case}.png"
    fig.savefig(png, dpi=110)
    print(f"SPHysics 2D case {case}: SPHysics wall {meta['wall_seconds'] or '-'} s for its 3 s run")
    print(f"differences from SPHysics at its outputs up to t = {COMPARED_UNTIL[case]} s (ours interpolated):")
    print("| dx [m] | fluid particles | outputs compared | front RMS [m] | front max [m] | height RMS [m] | "
          "height max [m] | our wall [s] (t_end {:g} s) |".format(base.time.t_end))
    print("|---|---|---|---|---|---|---|---|")
    for dx, n, d, wall, _ in rows:
        print(f"| {dx:.4g} | {n} | {d['n']} | {d['front_rms']:.4f} | {d['front_max']:.4f} | {d['height_rms']:.4f} | "
              f"{d['height_max']:.4f} | {wall:.0f} |")
    table = TABLES / f"sphysics_case{case}.csv"
    with open(table, "w") as fh:
        fh.write(f"# python -m benchmarks.sphysics_cases compare --case {case} --dx-factor "
                 f"{' '.join(f'{x:g}' for x in factors)}: cases/sphysics/case{case}.toml against "
                 f"tests/reference/sphysics_case{case}.csv (SPHysics wall {meta['wall_seconds'] or '-'} s for 3 s), "
                 f"RMS / max differences at its outputs up to t = {COMPARED_UNTIL[case]} s\n")
        fh.write("dx_m,n_fluid,outputs,front_rms_m,front_max_m,height_rms_m,height_max_m,our_wall_s,t_end_s,source_commit\n")
        for dx, n, d, wall, commit in rows:
            fh.write(f"{dx:.6g},{n},{d['n']},{d['front_rms']:.4f},{d['front_max']:.4f},{d['height_rms']:.4f},"
                     f"{d['height_max']:.4f},{wall:.0f},{base.time.t_end:g},{commit}\n")
    print(f"wrote {table} and {png}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    e = sub.add_parser("extract", help="SPHysics's run -> tests/reference/sphysics_caseN.csv")
    e.add_argument("case_dir", type=Path)
    e.add_argument("--case", type=int, default=1, choices=(1,))
    e.add_argument("--wall-seconds", type=float, help="SPHysics's wall time, to record in the header")
    c = sub.add_parser("compare", help="our run beside SPHysics's figures")
    c.add_argument("--case", type=int, default=1, choices=(1,))
    c.add_argument("--dx-factor", type=float, nargs="+", default=[1.0])
    args = ap.parse_args()
    if args.what == "extract":
        extract(args.case_dir, args.case, args.wall_seconds)
    else:
        compare(args.case, args.dx_factor)


if __name__ == "__main__":
    main()
