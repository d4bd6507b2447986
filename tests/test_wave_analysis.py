"""The wave-record analysis on synthetic records with known answers."""
import math

import numpy as np
import pytest

from sphflume.wave_analysis import harmonic_fit, harmonics, reflection_two_gauges, zero_crossing_stats


def test_zero_crossing_height_and_period():
    t = np.arange(0, 20, 0.005)
    eta = 0.02 * np.cos(2 * math.pi * t / 1.3 + 0.4) + 0.003  # offset removed by the method
    s = zero_crossing_stats(t, eta)
    # sampling at 0.005 s: the crest is found to (pi dt / T)^2 / 2 ~ 7e-5 relative
    assert s.height == pytest.approx(0.04, rel=1e-3)
    assert s.period == pytest.approx(1.3, rel=1e-6)
    assert s.count >= 13


def test_harmonic_fit_recovers_amplitude_and_phase():
    t = np.linspace(0, 10, 2001)
    eta = 0.015 * np.cos(2 * math.pi * t / 0.9 + 1.1)
    A = harmonic_fit(t, eta, 0.9)
    assert abs(A) == pytest.approx(0.015, rel=1e-3) and np.angle(A) == pytest.approx(1.1, abs=1e-3)


@pytest.mark.parametrize("kr", [0.0, 0.1, 0.5])
def test_goda_suzuki_separates_incident_and_reflected(kr):
    T, k, dx = 1.0, 2 * math.pi / 1.3, 0.2
    w = 2 * math.pi / T
    t = np.linspace(0, 12, 2401)

    def eta(x):
        return 0.02 * np.cos(w * t - k * x) + kr * 0.02 * np.cos(w * t + k * x + 0.7)

    a_i, a_r, K = reflection_two_gauges(t, eta(1.3), eta(1.3 + dx), dx, k, T)
    assert a_i == pytest.approx(0.02, rel=1e-3)
    assert K == pytest.approx(kr, abs=1e-3)


def test_two_gauge_spacing_checked():
    with pytest.raises(ValueError, match="spacing"):
        reflection_two_gauges(np.arange(10.0), np.zeros(10), np.zeros(10), 0.65, 2 * math.pi / 1.3, 1.0)


def _numpy_surface_elevation(x, z, vol, xg, h, kernel_id, swl, dz):
    """Independent (numpy) version of the gauge: last upward crossing of phi = 1/2."""
    from sphflume import _core
    near = np.abs(x - xg) < 2.0 * h
    xs, zs, vs = x[near], z[near], vol[near]
    line = np.arange(zs.min() - 2 * h, zs.max() + 2 * h + dz, dz)
    r = np.hypot(xs[None, :] - xg, zs[None, :] - line[:, None]).ravel()
    w, _ = _core.sph_kernel(kernel_id, h, np.ascontiguousarray(r))
    phi = (w.reshape(line.size, xs.size) * vs[None, :]).sum(axis=1)
    i = np.nonzero(phi >= 0.5)[0][-1]
    return line[i] + (phi[i] - 0.5) / (phi[i] - phi[i + 1]) * dz - swl


@pytest.mark.parametrize("kernel_id", [1, 2, 3])
@pytest.mark.parametrize("level", [0.3, 0.2937])
def test_gauge_on_a_flat_lattice(kernel_id, level):
    # Water of a square lattice up to `level`: the fluid fraction falls through 1/2
    # at the lattice's edge (a half-plane of particles has phi = 1/2 on its edge),
    # so eta is 0 to within a tenth of dx; and the core's gauge equals the numpy one
    # to round-off (1e-12 m).
    from sphflume.gauges import surface_elevation
    dx = 0.01
    h = 1.2 * np.sqrt(2) * dx
    n = int(round(level / dx))
    X, Z = np.meshgrid((np.arange(60) + 0.5) * dx, (np.arange(n) + 0.5) * dx)
    top = n * dx
    x, z, vol = X.ravel(), Z.ravel(), np.full(X.size, dx * dx)
    eta = surface_elevation(x, z, vol, 0.3, h, kernel_id, top, dx / 5)
    assert abs(eta) < 0.1 * dx
    assert eta == pytest.approx(_numpy_surface_elevation(x, z, vol, 0.3, h, kernel_id, top, dx / 5), abs=1e-12)


def test_spatial_split_recovers_bound_free_and_reflected_waves():
    # gauges every L/4 over 0.5-3 L, as the second-order benchmark; records synthesised from
    # known waves (first harmonic incident + reflected, second harmonic bound + free), sampled
    # in time and analysed by `harmonics` first: the split returns them to round-off
    from sphflume.wave_analysis import second_order_split
    from sphflume import waves
    depth, period = 0.25, 1.376
    k1, k2 = waves.wavenumber(period, depth), waves.wavenumber(period / 2, depth)
    L = 2 * np.pi / k1
    xs = np.array([q * L / 4 for q in range(2, 13)])
    inc, ref, bound, free = 0.023 * np.exp(0.3j), 0.0033 * np.exp(-1.1j), 0.0038 * np.exp(0.6j), 0.0021 * np.exp(2.0j)
    t = np.arange(0.0, 6 * period, period / 50)
    w = 2 * np.pi / period
    first, second = [], []
    for x in xs:
        a1 = inc * np.exp(-1j * k1 * x) + ref * np.exp(1j * k1 * x)
        a2 = bound * np.exp(-2j * k1 * x) + free * np.exp(-1j * k2 * x)
        eta = np.real(a1 * np.exp(1j * w * t) + a2 * np.exp(2j * w * t)) + 0.004
        h1, h2 = harmonics(t, eta, period, 2)
        first.append(h1)
        second.append(h2)
    s = second_order_split(xs, np.array(first), np.array(second), period, depth)
    for got, want in ((s.incident, inc), (s.reflected, ref), (s.bound, bound), (s.free, free)):
        assert abs(got - want) < 1e-9
    assert s.residual_first < 1e-9 and s.residual_second < 1e-9


def test_spatial_split_refuses_gauges_that_cannot_separate_the_waves():
    from sphflume.wave_analysis import spatial_components
    k = 3.0
    with pytest.raises(ValueError, match="do not separate"):
        spatial_components(np.array([0.0, 2 * np.pi / k, 4 * np.pi / k]), np.ones(3, complex), [k, -k])
    with pytest.raises(ValueError, match="cannot separate"):
        spatial_components(np.array([0.0]), np.ones(1, complex), [k, -k])


@pytest.mark.parametrize("paddle,period,depth", [("flap", 0.87, 1.16), ("piston", 0.8, 0.15)])
def test_paddle_face_fit_finds_a_shifted_face(paddle, period, depth):
    """A synthetic field: linear theory of a paddle whose face is 30 mm ahead of the
    nominal one, scaled by 0.97 and with 1% noise. The fit finds the grid offset nearest
    30 mm and the scale within the noise."""
    from sphflume.wave_analysis import paddle_face_fit
    from sphflume.waves import paddle_surface_transfer
    rng = np.random.default_rng(7)
    u = 0.1   # m/s, the paddle's velocity amplitude
    x = np.arange(0.04, 1.2, 0.05)
    a = 0.97 * u * paddle_surface_transfer(x - 0.03, period, depth, paddle)
    a = a + 0.01 * np.abs(a).mean() * (rng.standard_normal(x.size) + 1j * rng.standard_normal(x.size))
    fit = paddle_face_fit(x, a, period, depth, paddle, u, np.arange(-0.02, 0.0351, 0.005))
    assert fit.offset == pytest.approx(0.03, abs=1e-12)
    assert fit.scale == pytest.approx(0.97, abs=0.01)
    # the unshifted fit takes it for a phase lead (a face nearer the gauges: the wave
    # arrives early); for the flap, whose near field is strong, a lead fits worse than
    # the noise; for the piston's weak near field the two are close
    assert fit.misfit < 0.02 and fit.misfit <= fit.misfit_unshifted
    assert (fit.misfit_unshifted > 0.02) == (paddle == "flap")
    assert fit.lead_unshifted > 0
