"""Still water stays where it is in a long run: the free surface must not creep upwards.

The gauge criterion of tests/test_gauges_still_water.py (|eta| <= 0.05 dx at every gauge
at every sample, issue 11) held over 10 s instead of 2 s, on the wave flumes' numerics
(0.25 m deep, alpha = 0.01, Verlet, Wendland, h = 1.98 dx, DBC) at dx = 0.02, a 1 m tank,
gauges more than 2h from the walls. The plain Shepard filter (the default) fails it: its
one-sided average at the free surface takes in the denser water below, the top layers'
pressure lifts them a little at every filter step, and the surface rises steadily
(measured at h = 1.98 dx: 0.052 dx at 2 s, 0.085 dx at 4 s, 0.226 dx at 10 s; at h = 1.7 dx
0.035 / 0.076 / 0.199 dx; at dx = 0.01 +2.6 mm in 6 s, `python -m benchmarks.surface_dilation`)
while the SPH volume stays put. The hydrostatic Shepard filter (docs/equations.md, "Density
filters") holds it (0.024 / 0.028 / 0.034 dx at 2 / 4 / 10 s: the lattice's settling in the
first second, then little; at h = 1.7 dx 0.034 dx at 10 s; no filter at all: 0.025 dx at
h = 1.7 dx, not run here).
"""
import pytest

from sphflume.diagnostics import still_gauge_error

from conftest import make_case

BOUND = 0.05        # |eta| / dx: the still-water gauge criterion
DURATION = 10.0     # s: five times the gauge test's 2 s, long enough for a drift to show


def long_still_water(density_filter: str):
    return make_case(tank={"length": 1.0, "height": 0.35}, water=[{"width": 1.0, "height": 0.25}],
                     resolution={"dx": 0.02},   # h: the default coef_h
                     physics={"alpha": 0.01, "density_filter": density_filter},
                     time={"scheme": "verlet"},
                     gauge=[{"name": f"g{i}", "x": x} for i, x in enumerate((0.3, 0.5, 0.7))])


@pytest.mark.slow
@pytest.mark.parametrize("density_filter", [
    pytest.param("shepard", marks=pytest.mark.xfail(
        strict=True, reason="plain Shepard lifts the free surface: measured 0.226 dx at 10 s")),
    "shepard_hydrostatic",
])
def test_still_water_surface_holds_for_10_s(density_filter):
    worst = still_gauge_error(long_still_water(density_filter), t_end=DURATION, every=0.05)
    assert worst <= BOUND, (f"{density_filter}: worst |eta| over {DURATION:g} s = {worst:.4f} dx "
                            f"(bound {BOUND} dx)")
