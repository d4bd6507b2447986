"""The free-surface dilation of still water: how far the top particles rise above the
filled level in a long run, per numerical setting (issues 11 / 12; found in session 11).

    python -m benchmarks.surface_dilation [--t-end 10] [--dx 0.01] [--rows base shepard0 ...]
    python -m benchmarks.surface_dilation --bands RUN.h5 [--x 0.5 1.5] [--times 0 4 8 12]

The column is the wave flumes' (0.25 m deep, 2 m long, dx = 0.01 or --dx, alpha = 0.01,
Verlet, DBC, Wendland, h = 1.98 dx (the default since session 13; row "h1.70" has
session 12's 1.7 dx), Shepard every 30 steps, XSPH 0.5) with no wavemaker. For each row the mean over the 2 dx wide columns between 0.2 and 1.8 m of
(top particle + dx/2) minus the filled level is printed at every snapshot, with the
SPH volume sum(m / rho) per metre of flume (which a dilation at constant particle
volume leaves unchanged) and the largest speed. A rise is the particles spreading
apart, not water being added: the particle count and mass are fixed.

--bands reads any run file instead: in horizontal bands of the water (x between --x),
sum(m / rho) over the particles in the band divided by the band's area — 1 where the
particles' SPH volumes fill the band, below 1 where they have spread apart (gaps the
density does not know about), above 1 where they crowd; the start lattice reads
rho0 / rho (0.99-1.00, the hydrostatic compression)."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "out" / "surface_dilation"
LENGTH = 2.0   # m
BASE = [f"tank.length={LENGTH}", "tank.height=0.45", f"water[0].width={LENGTH}", "water[0].height=0.25",
        "resolution.dx=0.01", "physics.alpha=0.01", 'time.scheme="verlet"', "output.progress=false"]


def _paper_numerics() -> list[str]:
    """The paper case's numerics, read from its file by the still-water test's helper."""
    import sys
    sys.path.insert(0, str(ROOT / "tests"))
    from test_still_water import paper_numerics
    return paper_numerics()


PAPER = _paper_numerics()
ROWS = {
    "base": [],
    "shepard0": ["physics.shepard_every=0"],
    "xsph0": ["physics.xsph=0"],
    "mls": ['physics.density_filter="mls"'],
    "shepard_hydrostatic": ['physics.density_filter="shepard_hydrostatic"'],
    "delta0.1": ["physics.density_diffusion=0.1", "physics.shepard_every=0"],
    "h1.41": ["resolution.coef_h=1.0"],
    "h1.70": ["resolution.coef_h=1.2"],
    "h1.70_hydrostatic": ["resolution.coef_h=1.2", 'physics.density_filter="shepard_hydrostatic"'],
    "h1.41_hydrostatic": ["resolution.coef_h=1.0", 'physics.density_filter="shepard_hydrostatic"'],
    # the paper case's numerics (cases/floating_breakwater_paper.toml)
    "paper": PAPER,
    "paper_hydrostatic": PAPER + ['physics.density_filter="shepard_hydrostatic"'],
    "paper_h1.41": PAPER + ["resolution.coef_h=1.0"],
    "paper_h1.41_hydrostatic": PAPER + ["resolution.coef_h=1.0", 'physics.density_filter="shepard_hydrostatic"'],
}


def top_level(x: np.ndarray, z: np.ndarray, dx: float, lo: float = 0.2, hi: float = 1.8) -> float:
    """Mean over 2 dx wide columns of the highest particle's z + dx/2."""
    edges = np.arange(lo, hi + 1e-12, 2 * dx)
    col = np.digitize(x, edges) - 1
    keep = (col >= 0) & (col < len(edges) - 1)
    tops = np.full(len(edges) - 1, -np.inf)
    np.maximum.at(tops, col[keep], z[keep])
    return float(np.mean(tops[np.isfinite(tops)]) + dx / 2)


def run_row(name: str, t_end: float, dx: float = 0.01) -> tuple[Path, float]:
    from sphflume.case import load_case
    from sphflume.run import run_case
    sets = BASE + [f"resolution.dx={dx:g}", f"time.t_end={t_end:g}", f"output.snapshot_every={t_end / 4:g}"] + ROWS[name]
    case = load_case(ROOT / "cases" / "still_water.toml", sets)
    OUT.mkdir(parents=True, exist_ok=True)
    out = OUT / f"{name}_dx{dx:g}_t{t_end:g}.h5"
    t0 = time.perf_counter()
    run_case(case, out, progress=False)
    return out, time.perf_counter() - t0


def volume_bands(path: Path, x_range: tuple[float, float], times: list[float]) -> None:
    with h5py.File(path, "r", locking=False) as f:
        fluid = f["particles/kind"][:] == 0
        mass, level = float(f.attrs["particle_mass"]), float(f.attrs["still_water_level"])
        snaps = f["snapshots"]
        t_all = snaps["time"][:]
        dx = float(f.attrs["dx"])
        # band edges on lattice lines, so that the start lattice reads its compression only
        edges = [round(e / dx) * dx for e in (0.0, 0.1 * level, 0.45 * level, 0.85 * level, level - 0.08)]
        bands = list(zip(edges[:-1], edges[1:]))
        print(f"{path.name}: sum(m/rho) / band area for x in [{x_range[0]:g}, {x_range[1]:g}] m")
        print("| t [s] | " + " | ".join(f"z {lo:.2f}-{hi:.2f} m" for lo, hi in bands) + " |")
        print("|---|" + "---|" * len(bands))
        for t in times:
            i = int(np.argmin(np.abs(t_all - t)))
            if abs(t_all[i] - t) > 0.1:
                continue
            x, z, rho = snaps["x"][i][fluid], snaps["z"][i][fluid], snaps["rho"][i][fluid]
            cells = []
            for lo, hi in bands:
                sel = (x > x_range[0]) & (x < x_range[1]) & (z > lo) & (z < hi)
                cells.append(f"{np.sum(mass / rho[sel]) / ((x_range[1] - x_range[0]) * (hi - lo)):.4f}")
            print(f"| {t_all[i]:.1f} | " + " | ".join(cells) + " |")
        # what a user sees of it: the gauges' and bodies' mean over successive 2 s
        spans = np.arange(0.0, float(t_all[-1]) - 1.0, 2.0)
        print()
        print("| mean over [s] | " + " | ".join(f"{a:g}-{a + 2:g}" for a in spans) + " |")
        print("|---|" + "---|" * len(spans))
        for name, grp in list(f.get("gauges", {}).items()):
            t, eta = grp["time"][:], grp["eta"][:]
            print(f"| gauge {name} eta [cm] | " + " | ".join(
                f"{100 * np.nanmean(eta[(t >= a) & (t < a + 2)]):+.2f}" for a in spans) + " |")
        for name, grp in list(f.get("bodies", {}).items()):
            t, z = grp["time"][:], grp["z"][:]
            print(f"| body {name} z - z0 [cm] | " + " | ".join(
                f"{100 * (np.mean(z[(t >= a) & (t < a + 2)]) - grp.attrs['z0']):+.2f}" for a in spans) + " |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--rows", nargs="+", default=list(ROWS), choices=list(ROWS))
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--bands", type=Path, help="a run file: SPH volume against area in depth bands")
    ap.add_argument("--x", type=float, nargs=2, default=(0.5, 1.5))
    ap.add_argument("--times", type=float, nargs="+", default=[0, 4, 8, 12])
    args = ap.parse_args()
    if args.bands:
        volume_bands(args.bands, tuple(args.x), args.times)
        return
    print("| row | overrides | t [s] -> top particle level - filled level [mm] | sum(m/rho) per m [mm] first / last | largest speed at the end [m/s] | wall [s] |")
    print("|---|---|---|---|---|---|")
    for name in args.rows:
        out, wall = run_row(name, args.t_end, args.dx)
        with h5py.File(out) as f:
            dx, level, mass = float(f.attrs["dx"]), float(f.attrs["still_water_level"]), float(f.attrs["particle_mass"])
            fluid = f["particles/kind"][:] == 0
            snaps = f["snapshots"]
            cells, volumes = [], []
            times = snaps["time"][:]
            for i, t in enumerate(times):
                if i > 0 and t - times[i - 1] < 1e-6:   # the final state is written again at the end
                    continue
                x, z = snaps["x"][i][fluid], snaps["z"][i][fluid]
                cells.append(f"{t:g}: {1000 * (top_level(x, z, dx) - level):+.2f}")
                volumes.append(1000 * np.sum(mass / snaps["rho"][i][fluid]) / LENGTH)
            speed = float(np.max(np.hypot(snaps["u"][-1][fluid], snaps["w"][-1][fluid])))
        print(f"| {name} | {' '.join(ROWS[name]) or '-'} | {', '.join(cells)} | {volumes[0]:.1f} / {volumes[-1]:.1f} | "
              f"{speed:.3f} | {wall:.0f} |", flush=True)


if __name__ == "__main__":
    main()
