"""Issue 18's diagnosis: which difference between SPHysics 2D's dam break and ours
moves the surge front. Settings of the side-by-side comparison (h = 1.3 dx, i.e.
resolution.coef_h = 0.92; c0 = 10 sqrt(g 2a) = 44.3 m/s; alpha = 0.3; XSPH 0.5;
CFL 0.2; density filter every 30 steps), one row per isolated change, at each dx:

    python -m benchmarks.dam_break_diagnosis [--dx 0.02 0.01] [--rows base mls none ...]
        [--kernel wendland] [--threads N]

Rows: base (Shepard), mls (the first-order filter, SPHysics's i_densityFilter = 2),
none (no filter), cubic (the cubic spline instead of Wendland), walls (SPHysics's
staggered DBC rows, boundary.dbc_layout = "staggered"), hg15 (wall densities advanced
on every 15th step only, Hughes & Graham 2010, SPHysics's ndt_DBCPerform = 15),
walls+hg15 (SPHysics's walls), mls+walls+hg15 (its filter and walls), sphysics
(filter, walls and predictor-corrector: all of its Case 1 settings but the precision), pc (its
predictor-corrector time stepping), verlet (one rate evaluation per step, an Euler step in
every 40: DualSPHysics's Verlet), float32 (positions rounded to single precision after
every step, as SPHysics 2D keeps x and z: driven step by step from Python). Front RMS error in
Z = x_front/a against Koshizuka & Oka (1996) for T <= 3.3, the share of the released
potential energy lost to numerical dissipation by then, and the wall time;
runs go to benchmarks/out/diagnosis/, and a row already run is read, not rerun."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "reference" / "dambreak_front_koshizuka_oka_1996.csv"
OUT = ROOT / "benchmarks" / "out" / "diagnosis"
BASE = ["resolution.coef_h=0.92", "physics.coef_sound=10", "physics.alpha=0.3", "physics.xsph=0.5",
        "time.cfl=0.2", "physics.shepard_every=30", 'physics.density_filter="shepard"',
        "output.progress=false", "output.snapshot_every=0.1"]
ROWS = {
    "base": [],
    "mls": ['physics.density_filter="mls"'],
    "none": ['physics.density_filter="none"'],
    "cubic": ['physics.kernel="cubic"'],
    "walls": ['boundary.dbc_layout="staggered"'],
    "mls+walls": ['physics.density_filter="mls"', 'boundary.dbc_layout="staggered"'],
    "pc": ['time.scheme="predictor_corrector"'],
    "verlet": ['time.scheme="verlet"'],
    "float32": [],
    "hg15": ["boundary.dbc_update_every=15"],
    "walls+hg15": ['boundary.dbc_layout="staggered"', "boundary.dbc_update_every=15"],
    "mls+walls+hg15": ['physics.density_filter="mls"', 'boundary.dbc_layout="staggered"',
                       "boundary.dbc_update_every=15"],
    "sphysics": ['physics.density_filter="mls"', 'boundary.dbc_layout="staggered"',
                 "boundary.dbc_update_every=15", 'time.scheme="predictor_corrector"'],
}


def main() -> None:
    from sphflume.case import load_case
    from sphflume.diagnostics import front_rms_error

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02, 0.01])
    ap.add_argument("--rows", nargs="+", default=list(ROWS), choices=list(ROWS))
    ap.add_argument("--kernel", default="wendland", choices=("wendland", "cubic", "gaussian"))
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    t_end = 3.3 / np.sqrt(2 * 9.81) + 0.01
    print("| row | dx | fluid N | front RMS(Z), T <= 3.3 | energy dissipated / potential released | wall [s] |")
    print("|---|---|---|---|---|---|")
    for dx in args.dx:
        for row in args.rows:
            case = load_case(ROOT / "cases" / "dam_break.toml",
                             BASE + [f'physics.kernel="{args.kernel}"', f"resolution.dx={dx}",
                                     f"time.t_end={t_end}"] + ROWS[row])
            out = OUT / f"dam_break_{args.kernel}_{row}_{dx:g}.h5"
            if row == "float32" and not benchmark_done(out):
                single_precision_positions(case, out)
            wall, lost = run_or_read(case, out)
            rms = front_rms_error(out, REFERENCE, 1.0, 3.3)
            print(f"| {row} | a/{1 / dx:.0f} | {case_fluid(case)} | {rms:.3f} | {lost:.3f} | {wall:.0f} |",
                  flush=True)
    convergence(args.kernel, args.rows, sorted(args.dx, reverse=True))


def convergence(kernel: str, rows: list[str], dxs: list[float]) -> None:
    """RMS difference in Z between the front histories of successive resolutions of a
    row (T <= 3.3, 200 points), from the run files already there."""
    from sphflume.diagnostics import surge_front
    Ts = np.linspace(0.0, 3.3, 200)
    lines = []
    for row in rows:
        have = [dx for dx in dxs if (OUT / f"dam_break_{kernel}_{row}_{dx:g}.h5").exists()]
        for coarse, fine in zip(have, have[1:]):
            a = surge_front(OUT / f"dam_break_{kernel}_{row}_{coarse:g}.h5", 1.0)
            b = surge_front(OUT / f"dam_break_{kernel}_{row}_{fine:g}.h5", 1.0)
            d = float(np.sqrt(np.mean((np.interp(Ts, *a) - np.interp(Ts, *b)) ** 2)))
            lines.append(f"| {row} | a/{1 / coarse:.0f} to a/{1 / fine:.0f} | {d:.3f} |")
    if lines:
        print("\n| row | resolutions | RMS difference of the front histories, Z, T <= 3.3 |\n|---|---|---|")
        print("\n".join(lines))


def single_precision_positions(case, out: Path, sample_every: float = 0.005) -> None:
    """The case run one step per call, positions rounded to float32 after each step; the
    front and energies sampled like the run file's series, stored in a small HDF5 file."""
    from sphflume import layout as L
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    sim = Simulation(build_scene(case))
    t0 = time.perf_counter()
    rows, next_t = [], 0.0
    while sim.t < case.time.t_end - 1e-12:
        if sim.t >= next_t - 1e-12:
            act = sim.active_mask()
            ke, pe, el = sim.energies()
            rows.append((sim.t, float(sim.fluid[act, L.FX].max()), ke + pe + el, pe))
            next_t += sample_every
        rep = sim.advance(case.time.t_end, max_steps=1)
        if rep.failed:
            raise RuntimeError(sim.failure_message(rep))
        f = sim.fluid
        f[:, L.FX] = f[:, L.FX].astype(np.float32)
        f[:, L.FZ] = f[:, L.FZ].astype(np.float32)
    ke, pe, el = sim.energies()
    rows.append((sim.t, float(sim.fluid[sim.active_mask(), L.FX].max()), ke + pe + el, pe))
    a = np.array(rows)
    with h5py.File(out, "w") as f:
        for k, name in enumerate(("time", "front_x", "total", "potential")):
            f[f"series/{name}"] = a[:, k]
        f.attrs["status"] = "completed"
        f.attrs["benchmark_wall_s"] = time.perf_counter() - t0


def benchmark_done(out: Path) -> bool:
    if not out.exists():
        return False
    with h5py.File(out, "r") as f:
        return f.attrs.get("status") == "completed" and "benchmark_wall_s" in f.attrs


def run_or_read(case, out: Path) -> tuple[float, float]:
    """Run the case into out unless a completed benchmark run is there; (wall seconds, the
    share of the potential energy released by the end that is no longer in the flow:
    kinetic + potential + elastic, which inviscid flow keeps, i.e. numerical friction)."""
    from sphflume.run import run_case
    if not benchmark_done(out):
        t0 = time.perf_counter()
        run_case(case, out, progress=False)
        with h5py.File(out, "a") as f:
            f.attrs["benchmark_wall_s"] = time.perf_counter() - t0
    with h5py.File(out, "r") as f:
        wall = float(f.attrs["benchmark_wall_s"])
        total, pot = f["series/total"][:], f["series/potential"][:]
    return wall, float((total[0] - total[-1]) / (pot[0] - pot[-1]))


def case_fluid(case) -> int:
    from sphflume.scene import build_scene
    return int(build_scene(case).fluid.shape[0])


if __name__ == "__main__":
    main()
