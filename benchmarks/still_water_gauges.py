"""Still-water gauge bias: worst |eta|/dx over 2 s at three gauges, for dx = 0.02,
0.01, 0.005, a depth that is (0.2 m) and one that is not (0.2075 m) a whole number
of particle rows, and both boundary models — the table behind
tests/test_gauges_still_water.py (which runs all but the finest Monaghan-Kos runs).

    python -m benchmarks.still_water_gauges"""
from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    sys.path.insert(0, str(ROOT / "tests"))
    from test_gauges_still_water import still_water_case
    from sphflume.diagnostics import still_gauge_error
    print("| boundary | dx [m] | declared depth [m] | filled level [m] | worst abs(eta)/dx over 2 s | wall [s] |")
    print("|---|---|---|---|---|---|")
    for model in ("dbc", "repulsive"):
        for dx in (0.02, 0.01, 0.005):
            for depth in (0.2, 0.2075):
                case = still_water_case(dx, depth, model)
                t0 = time.perf_counter()
                worst = still_gauge_error(case)
                print(f"| {model} | {dx:g} | {depth:g} | {case.still_water_level:.4g} | {worst:.4f} | "
                      f"{time.perf_counter() - t0:.0f} |", flush=True)


if __name__ == "__main__":
    main()
