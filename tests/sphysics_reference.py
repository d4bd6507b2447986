"""SPHysics 2D's own runs as references (issue 19): the figures read from a state, the
committed reference files (tests/reference/sphysics_caseN.csv, written by
`python -m benchmarks.sphysics_cases extract`) and the differences of one of our runs from
them. Shared by tests/test_sphysics_cases.py and benchmarks/sphysics_cases.py.

Every figure is read the same way from either code's fluid particles (x, z) at one output
time, so the two are compared like for like. A surface record (cases 3, 4, 6 and 7, and case
7's run-up, the highest water on the trapezoid) is the top
particle within one spacing of the gauge, its z plus half that spacing (the surface that
particle stands for), so that runs at different spacings compare without the lattice's
offset or gaps in the window; the reference files store the top particle's z as read within
SPHysics's spacing, SPHYSICS_DX."""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Callable

import h5py
import numpy as np

REFERENCE = Path(__file__).resolve().parent / "reference"
WALL_STRIP = 0.1    # m (case 1): the column's height is read within this distance of the left wall
BORE_LEVEL = 0.04   # m (case 2): the bore's front is the last water above twice the wet bed's depth
GAUGE_HALF = 0.01   # m (case 2): a gauge's depth is the top of the water within this of its x
CASE2_GAUGES = (0.6, 0.9, 1.2)   # m: downstream of the gate (x = 0.39 m)


def case1_figures(x: np.ndarray, z: np.ndarray) -> dict[str, float]:
    """The front (largest x of the water) and the column's height at the left wall (largest
    z within WALL_STRIP of the leftmost water)."""
    near = x <= x.min() + WALL_STRIP
    return {"front_x": float(x.max()), "wall_height": float(z[near].max())}


def case2_figures(x: np.ndarray, z: np.ndarray) -> dict[str, float]:
    """The bore's front (largest x of water above BORE_LEVEL) and the depth at each gauge
    (the top of the water within GAUGE_HALF of its x)."""
    out = {"bore_front_x": float(x[z > BORE_LEVEL].max()) if np.any(z > BORE_LEVEL) else float("nan")}
    for xg in CASE2_GAUGES:
        near = np.abs(x - xg) <= GAUGE_HALF
        out[f"depth_{xg:g}"] = float(z[near].max()) if near.any() else 0.0
    return out


def surfaces(x: np.ndarray, z: np.ndarray, gauges, half: float) -> dict[str, float]:
    """The top of the water within `half` of each gauge's x (NaN where there is none)."""
    out = {}
    for xg in gauges:
        near = np.abs(x - xg) <= half
        out[f"surface_{xg:g}"] = float(z[near].max()) if near.any() else float("nan")
    return out


CASE3_GAUGES = (0.5, 1.0, 1.5, 2.0, 2.5)   # m: over the flat bed (to 1 m) and up the beach


def case3_figures(x: np.ndarray, z: np.ndarray, half: float = GAUGE_HALF) -> dict[str, float]:
    """The top of the water within `half` (one spacing: GAUGE_HALF for SPHysics's run) of
    each gauge's x (a surface record)."""
    return surfaces(x, z, CASE3_GAUGES, half)


# SPHysics's coordinates of our particles (x + dx, z + dz), where the cases' frames differ:
# case 3's paddle mean line is at x = 0.13 m there and its wall rows sit on the faces
# (cases/sphysics/case3.toml, "Frames"), case 6's at 0.23 m; case 7's beach and trapezoid are placed in its x frame
FRAME_SHIFT = {3: (0.135, 0.005), 4: (0.025, 0.025), 6: (0.235, 0.005), 7: (0.0, 0.01)}
# the spacing of SPHysics's runs behind the references with surface records
SPHYSICS_DX = {3: 0.01, 4: 0.05, 6: 0.01, 7: 0.02}


def _surface_offset(case: int, name: str, dx: float) -> float:
    return 0.5 * dx if case in SPHYSICS_DX and name.startswith(("surface_", "runup_")) else 0.0

CASE4_GAUGES = (1.5, 3.0, 4.5, 6.0)   # m: the flat bed, the slope's foot, and down the slope
CASE4_HALF = 0.05                      # m (case 4): its spacing, as GAUGE_HALF is case 2's and 3's


def case4_figures(x: np.ndarray, z: np.ndarray, half: float = CASE4_HALF) -> dict[str, float]:
    """The top of the water within `half` (one spacing: CASE4_HALF for SPHysics's run) of
    each gauge's x (a surface record), SPHysics's frame (its still top row is z = 3.0 m)."""
    return surfaces(x, z, CASE4_GAUGES, half)


CASE6_GAUGES = (1.0, 2.0)   # m (SPHysics's frame): over the flat bed, and at the slope's toe


def case6_figures(x: np.ndarray, z: np.ndarray, half: float = GAUGE_HALF) -> dict[str, float]:
    """The surface at CASE6_GAUGES as case 3's (the bodies' centres are read from the
    bodies' own particles: benchmarks/sphysics_cases.py)."""
    return surfaces(x, z, CASE6_GAUGES, half)


CASE7_GAUGES = (1.0, 4.0, 7.0, 9.0, 9.7)   # m (SPHysics's frame): the flat bed (to 1.48 m), up the
                                           # beach, and on the trapezoid's seaward face (9.605-10.065 m)
CASE7_FACE = 9.605                         # m: the trapezoid's seaward toe


def case7_figures(x: np.ndarray, z: np.ndarray, half: float = GAUGE_HALF) -> dict[str, float]:
    """The surface at CASE7_GAUGES as case 3's, and the run-up: the highest water at or
    beyond the trapezoid's toe (on its face, over its crest and behind it)."""
    out = surfaces(x, z, CASE7_GAUGES, half)
    on = x >= CASE7_FACE
    out["runup_z"] = float(z[on].max()) if on.any() else float("nan")
    return out


FIGURES: dict[int, Callable[[np.ndarray, np.ndarray], dict[str, float]]] = {
    1: case1_figures, 2: case2_figures, 3: case3_figures, 4: case4_figures, 6: case6_figures,
    7: case7_figures}
UNITS = "m"
# the comparison's end: case 1, the front reaches the right wall (x = 4 m) at about 0.68 s
# in both codes, and after the impact the front is the wall (and a few particles past it);
# case 2, the whole run (the bore is at x = 1.7 m when it ends)
COMPARED_UNTIL = {1: 0.66, 2: 1.2, 3: 5.0, 4: 3.0, 6: 7.0, 7: 12.0}


def read_reference(case: int) -> tuple[np.ndarray, dict[str, np.ndarray], dict]:
    """Times, the figures by name, and what the header records (SPHysics's wall time)."""
    path = REFERENCE / f"sphysics_case{case}.csv"
    lines = path.read_text().splitlines()
    meta = {"wall_seconds": None, "cpu_seconds": None}
    for ln in lines:
        m = re.match(r"# SPHysics wall time: (\d+) s", ln)
        if m:
            meta["wall_seconds"] = float(m.group(1))
        m = re.search(r"CPU time: (\d+) s", ln)
        if m:
            meta["cpu_seconds"] = float(m.group(1))
    body = [ln for ln in lines if not ln.startswith("#")]
    names = [n.removesuffix("_m") for n in body[0].split(",")]
    data = np.loadtxt(body[1:], delimiter=",", ndmin=2)
    return data[:, 0], {n: data[:, k] + _surface_offset(case, n, SPHYSICS_DX.get(case, 0.0))
                        for k, n in enumerate(names) if k > 0}, meta


def our_figures(case: int, run_file: str | Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The same figures from one of our run files' snapshots, in SPHysics's frame."""
    sx, sz = FRAME_SHIFT.get(case, (0.0, 0.0))
    with h5py.File(run_file, "r") as f:
        fluid = f["particles/kind"][:] == 0
        times = f["snapshots/time"][:]
        dx = float(f.attrs["dx"])
        # a surface gauge reads within one of the run's spacings, as SPHysics's within its own
        window = {"half": dx} if case in SPHYSICS_DX else {}
        rows = [FIGURES[case](f["snapshots/x"][i][fluid].astype(float) + sx,
                              f["snapshots/z"][i][fluid].astype(float) + sz, **window)
                for i in range(times.size)]
        out = {k: np.array([r[k] for r in rows]) + _surface_offset(case, k, dx) for k in rows[0]}
        # floating bodies (case 6): bodyJ = the J-th [[body]], its centre from its own record
        # (the centre of its outline: the mean of its particles, as read from SPHysics's)
        for name, grp in (f["bodies"].items() if "bodies" in f else ()):
            j = int(grp.attrs["index"]) + 1
            for c, shift in (("x", sx), ("z", sz)):
                out[f"body{j}_{c}"] = np.interp(times, grp["time"][:], grp[c][:]) + shift
    return times, out


def differences(case: int, run_file: str | Path, t_max: float | None = None) -> dict[str, dict[str, float]]:
    """For each figure: RMS and largest difference from SPHysics's at its output times up to
    t_max (default COMPARED_UNTIL), ours interpolated in time (our snapshots are as frequent
    as its outputs), its mean (ours less SPHysics's) and its RMS about that mean; n = the
    number of output times compared: those where both codes have a value (a surface gauge
    finds no particle in its window while a wave breaks over it)."""
    t_max = COMPARED_UNTIL[case] if t_max is None else t_max
    t_ref, ref, _ = read_reference(case)
    t, ours = our_figures(case, run_file)
    sel = (t_ref <= t_max) & (t_ref <= t[-1] + 1e-9)
    out = {}
    for name, values in ref.items():
        ok = sel & np.isfinite(values)
        d = np.interp(t_ref[ok], t, ours[name]) - values[ok]
        d = d[np.isfinite(d)]
        # the mean difference (a level's offset) and what is left of the RMS without it
        out[name] = dict(n=int(d.size), rms=float(np.sqrt(np.mean(d ** 2))), max=float(np.max(np.abs(d))),
                         mean=float(np.mean(d)), rms_demeaned=float(np.std(d)))
    return out


# Case 1 is Koshizuka & Oka's (1996) experiment at a = 1 m: a column a wide and 2a high against
# the left wall of a tank 4a long. Their front, Z = x / a against T = t sqrt(2 g / a), is the
# dam break's reference (tests/reference/dambreak_front_koshizuka_oka_1996.csv).
CASE1_COLUMN = 1.0   # m, a
KO_T_MAX = 3.3       # their last point (Z = 4.13) lies beyond the 4a wall


def front_against_experiment(t: np.ndarray, front_x: np.ndarray, t_max: float | None = None,
                             a: float = CASE1_COLUMN, g: float = 9.81) -> tuple[float, int]:
    """RMS of our (or SPHysics's) front Z = front_x / a minus Koshizuka & Oka's at their
    times T <= min(KO_T_MAX, t_max sqrt(2 g / a)) (front_x from the inner face of the left
    wall, no time shift), and the number of their points used."""
    from sphflume.diagnostics import load_reference_csv
    ko = load_reference_csv(REFERENCE / "dambreak_front_koshizuka_oka_1996.csv")
    scale = math.sqrt(2.0 * g / a)
    limit = KO_T_MAX if t_max is None else min(KO_T_MAX, t_max * scale)
    sel = ko["T"] <= limit + 1e-12
    ok = np.isfinite(front_x)
    z = np.interp(ko["T"][sel] / scale, t[ok], front_x[ok]) / a
    return float(np.sqrt(np.mean((z - ko["Z"][sel]) ** 2))), int(sel.sum())


def stoker_bore(h_reservoir: float, h_tail: float, g: float = 9.81) -> tuple[float, float, float]:
    """Stoker's (1957) ideal-fluid dam break over a wet bed (instantaneous release, shallow
    water, no friction): (bore speed S [m/s], depth behind the bore h2 [m], velocity there u2
    [m/s]). The rarefaction from the reservoir keeps u + 2 sqrt(g h) = 2 sqrt(g h_reservoir);
    across the bore mass and momentum are conserved, S^2 = g h2 (h2 + h_tail) / (2 h_tail) and
    u2 = S (1 - h_tail / h2). h2 by bisection between the two depths."""
    if not 0.0 < h_tail < h_reservoir:
        raise ValueError(f"stoker_bore: needs 0 < h_tail < h_reservoir, got {h_tail}, {h_reservoir}")

    def state(h2: float) -> tuple[float, float]:
        s = math.sqrt(g * h2 * (h2 + h_tail) / (2.0 * h_tail))
        return s, s * (1.0 - h_tail / h2)

    def mismatch(h2: float) -> float:
        return state(h2)[1] - 2.0 * (math.sqrt(g * h_reservoir) - math.sqrt(g * h2))

    lo, hi = h_tail, h_reservoir     # mismatch < 0 at h_tail (u2 = 0), > 0 at h_reservoir
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if mismatch(mid) < 0.0 else (lo, mid)
    h2 = 0.5 * (lo + hi)
    s, u2 = state(h2)
    return s, h2, u2
