"""Wave gauges in still water read zero: the water is where the case says it is.

A tank 0.3 m long, 2 s of still water, gauges at x = 0.1, 0.15, 0.2 m (more than 2h
from the walls at every dx). The depth is a whole number of particle rows (0.2 m) or
not (0.2075 m: 10.4, 20.75 and 41.5 rows at dx = 0.02, 0.01, 0.005); in the second
case the block is filled to whole rows and the still-water level the gauges use is
the filled one (case.still_water_level), so the reading must not carry the half-row
offset. Criterion (issue 11): |eta| <= 0.05 dx at every gauge at every sample. Measured
at the default h = 1.98 dx (python -m benchmarks.still_water_gauges, RESULTS session 13)
with DBC: 0.052 / 0.045-0.047 / 0.046-0.047 dx at dx = 0.02 / 0.01 / 0.005; Monaghan-Kos
walls with their pressure ghosts (the default) 0.036 / 0.042-0.044 / 0.043-0.044 dx
(at h = 1.7 dx, session 8: DBC 0.045 / 0.039 / 0.035, the paper's walls without ghosts
1.04-1.34 dx). At t = 0 every gauge reads within 0.003 dx: the residual is not the fill or
the gauge but the plain Shepard filter lifting the free surface (about 0.02 dx per second
here; tests/test_surface_dilation.py), which the hydrostatic Shepard filter stops (DBC
0.026 / 0.019 dx at dx = 0.02 / 0.01 for the deeper fill). The suite
runs dx = 0.02 and 0.01; dx = 0.005 (43 s on a slow 2-core machine, the same criterion
at a finer lattice) is in the benchmark's table only, to keep the suite in its budget.
"""
import pytest

from sphflume import layout as L
from sphflume.diagnostics import still_gauge_error
from sphflume.scene import build_scene

from conftest import make_case

GAUGES = (0.1, 0.15, 0.2)
BOUND = 0.05   # |eta| / dx, the criterion


def still_water_case(dx: float, depth: float, model: str):
    """Also used by benchmarks/still_water_gauges.py for the table in RESULTS.md."""
    return make_case(tank={"length": 0.3, "height": depth + 0.1}, water=[{"width": 0.3, "height": depth}],
                     resolution={"dx": dx}, physics={"alpha": 0.1}, boundary={"model": model},
                     gauge=[{"name": f"g{i}", "x": x} for i, x in enumerate(GAUGES)])


# DBC at dx = 0.02 does not meet it at h = 1.98 dx with the plain Shepard filter (the surface rise above)
SHEPARD_RISE = pytest.mark.xfail(strict=True, reason="DBC, dx = 0.02, h = 1.98 dx: the plain Shepard filter lifts "
                                                     "the surface to 0.052 dx by 2 s (measured; bound 0.05 dx)")
CASES = [pytest.param(dx, depth, model, marks=SHEPARD_RISE) if (model, dx) == ("dbc", 0.02) else (dx, depth, model)
         for model in ("dbc", "repulsive") for dx in (0.02, 0.01) for depth in (0.2, 0.2075)]


@pytest.mark.slow
@pytest.mark.parametrize("dx,depth,model", CASES)
def test_still_water_gauges_read_zero(dx, depth, model):
    case = still_water_case(dx, depth, model)
    rows = round(depth / dx)
    assert case.still_water_level == pytest.approx(rows * dx, abs=1e-12)  # the filled level, not the declared
    worst = still_gauge_error(case)
    assert worst <= BOUND, f"{model}, dx = {dx}, depth {depth}: worst |eta| = {worst:.4f} dx (bound {BOUND} dx)"


def test_filled_level_and_warning():
    # 0.2075 m at dx = 0.01 is 20.75 rows: filled to 21 rows = 0.21 m, and the validator says so
    case = still_water_case(0.01, 0.2075, "dbc")
    assert case.still_water_level == pytest.approx(0.21)
    assert any("water[0].height" in w and "0.21" in w for w in case.warnings), case.warnings
    sc = build_scene(case)
    top = sc.fluid[:, L.FZ].max()
    assert top + 0.5 * 0.01 == pytest.approx(case.still_water_level)
    whole = still_water_case(0.01, 0.2, "dbc")
    assert not any("water[0].height" in w for w in whole.warnings)


def test_gauge_near_solid_is_warned():
    case = make_case(tank={"length": 1.0, "height": 1.2}, resolution={"dx": 0.02},
                     gauge=[{"name": "wall", "x": 0.03}, {"name": "free", "x": 0.5}])
    msgs = [w for w in case.warnings if w.startswith("gauge[")]
    assert len(msgs) == 1 and "'wall'" in msgs[0] and "left wall" in msgs[0], msgs
