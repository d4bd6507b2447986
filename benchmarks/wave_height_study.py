"""Waves that keep their height (issue 11, item 4): generated wave height at 1, 2, 3
and 4 wavelengths from the paddle, per candidate numerical setting, paddle and
resolution, with the wall time per simulated second.

The flume is the test flume's water (h = 0.15 m, T = 0.8 s, H = 0.03 m, L = 0.818 m,
kh = 1.15) made long enough for four wavelengths plus a one-wavelength damping zone
(4.1 m). Heights are zero-crossing means (and first harmonics) in each gauge's steady
window: from the first wave after which first-order theory of the same ramped paddle
motion (sphflume.waves.ramped_paddle_wave: each frequency with its own transfer function
and wavenumber, so the train's front disperses) keeps every wave within 1% of the target
height (steady_wave_time: 3.8 / 5.4 / 7.0 / 8.6 s at 1-4 L for the piston), to the end of
the run, N_STEADY = 6 periods after the 4 L gauge's window opens (13.4 s; the damping
zone's ~2.5% reflection, re-reflected by the paddle, is back at 4 L after ~15 s). Runs
made before session 14 ended 4 periods after the linear group-speed arrival at 4 L (9.17
s), inside the front's overshoot there (linear theory: 1.11 / 1.04 / 0.97 H for the last
waves at 4 L); they are kept in benchmarks/out/waves/short/ behind the RESULTS tables of
sessions 13-14 and the report skips them.

    python -m benchmarks.wave_height_study run --candidate base --paddle piston --H-over-dx 8
    python -m benchmarks.wave_height_study report      # tables of every run in benchmarks/out/waves/
    python -m benchmarks.wave_height_study report --dir benchmarks/out/waves/short --window arrival
    python -m benchmarks.wave_height_study report --write   # ... and merge them into TABLE
    python -m benchmarks.wave_height_study plot        # height error at 3 L against wall time, from TABLE
    python -m benchmarks.wave_height_study waves RUN.h5  # each wave's height at each gauge

Candidates (chosen from physics, not fitted to the target; the comparison decides):
    base          artificial viscosity alpha = 0.01 (the wave cases' setting), Wendland, h = 1.98 dx
                  (coef_h = 1.4, the test flume's; runs before session 13 had h = 1.7 dx: the
                  report's h/dx column says which)
    alpha_scaled  alpha = 0.01 * dx / dx_4, dx_4 = H/4: vanishes with the resolution (the
                  artificial viscosity's effective nu ~ alpha h c0 / 8 then falls as dx^2)
    laminar_delta laminar viscosity nu = 1e-6 (water) with delta-SPH density diffusion 0.1
    laminar_delta_noxsph  the same without XSPH (the least height lost at H/dx = 4 in
                  benchmarks.wave_height_decay, RESULTS session 12)
    laminar_delta_nofilter / _c20 / _h212  laminar_delta_noxsph with one numerical parameter
                  moved toward its converged limit: no Shepard filter (delta-SPH alone),
                  c0 = 20 sqrt(gh) instead of 10, h = 2.12 dx (coef_h = 1.5)
    cubic         the cubic spline instead of Wendland (alpha = 0.01)
    h141          h = 1.41 dx (coef_h = 1.0) instead of 1.98 dx (alpha = 0.01)
    h170          h = 1.70 dx (coef_h = 1.2, the default before session 13; alpha = 0.01)
Each run is one process (run them side by side with OMP_NUM_THREADS=1 each).

The run files stay in benchmarks/out/waves/ (not committed); `report --write` merges their
rows into benchmarks/tables/wave_heights.csv (committed), each row with the commit and date
it was measured at and how many jobs shared the machine, so that the plot and the README's
figures can be redrawn from the repository alone."""
from __future__ import annotations

import csv
import dataclasses
import datetime
import json
import os
import time
from pathlib import Path

import h5py
import numpy as np

from benchmarks import subcommand_parser

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out" / "waves"
TABLE = ROOT / "benchmarks" / "tables" / "wave_heights.csv"
H, T, DEPTH = 0.03, 0.8, 0.15
DISTANCES = (1, 2, 3, 4)   # wavelengths from the paddle

# every candidate starts from these, not from the case file's numerics, so that a run keeps
# its meaning when the shipped cases' defaults change
BASE_NUMERICS = ['physics.kernel="wendland"', 'physics.viscosity="artificial"', "physics.alpha=0.01",
                 "physics.xsph=0.5", "physics.density_diffusion=0", "resolution.coef_h=1.4",
                 "physics.shepard_every=30", 'physics.density_filter="shepard"']
CANDIDATES: dict[str, list[str]] = {
    "base": [],
    "alpha_scaled": ["ALPHA_SCALED"],
    "laminar_delta": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1"],
    "laminar_delta_noxsph": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1",
                             "physics.xsph=0"],
    # the same, each with one numerical parameter moved toward its converged limit (where does
    # the loss over 4 L come from?): no periodic density filter (delta-SPH alone), twice the
    # speed of sound (less compressible), h = 2.12 dx (more neighbours)
    "laminar_delta_nofilter": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1",
                               "physics.xsph=0", "physics.shepard_every=0"],
    "laminar_delta_c20": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1",
                          "physics.xsph=0", "physics.coef_sound=20"],
    "laminar_delta_h212": ['physics.viscosity="laminar"', "physics.nu=1e-6", "physics.density_diffusion=0.1",
                           "physics.xsph=0", "resolution.coef_h=1.5"],
    "cubic": ['physics.kernel="cubic"'],
    "h141": ["resolution.coef_h=1.0"],
    "h170": ["resolution.coef_h=1.2"],
}


def flume_case(candidate: str, paddle: str, h_over_dx: float):
    from sphflume.case import Gauge, load_case
    from sphflume.waves import wavenumber
    L = 2 * np.pi / wavenumber(T, DEPTH)
    length = round((max(DISTANCES) + 1.0) * L + 0.2 * L, 3)
    dx = H / h_over_dx
    overrides = [f"resolution.dx={dx}", f'wavemaker.type="{paddle}"', f"tank.length={length}",
                 f"water[0].width={length}", "output.progress=false", "output.snapshot_every=1.0",
                 *BASE_NUMERICS]
    for o in CANDIDATES[candidate]:
        overrides.append(f"physics.alpha={0.01 * dx / (H / 4):.6g}" if o == "ALPHA_SCALED" else o)
    t_end = steady_from(paddle, max(DISTANCES) * L) + N_STEADY * T
    case = load_case(ROOT / "cases" / "test_flume.toml", overrides + [f"time.t_end={t_end:.3f}"])
    case = dataclasses.replace(case, gauges=tuple(Gauge(name=f"L{n}", x=n * L) for n in DISTANCES))
    return case


N_STEADY = 6          # periods of steady record at the farthest gauge
RAMP_PERIODS = 2      # the test flume's wavemaker.ramp_periods


def steady_from(paddle: str, x: float) -> float:
    """When the first-order wave train has settled within 1% at x (theory, not the run)."""
    from sphflume.waves import steady_wave_time
    return steady_wave_time(x, H, T, DEPTH, RAMP_PERIODS * T, paddle)


def run_file(candidate: str, paddle: str, h_over_dx: float) -> Path:
    return OUT / f"{candidate}_{paddle}_H{h_over_dx:g}dx.h5"


def run(candidate: str, paddle: str, h_over_dx: float) -> None:
    from sphflume.run import run_case
    case = flume_case(candidate, paddle, h_over_dx)
    out = run_file(candidate, paddle, h_over_dx)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    # an interrupted run (Ctrl-C, SIGTERM, a machine that went away) resumes from its checkpoint
    resume = Path(str(out) + ".checkpoint").is_file()
    res = run_case(case, out, progress=True, resume=resume)
    with h5py.File(out, "a") as f:
        f.attrs["benchmark"] = json.dumps(dict(candidate=candidate, paddle=paddle, h_over_dx=h_over_dx,
                                               wall=res.wall_seconds if resume else time.perf_counter() - t0,
                                               steps=res.steps,
                                               n_fluid=res.n_fluid, t_end=case.time.t_end,
                                               threads=int(os.environ.get("OMP_NUM_THREADS", "0") or 0)))
    print(f"wrote {out}")


def heights(path: Path, window: str = "steady") -> dict:
    """window "steady": from steady_from (theory) to the end; "arrival": from one period after
    the ramped wave's arrival at the linear group speed (the window of the runs before
    session 14, kept to reproduce their tables)."""
    from sphflume.wave_analysis import harmonic_fit, zero_crossing_stats
    from sphflume.waves import group_speed
    with h5py.File(path, "r", locking=False) as f:
        meta = json.loads(f.attrs["benchmark"])
        ramp, target = float(f.attrs["ramp_time"]), float(f.attrs["wave_height"])
        assert abs(ramp - RAMP_PERIODS * T) < 1e-9, ramp
        meta["h_over_dx_kernel"] = float(f.attrs["h"]) / float(f.attrs["dx"])
        rows = {}
        for n in DISTANCES:
            g = f["gauges"][f"L{n}"]
            t, eta, x = g["time"][:], g["eta"][:], float(g.attrs["x"])
            if window == "steady":
                s = t >= steady_from(meta["paddle"], x)
            else:
                s = t >= ramp + x / group_speed(T, DEPTH) + T
            st = zero_crossing_stats(t[s], eta[s])
            if window == "steady" and st.count < N_STEADY - 1:
                raise KeyError(f"{path.name}: {st.count} steady waves at {n} L (the run is too short)")
            rows[n] = (st.height / target, 2 * abs(harmonic_fit(t[s], eta[s], T)) / target)
    meta["heights"] = rows
    meta["wall_per_sim_s"] = meta["wall"] / meta["t_end"]
    return meta


TABLE_FIELDS = ["candidate", "paddle", "H_over_dx", "h_over_dx", "n_fluid", "window",
                *[f"H_{n}L" for n in DISTANCES], *[f"first_harmonic_{n}L" for n in DISTANCES],
                "wall_s", "wall_per_sim_s", "threads", "commit", "date", "run_file"]


def table_row(path: Path, window: str) -> dict:
    m = heights(path, window)
    if "commit" not in m:   # the run file's source_commit (the H/dx 8 runs of session 15 predate it:
        # their commit was added to the benchmark metadata by hand)
        with h5py.File(path, "r", locking=False) as f:
            m["commit"] = str(f.attrs.get("source_commit", "unknown")) or "unknown"
    row = dict(candidate=m["candidate"], paddle=m["paddle"], H_over_dx=f"{m['h_over_dx']:g}",
               h_over_dx=f"{m['h_over_dx_kernel']:.2f}", n_fluid=m["n_fluid"], window=window,
               wall_s=f"{m['wall']:.0f}", wall_per_sim_s=f"{m['wall_per_sim_s']:.0f}",
               threads=m.get("threads", ""), commit=m.get("commit", "unknown"),
               date=datetime.datetime.fromtimestamp(path.stat().st_mtime).strftime("%Y-%m-%d"),
               run_file=path.name)
    for n in DISTANCES:
        row[f"H_{n}L"] = f"{m['heights'][n][0]:.4f}"
        row[f"first_harmonic_{n}L"] = f"{m['heights'][n][1]:.4f}"
    return row


def read_table(path: Path = TABLE) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def write_table(rows: list[dict], path: Path = TABLE) -> None:
    """Merge rows into the table: a row replaces the one of the same candidate, paddle,
    resolution, h/dx and window."""
    key = lambda r: (r["candidate"], r["paddle"], r["H_over_dx"], r["h_over_dx"], r["window"])
    merged = {key(r): r for r in read_table(path)}
    merged.update({key(r): r for r in rows})
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        fh.write("# python -m benchmarks.wave_height_study report --write: generated wave height / target "
                 "(zero-crossing mean, and first harmonic) at 1-4 wavelengths from the paddle; wall_s with "
                 "`threads` OpenMP threads, other jobs sharing the 2-core machine (RESULTS says how many)\n")
        w = csv.DictWriter(fh, fieldnames=TABLE_FIELDS)
        w.writeheader()
        for k in sorted(merged, key=lambda k: (k[0], k[1], float(k[2]), k[3], k[4])):
            w.writerow({f: merged[k].get(f, "") for f in TABLE_FIELDS})
    print(f"wrote {path}")


def report(folder: Path = OUT, window: str = "steady", write: bool = False) -> None:
    runs = sorted(folder.glob("*_H*dx.h5"))
    if not runs:
        print(f"no runs in {folder}; start one with: python -m benchmarks.wave_height_study run ...")
        return
    print("| candidate | paddle | H/dx | h/dx | fluid N | " + " | ".join(f"H/target at {n} L" for n in DISTANCES)
          + " | worst error 1-4 L | first harmonic 1-4 L | wall [s] | wall per simulated s |")
    print("|---|---|---|---|---|" + "---|" * len(DISTANCES) + "---|---|---|---|")
    rows = []
    for p in runs:
        try:
            r = table_row(p, window)
        except (KeyError, OSError) as exc:
            print(f"| {p.stem}: incomplete ({exc}) |")
            continue
        rows.append(r)
        hs = [float(r[f"H_{n}L"]) for n in DISTANCES]
        print(f"| {r['candidate']} | {r['paddle']} | {r['H_over_dx']} | {r['h_over_dx']} | {int(r['n_fluid']):,} | "
              + " | ".join(f"{h:.3f}" for h in hs)
              + f" | {max(abs(h - 1) for h in hs):.1%} | "
              + " / ".join(f"{float(r[f'first_harmonic_{n}L']):.3f}" for n in DISTANCES)
              + f" | {r['wall_s']} | {r['wall_per_sim_s']} |")
    print("(zero-crossing heights, and the first harmonic's over the same windows; 5% at every distance "
          "is the issue's criterion)")
    if write:
        write_table(rows)


def wave_by_wave(path: Path) -> None:
    """Zero-up-crossing height of every wave at each gauge, from the ramped front's arrival
    (at the linear group speed) on, beside first-order theory's height for the same wave
    (ramped_paddle_wave, the wave that starts nearest in time): does a gauge's height
    settle, or keep falling, and how much of the front is linear dispersion?"""
    from sphflume.waves import group_speed, ramped_paddle_wave
    with h5py.File(path, "r", locking=False) as f:
        ramp, target = float(f.attrs["ramp_time"]), float(f.attrs["wave_height"])
        period, depth = float(f.attrs["wave_period"]), float(f.attrs["still_water_level"])
        paddle = json.loads(f.attrs["benchmark"])["paddle"]
        cg = group_speed(period, depth)
        print(f"{path.name}: each wave's zero up-crossing start [s]: H / target (first-order theory's "
              "H / target); * = inside the report's steady window")
        for n in DISTANCES:
            g = f["gauges"][f"L{n}"]
            t, eta, x = g["time"][:], g["eta"][:], float(g.attrs["x"])
            lin = ramped_paddle_wave(x, t, target, period, depth, ramp, paddle)
            lup = np.flatnonzero((lin[:-1] < 0) & (lin[1:] >= 0))
            lh = {t[a]: (lin[a:b].max() - lin[a:b].min()) / target for a, b in zip(lup[:-1], lup[1:])}
            lo = steady_from(paddle, x)
            up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
            cells = []
            for a, b in zip(up[:-1], up[1:]):
                if t[a] < ramp + x / cg - period:
                    continue
                near = min(lh, key=lambda s: abs(s - t[a])) if lh else None
                theory = f" ({lh[near]:.3f})" if near is not None and abs(near - t[a]) < 0.25 * period else ""
                cells.append(f"{t[a]:.2f}{'*' if t[a] >= lo - 0.05 * period else ''}: "
                             f"{(eta[a:b].max() - eta[a:b].min()) / target:.3f}{theory}")
            print(f"  {n} L: " + ", ".join(cells))


def plot(table: Path = TABLE) -> None:
    """Height error at 3 L (signed; the issue's criterion is +-5%) against wall time, one
    line per candidate, paddle and h/dx through its resolutions, from the committed table
    (steady-window rows)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = [r for r in read_table(table) if r["window"] == "steady"]
    if not rows:
        print(f"no steady-window rows in {table}; make them with: report --write")
        return
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    series: dict[tuple, list] = {}
    for r in rows:
        series.setdefault((r["candidate"], r["paddle"], r["h_over_dx"]), []).append(
            (float(r["wall_s"]), float(r["H_3L"]) - 1, float(r["H_over_dx"])))
    for (cand, paddle, h), pts in sorted(series.items()):
        pts.sort()
        ax.plot([p[0] for p in pts], [100 * p[1] for p in pts], "o-", label=f"{cand}, {paddle}, h = {h} dx")
        for w, e, r in pts:
            ax.annotate(f"H/dx={r:g}", (w, 100 * e), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    walls = [p[0] for pts in series.values() for p in pts]
    ax.set_xticks([t for t in (30, 100, 300, 1000, 3000, 10000, 30000) if min(walls) / 2 <= t <= max(walls) * 2])
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("wall time for 13.4 s simulated [s] (one thread; machine shared, see RESULTS)")
    ax.set_ylabel("H/H_target - 1 at 3 L [%] (zero-crossing height)")
    for y in (-5, 5):
        ax.axhline(y, color="grey", lw=0.8, ls="--")
    ax.axhline(0, color="grey", lw=0.5)
    ax.legend(fontsize=7)
    fig.tight_layout()
    out = table.with_name("height_error_vs_wall_time.png")
    fig.savefig(out, dpi=120)
    print(out)


def main() -> None:
    ap, sub = subcommand_parser(__doc__)
    r = sub.add_parser("run", help="one run")
    r.add_argument("--candidate", choices=sorted(CANDIDATES), default="base")
    r.add_argument("--paddle", choices=("piston", "flap"), default="piston")
    r.add_argument("--H-over-dx", dest="h_over_dx", type=float, default=8.0)
    rp = sub.add_parser("report", help="tabulate the runs in benchmarks/out/waves")
    rp.add_argument("--dir", type=Path, default=OUT, help="folder of runs (default benchmarks/out/waves)")
    rp.add_argument("--window", choices=("steady", "arrival"), default="steady",
                    help="steady: from when first-order theory has settled (default); arrival: one period "
                         "after the linear group-speed arrival (runs before session 14, in short/)")
    rp.add_argument("--write", action="store_true", help=f"merge the rows into {TABLE.relative_to(ROOT)}")
    sub.add_parser("plot", help="height error at 3 L against wall time, from the committed table")
    w = sub.add_parser("waves", help="each wave's height at each gauge of one run")
    w.add_argument("run_file", type=Path)
    args = ap.parse_args()
    if args.what == "run":
        run(args.candidate, args.paddle, args.h_over_dx)
    elif args.what == "report":
        report(args.dir, args.window, args.write)
    elif args.what == "waves":
        wave_by_wave(args.run_file)
    else:
        plot()


if __name__ == "__main__":
    main()
