"""The published SPHysics 2D demonstration cases against SPHysics itself (issue 19).

    python -m benchmarks.sphysics_cases extract CASE_DIR --case N [--wall-seconds S]
        Read a finished SPHysics 2D v2.2 run (its IPART, PART_nnnn, sph.out and the
        generator's CaseN.out in CASE_DIR) and write the reference figures to
        tests/reference/sphysics_caseN.csv with a header saying how they were made.
        SPHysics is built and run outside this repository from its public source
        (gfortran -O3): in its run_directory/CaseN, set the compiler line of CaseN.txt to
        1 (gfortran), run its generator (execs/SPHYSICSgen_2D < CaseN.txt > CaseN.out),
        build source/SPHYSICS2D with the SPHYSICS.mak it wrote (the copy of the source
        used here also ships a fixed SPHYSICS_gfortran.mak, whose object list is case 1's
        only) and run SPHYSICS_2D in CASE_DIR.
    python -m benchmarks.sphysics_cases compare [--case N] [--dx-factor 1 0.5] [--set F=V --tag NAME]
        Run cases/sphysics/caseN.toml (at its dx, and at dx times each factor), print our
        figures beside SPHysics's at each of its output times, the RMS differences and both
        wall times (a piston that starts displaced is shifted onto each spacing's lattice:
        wavemaker.signal_offset, printed); writes benchmarks/tables/sphysics_caseN.csv and .png (overlay). Runs
        already in benchmarks/out/sphysics are read back.

    python -m benchmarks.sphysics_cases bore [RUN.h5 ...]
        Case 2's bore front speed (SPHysics's and each run's) over three windows against
        Stoker's (1957) ideal-fluid dam break over a wet bed, an analytic reference.

    python -m benchmarks.sphysics_cases experiment [RUN.h5 ...]
        Case 1 (Koshizuka & Oka's 1996 column at a = 1 m) against their measured front:
        RMS of Z = x / a over their points up to the front's arrival at the right wall, for
        SPHysics's reference and each of our run files; writes
        benchmarks/tables/sphysics_case1_experiment.csv.

    python -m benchmarks.sphysics_cases paddle-signal FocusWavePaddle.dat -o OUT.csv
        SPHysics's prescribed piston motion (case 7) -> a wavemaker.signal file (t, X).
        Its file holds two records, rows every 0.05 s to 20 s and then rows every 0.001 s
        from 0.402 s whose times are printed to two decimals (U in them is dX/dt at that
        spacing); SPHysics moves the paddle through the first up to 0.4 s and, keeping the
        last interval that holds t, through the second's after it. The signal written is
        the first record to 0.40 s and the second at its true times (0.402 + 0.001 k s).

The figures at each output time (tests/sphysics_reference.py): case 1 (dam break in a
box), the front and the column's height at the left wall; case 2 (dam break over a wet
bed, gate lifted), the bore's front and the depth at three gauges; case 3 (waves from a
flap on a beach), the surface at five gauges; case 4 (a wedge sliding into the water), the
surface at four; case 6 (floating bodies), the surface at two gauges and the bodies'
centres; case 7 (a focused wave group onto a trapezoid), the surface at five
gauges and the run-up on the trapezoid. x is measured from the inner wall row in
SPHysics and from the tank face in ours (each case file's header gives the stand-offs;
case 3's frames differ by a shift, tests/sphysics_reference.py FRAME_SHIFT). With two or
more --dx-factor, our own RMS change between consecutive resolutions is printed too (our
discretisation error, which the tests' tolerances use). Threads: OMP_NUM_THREADS (one
core, as SPHysics, for the wall-time comparison)."""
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
from sphysics_reference import (COMPARED_UNTIL, FIGURES, FRAME_SHIFT, REFERENCE, differences,  # noqa: E402
                                front_against_experiment, our_figures, read_reference, stoker_bore)

# how each reference was made: SPHysics's input and what the figures are
PROVENANCE = {
    1: ["dam break in a box",
        "Wendland, predictor-corrector, MLS every 30 steps, alpha 0.3, Tait (coefficient of sound 10,",
        "h_SWL 2 m), DBC with ndt_DBCPerform 15, box 4 x 4 m, dx = dz = 0.03 m on its BCC lattice,",
        "h = 0.92 sqrt(dx^2 + dz^2), CFL 0.2, single-precision x, z, 3 s.",
        "(Built by its Case1_unix_gfortran.bat with the shipped SPHYSICS_gfortran.mak, whose object list",
        "equals the generated one's.)",
        "front_x = largest x of a fluid particle; wall_height = largest z of a fluid particle within",
        "0.1 m of the leftmost one; x from SPHysics's inner wall row."],
    2: ["dam break over a wet bed, gate lifted at 1.5 m/s",
        "cubic spline, predictor-corrector, no density filter, alpha 0.08, Tait (coefficient of sound",
        "13, h_SWL 0.15 m), DBC every step, box 2 x 0.16 m, gate at x = 0.388 m, dx = dz = 0.005 m on",
        "its BCC lattice, h = 0.92 sqrt(dx^2 + dz^2), CFL 0.2, single-precision x, z, 1.2 s.",
        "bore_front_x = largest x of a fluid particle above z = 0.04 m; depth_X = largest z of a fluid",
        "particle within 0.01 m of x = X (NaN / 0 where there is none)."],
    3: ["waves from a flap on a beach",
        "cubic spline, symplectic, Shepard every 30 steps, laminar + SPS viscosity (nu 1e-6), Tait",
        "(coefficient of sound 16, h_SWL 0.2 m), repulsive (Monaghan-Kos) walls with wall viscosity",
        "1e-5, 3.75 m tank: flat 1 m then a 4.2364 deg beach, piston-flap paddle at x = 0.13 m hinged",
        "0.1344 m below the bed, stroke 0.2422 m at its paddle_SWL 0.15 m, T = 1.4 s, moving as",
        "x = X_c + f(z) S/2 cos(w t) from t = 0 (no ramp: it starts at full stroke), water to z = 0.18 m",
        "(particles 0.01-0.18 m), dx = dz = 0.01 m simple cubic, h = 0.92 sqrt(2) dx, CFL 0.2, double",
        "precision, 5 s. surface_X = largest z of a fluid particle within 0.01 m of x = X."],
    4: ["a wedge sliding down a 1:2 slope into 3 m of water",
        "quadratic kernel, predictor-corrector, Shepard every 30 steps, laminar + SPS viscosity (nu",
        "1e-6), Tait (coefficient of sound 16, h_SWL 3 m), repulsive (Monaghan-Kos) walls with wall",
        "viscosity 2e-4, 9.5 x 4 m box: flat 2.25 m then a 26.565 deg (1:2) slope, water to z = 3.0 m,",
        "the Raichlen wedge (0.91 x 0.455 m, top 0.3 m above still water, its vertical face at x =",
        "8.0 m) moved down the slope by Benchmark_4_run30.txt, dx = dz = 0.05 m simple cubic, h = 0.92",
        "sqrt(2) dx, CFL 0.1, double precision, 3 s. surface_X = largest z of a fluid particle within",
        "0.05 m of x = X."],
    6: ["floating bodies in waves on a beach",
        "quadratic kernel, symplectic, no density filter, laminar viscosity (nu 1e-6), Tait",
        "(coefficient of sound 16, h_SWL 0.18 m), repulsive (Monaghan-Kos) walls without wall",
        "viscosity, the Riemann solver (Vila, conservative) with TVD slope limiter beta 1.3, 4.75 m",
        "tank: flat 2 m then a 4.2364 deg beach, piston-flap paddle at x = 0.23 m hinged 0.1344 m",
        "below the bed, stroke 0.2 m at its paddle_SWL 0.15 m, T = 1.4 s, from full stroke, water to",
        "z = 0.18 m, three 0.06 x 0.06 m floating squares of specific weight 1.0 (friction 0.2)",
        "with bottom-left corners at (2.38, 0.16), (2.70, 0.16) and (3.56, 0.22) m, the third",
        "turning at 10 rad/s at the start, dx = dz = 0.01 m simple cubic, h = 0.92 sqrt(2) dx, CFL",
        "0.2, double precision, 7 s. surface_X = largest z of a fluid particle within 0.01 m of",
        "x = X; bodyJ_x, bodyJ_z = the mean of body J's particles (its outline's centre)."],
    7: ["a focused wave group on a 1:20 beach, over a trapezoid",
        "cubic spline, symplectic, no density filter, laminar viscosity (nu 1e-6), Tait (coefficient",
        "of sound 30, h_SWL 0.5 m), repulsive (Monaghan-Kos) walls with wall viscosity 8e-4, the",
        "Riemann solver (Vila, conservative) with TVD slope limiter beta 1.3, 13 x 0.8 m tank: flat",
        "1.48 m then a 2.8624 deg (1:20) beach, a trapezoid with corners (9.605, 0.40625), (10.065,",
        "0.6085), (10.28, 0.6085), (10.62, 0.457) m, a piston moved by FocusWavePaddle.dat from X =",
        "0.129 m, water to z = 0.50 m (particles 0.02-0.50 m), dx = dz = 0.02 m simple cubic, h = 0.92",
        "sqrt(2) dx, CFL 0.4, double precision, 12 s. Run in two parts: interrupted after PART_0077",
        "(t = 3.08 s) and restarted from it by SPHysics's own restart (i_restartRun = 1 in INDAT,",
        "which reads the positions, velocities and densities that PART file holds to 8 digits);",
        "PART times from sph.out, and from the DT file after the restart. The CPU time below is the",
        "restarted part's alone (t = 3.08-12 s; /usr/bin/time -v), the first part's was not recorded.",
        "surface_X = largest z of a fluid particle within 0.02 m of x = X; runup_z = largest z of a",
        "fluid particle at x >= 9.605 m (the trapezoid's toe)."],
}


def floating_body_ranges(case_dir: Path, nb: int) -> list[tuple[int, int]]:
    """0-based [first, last) particle ranges of SPHysics's floating bodies, from its
    Floating_Bodies.txt: after the flag, each body's block starts with the index of the
    particle before its first (the last of the walls, then of the body before), then the
    body's number and eight lines of its properties; the last body ends at nb."""
    lines = [ln.split() for ln in (case_dir / "Floating_Bodies.txt").read_text().splitlines() if ln.strip()]
    if not lines or lines[0] != ["1"]:
        return []
    starts, k = [], 1
    while k < len(lines) and len(lines[k]) == 1 and k + 1 < len(lines) and len(lines[k + 1]) == 1:
        starts.append(int(lines[k][0]))
        k += 10   # the start, the body's number and its eight property lines
    return list(zip(starts, starts[1:] + [nb]))


def body_centres(a: np.ndarray, ranges: list[tuple[int, int]]) -> dict[str, float]:
    """Each floating body's centre, the mean of its particles (a square's outline)."""
    out = {}
    for j, (i0, i1) in enumerate(ranges, start=1):
        out[f"body{j}_x"] = float(a[i0:i1, 0].mean())
        out[f"body{j}_z"] = float(a[i0:i1, 1].mean())
    return out


def part_times(case_dir: Path) -> dict[int, float]:
    """Each PART file's time: as sph.out (SPHysics's standard output) prints it after the
    file's name, and, for the files it does not name (a run restarted from its last PART
    file, i_restartRun = 1, whose output went elsewhere), the time SPHysics writes to its DT
    file at each output, whose k-th row is PART_k's (checked against sph.out where both
    have it)."""
    times: dict[int, float] = {}
    log = case_dir / "sph.out"
    if log.exists():
        times = {int(m.group(1)): float(m.group(2)) for m in re.finditer(
            r"PART_(\d+)\s+In poute_2D, itime =\s+\d+\s+time, dt\s+(\S+)", log.read_text())}
    dt_file = case_dir / "DT"
    if dt_file.exists():
        rows = [ln.split() for ln in dt_file.read_text().splitlines()[1:] if ln.strip()]
        for k, row in enumerate(rows, start=1):
            t = float(row[0])
            if k in times and abs(times[k] - t) > 1e-6:
                raise SystemExit(f"{dt_file}: row {k} gives t = {t}, sph.out gives PART_{k:04d} at {times[k]}")
            times.setdefault(k, t)
    return times


def read_sphysics_run(case_dir: Path, case: int) -> tuple[np.ndarray, dict[str, np.ndarray], int]:
    """Times and figures of a SPHysics 2D run, with its number of fluid particles. The
    boundary particles (walls, then moving ones: paddle, gate, floating bodies) come first in
    IPART and in every PART file, nb of them as the generator printed (CaseN.out); each PART
    file's time is the one sph.out prints after its name. Floating bodies' centres are added
    to the figures."""
    ipart = np.loadtxt(case_dir / "IPART")
    m = re.search(r"^\s*nb\s+(\d+)\s*$", (case_dir / f"Case{case}.out").read_text(), re.M)
    if not m:
        raise SystemExit(f"{case_dir}: Case{case}.out does not give nb (the generator's output)")
    nb = int(m.group(1))
    times = part_times(case_dir)
    parts = sorted(case_dir.glob("PART_*"), key=lambda p: int(p.name.split("_")[1]))
    ranges = floating_body_ranges(case_dir, nb) if (case_dir / "Floating_Bodies.txt").exists() else []

    def figures(a: np.ndarray) -> dict[str, float]:
        return {**FIGURES[case](a[nb:, 0], a[nb:, 1]), **body_centres(a, ranges)}

    rows, t = [figures(ipart)], [0.0]
    for p in parts:
        k = int(p.name.split("_")[1])
        if k not in times:
            continue
        rows.append(figures(np.loadtxt(p)))
        t.append(times[k])
    return np.array(t), {k: np.array([r[k] for r in rows]) for k in rows[0]}, ipart.shape[0] - nb


def extract(case_dir: Path, case: int, wall_seconds: float | None, cpu_seconds: float | None = None) -> Path:
    t, figures, n_fluid = read_sphysics_run(case_dir, case)
    out = REFERENCE / f"sphysics_case{case}.csv"
    src = (case_dir / f"Case{case}.txt").read_text().splitlines()
    what, *rest = PROVENANCE[case]
    header = [
        f"# SPHysics 2D v2.2 demonstration case {case} ({what}), run by SPHysics itself: public",
        "# source (github.com/slitvinov/sphysics2d, a copy of the v2.2 release), built with gfortran -O3",
        f"# from the make file its generator wrote for Case{case}.txt (objects checked against the input),",
        f"# input run_directory/Case{case}/Case{case}.txt unchanged but for the compiler line (1 = gfortran):",
        *[f"# {ln}" for ln in rest],
        f"# {n_fluid} fluid particles. Extracted by python -m benchmarks.sphysics_cases extract at each",
        "# PART file's time from sph.out.",
        f"# SPHysics wall time: {wall_seconds:.0f} s for the whole run on one core of a 2-core Intel Xeon "
        "2.0 GHz VM" if wall_seconds else
        f"# SPHysics wall time: not recorded (it shared the machine); CPU time: {cpu_seconds:.0f} s on one "
        "core of a 2-core Intel Xeon 2.0 GHz VM" if cpu_seconds else "# SPHysics wall time: not recorded",
        f"# Case{case}.txt first lines: " + " | ".join(ln.split()[0] for ln in src[:16]),
    ]
    with open(out, "w") as fh:
        fh.write("\n".join(header) + "\n")
        fh.write(",".join(["t_s"] + [f"{k}_m" for k in figures]) + "\n")
        for i in range(t.size):
            fh.write(",".join([f"{t[i]:.6f}"] + [f"{figures[k][i]:.5f}" for k in figures]) + "\n")
    print(f"wrote {out} ({t.size} rows)")
    return out


def compare(case: int, factors: list[float], overrides: list[str] | None = None, tag: str = "") -> None:
    """overrides (FIELD=VALUE, as sphflume run --set) change the case file's numerics; their runs,
    table and plot carry the tag (case7_delta_alpha_dx0.02.h5, sphysics_case7_delta_alpha.csv)."""
    from sphflume.case import load_case
    from sphflume.run import run_case
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    path = ROOT / "cases" / "sphysics" / f"case{case}.toml"
    if not path.exists():
        raise SystemExit(f"--case {case}: {path.relative_to(ROOT)} is not written yet (its reference is: "
                         f"tests/reference/sphysics_case{case}.csv)")
    overrides = list(overrides or [])
    stem = f"case{case}_{tag}" if tag else f"case{case}"
    base = load_case(path, overrides)
    t_ref, ref, meta = read_reference(case)
    names = list(ref)
    OUT.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.8), constrained_layout=True, squeeze=False)
    for ax, name in zip(axes[0], names):
        ax.plot(t_ref, ref[name], "k.", ms=3, label="SPHysics 2D v2.2")
    rows = []
    for factor in factors:
        dx = base.resolution.dx * factor
        out = OUT / f"{stem}_dx{dx:.5g}.h5"
        if not out.exists():
            # a body two spacings wide (case 2's gate) stays two spacings wide on a coarser lattice
            widths = [f"body[{i}].width={b.width * factor}" for i, b in enumerate(base.bodies)
                      if factor > 1 and b.width <= 2 * base.resolution.dx * (1 + 1e-9)]
            sets = [*overrides, f"resolution.dx={dx}", "output.progress=false", *widths]
            # a piston that starts displaced (case 7) has its face put on this spacing's lattice,
            # as the case file puts it on its own (the validator's shift)
            slot = load_case(path, sets).piston_start_slot()
            if slot is not None and slot[1] > 1e-9 * dx:
                sets.append(f"wavemaker.signal_offset={base.wavemaker.signal_offset + slot[2]:.9g}")
                print(f"dx = {dx:g} m: the paddle's motion shifted by {slot[2]:+.4g} m onto the lattice")
            run_case(load_case(path, sets), out, progress=False)
        with h5py.File(out, "r") as f:
            wall, n_fluid = float(f.attrs["wall_seconds"]), int(f.attrs["n_fluid"])
            commit = f.attrs.get("source_commit", "")
            commit = commit.decode() if isinstance(commit, bytes) else str(commit)
        rows.append((dx, n_fluid, differences(case, out), wall, commit))
        t, ours = our_figures(case, out)
        for ax, name in zip(axes[0], names):
            ax.plot(t, ours[name], "-", label=f"sphflume dx = {dx:.4g} m")
    for ax, name in zip(axes[0], names):
        ax.axvline(COMPARED_UNTIL[case], color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("t [s]"); ax.set_ylabel(f"{name} [m]"); ax.grid(alpha=0.3); ax.legend(fontsize=7)
    fig.suptitle(f"SPHysics 2D case {case} against sphflume" + (f" ({tag}: {', '.join(overrides)})" if tag else "")
                 + " (compared up to the dotted line)")
    TABLES.mkdir(parents=True, exist_ok=True)
    png = TABLES / f"sphysics_{stem}.png"
    fig.savefig(png, dpi=110)
    sph_time = (f"wall {meta['wall_seconds']:.0f} s" if meta["wall_seconds"] else
                f"CPU {meta['cpu_seconds']:.0f} s" if meta["cpu_seconds"] else "time not recorded")
    print(f"SPHysics 2D case {case}: SPHysics {sph_time} (one core; what it covers: the reference's header)")
    print(f"differences from SPHysics at its outputs up to t = {COMPARED_UNTIL[case]} s (ours interpolated), "
          "RMS / max [m]:")
    print("| dx [m] | fluid particles | outputs | " + " | ".join(names) + f" | our wall [s] (t_end {base.time.t_end:g} s) |")
    print("|---" * (len(names) + 4) + "|")
    for dx, n, d, wall, _ in rows:
        cells = " | ".join(f"{d[k]['rms']:.4f} / {d[k]['max']:.4f}" for k in names)
        print(f"| {dx:.4g} | {n} | {d[names[0]]['n']} | {cells} | {wall:.0f} |")
    # a difference that is mostly an offset (a mean level) shows here
    offsets = [f"dx = {dx:.4g} m, mean difference (ours - SPHysics) / RMS about it [m]: "
               + ", ".join(f"{k} {d[k]['mean']:+.4f} / {d[k]['rms_demeaned']:.4f}" for k in names)
               for dx, n, d, wall, _ in rows]
    print("\n".join(offsets))
    # our own convergence: the RMS change of each figure between consecutive resolutions, at
    # SPHysics's output times (the discretisation error at the coarser one, first order)
    runs = [OUT / f"{stem}_dx{dx:.5g}.h5" for dx, *_ in rows]
    sel = t_ref <= COMPARED_UNTIL[case]
    changes = []
    for (dx_a, *_), (dx_b, *_), ra, rb in zip(rows, rows[1:], runs, runs[1:]):
        (ta, a), (tb, b) = our_figures(case, ra), our_figures(case, rb)
        ok = sel & (t_ref <= min(ta[-1], tb[-1]) + 1e-9)
        change = {k: float(np.sqrt(np.nanmean((np.interp(t_ref[ok], ta, a[k]) - np.interp(t_ref[ok], tb, b[k])) ** 2)))
                  for k in names}
        line = f"our RMS change from dx = {dx_a:.4g} to {dx_b:.4g} m: " + ", ".join(f"{k} {v:.4f}" for k, v in change.items())
        changes.append(line)
        print(line)
    table = TABLES / f"sphysics_{stem}.csv"
    with open(table, "w") as fh:
        fh.write(f"# python -m benchmarks.sphysics_cases compare --case {case} --dx-factor "
                 f"{' '.join(f'{x:g}' for x in factors)}"
                 + "".join(f" --set {o}" for o in overrides) + (f" --tag {tag}" if tag else "")
                 + f": cases/sphysics/case{case}.toml against "
                 f"tests/reference/sphysics_case{case}.csv (SPHysics {sph_time}: its header says for what), "
                 f"RMS / max differences [m] at its outputs up to t = {COMPARED_UNTIL[case]} s\n")
        fh.write(",".join(["dx_m", "n_fluid", "outputs"] + [f"{k}_{w}_m" for k in names for w in ("rms", "max")]
                          + ["our_wall_s", "t_end_s", "source_commit"]) + "\n")
        for dx, n, d, wall, commit in rows:
            fh.write(",".join([f"{dx:.6g}", str(n), str(d[names[0]]["n"])]
                              + [f"{d[k][w]:.4f}" for k in names for w in ("rms", "max")]
                              + [f"{wall:.0f}", f"{base.time.t_end:g}", commit]) + "\n")
        # the figures the tests' tolerances are made of (twice the change, tests/test_sphysics_cases.py)
        fh.writelines(f"# {line}\n" for line in changes)
        fh.writelines(f"# {line}\n" for line in offsets)
    print(f"wrote {table} and {png}")


def water_budget(case_dir: Path, case: int, run: Path, edges: list[float], t_from: float) -> None:
    """Where the water is: the fluid particles of SPHysics's run (CASE_DIR) and of ours (RUN,
    in SPHysics's frame) between consecutive x `edges`, at the start and on average from
    t_from on; each count times dx^2 is that reach's water per metre of flume."""
    ipart = np.loadtxt(case_dir / "IPART")
    m = re.search(r"^\s*nb\s+(\d+)\s*$", (case_dir / f"Case{case}.out").read_text(), re.M)
    nb = int(m.group(1))
    times = part_times(case_dir)
    bins = np.asarray(edges, dtype=float)

    def counts(x: np.ndarray) -> np.ndarray:
        return np.histogram(x, bins=bins)[0]

    sph = [counts(ipart[nb:, 0])]
    t_sph = [0.0]
    for k in sorted(times):
        p = case_dir / f"PART_{k:04d}"
        if p.exists():
            sph.append(counts(np.loadtxt(p)[nb:, 0]))
            t_sph.append(times[k])
    sx, _ = FRAME_SHIFT.get(case, (0.0, 0.0))
    with h5py.File(run, "r") as f:
        fluid = f["particles/kind"][:] == 0
        t_ours = f["snapshots/time"][:]
        ours = [counts(f["snapshots/x"][i][fluid] + sx) for i in range(t_ours.size)]
    sph, ours, t_sph = np.array(sph), np.array(ours), np.array(t_sph)
    print(f"fluid particles by reach (SPHysics's frame), at t = 0 and the mean over t >= {t_from:g} s: "
          f"SPHysics {int(sph[0].sum())} in all, ours {int(ours[0].sum())}")
    print("| x [m] | SPHysics t = 0 | ours t = 0 | SPHysics mean | ours mean | change SPHysics | change ours |")
    print("|---|---|---|---|---|---|---|")
    for j in range(bins.size - 1):
        a, b = sph[0, j], ours[0, j]
        ma, mb = sph[t_sph >= t_from, j].mean(), ours[t_ours >= t_from, j].mean()
        print(f"| {bins[j]:g}-{bins[j + 1]:g} | {a} | {b} | {ma:.0f} | {mb:.0f} | {ma - a:+.0f} | {mb - b:+.0f} |")


def paddle_signal(source: Path, out: Path, t_max: float | None = None, second_only: bool = False,
                  x_shift: float = 0.0) -> None:
    data = np.loadtxt(source)
    t = data[:, 0]
    split = int(np.argmax(np.diff(t) <= 0)) + 1          # where the second record starts
    first, second = data[:split], data[split:]
    t2 = 0.402 + 0.001 * np.arange(len(second))
    if not np.allclose(np.round(t2 + 1e-9, 2), second[:, 0], atol=1e-9):
        raise SystemExit(f"{source}: the second record's times are not 0.402 + 0.001 k s printed to two decimals")
    dxdt = np.gradient(second[:, 1], t2)
    if np.max(np.abs(dxdt - second[:, 2])) > 1e-3:
        raise SystemExit(f"{source}: the second record's U is not its dX/dt at 0.001 s spacing")
    if second_only:
        # the second record from t = 0: the paddle held at its first X until 0.402 s
        rows = np.vstack([[0.0, second[0, 1]], np.column_stack([t2, second[:, 1]])])
        what = ("its second record (every 0.001 s, times printed to two decimals there) at its true times "
                "0.402 + 0.001 k s, held at its first X from t = 0 (SPHysics runs its first record, a different "
                "slower motion, up to 0.40 s and then jumps 6.4 mm in 2 ms to the second)")
    else:
        keep = first[:, 0] <= 0.4 + 1e-9
        rows = np.vstack([first[keep, :2], np.column_stack([t2, second[:, 1]])])
        what = ("its first record (every 0.05 s) to 0.40 s, then its second (every 0.001 s, times printed to "
                "two decimals there) at its true times 0.402 + 0.001 k s")
    rows[:, 1] += x_shift
    if x_shift:
        what += f", every X shifted by {x_shift:+.6g} m"
    if t_max is not None:
        rows = rows[rows[:, 0] <= t_max + 1e-9]
    header = (f"SPHysics 2D v2.2 case 7's prescribed piston motion, from {source.name} by python -m "
              f"benchmarks.sphysics_cases paddle-signal{' --second-only' if second_only else ''}"
              f"{f' --x-shift {x_shift:g}' if x_shift else ''}: {what}. "
              "Columns: t [s], X [m] (the piston's position; SPHysics starts it at the first X)")
    np.savetxt(out, rows, delimiter=",", fmt="%.6g", header=header)
    print(f"wrote {out}: {len(rows)} rows, t = 0..{rows[-1, 0]:g} s, X = {rows[:, 1].min():.4f}..{rows[:, 1].max():.4f} m")


BORE_WINDOWS = ((0.3, 0.6), (0.6, 0.9), (0.9, 1.2))   # s: after the gate has cleared the water (0.1 s)


def bore(runs: list[Path]) -> None:
    """Case 2's bore against Stoker's ideal-fluid bore (an analytic reference, independent of
    both codes; instantaneous release, no friction or viscosity): the front's mean speed (a
    straight-line fit of bore_front_x) over each window, for SPHysics's reference and each run."""
    from sphflume.case import load_case
    case = load_case(ROOT / "cases" / "sphysics" / "case2.toml")
    h1, h0 = case.water[0].height, case.water[1].height
    s, h2, u2 = stoker_bore(h1, h0, case.physics.gravity)
    print(f"Stoker, reservoir {h1:g} m over a {h0:g} m bed: bore speed {s:.3f} m/s, {h2:.4f} m deep behind "
          f"it (our front is the last water above {2 * h0:g} m), u2 = {u2:.3f} m/s")
    t_ref, ref, _ = read_reference(2)
    records = [("SPHysics", t_ref, ref["bore_front_x"])]
    for run in runs:
        t, ours = our_figures(2, run)
        records.append((run.name, t, ours["bore_front_x"]))
    print("| front speed [m/s] (/ Stoker) | " + " | ".join(f"{a:g}-{b:g} s" for a, b in BORE_WINDOWS) + " |")
    print("|---|" + "---|" * len(BORE_WINDOWS))
    for name, t, x in records:
        cells = []
        for a, b in BORE_WINDOWS:
            sel = (t >= a - 1e-9) & (t <= b + 1e-9) & np.isfinite(x)
            v = float(np.polyfit(t[sel], x[sel], 1)[0])
            cells.append(f"{v:.3f} ({v / s:.3f})")
        print(f"| {name} | " + " | ".join(cells) + " |")


def experiment(runs: list[Path]) -> None:
    """Case 1's front against Koshizuka & Oka's experiment (the same column and tank at
    a = 1 m): SPHysics's reference and each run, over the times both codes are compared."""
    import h5py
    t_max = COMPARED_UNTIL[1]
    t_ref, ref, _ = read_reference(1)
    rows = [("SPHysics 2D v2.2 (tests/reference/sphysics_case1.csv)", "",
             *front_against_experiment(t_ref, ref["front_x"], t_max))]
    for run in runs:
        t, ours = our_figures(1, run)
        with h5py.File(run, "r") as f:
            dx, commit = float(f.attrs["dx"]), str(f.attrs.get("source_commit", ""))
        rows.append((run.name, f"{dx:.6g}", *front_against_experiment(t, ours["front_x"], t_max), commit))
    print(f"Case 1 against Koshizuka & Oka (1996), Z = x / a (a = 1 m) at their times up to t = {t_max} s "
          f"(T = t sqrt(2 g / a) = {t_max * np.sqrt(2 * 9.81):.2f}):")
    print("| run | dx [m] | RMS of Z (ours - experiment) | their points | commit |")
    print("|---|---|---|---|---|")
    lines = ["# python -m benchmarks.sphysics_cases experiment " + " ".join(str(r) for r in runs),
             "# RMS of the front Z = x / a (a = 1 m) minus Koshizuka & Oka's (1996) at their times up to "
             f"t = {t_max} s; x from SPHysics's inner wall row",
             "run,dx_m,rms_Z,points,source_commit"]
    for name, dx, rms, n, *commit in rows:
        c = commit[0] if commit else ""
        print(f"| {name} | {dx or '0.03 BCC'} | {rms:.4f} | {n} | {c} |")
        lines.append(f"{name},{dx},{rms:.5f},{n},{c}")
    out = TABLES / "sphysics_case1_experiment.csv"
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    e = sub.add_parser("extract", help="SPHysics's run -> tests/reference/sphysics_caseN.csv")
    e.add_argument("case_dir", type=Path)
    e.add_argument("--case", type=int, default=1, choices=sorted(FIGURES))
    e.add_argument("--wall-seconds", type=float, help="SPHysics's wall time, to record in the header")
    e.add_argument("--cpu-seconds", type=float, help="or its CPU time, when it shared the machine")
    c = sub.add_parser("compare", help="our run beside SPHysics's figures")
    c.add_argument("--case", type=int, default=1, choices=sorted(FIGURES))
    c.add_argument("--dx-factor", type=float, nargs="+", default=[1.0])
    c.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                   help="change a field of the case file (repeatable); use with --tag")
    c.add_argument("--tag", default="", help="name of the variant in its run files, table and plot")
    d = sub.add_parser("differences", help="any run file of a case (e.g. one with a field changed) against "
                       "SPHysics's figures")
    d.add_argument("run", type=Path)
    d.add_argument("--case", type=int, required=True, choices=sorted(FIGURES))
    w = sub.add_parser("water-budget", help="fluid particles by reach of the flume, SPHysics's run against ours")
    w.add_argument("case_dir", type=Path)
    w.add_argument("run", type=Path)
    w.add_argument("--case", type=int, required=True, choices=sorted(FIGURES))
    w.add_argument("--edges", type=float, nargs="+", required=True, help="reach boundaries in x [m], SPHysics's frame")
    w.add_argument("--from", dest="t_from", type=float, default=2.0, help="average from this time [s]")
    b = sub.add_parser("bore", help="case 2's bore speed against Stoker's ideal-fluid bore, SPHysics's and our runs")
    b.add_argument("runs", type=Path, nargs="*", help="our run files of case 2")
    x = sub.add_parser("experiment", help="case 1's front against Koshizuka & Oka's experiment, SPHysics's and our runs")
    x.add_argument("runs", type=Path, nargs="*", help="our run files of case 1")
    g = sub.add_parser("paddle-signal", help="SPHysics's prescribed paddle motion -> a wavemaker.signal CSV")
    g.add_argument("source", type=Path)
    g.add_argument("-o", "--output", type=Path, required=True)
    g.add_argument("--t-max", type=float, help="keep the rows up to this time [s]")
    g.add_argument("--second-only", action="store_true",
                   help="the second record from t = 0, without SPHysics's switch from the first at 0.4 s")
    g.add_argument("--x-shift", type=float, default=0.0, help="add this to every X [m]")
    args = ap.parse_args()
    if args.what == "bore":
        bore(args.runs)
    elif args.what == "experiment":
        experiment(args.runs)
    elif args.what == "paddle-signal":
        paddle_signal(args.source, args.output, args.t_max, args.second_only, args.x_shift)
    elif args.what == "water-budget":
        water_budget(args.case_dir, args.case, args.run, args.edges, args.t_from)
    elif args.what == "differences":
        print(f"{args.run} against SPHysics's case {args.case} up to t = {COMPARED_UNTIL[args.case]} s: "
              "RMS / max / mean (ours - SPHysics) / RMS about the mean [m]")
        for k, v in differences(args.case, args.run).items():
            print(f"  {k}: {v['rms']:.4f} / {v['max']:.4f} / {v['mean']:+.4f} / {v['rms_demeaned']:.4f} ({v['n']} outputs)")
    elif args.what == "extract":
        extract(args.case_dir, args.case, args.wall_seconds, args.cpu_seconds)
    else:
        if args.overrides and not args.tag:
            raise SystemExit("compare: --set needs --tag (the case file's own runs and table keep their names)")
        compare(args.case, args.dx_factor, args.overrides, args.tag)


if __name__ == "__main__":
    main()
