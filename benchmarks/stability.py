"""Stability stress suite: each combination -> stable or not, and its worst figures.

    python -m benchmarks.stability [--only dam,cfl,sound,still,breakwater,drop] [--dx-dam 0.02]
                                   [--models dbc repulsive]

dam         dam break, each kernel x boundary model x density filter on/off
cfl         dam break and still water, CFL 0.1 ... 0.5
sound       dam break, coef_sound 5, 10, 20, 30
still       still water for 100 s, each boundary model
breakwater  the floating breakwater for 30 wave periods (quick-start resolution)
drop        a box dropped onto the free surface from 0.1 m

Prints a markdown table (paste into benchmarks/RESULTS.md); the fast subset
runs in tests/test_stability.py."""
from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DAM_T_END = 3.3 / math.sqrt(2 * 9.81) + 0.01   # T = 3.3, the dam-break validation window


def dam(overrides: list[str], dx: float):
    from sphflume.case import load_case
    return load_case(ROOT / "cases" / "dam_break.toml",
                     [f"resolution.dx={dx}", f"time.t_end={DAM_T_END}", "output.progress=false"] + overrides)


def still(overrides: list[str], t_end: float):
    from sphflume.case import load_case
    return load_case(ROOT / "cases" / "still_water.toml", [f"time.t_end={t_end}", "output.progress=false"] + overrides)


def drop(overrides: list[str], dx: float = 0.01, t_end: float = 2.0):
    """The floating box released with its bottom 0.1 m above the free surface."""
    from sphflume.case import load_case
    swl, h = 0.4, 0.1
    return load_case(ROOT / "cases" / "floating_box.toml",
                     [f"resolution.dx={dx}", f"time.t_end={t_end}", "output.progress=false",
                      "tank.height=0.8", "body[0].draft=0.05", "body[0].lift=0.15"] + overrides)


def configurations(parts: set[str], dx_dam: float) -> list[tuple[str, object, dict]]:
    out = []
    if "dam" in parts:
        for kern, bc, shep in itertools.product(("gaussian", "cubic", "wendland"), ("dbc", "repulsive"), (30, 0)):
            out.append((f"dam break a/{1 / dx_dam:.0f}, {kern}, {bc}, Shepard {'every 30' if shep else 'off'}",
                        lambda k=kern, b=bc, s=shep: dam([f'physics.kernel="{k}"', f'boundary.model="{b}"',
                                                          f"physics.shepard_every={s}"], dx_dam), {}))
    if "cfl" in parts:
        for cfl in (0.1, 0.2, 0.3, 0.4, 0.5):
            out.append((f"dam break a/{1 / dx_dam:.0f}, CFL {cfl}", lambda c=cfl: dam([f"time.cfl={c}"], dx_dam), {}))
        for cfl in (0.1, 0.2, 0.3, 0.4, 0.5):
            out.append((f"still water 2 s, CFL {cfl}", lambda c=cfl: still([f"time.cfl={c}"], 2.0),
                        dict(speed_limit=0.05)))
    if "sound" in parts:
        for cs in (5.0, 10.0, 20.0, 30.0):
            out.append((f"dam break a/{1 / dx_dam:.0f}, coef_sound {cs:g}",
                        lambda c=cs: dam([f"physics.coef_sound={c}"], dx_dam), {}))
    if "still" in parts:
        # both wall models at the validation spacing (0.02 m) and the same speed limit;
        # Monaghan-Kos walls with their pressure ghosts (the default) since session 6
        for bc in ("dbc", "repulsive"):
            out.append((f"still water 100 s, {bc}, dx 0.02",
                        lambda b=bc: still([f'boundary.model="{b}"', "resolution.dx=0.02"], 100.0),
                        dict(speed_limit=0.05, chunk=0.5)))
    if "drop" in parts:
        for bc in ("dbc", "repulsive"):
            out.append((f"box dropped from 0.1 m, {bc}", lambda b=bc: drop([f'boundary.model="{b}"']), {}))
    if "breakwater" in parts:
        from sphflume.case import load_case
        out.append(("floating breakwater, 30 periods (26.1 s), dx 0.02",
                    lambda: load_case(ROOT / "cases" / "floating_breakwater.toml",
                                      ["time.t_end=26.1", "output.progress=false"]),
                    # waves: energy enters through the paddle, so no energy criterion; the
                    # deep-water orbital speed is pi H / T = 0.18 m/s = 0.05 sqrt(gH)
                    dict(energy_rise_limit=math.inf, speed_limit=0.5, chunk=0.5)))
    return out


def main() -> None:
    from sphflume.stress import HEADER, stress_run
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", default="dam,cfl,sound,drop,still,breakwater")
    ap.add_argument("--dx-dam", type=float, default=0.02, help="dam-break spacing (a = 1 m)")
    ap.add_argument("--models", nargs="+", choices=("dbc", "repulsive"),
                    help="only the rows of these wall models (rows that name none always run)")
    args = ap.parse_args()
    parts = {p.strip() for p in args.only.split(",")}
    head, sep = HEADER.split("\n")
    print(head + " wall |\n" + sep + "---|")
    for label, make, kw in configurations(parts, args.dx_dam):
        named = [m for m in ("dbc", "repulsive") if m in label]
        if args.models and named and not set(named) & set(args.models):
            continue
        t0 = time.perf_counter()
        r = stress_run(make(), label, **kw)
        print(r.row() + f" {time.perf_counter() - t0:.0f} s |", flush=True)
        print(f"  {label}: {'stable' if r.stable else r.reason}", file=sys.stderr)


if __name__ == "__main__":
    main()
