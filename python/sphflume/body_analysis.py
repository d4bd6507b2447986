"""Floating-body records: steady-state heave amplitude, peak speeds, and the water
speed around the body (the paper's figures 6-8)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .wave_analysis import harmonic_fit, zero_crossing_stats
from .waves import group_velocity


@dataclass
class BodyResponse:
    name: str
    window: tuple[float, float]   # steady-state window used [s]
    heave_height: float           # mean peak-to-trough heave (zero crossings) [m]
    heave_amplitude: float        # first-harmonic amplitude at the wave period [m]
    heave_period: float           # zero-crossing period of the heave [s]
    peak_heave_speed: float       # max |w| in the window [m/s]
    wave_height: float            # target (incident) wave height [m]


@dataclass
class PeakWaterSpeed:
    speed: float                  # max fluid speed near the body over the window [m/s]
    time: float
    x: float
    z: float
    where: str                    # "bottom corner", "top corner", "bottom", "side", ...
    snapshot: int


def steady_window(f: h5py.File, x: float) -> tuple[float, float]:
    """From when the fully ramped wave has reached x (linear group speed) plus one
    period, to the end of the record."""
    T, L, depth = f.attrs["wave_period"], f.attrs["wavelength"], f.attrs["still_water_level"]
    cg = group_velocity(L, T, depth)
    t_end = float(f["snapshots/time"][-1])
    return min(f.attrs["ramp_time"] + x / cg + T, t_end), t_end


def body_response(run_file: str | Path, name: str | None = None) -> BodyResponse:
    with h5py.File(run_file, "r") as f:
        name = name or next(iter(f["bodies"]))
        g = f["bodies"][name]
        t, z, w = g["time"][:], g["z"][:], g["w"][:]
        x0 = g.attrs["x0"]
        T, H = f.attrs["wave_period"], f.attrs["wave_height"]
        lo, hi = steady_window(f, x0)
    sel = (t >= lo) & (t <= hi)
    stats = zero_crossing_stats(t[sel], z[sel])
    amp = abs(harmonic_fit(t[sel], z[sel], T)) if sel.sum() > 3 else float("nan")
    return BodyResponse(name, (lo, hi), stats.height, amp, stats.period,
                        float(np.abs(w[sel]).max()) if sel.any() else float("nan"), float(H))


def _classify(dxb: float, dzb: float, half_w: float, half_h: float) -> str:
    """The body feature nearest a point given relative to the body centre (waves
    travel in +x, so x < 0 is the upstream side): a corner, or the middle of a face,
    with the distance to it."""
    side = "upstream" if dxb < 0 else "downstream"
    vert = "bottom" if dzb < 0 else "top"
    cx, cz = math.copysign(half_w, dxb), math.copysign(half_h, dzb)
    d_corner = math.hypot(dxb - cx, dzb - cz)
    # distance to the nearest face, measured from that face's mid-segment
    d_side = abs(abs(dxb) - half_w) if abs(dzb) <= half_h else float("inf")
    d_flat = abs(abs(dzb) - half_h) if abs(dxb) <= half_w else float("inf")
    if d_corner <= min(d_side, d_flat) + 0.25 * min(half_w, half_h):
        return f"{side} {vert} corner, {100 * d_corner:.1f} cm from it"
    if d_side < d_flat:
        return f"{side} face, {100 * d_side:.1f} cm from it"
    return f"{vert} face, {100 * d_flat:.1f} cm from it"


def peak_water_speed(run_file: str | Path, name: str | None = None, reach: float = 0.1) -> PeakWaterSpeed:
    """Largest fluid speed within `reach` of the body's outline (a box around it)
    over the snapshots in the steady window."""
    with h5py.File(run_file, "r") as f:
        name = name or next(iter(f["bodies"]))
        g = f["bodies"][name]
        bt, bz = g["time"][:], g["z"][:]
        x0, hw, hh = g.attrs["x0"], 0.5 * g.attrs["width"], 0.5 * g.attrs["height"]
        lo, hi = steady_window(f, x0)
        times = f["snapshots/time"][:]
        fluid = f["particles/kind"][:] == 0
        best = PeakWaterSpeed(0.0, float("nan"), float("nan"), float("nan"), "", -1)
        for i in np.nonzero((times >= lo) & (times <= hi))[0]:
            x, z = f["snapshots/x"][i][fluid], f["snapshots/z"][i][fluid]
            zc = float(np.interp(times[i], bt, bz))
            near = (np.abs(x - x0) < hw + reach) & (np.abs(z - zc) < hh + reach)
            if not near.any():
                continue
            sp = np.hypot(f["snapshots/u"][i][fluid][near], f["snapshots/w"][i][fluid][near])
            j = int(np.argmax(sp))
            if sp[j] > best.speed:
                xj, zj = float(x[near][j]), float(z[near][j])
                best = PeakWaterSpeed(float(sp[j]), float(times[i]), xj, zj,
                                      _classify(xj - x0, zj - zc, hw, hh), int(i))
    return best


def largest_heave_snapshot(run_file: str | Path, name: str | None = None) -> int:
    """Index of the steady-window snapshot nearest the largest heave displacement."""
    with h5py.File(run_file, "r") as f:
        name = name or next(iter(f["bodies"]))
        g = f["bodies"][name]
        bt, bz = g["time"][:], g["z"][:]
        lo, hi = steady_window(f, g.attrs["x0"])
        times = f["snapshots/time"][:]
    sel = np.nonzero((times >= lo) & (times <= hi))[0]
    if sel.size == 0:
        sel = np.arange(times.size)
    disp = np.interp(times[sel], bt, bz) - bz[0]
    return int(sel[np.argmax(disp)])
