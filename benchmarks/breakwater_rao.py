"""The floating breakwater's heave RAO against resolution and time scheme (issues 11, 13).

    python -m benchmarks.breakwater_rao [--dx 0.02 0.01] [--scheme symplectic verlet]
        [--t-end 9] [--jobs 2] [--threads N] [--no-companion DX ...] [--standalone DX ...]
        [--report] [--write]

Runs `cases/floating_breakwater.toml` (the body run) and, unless its dx is listed after
--no-companion, its companion without the body, for every dx and scheme, as separate
`sphflume run` processes, --jobs at a time with the cores shared out between them
(OMP_NUM_THREADS = cores // jobs), longest first. Runs go to benchmarks/out/breakwater/;
a completed run is read, not rerun, and an interrupted one (Ctrl-C, SIGTERM) is resumed
from its checkpoint. t_end = 9 s covers the heave window (it ends at 8.83 s, when the
body's reflection can be back from the flap). Then the table of `benchmarks.floating_body
breakwater` for every run, and the change of the RAO between successive resolutions of
each scheme (the convergence the issue asks for: <= 5% from 0.01 to 0.005). A dx listed
after --standalone runs through the compiled solver instead (`sphflume prepare`, then
`sphflume solve`, resumed with `solve --resume`), the way to make a long run: the same
Fortran, no Python in the step loop, and checkpoints every 60 wall seconds. --write
also writes the table of every completed run to benchmarks/tables/breakwater_rao.csv
(with each run's source commit) and plots the RAO against dx beside it
(breakwater_rao_vs_dx.png), with the run time against error: each run's RAO (against the
split) relative to the finest run's, against its wall time (a reference, not a converged
value)."""
from __future__ import annotations

import argparse
import functools
import os
import shlex
import subprocess
import sys
import time
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out" / "breakwater"
CASE = ROOT / "cases" / "floating_breakwater.toml"


def run_path(dx: float, scheme: str, incident: bool = False) -> Path:
    return OUT / f"fb_{scheme}_dx{dx:g}{'_incident' if incident else ''}.h5"


def _text(value) -> str:
    # the standalone solver writes fixed-length strings, which h5py gives as bytes
    return value.decode() if isinstance(value, bytes) else str(value)


def completed(path: Path, until: float | None = None) -> bool:
    """A finished run made with the numerics cases/floating_breakwater.toml has now; a run
    from before a change of the case's numerics is stale and is made again. With `until`,
    also a run stopped on the way (its checkpoint kept) whose gauge record reaches that time:
    an analysis window that ends there reads nothing later."""
    if not path.exists():
        return False
    try:
        with h5py.File(path, "r", locking=False) as f:
            status, toml = _text(f.attrs.get("status")), _text(f.attrs.get("case_toml", ""))
            reached = max((float(g["time"][-1]) for g in f["gauges"].values() if len(g["time"])),
                          default=0.0) if "gauges" in f else 0.0
    except OSError:
        return False
    if status != "completed" and (until is None or reached < until):
        return False
    import tomllib
    from sphflume.case import load_case
    case = load_case(CASE)
    ran, now = tomllib.loads(toml), tomllib.loads(case.to_toml())
    # compare the filters as resolved: runs from before "auto" was the default name the plain
    # one, later runs "auto" (the boundary models are compared as well, so it resolves alike)
    for numerics in (ran, now):
        if numerics.get("physics", {}).get("density_filter", "auto") == "auto":
            numerics.setdefault("physics", {})["density_filter"] = case.density_filter
    keys = ("physics", "boundary")
    if any(ran.get(k) != now.get(k) for k in keys) or \
            ran["resolution"].get("coef_h") != now["resolution"].get("coef_h"):
        print(f"{path.name}: made with other numerics than {CASE.name} has now: stale, run again", flush=True)
        return False
    return True


def companion_case() -> Path:
    """The flume without the body, with a gauge at its x: the CLI's --companion case."""
    from sphflume.case import load_case
    path = OUT / "floating_breakwater_incident.toml"
    path.write_text(load_case(CASE).companion().to_toml())
    return path


def command(dx: float, scheme: str, t_end: float, incident: bool, standalone: bool = False,
            threads: int = 1) -> list[str]:
    out = run_path(dx, scheme, incident)
    case = companion_case() if incident else CASE
    if standalone:
        solve = [sys.executable, "-m", "sphflume", "solve", str(out), "--threads", str(threads)]
        if out.exists() and Path(str(out) + ".checkpoint").exists():
            return solve + ["--resume"]
        prepare = [sys.executable, "-m", "sphflume", "prepare", str(case), "--dx", str(dx), "--t-end",
                   str(t_end), "--set", f'time.scheme="{scheme}"', "-o", str(out), "--overwrite"]
        # one process line per run: prepare, then solve the file it wrote
        return ["sh", "-c", shlex.join(prepare) + " && " + shlex.join(solve)]
    cmd = [sys.executable, "-m", "sphflume", "run", str(case), "--dx", str(dx), "--t-end", str(t_end),
           "--set", f'time.scheme="{scheme}"', "-o", str(out), "--no-progress"]
    if out.exists() and Path(str(out) + ".checkpoint").exists():
        cmd.append("--resume")
    elif out.exists():
        cmd.append("--overwrite")
    return cmd


def run_all(jobs: list[tuple[float, str, bool]], t_end: float, parallel: int, threads: int | None,
            standalone: tuple[float, ...] = ()) -> None:
    threads = threads or max(1, (os.cpu_count() or 1) // parallel)
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    todo = [j for j in sorted(jobs, key=lambda j: j[0]) if not completed(run_path(*j))]
    running: list[tuple[subprocess.Popen, tuple, float]] = []
    while todo or running:
        while todo and len(running) < parallel:
            job = todo.pop(0)
            log = open(run_path(*job).with_suffix(".log"), "a")
            p = subprocess.Popen(command(job[0], job[1], t_end, job[2], job[0] in standalone, threads),
                                 env=env, cwd=ROOT, stdout=log,
                                 stderr=subprocess.STDOUT)
            running.append((p, job, time.perf_counter()))
            print(f"started {run_path(*job).name} ({threads} threads)", flush=True)
        time.sleep(5)
        for item in list(running):
            p, job, t0 = item
            if p.poll() is not None:
                running.remove(item)
                print(f"{run_path(*job).name}: exit {p.returncode} after {time.perf_counter() - t0:.0f} s", flush=True)


@functools.lru_cache(maxsize=None)
def _analysis(dx: float, scheme: str):
    """The body run's RAO analysis (with its companion if that is complete), once per run."""
    from sphflume.body_analysis import analyse_body
    inc = run_path(dx, scheme, True)
    return analyse_body(str(run_path(dx, scheme)), str(inc) if completed(inc) else None)


TABLE = ROOT / "benchmarks" / "tables" / "breakwater_rao.csv"


def report(dxs: list[float], schemes: list[str]) -> None:
    from benchmarks.floating_body import breakwater
    specs = []
    for scheme in schemes:
        for dx in dxs:
            run, inc = run_path(dx, scheme), run_path(dx, scheme, True)
            if completed(run):
                specs.append(Path(f"{run}:{inc}") if completed(inc) else run)
    print("\n".join(breakwater(specs)))
    rows = table_rows(dxs, schemes)
    for r in rows:
        if not completed(run_path(float(r["dx"]), r["scheme"])):
            print(f"{r['scheme']} dx {r['dx']}: body run not here, its row kept from {TABLE.name} "
                  f"(made at {r['source_commit']}): heave {r['heave_height_cm']} cm, RAO companion "
                  f"{r['rao_companion'] or '-'}, split {r['rao_split'] or '-'}")
    lines = []
    for scheme in schemes:
        have = [r for r in rows if r["scheme"] == scheme]
        for a, b in zip(have, have[1:]):
            # each change relative to the finer run's value (the one nearer convergence)
            line = f"| {scheme} | {float(a['dx']):g} to {float(b['dx']):g} |"
            for key in ("heave_height_cm", "rao_companion", "rao_split"):
                va, vb = a[key], b[key]
                line += f" {(float(vb) - float(va)) / float(vb):+.1%} |" if va != "" and vb != "" else " - |"
            lines.append(line)
    if lines:
        print("\n| scheme | dx | change of the heave height | change of the RAO (companion) | "
              "change of the RAO (split) |\n|---|---|---|---|---|")
        print("\n".join(lines))


def _committed_rows() -> dict[tuple[str, float], dict]:
    """The rows of the committed table, by (scheme, dx): a body run that is no longer on
    disk (a fresh checkout) keeps its row, with the commit that made it."""
    import csv
    if not TABLE.exists():
        return {}
    with open(TABLE, newline="") as fh:
        lines = [ln for ln in fh if not ln.startswith("#")]
    return {(r["scheme"], float(r["dx"])): r for r in csv.DictReader(lines)}


def _kept_row(row: dict, dx: float, scheme: str) -> dict:
    """A committed row whose body run is not here; if its companion run is (complete, on
    disk), the companion's incident wave over the row's heave window and the RAO against it.
    The heave height is the committed one: the body run is not made again."""
    from sphflume.body_analysis import companion_incident
    from sphflume.case import load_case
    row = dict(row)
    inc = run_path(dx, scheme, True)
    window = tuple(float(v) for v in row["heave_window"].split("-"))
    if completed(inc, until=window[1]):
        x_body = load_case(CASE).bodies[0].x
        w = companion_incident(inc, x_body, window)
        row["incident_companion_cm"] = round(100 * w.height, 3)
        row["incident_companion_window"] = f"{w.window[0]:.2f}-{w.window[1]:.2f}"
        row["rao_companion"] = round(float(row["heave_height_cm"]) / (100 * w.height), 4)
        with h5py.File(inc, "r", locking=False) as f:
            row["companion_source_commit"] = _text(f.attrs.get("source_commit", ""))
            if _text(f.attrs.get("status")) != "completed":
                row["companion_source_commit"] += " (stopped after the window)"
    return row


def table_rows(dxs: list[float], schemes: list[str]) -> list[dict]:
    """One row per body run, completed on disk or kept from the committed table: heave, the
    incident waves with their windows, the RAO by each normalisation, K_r, wall time and the
    commits that made the body run and its companion."""
    kept = _committed_rows()
    rows = []
    for scheme in schemes:
        for dx in sorted(dxs, reverse=True):
            run = run_path(dx, scheme)
            if not completed(run):
                if (scheme, dx) in kept:
                    rows.append(_kept_row(kept[(scheme, dx)], dx, scheme))
                continue
            r = _analysis(dx, scheme)
            waves = {w.method: w for w in r.incident}
            with h5py.File(run) as f:
                commit, wall = _text(f.attrs.get("source_commit", "")), float(f.attrs.get("wall_seconds", float("nan")))
                n_fluid = int(f.attrs["n_fluid"])
            row = dict(scheme=scheme, dx=dx, n_fluid=n_fluid, heave_window=f"{r.response.window[0]:.2f}-{r.response.window[1]:.2f}",
                       heave_height_cm=round(200 * r.response.heave_amplitude, 3),
                       rao_target=round(r.rao_target, 4), wall_s=round(wall), source_commit=commit)
            for key, method in (("companion", "companion"), ("split", "two-gauge split")):
                w = waves.get(method)
                row[f"incident_{key}_cm"] = round(100 * w.height, 3) if w else ""
                row[f"incident_{key}_window"] = f"{w.window[0]:.2f}-{w.window[1]:.2f}" if w else ""
                row[f"rao_{key}"] = round(r.rao(w), 4) if w else ""
            row["reflection_kr"] = round(waves["two-gauge split"].reflection, 4) if "two-gauge split" in waves else ""
            inc = run_path(dx, scheme, True)
            row["companion_source_commit"] = ""
            if completed(inc):
                with h5py.File(inc, "r", locking=False) as f:
                    row["companion_source_commit"] = _text(f.attrs.get("source_commit", ""))
            rows.append(row)
    fields = list(dict.fromkeys(k for r in rows for k in r))
    return [{k: r.get(k, "") for k in fields} for r in rows]


def write_table(dxs: list[float], schemes: list[str]) -> None:
    """The table of table_rows() as benchmarks/tables/breakwater_rao.csv, and its plot."""
    import csv
    rows = table_rows(dxs, schemes)
    if not rows:
        print("no completed runs to tabulate")
        return
    TABLE.parent.mkdir(parents=True, exist_ok=True)
    with open(TABLE, "w", newline="") as fh:
        fh.write("# python -m benchmarks.breakwater_rao --report --write: cases/floating_breakwater.toml "
                 "(heave only), RAO = first-harmonic heave height / incident height at the body\n")
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {TABLE}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, ax_t) = plt.subplots(1, 2, figsize=(11, 4))
    for scheme in schemes:
        sel = [r for r in rows if r["scheme"] == scheme]
        for key, label, mark in (("rao_companion", "against the companion's wave", "o-"),
                                 ("rao_split", "against the two-gauge split", "s-"),
                                 ("rao_target", "against the target H", "^--")):
            pts = [(float(r["dx"]), float(r[key])) for r in sel if r[key] != ""]
            if pts:
                ax.plot(*zip(*pts), mark, label=f"{label} ({scheme})")
    ax.set_xscale("log")
    ticks = sorted({float(r["dx"]) for r in rows})
    # a row kept from an earlier code says so under its dx: the commit of the body run
    commits = [r["source_commit"] for r in rows]
    newest = max(set(commits), key=commits.count)
    made = {float(r["dx"]): r["source_commit"] for r in rows}
    ax.set_xticks(ticks, [f"{d:g}" if made[d] == newest else f"{d:g}\n(at {made[d]})" for d in ticks])
    ax.minorticks_off()
    ax.invert_xaxis()
    ax.set_xlabel("dx [m]")
    ax.set_ylabel("heave RAO")
    ax.set_title(f"Heave RAO against resolution (runs at {newest})", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    # run time against error: each run's RAO (split: every row has it) against the finest
    # run's, which is a reference, not a converged value (the RAO still moves at 0.005)
    finest = min((r for r in rows if r["rao_split"] != ""), key=lambda r: float(r["dx"]))
    ref = float(finest["rao_split"])
    for scheme in schemes:
        pts = [(float(r["wall_s"]), abs(float(r["rao_split"]) - ref) / ref, float(r["dx"])) for r in rows
               if r["scheme"] == scheme and r["rao_split"] != "" and r is not finest]
        if pts:
            ax_t.plot([p[0] for p in pts], [p[1] for p in pts], "s-", label=scheme)
            for wall, err, dx in pts:
                ax_t.annotate(f"dx {dx:g}", (wall, err), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax_t.set_xscale("log")
    ax_t.set_yscale("log")
    ax_t.set_xlabel("wall time of the body run [s] (9 s simulated)")
    ax_t.set_ylabel("|RAO - RAO_finest| / RAO_finest")
    ax_t.set_title(f"Run time against error (RAO against the split; reference: dx {float(finest['dx']):g} "
                   f"{finest['scheme']})", fontsize=9)
    ax_t.grid(True, which="both", alpha=0.3)
    ax_t.legend(fontsize=8)
    fig.tight_layout()
    png = TABLE.with_name("breakwater_rao_vs_dx.png")
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02, 0.01])
    ap.add_argument("--scheme", nargs="+", default=["symplectic", "verlet"],
                    choices=("symplectic", "predictor_corrector", "verlet"))
    ap.add_argument("--t-end", type=float, default=9.0)
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
    ap.add_argument("--threads", type=int, help="OpenMP threads per run (default: cores // jobs)")
    ap.add_argument("--no-companion", type=float, nargs="*", default=[], metavar="DX",
                    help="resolutions whose companion run is left out (the split's incident wave only)")
    ap.add_argument("--standalone", type=float, nargs="*", default=[], metavar="DX",
                    help="resolutions run by the compiled solver (prepare + solve) instead of 'sphflume run'")
    ap.add_argument("--report", action="store_true", help="only the table of the runs already there")
    ap.add_argument("--write", action="store_true",
                    help="also write benchmarks/tables/breakwater_rao.csv and its plot")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if not args.report:
        jobs = [(dx, s, inc) for s in args.scheme for dx in args.dx for inc in (False, True)
                if not (inc and dx in args.no_companion)]
        run_all(jobs, args.t_end, args.jobs, args.threads, tuple(args.standalone))
    report(args.dx, args.scheme)
    if args.write:
        write_table(args.dx, args.scheme)


if __name__ == "__main__":
    main()
