"""Dam break (cases/dam_break.toml, Wendland): the surge front against Koshizuka & Oka
(1996), its convergence with resolution, and the energy balance of a dissipative flow.

Two sets of numerics:
- the convergence and validation runs (benchmarks/dam_break_convergence.py SETTINGS):
  alpha = 0.01, the engine's default artificial viscosity (the wave cases' until session 14,
  when they moved to laminar viscosity), chosen on the generated waves, not on this
  experiment; Verlet time stepping. The front at a/100
  is compared with the committed a/200 front history
  (tests/reference/dam_break_front_convergence.csv, made by
  `python -m benchmarks.dam_break_convergence --write-reference`), and the error to the
  experiment is bounded at both resolutions run here.
- the regression run at the shipped case's alpha = 0.3 (SPHysics's own dam-break value):
  its error against the experiment grows under refinement (0.133 at a/50, 0.197 at
  a/100, 0.230 at a/200: benchmarks/RESULTS.md), so that test says the code still gives
  what it gave with this much numerical viscosity, not that it converges to the
  experiment."""
import h5py
import numpy as np
import pytest

from benchmarks.dam_break_convergence import case_at, front_history, read_reference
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


# ---------------------------------------------------------------- convergence, untuned numerics
@pytest.fixture(scope="module")
def untuned_runs(tmp_path_factory):
    """The run at each dx, made when a test first asks for it: the timed suite runs a/50
    only, the validation runs (python -m benchmarks.validation) a/100 too (about 2.5 min on
    a 2-core machine)."""
    d, cache = tmp_path_factory.mktemp("dam_untuned"), {}

    def get(dx):
        if dx not in cache:
            cache[dx] = run_case(case_at(dx), d / f"dam_break_{dx:g}.h5").path
        return cache[dx]
    return get


# a/100: a long validation run, outside the timed suite
AT_A100 = pytest.param(0.01, marks=pytest.mark.validation)


@pytest.mark.validation
def test_front_converges_from_a100_to_a200(untuned_runs):
    """The issue's convergence criterion: the front history (Z at 200 instants, T <= 3.3)
    at a/100 within RMS 0.03 of a/200's. Measured: 0.006 (a/50 to a/100: 0.018;
    benchmarks/RESULTS.md, session 9). The a/200 history is committed, made by this code
    with the same settings (its header says the commit), because a/200 takes ~15 min."""
    dx_ref, z_ref = read_reference()
    assert dx_ref == pytest.approx(0.005)
    z = front_history(untuned_runs(0.01))
    d = float(np.sqrt(np.mean((z - z_ref) ** 2)))
    assert d <= 0.03, f"a/100 to a/200: RMS front difference {d:.4f} (bound 0.03)"


@pytest.mark.slow
@pytest.mark.parametrize("dx", [0.02, AT_A100])
def test_front_error_to_experiment_is_bounded(untuned_runs, reference_front_csv, dx):
    """RMS error of Z against the experiment (T <= 3.3) at most 0.35 at every resolution
    run. Measured 0.263 (a/50), 0.281 (a/100), 0.286 (a/200: RESULTS). With this little
    dissipation the front leads the experiment at every resolution and the lead does not
    shrink with refinement: the model releases the column instantly and has no bed
    friction, so the error is the model's, not one that refinement removes; the bound
    (about 0.06 above the largest measured) catches a front that goes wrong (a lost wall,
    a time-step error of a few dx), it is not a calibration."""
    rms = front_rms_error(untuned_runs(dx), reference_front_csv, A, T_MAX)
    assert rms <= 0.35, f"a/{1 / dx:.0f}: front RMS error {rms:.3f} (bound 0.35)"


@pytest.mark.slow
@pytest.mark.parametrize("dx", [0.02, AT_A100])
def test_energy_never_rises_untuned(untuned_runs, dx):
    # as test_energy_never_rises, at alpha = 0.01 (the 0.5% bound): the flow loses
    # 3-5% of the released potential energy by T = 3.3 and must never gain
    with h5py.File(untuned_runs(dx)) as f:
        e = f["series/total"][:]
    assert np.max(e - e[0]) <= 0.005 * e[0]
    assert e[-1] < e[0]
