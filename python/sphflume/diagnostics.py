"""Post-processing that compares runs with references: the dam-break surge
front against Koshizuka & Oka (1996), the still-water pressure profile and gauges,
and a floating body's settled draft against Archimedes."""
from __future__ import annotations

import csv
from pathlib import Path

import h5py
import numpy as np


def load_reference_csv(path: str | Path) -> dict[str, np.ndarray]:
    """A CSV with '#' comment lines and a header row."""
    with open(path) as fh:
        rows = [r for r in csv.reader(line for line in fh if not line.lstrip().startswith("#")) if r]
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name.strip(): data[:, i] for i, name in enumerate(header)}


def surge_front(run_file: str | Path, column_width: float, gravity: float = 9.81) -> tuple[np.ndarray, np.ndarray]:
    """(T, Z): T = t sqrt(2 g / a), Z = largest fluid x / a, from the sampled series."""
    with h5py.File(run_file, "r") as f:
        t = f["series/time"][:]
        x = f["series/front_x"][:]
    return t * np.sqrt(2.0 * gravity / column_width), x / column_width


def front_rms_error(run_file: str | Path, reference_csv: str | Path, column_width: float,
                    t_max: float = 3.3, gravity: float = 9.81) -> float:
    """RMS of Z_sph - Z_ref at the reference times T <= t_max (no time shift)."""
    T, Z = surge_front(run_file, column_width, gravity)
    ref = load_reference_csv(reference_csv)
    sel = ref["T"] <= t_max + 1e-12
    Zs = np.interp(ref["T"][sel], T, Z)
    return float(np.sqrt(np.mean((Zs - ref["Z"][sel]) ** 2)))


def layer_pressure_errors(z: np.ndarray, p: np.ndarray, z_layers: np.ndarray, surface: float,
                          rho0: float, gravity: float, dx: float) -> np.ndarray:
    """Relative error of the layer-averaged pressure against rho0 g d, d measured
    from the still-water surface to the layer's mean elevation."""
    errs = []
    for zl in z_layers:
        sel = np.abs(z - zl) < 0.5 * dx
        if not np.any(sel):
            errs.append(np.inf)
            continue
        d = surface - z[sel].mean()
        errs.append(p[sel].mean() / (rho0 * gravity * d) - 1.0)
    return np.array(errs)


def still_gauge_error(case, t_end: float = 2.0, every: float = 0.02) -> float:
    """Largest |eta| / dx read by the case's gauges, every `every` seconds over
    t_end of its run from rest (for still water: the gauges' bias)."""
    from . import layout as L
    from .core import Simulation
    from .gauges import surface_elevation
    from .errors import SimulationError
    from .scene import build_scene
    sim = Simulation(build_scene(case))
    dx, worst = case.resolution.dx, 0.0
    while True:
        fl, act = sim.fluid, sim.active_mask()
        vol = sim.mass / fl[act, L.FRHO]
        for g in case.gauges:
            eta = surface_elevation(fl[act, L.FX], fl[act, L.FZ], vol, g.x, case.h, L.KERNELS[case.physics.kernel],
                                    case.still_water_level, dx / L.GAUGE_DZ_DIVISOR)
            worst = max(worst, abs(eta) / dx) if np.isfinite(eta) else float("inf")
        if sim.t >= t_end:
            return worst
        rep = sim.advance(min(sim.t + every, t_end))
        if rep.failed:
            raise SimulationError(sim.failure_message(rep), time=sim.t)


def settled_draft(case, average_last: float = 1.0) -> dict:
    """Release the case's first body at rest and run to case.time.t_end; the draft over
    the last `average_last` seconds, measured from the free surface at two gauges a
    quarter tank from each end, with Archimedes' draft and the body's surge and pitch
    records (for the degree-of-freedom check)."""
    from . import layout as L
    from .core import Simulation
    from .gauges import surface_elevation
    from .scene import archimedes_draft, build_scene
    b, dx, t_end = case.bodies[0], case.resolution.dx, case.time.t_end
    sim = Simulation(build_scene(case))
    x0, th0 = sim.bodies[0, L.YX], sim.bodies[0, L.YTH]
    gauges = (0.15 * case.tank.length, 0.85 * case.tank.length)
    drafts, xs, ths = [], [], []
    while sim.t < t_end - 1e-12:
        rep = sim.advance(min(sim.t + 0.02, t_end))
        if rep.failed:
            raise RuntimeError(sim.failure_message(rep))
        xs.append(sim.bodies[0, L.YX])
        ths.append(sim.bodies[0, L.YTH])
        if sim.t > t_end - average_last:
            f = sim.fluid
            act = sim.active_mask()
            level = case.still_water_level + np.mean([
                surface_elevation(f[act, L.FX], f[act, L.FZ], sim.mass / f[act, L.FRHO], xg, case.h,
                                  L.KERNELS[case.physics.kernel], case.still_water_level, dx / L.GAUGE_DZ_DIVISOR)
                for xg in gauges])
            drafts.append(level - (sim.bodies[0, L.YZ] - 0.5 * b.height))
    return dict(draft=float(np.mean(drafts)), archimedes=archimedes_draft(b, case.physics.rho0),
                x=np.array(xs), theta=np.array(ths), x0=x0, theta0=th0)
