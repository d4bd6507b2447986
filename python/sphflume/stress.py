"""Stability stress runs: run a case (usually short and coarse) and judge it.

A run counts as stable when the stepper never stopped (no NaN, no dt collapse,
no particles lost), no fluid particle ended up behind a wall, the total energy
never rose more than `energy_rise_limit` of the initial potential energy above
its start (10% by default: a gross gain is a blow-up in the making; with DBC
walls a run only dissipates, while the Monaghan-Kos force, whose strength
depends on the particle's depth, is not conservative and gains a few per cent
on a dam break), and the peak speed stayed below `speed_limit` times sqrt(g H)
(a dam-break front runs at 2 sqrt(g H)). The figures are reported either way.

Used by tests/test_stability.py (the fast part) and benchmarks/stability.py
(the long part and the table in benchmarks/RESULTS.md)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import layout as L
from .case import Case
from .core import Simulation
from .scene import build_scene


@dataclass
class StressResult:
    label: str
    stable: bool
    reason: str            # "" when stable; what failed otherwise
    peak_speed_ratio: float    # max |v| / sqrt(g H)
    energy_rise: float         # max (E - E0) / PE0
    behind_walls: int          # fluid particles outside the tank's inner faces (+ dx/2)
    t_reached: float
    steps: int

    def row(self) -> str:
        verdict = "stable" if self.stable else f"UNSTABLE ({self.reason})"
        return (f"| {self.label} | {verdict} | {self.peak_speed_ratio:.3f} | {100 * self.energy_rise:+.3f}% | "
                f"{self.behind_walls} | {self.t_reached:.3g} | {self.steps} |")


HEADER = ("| case | verdict | peak speed / sqrt(gH) | max energy rise / PE0 | particles behind walls "
          "| t reached [s] | steps |\n|---|---|---|---|---|---|---|")


def stress_run(case: Case, label: str, speed_limit: float = 3.0, energy_rise_limit: float = 0.10,
               chunk: float | None = None) -> StressResult:
    sim = Simulation(build_scene(case))
    g = case.physics.gravity
    depth = case.still_water_level
    vref = math.sqrt(g * depth)
    chunk = chunk or max(case.time.t_end / 50, 1e-3)
    ke, pe, el = sim.energies()
    # potential energy above the lowest particle: the scale of what can be released
    zmin = float(sim.fluid[:, L.FZ].min())
    pe_scale = max(pe - sim.mass * g * zmin * sim.fluid.shape[0], 1e-30)
    e0 = ke + pe + el
    peak, rise, reason = 0.0, -math.inf, ""
    while sim.t < case.time.t_end - 1e-12:
        rep = sim.advance(min(sim.t + chunk, case.time.t_end))
        if rep.failed:
            reason = sim.failure_message(rep).split(":")[0]
            break
        f = sim.fluid
        peak = max(peak, float(np.hypot(f[:, L.FU], f[:, L.FW]).max()) / vref)
        ke, pe, el = sim.energies()
        # energy of the bodies is not in the fluid sum; their work on the fluid is small here
        rise = max(rise, (ke + pe + el - e0) / pe_scale)
        if peak > speed_limit:
            reason = f"peak speed {peak:.2f} sqrt(gH) above {speed_limit:g}"
            break
    f = sim.fluid
    half = 0.5 * case.resolution.dx
    behind = int(np.sum((f[:, L.FX] < -half) | (f[:, L.FX] > case.tank.length + half) | (f[:, L.FZ] < -half)))
    if not reason and rise > energy_rise_limit:
        reason = f"energy rose {100 * rise:.2f}% of PE0"
    if not reason and behind:
        reason = f"{behind} particles behind the walls"
    return StressResult(label, not reason, reason, peak, max(rise, 0.0) if math.isfinite(rise) else math.nan,
                        behind, sim.t, sim.step)
