"""The wave gauge (fortran/diagnostics.f90) against a brute-force numpy version of
its definition: the last up-crossing of 1/2 by the fluid fraction
phi(z) = sum_b V_b W(|r - r_b|) sampled every dz on the vertical line x = xg."""
import numpy as np
import pytest

from sphflume import layout as L
from sphflume._core import sph_kernel
from sphflume.gauges import surface_elevation


def brute_force_eta(x, z, vol, xg, h, kernel, swl, dz):
    near = np.abs(x - xg) < 2 * h
    x, z, vol = x[near], z[near], vol[near]
    line = np.arange(z.min() - 2 * h, z.max() + 2 * h + dz, dz)
    r = np.hypot(x[None, :] - xg, z[None, :] - line[:, None]).ravel()
    w = sph_kernel(kernel, h, r)[0].reshape(line.size, x.size)
    phi = (w * vol[None, :]).sum(axis=1)
    last = np.nonzero(phi >= 0.5)[0].max()
    if last + 1 == line.size:
        return line[last] - swl
    return line[last] + (phi[last] - 0.5) / (phi[last] - phi[last + 1]) * dz - swl


@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland"])
def test_gauge_matches_brute_force_on_a_wavy_disordered_surface(kernel):
    rng = np.random.default_rng(3)
    dx, h = 0.01, 1.7 * 0.01
    X, Z = np.meshgrid((np.arange(60) + 0.5) * dx, (np.arange(30) + 0.5) * dx)
    X, Z = X.ravel(), Z.ravel()
    keep = Z < 0.3 + 0.03 * np.sin(2 * np.pi * X / 0.4)   # a wavy top
    x = X[keep] + rng.uniform(-0.2, 0.2, keep.sum()) * dx
    z = Z[keep] + rng.uniform(-0.2, 0.2, keep.sum()) * dx
    vol = dx * dx * rng.uniform(0.97, 1.03, x.size)
    x = np.r_[x, 0.3]                                     # one splash particle above the column
    z = np.r_[z, 0.42]
    vol = np.r_[vol, dx * dx]
    for xg in (0.1, 0.3, 0.45):
        kid = L.KERNELS[kernel]
        got = surface_elevation(x, z, vol, xg, h, kid, 0.3, dx / 5)
        want = brute_force_eta(x, z, vol, xg, h, kid, 0.3, dx / 5)
        # the same sums in the same order: equal to rounding
        assert got == pytest.approx(want, abs=1e-12), (kernel, xg)


def test_gauge_on_a_flat_lattice_reads_its_top():
    # a still lattice of 20 rows reads its top (20 dx) within 0.02 dx, away from its ends
    dx, h = 0.01, 1.7 * 0.01
    X, Z = np.meshgrid((np.arange(40) + 0.5) * dx, (np.arange(20) + 0.5) * dx)
    eta = surface_elevation(X.ravel(), Z.ravel(), np.full(X.size, dx * dx), 0.2, h, L.KERNELS["wendland"],
                            0.2, dx / 5)
    assert abs(eta) < 0.02 * dx, eta / dx
