"""Does the water keep its density next to Monaghan-Kos walls? (issue 12: a floating body
with these walls sinks in waves.)

    python -m benchmarks.wall_density still [--set FIELD=VALUE ...]
        cases/still_water.toml (1 m deep, dx = 0.02) with Monaghan-Kos walls, 4 s: the
        mean density of the whole fluid and of the two bottom rows, the lowest particle
        and the fastest one, every 0.5 s. The bottom rows' density carries the water's
        weight onto the wall through the pressure ghosts; when it falls, the fluid
        settles onto the short-range wall force.
    python -m benchmarks.wall_density box [--boundary repulsive] [--viscosity laminar] [--set ...]
        cases/test_flume.toml (piston, h = 0.15 m, T = 0.8 s, H = 0.03 m) at dx = 0.01 with
        a box 0.12 m x 0.08 m at 0.04 m draft (density 500, heave only) 1 m from the
        paddle, XSPH 0.5, 10 s: the box's mean height over each wave period against its
        start and the fluid's mean density. A fall of the mean density by d_rho lowers
        the pressure everywhere by about c0^2 d_rho, so the box sinks by about
        c0^2 d_rho / (rho0 g); the table prints that estimate beside the measured sinking.
    python -m benchmarks.wall_density layers
        cases/still_water.toml, 2 s, for DBC and Monaghan-Kos walls with each ghost pressure:
        the worst layer's pressure error (tests/test_still_water.py's measure) at each instant
        from 1.5 to 2 s (every 0.02 s), its range, and that of the 1.5-2 s mean (the test's).
    python -m benchmarks.wall_density regions [--boundary repulsive|dbc] [--set ...]
        the same flume without the box, 8 s: where the density goes. The mean density of
        the fluid within 3h of the paddle, of the end wall, of the floor, of the still-water
        surface, and of the rest, every half period; and the mean height of the row next to
        the floor (the particles below one dx).

Monaghan-Kos walls take the default ghost pressure ("interpolated" since session 9); the
session-7/8 rows for the older form come from --set 'boundary.ghost_pressure="extrapolated"'.
1 thread is enough (4,000-5,000 particles); each run is a few minutes on a quiet core."""
from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def still(overrides: list[str]) -> None:
    from sphflume import layout as L
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    case = load_case(ROOT / "cases" / "still_water.toml",
                     ['boundary.model="repulsive"', "time.t_end=4", "output.progress=false"] + overrides)
    sim = Simulation(build_scene(case))
    depth, dx = case.water[0].height, case.resolution.dx
    t0 = time.perf_counter()
    print(f"still water, Monaghan-Kos walls {' '.join(overrides)}")
    print("| t [s] | mean density | bottom two rows | top two rows | lowest z [m] | peak speed [m/s] |")
    print("|---|---|---|---|---|---|")
    for t in np.arange(0.5, case.time.t_end + 1e-9, 0.5):
        rep = sim.advance(t)
        if rep.failed:
            print(sim.failure_message(rep))
            break
        f = sim.fluid[sim.active_mask()]
        z, rho = f[:, L.FZ], f[:, L.FRHO]
        print(f"| {t:.1f} | {rho.mean():.3f} | {rho[z < 2 * dx].mean():.3f} | {rho[z > depth - 2 * dx].mean():.3f} "
              f"| {z.min():.4f} | {np.hypot(f[:, L.FU], f[:, L.FW]).max():.3f} |", flush=True)
    print(f"wall {time.perf_counter() - t0:.0f} s")


def flume_case(boundary: str, viscosity: str, t_end: float, overrides: list[str]):
    """The test flume (piston) at dx = 0.01 with XSPH 0.5: the box and regions runs' case."""
    from sphflume.case import load_case
    return load_case(ROOT / "cases" / "test_flume.toml", [
        "resolution.dx=0.01", f'boundary.model="{boundary}"', f'physics.viscosity="{viscosity}"',
        "physics.xsph=0.5", f"time.t_end={t_end:g}", "output.progress=false"] + overrides)


def box(boundary: str, viscosity: str, overrides: list[str]) -> None:
    from sphflume import layout as L
    from sphflume.case import Body
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    case = flume_case(boundary, viscosity, 10.0, overrides)
    case = dataclasses.replace(case, bodies=[Body(name="box", x=1.0, width=0.12, height=0.08, draft=0.04,
                                                  density=500.0, dof="heave")])
    case.check()
    sim = Simulation(build_scene(case))
    period = case.wavemaker.period
    z0, rho_start = sim.bodies[0, L.YZ], sim.fluid[:, L.FRHO].mean()
    c0 = sim.rp[L.R_C0]
    g, rho0 = case.physics.gravity, case.physics.rho0
    t0 = time.perf_counter()
    print(f"box in waves, {boundary} walls, {viscosity} viscosity {' '.join(overrides)}")
    print("| period ending at t [s] | mean box height - start [cm] | mean fluid density | "
          "c0^2 (density - start) / (rho0 g) [cm] |")
    print("|---|---|---|---|")
    zs: list[float] = []
    n_per = 20
    for k in range(1, int(round(case.time.t_end / period * n_per)) + 1):
        rep = sim.advance(min(k * period / n_per, case.time.t_end))
        if rep.failed:
            print(sim.failure_message(rep))
            break
        zs.append(sim.bodies[0, L.YZ])
        if k % n_per == 0:
            rho = sim.fluid[sim.active_mask(), L.FRHO].mean()
            print(f"| {sim.t:.2f} | {100 * (np.mean(zs[-n_per:]) - z0):+.2f} | {rho:.2f} | "
                  f"{100 * c0 * c0 * (rho - rho_start) / (rho0 * g):+.2f} |", flush=True)
    print(f"wall {time.perf_counter() - t0:.0f} s")


def regions(boundary: str, viscosity: str, overrides: list[str]) -> None:
    from sphflume import layout as L
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    case = flume_case(boundary, viscosity, 8.0, overrides)
    sim = Simulation(build_scene(case))
    h, dx, length, depth = case.h, case.resolution.dx, case.tank.length, case.water[0].height
    period = case.wavemaker.period
    t0 = time.perf_counter()
    print(f"flume without a body, {boundary} walls, {viscosity} viscosity {' '.join(overrides)}; density - 1000 [kg/m^3]")
    print("| t [s] | all | within 3h of the paddle | of the end wall | of the floor | of the surface | the rest "
          "| floor row's mean z [mm] |")
    print("|---|---|---|---|---|---|---|---|")
    for k in range(1, int(round(case.time.t_end / period * 2)) + 1):
        rep = sim.advance(k * period / 2)
        if rep.failed:
            print(sim.failure_message(rep))
            break
        f = sim.fluid[sim.active_mask()]
        x, z, rho = f[:, L.FX], f[:, L.FZ], f[:, L.FRHO] - 1000.0
        near = [x < x.min() + 3 * h, x > length - 3 * h, z < 3 * h, z > depth - 3 * h]
        rest = ~np.any(near, axis=0)
        print(f"| {sim.t:.2f} | {rho.mean():.3f} | " + " | ".join(f"{rho[m].mean():.3f}" for m in near + [rest])
              + f" | {1000 * z[z < dx].mean():.2f} |",
              flush=True)
    print(f"wall {time.perf_counter() - t0:.0f} s")


def layers() -> None:
    from sphflume import layout as L
    from sphflume.case import load_case
    from sphflume.core import Simulation
    from sphflume.diagnostics import layer_pressure_errors
    from sphflume.scene import build_scene
    depth, dx, g = 1.0, 0.02, 9.81
    centres = (np.arange(int(depth / dx)) + 0.5) * dx
    print("| walls | worst layer, single instants 1.5-2 s | worst layer of the 1.5-2 s mean |")
    print("|---|---|---|")
    for name, over in (("dbc", ['boundary.model="dbc"']), ("repulsive, extrapolated", ['boundary.model="repulsive"',
                                                    'boundary.ghost_pressure="extrapolated"']),
                       ("repulsive, interpolated", ['boundary.model="repulsive"',
                                                    'boundary.ghost_pressure="interpolated"'])):
        sim = Simulation(build_scene(load_case(ROOT / "cases" / "still_water.toml", over)))
        errs = []
        while sim.t < 2.0 - 1e-9:
            sim.advance(min(sim.t + 0.02, 2.0))
            if sim.t > 1.5 - 1e-9:
                f = sim.fluid_state()
                errs.append(layer_pressure_errors(f[:, L.FZ], sim.eos(f[:, L.FRHO])[0], centres[:-3], depth,
                                                  1000.0, g, dx))
        e = np.array(errs)
        worst = np.abs(e).max(axis=1)
        print(f"| {name} | {worst.min():.3f}-{worst.max():.3f} | {np.abs(e.mean(axis=0)).max():.3f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("still", "box", "regions", "layers"))
    ap.add_argument("--boundary", default="repulsive", choices=("repulsive", "dbc"))
    ap.add_argument("--viscosity", default="laminar", choices=("laminar", "artificial"))
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE", help="a case override")
    args = ap.parse_args()
    if args.what == "still":
        still(args.set)
    elif args.what == "layers":
        layers()
    elif args.what == "box":
        box(args.boundary, args.viscosity, args.set)
    else:
        regions(args.boundary, args.viscosity, args.set)


if __name__ == "__main__":
    main()
