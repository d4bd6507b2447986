"""Heave RAO against the target and the incident wave (body_analysis.analyse_body),
on synthetic run files whose answers are known: a heave of amplitude 0.02 m under an
incident wave of amplitude 0.025 m reflected with K_r = 0.4 by the body, and a
companion run that records the incident wave alone at the body."""
import math
import subprocess
import sys

import h5py
import numpy as np
import pytest

from sphflume.body_analysis import analyse_body
from sphflume.case import load_case
from sphflume.waves import group_speed, wavenumber

from conftest import ROOT

T, DEPTH, H_TARGET = 0.87, 1.16, 0.05
A_INC, K_R, A_HEAVE, X_BODY, WIDTH = 0.025, 0.4, 0.02, 2.0, 0.24


def write_run(path, gauges, body=True, t_end=10.0):
    L = 2 * math.pi / wavenumber(T, DEPTH)
    t = np.arange(0.0, t_end + 1e-9, 0.01)
    w = 2 * math.pi / T
    with h5py.File(path, "w") as f:
        f.attrs.update(dict(wave_period=T, wavelength=L, still_water_level=DEPTH, ramp_time=2 * T, h=0.034,
                            paddle_stroke=0.03, dx=0.02, wave_height=H_TARGET))
        f["snapshots/time"] = t[::5]
        for name, (x, eta) in gauges.items():
            g = f.create_group(f"gauges/{name}")
            g.attrs["x"] = x
            g["time"], g["eta"] = t, eta(t, x)
        if body:
            g = f.create_group("bodies/box")
            g.attrs.update(dict(x0=X_BODY, width=WIDTH, z0=1.1))
            g["time"], g["z"] = t, 1.1 + A_HEAVE * np.sin(w * t)
            g["w"] = A_HEAVE * w * np.cos(w * t)
    return path


def standing(t, x):
    """Incident a e^{i(wt - kx)} plus the body's reflection K_r a e^{i(wt + kx)} (any phase)."""
    k, w = wavenumber(T, DEPTH), 2 * math.pi / T
    return A_INC * np.cos(w * t - k * x) + K_R * A_INC * np.cos(w * t + k * x + 0.7)


def test_rao_against_target_companion_and_split(tmp_path):
    run = write_run(tmp_path / "run.h5", {"a": (1.45, standing), "b": (1.70, standing)})
    k = wavenumber(T, DEPTH)
    comp = write_run(tmp_path / "comp.h5", {"at_box": (X_BODY, lambda t, x: A_INC * np.cos(2 * math.pi / T * t - k * x))},
                     body=False)
    res = analyse_body(run, comp)
    assert res.rao_target == pytest.approx(2 * A_HEAVE / H_TARGET, rel=1e-3)
    by = {w.method: w for w in res.incident}
    assert by["companion"].height == pytest.approx(2 * A_INC, rel=1e-3)
    assert res.rao(by["companion"]) == pytest.approx(A_HEAVE / A_INC, rel=1e-3)
    split = by["two-gauge split"]
    assert split.height == pytest.approx(2 * A_INC, rel=1e-3) and split.reflection == pytest.approx(K_R, rel=1e-3)
    # windows: the heave's ends at 3 x_b / c_g, before the body's reflection can return
    cg = group_speed(T, DEPTH)
    assert res.response.window == pytest.approx((2 * T + X_BODY / cg + T, 3 * X_BODY / cg))
    with h5py.File(run) as f:
        a = f["analysis/box"].attrs
        assert a["rao_incident_companion"] == pytest.approx(A_HEAVE / A_INC, rel=1e-3)
        assert a["rao_incident_split"] == pytest.approx(A_HEAVE / A_INC, rel=1e-3)


def test_companion_that_stops_inside_the_window_is_refused(tmp_path):
    # a companion interrupted at 7 s, inside the heave window (5.56-8.84 s): its height over
    # the part it has would be reported under the whole window's name; refused, naming both
    run = write_run(tmp_path / "run.h5", {"a": (1.45, standing), "b": (1.70, standing)})
    k = wavenumber(T, DEPTH)
    comp = write_run(tmp_path / "comp.h5", {"at_box": (X_BODY, lambda t, x: A_INC * np.cos(2 * math.pi / T * t - k * x))},
                     body=False, t_end=7.0)
    with pytest.raises(ValueError, match=r"does not cover the window 5\.5.-8\.8. s \(its record: 0\.00-7\.00 s\)"):
        analyse_body(run, comp)


def test_companion_case_is_the_flume_without_bodies():
    case = load_case(ROOT / "cases" / "floating_breakwater.toml")
    twin = case.companion()
    assert not twin.bodies and twin.resolution == case.resolution and twin.physics == case.physics
    assert twin.still_water_level == case.still_water_level
    at = [g for g in twin.gauges if g.name == "at_breakwater"]
    assert len(at) == 1 and at[0].x == case.bodies[0].x


@pytest.mark.parametrize("args,word", [
    (["run", str(ROOT / "cases" / "dam_break.toml"), "--companion"], "body"),
    (["analyse", str(ROOT / "cases" / "dam_break.toml")], "run_file"),
])
def test_cli_refuses_body_analysis_without_a_body(args, word, tmp_path):
    res = subprocess.run([sys.executable, "-m", "sphflume", *args, "-o", str(tmp_path / "x.h5")]
                         if args[0] == "run" else [sys.executable, "-m", "sphflume", *args],
                         capture_output=True, text=True)
    assert res.returncode == 2, res.stderr
    assert res.stderr.startswith("error: " + word) and "Traceback" not in res.stderr, res.stderr
    assert not (tmp_path / "x.h5").exists()


def test_phase_lag_and_transmission_against_the_companion(tmp_path):
    # heave A sin(wt) = A cos(wt - pi/2) under the incident a cos(wt - k x_b): it lags the
    # wave at the body by pi/2 - k x_b (wrapped); behind the body a transmitted wave of
    # 0.6 times the companion's there (any phase): K_t = 0.6. Exact harmonic records, so
    # the tolerances are the least-squares fit's round-off over whole periods or not.
    k, w = wavenumber(T, DEPTH), 2 * math.pi / T
    lee = lambda t, x: 0.6 * A_INC * np.cos(w * t - k * x + 1.1)
    free = lambda t, x: A_INC * np.cos(w * t - k * x)
    run = write_run(tmp_path / "run.h5", {"a": (1.45, standing), "b": (1.70, standing), "lee": (2.5, lee)})
    comp = write_run(tmp_path / "comp.h5", {"at_box": (X_BODY, free), "lee": (2.5, free)}, body=False)
    res = analyse_body(run, comp)
    want = math.degrees((math.pi / 2 - k * X_BODY + math.pi) % (2 * math.pi) - math.pi)
    assert res.phase_lag_deg == pytest.approx(want, abs=0.05)
    assert res.transmission == pytest.approx(0.6, rel=1e-3) and res.transmission_gauge == "lee"
    with h5py.File(run) as f:
        assert f["analysis/box"].attrs["transmission"] == pytest.approx(0.6, rel=1e-3)
