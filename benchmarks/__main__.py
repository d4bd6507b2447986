"""The benchmark suite: one command, a markdown report, CSV files and PNG plots.

    python -m benchmarks [--only scaling,accuracy,waves,options] [--quick]

scaling   dam break at N ~ 10k, 50k, 200k, 1M fluid particles, 1 and 2 threads:
          particle-steps/s, pair interactions/s per core, peak RSS per particle
accuracy  dam-break surge-front RMS error against Koshizuka & Oka vs wall time,
          dx = a/25, a/50, a/100 each kernel, a/200 Wendland (every kernel with --full)
waves     wave-height error one wavelength from the piston vs wall time, three dx
options   the cost of each option on the same dam break: density filter, XSPH,
          laminar vs artificial viscosity, DBC vs repulsive, density diffusion,
          kernel correction, a floating body

Everything goes to benchmarks/out/: report.md (also printed), one CSV per part,
scaling.png, accuracy.png, waves.png. Each measurement runs in a fresh process,
so that OMP_NUM_THREADS takes effect and peak memory is that run's own."""
from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out"
REFERENCE = ROOT / "tests" / "reference" / "dambreak_front_koshizuka_oka_1996.csv"
FULL = False


# ---------------------------------------------------------------- workers (fresh process each)
def _rss_mb() -> float:
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def worker_throughput(n_target: int, steps: int, overrides: list[str], body: bool) -> dict:
    from sphflume.case import case_from_dict, load_case
    from sphflume.core import Simulation
    from sphflume.scene import build_scene

    base_rss = _rss_mb()
    dx = (2.0 / n_target) ** 0.5          # column 1 m x 2 m: N = 2 / dx^2
    ov = [f"resolution.dx={dx}", "time.t_end=1.0"] + overrides
    if body:
        # the dam break with a box floating on top of the column
        import tomllib
        raw = tomllib.loads((ROOT / "cases" / "dam_break.toml").read_text())
        raw["body"] = [dict(name="box", x=0.5, width=0.4, height=0.2, density=500.0, dof="heave")]
        from sphflume.case import apply_overrides
        case = case_from_dict(apply_overrides(raw, ov))
    else:
        case = load_case(ROOT / "cases" / "dam_break.toml", ov)
    sim = Simulation(build_scene(case))
    sim.advance(1.0, max_steps=5)  # warm-up (first touch, caches)
    t0, s0 = time.perf_counter(), sim.step
    sim.advance(1.0, max_steps=steps)
    wall = time.perf_counter() - t0
    nsteps = sim.step - s0
    from benchmarks.throughput import fluid_pairs
    f, b = sim.fluid, sim.boundary
    nf = f.shape[0]
    pairs, _ = fluid_pairs(sim, case.h)
    return dict(n_fluid=nf, n_boundary=b.shape[0], steps=nsteps, wall=wall,
                step_ms=1000 * wall / nsteps, particle_steps_per_s=nsteps * nf / wall,
                pairs_per_s=2 * pairs * nsteps / wall, neighbours=pairs / nf,
                threads=int(os.environ.get("OMP_NUM_THREADS", "0")), rss_mb=_rss_mb(), base_rss_mb=base_rss)


def worker_front(dx: float, kernel: str) -> dict:
    import numpy as np

    from sphflume.case import load_case
    from sphflume.diagnostics import front_rms_error
    from sphflume.run import run_case
    t_end = 3.3 / np.sqrt(2 * 9.81) + 0.01
    case = load_case(ROOT / "cases" / "dam_break.toml",
                     [f"resolution.dx={dx}", f'physics.kernel="{kernel}"', f"time.t_end={t_end}",
                      "output.progress=false", "output.snapshot_every=0.1"])
    res = run_case(case, OUT / f"bench_front_{kernel}_{dx:g}.h5", progress=False)
    return dict(dx=dx, kernel=kernel, n_fluid=res.n_fluid, wall=res.wall_seconds, steps=res.steps,
                rms=front_rms_error(res.path, REFERENCE, 1.0, 3.3))


def worker_wave(dx: float) -> dict:
    import h5py

    from sphflume.case import load_case
    from sphflume.run import run_case
    from sphflume.wave_analysis import zero_crossing_stats
    from sphflume.waves import group_speed
    case = load_case(ROOT / "cases" / "test_flume.toml", [f"resolution.dx={dx}", "output.progress=false",
                                                          'wavemaker.type="piston"'])
    res = run_case(case, OUT / f"bench_wave_{dx:g}.h5", progress=False)
    with h5py.File(res.path) as f:
        H, T, depth, ramp = (f.attrs[k] for k in ("wave_height", "wave_period", "still_water_level", "ramp_time"))
        L = f.attrs["wavelength"]
        g = min(f["gauges"].values(), key=lambda g: abs(g.attrs["x"] - L))
        t, eta, x = g["time"][:], g["eta"][:], g.attrs["x"]
    cg = group_speed(T, depth)
    s = zero_crossing_stats(t[t >= ramp + x / cg + T], eta[t >= ramp + x / cg + T])
    return dict(dx=dx, H_over_dx=H / dx, n_fluid=res.n_fluid, wall=res.wall_seconds, steps=res.steps,
                height_ratio=s.height / H, error=abs(s.height / H - 1), x=x)


def _spawn(kind: str, args: dict, threads: int) -> dict:
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    out = subprocess.run([sys.executable, "-m", "benchmarks", "--worker", kind, json.dumps(args)], env=env,
                         cwd=ROOT, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


# ---------------------------------------------------------------- parts
def part_scaling(quick: bool) -> tuple[list[str], list[dict]]:
    sizes = [10_000, 50_000, 200_000] + ([] if quick else [1_000_000])
    rows = []
    for n in sizes:
        steps = max(10, min(200, int(4e7 / n)))
        for threads in (1, 2):
            # best of three: the machine's own noise (a shared VM) is larger than the effects
            r = min((_spawn("throughput", dict(n_target=n, steps=steps, overrides=[], body=False), threads)
                     for _ in range(3)), key=lambda x: x["step_ms"])
            rows.append(r)
            print(f"  scaling N={r['n_fluid']} threads={threads}: {r['particle_steps_per_s']:.3g} particle-steps/s",
                  file=sys.stderr)
    md = ["| fluid N | threads | steps | ms/step | particle-steps/s | per core | pair interactions/s per core "
          "| neighbours | peak RSS [MB] | RSS/N [B] | (RSS - interpreter)/N [B] |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        per_core = r["particle_steps_per_s"] / r["threads"]
        md.append(f"| {r['n_fluid']} | {r['threads']} | {r['steps']} | {r['step_ms']:.2f} | "
                  f"{r['particle_steps_per_s']:.3g} | {per_core:.3g} | {r['pairs_per_s'] / r['threads']:.3g} | "
                  f"{r['neighbours']:.1f} | {r['rss_mb']:.0f} | {1e6 * r['rss_mb'] / r['n_fluid']:.0f} | "
                  f"{1e6 * (r['rss_mb'] - r['base_rss_mb']) / r['n_fluid']:.0f} |")
    one = [r for r in rows if r["threads"] == 1]
    two = [r for r in rows if r["threads"] == 2]
    cost = [1e9 * r["wall"] / (r["steps"] * r["n_fluid"]) for r in one]
    md.append("")
    md.append("cost per particle-step (1 thread) [ns]: " + ", ".join(
        f"N={r['n_fluid']}: {c:.1f}" for r, c in zip(one, cost)) +
        f"; spread {100 * (max(cost) / min(cost) - 1):.0f}% (max/min - 1)")
    md.append("speed-up 2 vs 1 threads: " + ", ".join(
        f"N={a['n_fluid']}: {b['particle_steps_per_s'] / a['particle_steps_per_s']:.2f}x" for a, b in zip(one, two)))
    return md, rows


def part_accuracy(quick: bool) -> tuple[list[str], list[dict]]:
    # a/200 (80k particles, ~8 min a run on 2 cores) only for Wendland unless --full
    runs = [(dx, k) for dx in (1 / 25, 1 / 50, 1 / 100) for k in ("gaussian", "cubic", "wendland")]
    if not quick:
        runs += [(1 / 200, k) for k in (("gaussian", "cubic", "wendland") if FULL else ("wendland",))]
    rows = []
    for dx, kern in runs:
        r = _spawn("front", dict(dx=dx, kernel=kern), 2)
        rows.append(r)
        print(f"  accuracy a/{1 / dx:.0f} {kern}: RMS {r['rms']:.3f}, {r['wall']:.0f} s", file=sys.stderr)
    md = ["| kernel | dx | fluid N | steps | wall [s] (2 threads) | front RMS error in Z, T <= 3.3 |",
          "|---|---|---|---|---|---|"]
    md += [f"| {r['kernel']} | a/{1 / r['dx']:.0f} | {r['n_fluid']} | {r['steps']} | {r['wall']:.1f} | {r['rms']:.3f} |"
           for r in rows]
    return md, rows


def part_waves(quick: bool) -> tuple[list[str], list[dict]]:
    dxs = [0.01, 0.0075, 0.005]
    rows = [_spawn("wave", dict(dx=dx), 2) for dx in dxs]
    md = ["| dx [m] | H/dx | fluid N | steps | wall [s] (2 threads) | H at one wavelength / target | error |",
          "|---|---|---|---|---|---|---|"]
    md += [f"| {r['dx']:g} | {r['H_over_dx']:.1f} | {r['n_fluid']} | {r['steps']} | {r['wall']:.1f} | "
           f"{r['height_ratio']:.3f} | {100 * r['error']:.1f}% |" for r in rows]
    return md, rows


OPTIONS = [
    ("baseline: Wendland, artificial, DBC, XSPH 0.5, Shepard every 30", [], False),
    ("no density filter (shepard_every = 0)", ["physics.shepard_every=0"], False),
    ("no XSPH", ["physics.xsph=0.0"], False),
    ("laminar viscosity", ['physics.viscosity="laminar"'], False),
    ("repulsive walls", ['boundary.model="repulsive"'], False),
    ("density diffusion 0.1", ["physics.density_diffusion=0.1"], False),
    ("repulsive + kernel correction", ['boundary.model="repulsive"', "physics.kernel_correction=true"], False),
    ("cubic kernel", ['physics.kernel="cubic"'], False),
    ("gaussian kernel", ['physics.kernel="gaussian"'], False),
    ("with a floating box (heave)", [], True),
]


def part_options(quick: bool) -> tuple[list[str], list[dict]]:
    n, steps, repeats = 20_000, 150, 3
    rows = []
    for label, ov, body in OPTIONS:
        # best of three runs: the cost of an option, not of the machine's noise
        best = min((_spawn("throughput", dict(n_target=n, steps=steps, overrides=ov, body=body), 1)
                    for _ in range(repeats)), key=lambda r: r["step_ms"])
        best["label"] = label
        rows.append(best)
        print(f"  options {label}: {best['step_ms']:.2f} ms/step", file=sys.stderr)
    base = rows[0]["step_ms"]
    md = ["| variant (dam break, 20k fluid particles, 1 thread) | ms/step | vs baseline |", "|---|---|---|"]
    md += [f"| {r['label']} | {r['step_ms']:.2f} | {100 * (r['step_ms'] / base - 1):+.1f}% |" for r in rows]
    return md, rows


# ---------------------------------------------------------------- plots and report
def plot_all(results: dict) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    outs = []
    if "scaling" in results:
        rows = results["scaling"]
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
        for th in (1, 2):
            r = [x for x in rows if x["threads"] == th]
            ax.loglog([x["n_fluid"] for x in r], [x["particle_steps_per_s"] for x in r], "o-", label=f"{th} thread(s)")
        ax.axhline(4.5e5, color="0.5", ls=":", label="SPHysics (serial)")
        ax.axhline(1.2e6, color="0.5", ls="--", label="PySPH (per core)")
        ax.set_xlabel("fluid particles N")
        ax.set_ylabel("particle-steps per second")
        ax.legend()
        ax.set_title("dam break throughput")
        fig.savefig(OUT / "scaling.png", dpi=130)
        plt.close(fig)
        outs.append(OUT / "scaling.png")
    if "accuracy" in results:
        rows = results["accuracy"]
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
        for kern in ("gaussian", "cubic", "wendland"):
            r = sorted([x for x in rows if x["kernel"] == kern], key=lambda x: x["wall"])
            ax.loglog([x["wall"] for x in r], [x["rms"] for x in r], "o-", label=kern)
            for x in r:
                ax.annotate(f"a/{1 / x['dx']:.0f}", (x["wall"], x["rms"]), fontsize=7)
        ax.set_xlabel("wall time [s] (2 threads)")
        ax.set_ylabel("surge-front RMS error in Z")
        ax.legend()
        ax.set_title("dam break: error against wall time")
        fig.savefig(OUT / "accuracy.png", dpi=130)
        plt.close(fig)
        outs.append(OUT / "accuracy.png")
    if "waves" in results:
        rows = results["waves"]
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
        ax.loglog([x["wall"] for x in rows], [x["error"] for x in rows], "o-")
        for x in rows:
            ax.annotate(f"dx={x['dx']:g}", (x["wall"], x["error"]), fontsize=7)
        ax.set_xlabel("wall time [s] (2 threads)")
        ax.set_ylabel("|H / H_target - 1| at one wavelength")
        ax.set_title("piston test flume: wave-height error against wall time")
        fig.savefig(OUT / "waves.png", dpi=130)
        plt.close(fig)
        outs.append(OUT / "waves.png")
    return outs


def machine() -> str:
    model = ""
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return f"{model or platform.processor()}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        kind, args = sys.argv[2], json.loads(sys.argv[3])
        fn = dict(throughput=worker_throughput, front=worker_front, wave=worker_wave)[kind]
        print(json.dumps(fn(**args)))
        return
    ap = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", default="scaling,accuracy,waves,options", help="comma-separated parts to run")
    ap.add_argument("--quick", action="store_true", help="skip the largest sizes (1M particles, a/200)")
    ap.add_argument("--full", action="store_true", help="a/200 with every kernel (default: Wendland only)")
    args = ap.parse_args()
    global FULL
    FULL = args.full
    OUT.mkdir(parents=True, exist_ok=True)
    parts = dict(scaling=part_scaling, accuracy=part_accuracy, waves=part_waves, options=part_options)
    report = [f"# sphflume benchmarks, {time.strftime('%Y-%m-%d')}", "", f"Machine: {machine()}", ""]
    results = {}
    for name in [p.strip() for p in args.only.split(",") if p.strip()]:
        if name not in parts:
            raise SystemExit(f"error: --only: unknown part {name!r} (known: {', '.join(parts)})")
        t0 = time.perf_counter()
        md, rows = parts[name](args.quick)
        results[name] = rows
        with open(OUT / f"{name}.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        report += [f"## {name} ({time.perf_counter() - t0:.0f} s)", ""] + md + [""]
    for p in plot_all(results):
        report.append(f"![{p.stem}]({p.name})")
    text = "\n".join(report) + "\n"
    (OUT / "report.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
