"""SPHysics 2D's own runs as references (issue 19): the figures read from a state, the
committed reference files (tests/reference/sphysics_caseN.csv, written by
`python -m benchmarks.sphysics_cases extract`) and the differences of one of our runs from
them. Shared by tests/test_sphysics_cases.py and benchmarks/sphysics_cases.py."""
from __future__ import annotations

import re
from pathlib import Path

import h5py
import numpy as np

REFERENCE = Path(__file__).resolve().parent / "reference"
WALL_STRIP = 0.1   # m: the column's height is read within this distance of the left wall
# the comparison's end: case 1, the front reaches the right wall (x = 4 m) at about 0.68 s
# in both codes; after the impact the front is the wall (and a few particles past it)
COMPARED_UNTIL = {1: 0.66}


def column_figures(x: np.ndarray, z: np.ndarray) -> tuple[float, float]:
    """(front x, column height at the left wall) of one state's fluid particles."""
    near = x <= x.min() + WALL_STRIP
    return float(x.max()), float(z[near].max())


def read_reference(case: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    path = REFERENCE / f"sphysics_case{case}.csv"
    lines = path.read_text().splitlines()
    meta = {"wall_seconds": None}
    for ln in lines:
        m = re.match(r"# SPHysics wall time: (\d+) s", ln)
        if m:
            meta["wall_seconds"] = float(m.group(1))
    data = np.loadtxt([ln for ln in lines if not ln.startswith("#")][1:], delimiter=",", ndmin=2)
    return data[:, 0], data[:, 1], data[:, 2], meta


def our_figures(run_file: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The same figures from one of our run files' snapshots."""
    with h5py.File(run_file, "r") as f:
        fluid = f["particles/kind"][:] == 0
        times = f["snapshots/time"][:]
        front, height = [], []
        for i in range(times.size):
            fr, hi = column_figures(f["snapshots/x"][i][fluid].astype(float), f["snapshots/z"][i][fluid].astype(float))
            front.append(fr); height.append(hi)
    return times, np.array(front), np.array(height)


def differences(case: int, run_file: Path, t_max: float) -> dict:
    """RMS and largest differences from SPHysics's figures at its output times up to
    t_max, ours interpolated in time (snapshots every 0.02 s, as its outputs)."""
    t_ref, front_ref, height_ref, _ = read_reference(case)
    t, front, height = our_figures(run_file)
    sel = t_ref <= t_max
    df = np.interp(t_ref[sel], t, front) - front_ref[sel]
    dh = np.interp(t_ref[sel], t, height) - height_ref[sel]
    return dict(n=int(sel.sum()), front_rms=float(np.sqrt(np.mean(df ** 2))), front_max=float(np.max(np.abs(df))),
                height_rms=float(np.sqrt(np.mean(dh ** 2))), height_max=float(np.max(np.abs(dh))))


