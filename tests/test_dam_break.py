"""Dam break (cases/dam_break.toml, dx = a/50, Wendland): the surge front against
Koshizuka & Oka (1996), and the energy balance of a dissipative flow.

What the front test is: a regression test of the shipped case's settings, not a
validation. Its alpha = 0.3 is SPHysics's own dam-break value, and the error against
the experiment grows under refinement at fixed alpha (0.052 at a/25, 0.133 at a/50,
0.197 at a/100, 0.230 at a/200: benchmarks/RESULTS.md), so a pass here says the code
still gives what it gave with this much numerical viscosity, not that it converges to
the experiment. The convergence test (front at a/100 against a/200) and a resolution
study with dissipation not tuned to this experiment are open (issue 12, item 4)."""
import h5py
import numpy as np
import pytest

from sphflume.case import load_case
from sphflume.diagnostics import front_rms_error
from sphflume.run import run_case

from conftest import ROOT

A = 1.0
T_MAX = 3.3  # dimensionless, t = T / sqrt(2 g / a)


@pytest.fixture(scope="module")
def dam_break_run(tmp_path_factory):
    t_end = T_MAX / np.sqrt(2 * 9.81 / A) + 0.01
    case = load_case(ROOT / "cases" / "dam_break.toml", [f"time.t_end={t_end}", "output.progress=false",
                                                         "output.snapshot_every=0.25"])
    return run_case(case, tmp_path_factory.mktemp("dam") / "dam_break.h5").path


@pytest.mark.slow
def test_surge_front_regression_at_sphysics_alpha(dam_break_run, reference_front_csv):
    """Regression at the shipped settings (Wendland, a/50, alpha = 0.3 as SPHysics's case,
    h = 1.7 dx): RMS error in Z at most 0.15 for T <= 3.3, no time shift (the first issue's
    bound); measured 0.133. The reference's last point (Z = 4.13) lies beyond the 4a wall
    and costs about 0.04 of it."""
    rms = front_rms_error(dam_break_run, reference_front_csv, A, T_MAX)
    assert rms <= 0.15, f"front RMS error {rms:.3f} (bound 0.15)"


@pytest.mark.slow
def test_energy_never_rises(dam_break_run):
    # kinetic + potential + elastic never more than 0.5% above its initial value (the bound)
    with h5py.File(dam_break_run) as f:
        e = f["series/total"][:]
        assert f["series/kinetic"][-1] > 0
    assert np.max(e - e[0]) <= 0.005 * e[0]
    assert e[-1] < e[0]  # and it is dissipative over the run
