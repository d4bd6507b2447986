"""Wavemaker theory against independent values: the dispersion relation's
limits, the transfer functions' limits, and Dean & Dalrymple's forms."""
import math

import pytest

from sphflume.waves import (height_for_stroke, height_to_stroke, miche_limit, phase_speed,
                            stroke_for_height, wavelength, wavenumber)

G = 9.81


def test_dispersion_satisfied_to_machine_precision():
    for T, h in [(0.87, 1.17), (2.0, 0.3), (10.0, 5.0), (1.0, 100.0), (30.0, 0.5)]:
        k = wavenumber(T, h)
        w2 = (2 * math.pi / T) ** 2
        assert abs(G * k * math.tanh(k * h) - w2) <= 1e-14 * w2


def test_deep_and_shallow_limits():
    # deep: L = g T^2 / 2 pi (kh = 60, tanh = 1 to 1e-52)
    assert wavelength(1.0, 100.0) == pytest.approx(G / (2 * math.pi), rel=1e-15)
    # shallow: c -> sqrt(g h); at kh ~ 0.02 the relative error is (kh)^2/6 ~ 7e-5
    T, h = 60.0, 0.5
    assert phase_speed(T, h) == pytest.approx(math.sqrt(G * h), rel=1e-4)


def test_transfer_function_limits():
    # piston shallow: H/S -> kh (error O(kh^3)); piston deep -> 2; flap shallow -> kh/2
    kh = 1e-3
    assert height_to_stroke(kh, "piston") == pytest.approx(kh, rel=1e-5)
    assert height_to_stroke(kh, "flap") == pytest.approx(kh / 2, rel=1e-5)
    assert height_to_stroke(40.0, "piston") == pytest.approx(2.0, rel=1e-12)
    # flap deep: eq. 29 tends to 2 (kh - 1)/kh -> 2, approached slowly (the 1/kh term)
    for kh in (20.0, 40.0):
        assert height_to_stroke(kh, "flap") == pytest.approx(2 * (kh - 1) / kh, rel=1e-9)
    # a flap is always less efficient than a piston; the hinge offset sits between them
    for kh in (0.3, 1.0, 3.0):
        f, p, o = (height_to_stroke(kh, "flap"), height_to_stroke(kh, "piston"),
                   height_to_stroke(kh, "flap_offset", 1.0))
        assert f < o < p


def test_offset_flap_reduces_to_bed_hinged_and_to_piston():
    assert height_to_stroke(1.3, "flap_offset", 0.0) == pytest.approx(height_to_stroke(1.3, "flap"), rel=1e-14)
    # hinge infinitely far below: the flap moves like a piston
    assert height_to_stroke(1.3, "flap_offset", 1e9) == pytest.approx(height_to_stroke(1.3, "piston"), rel=1e-8)


def test_paper_case_and_round_trip():
    # h = 1.17 m, T = 0.87 s: deep water (kh = 6.2), H/S of eq. 29 = 1.68
    kh = wavenumber(0.87, 1.17) * 1.17
    assert 6.0 < kh < 6.4
    hs = height_to_stroke(kh, "flap")
    assert 1.6 < hs < 1.75
    S = stroke_for_height(0.05, 0.87, 1.17, "flap")
    assert height_for_stroke(S, 0.87, 1.17, "flap") == pytest.approx(0.05, rel=1e-14)
    assert 0.05 < miche_limit(0.87, 1.17)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_input_names_the_argument(bad):
    with pytest.raises(ValueError, match="period"):
        wavenumber(bad, 1.0)
    with pytest.raises(ValueError, match="paddle"):
        height_to_stroke(1.0, "plunger")


def test_group_speed_limits():
    # linear theory: c_g -> sqrt(g h) in shallow water (kh -> 0), -> c / 2 in deep water
    from sphflume.waves import group_speed, phase_speed
    assert group_speed(200.0, 0.1) == pytest.approx(math.sqrt(9.81 * 0.1), rel=1e-3)
    assert group_speed(0.8, 50.0) == pytest.approx(0.5 * phase_speed(0.8, 50.0), rel=1e-9)


@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_ramped_wave_train_settles_to_the_steady_solution(paddle):
    # Fourier synthesis of the ramped paddle's wave train against the closed-form steady
    # first-order wave (paddle_wave, an independent formula): once the train has settled the
    # two agree within 0.5% of H (the synthesis samples the paddle every T/64 and
    # interpolates in time: ~0.15% measured); the fastest linear waves travel at sqrt(gh),
    # so nothing reaches x before x / sqrt(gh) (bound 0.1% of H, the ramp's spectral tail).
    import numpy as np
    from sphflume.waves import paddle_wave, ramped_paddle_wave, steady_wave_time
    H, T, h, ramp = 0.03, 0.8, 0.15, 1.6
    L = wavelength(T, h)
    x = 3 * L
    t_steady = steady_wave_time(x, H, T, h, ramp, paddle)
    t = np.linspace(t_steady + 2 * T, t_steady + 8 * T, 1500)
    diff = ramped_paddle_wave(x, t, H, T, h, ramp, paddle) - paddle_wave(x, t, H, T, h, ramp)
    assert np.abs(diff).max() < 0.005 * H
    early = np.linspace(0.0, 0.9 * x / math.sqrt(G * h), 400)
    assert np.abs(ramped_paddle_wave(x, early, H, T, h, ramp, paddle)).max() < 1e-3 * H


def test_steady_wave_time_grows_with_distance_past_the_group_arrival():
    # the front disperses: the train settles later than its group-speed arrival, the more so
    # the farther it has run
    from sphflume.waves import group_speed, steady_wave_time
    H, T, h, ramp = 0.03, 0.8, 0.15, 1.6
    L = wavelength(T, h)
    lag = [steady_wave_time(n * L, H, T, h, ramp) - (ramp + n * L / group_speed(T, h)) for n in (1, 2, 4)]
    assert 0 < lag[0] < lag[1] < lag[2]
