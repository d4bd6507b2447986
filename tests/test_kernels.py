"""Kernel tests in the style of SPlisHSPlasH's: normalisation and zero gradient
sums on a lattice, the continuous integral, and W' against finite differences."""
import numpy as np
import pytest

from sphflume import _core
from sphflume.layout import KERNELS

DX = 0.02
H = 0.92 * np.sqrt(2.0) * DX  # the default coef_h


def lattice_offsets(n=6):
    i = np.arange(-n, n + 1)
    X, Z = np.meshgrid(i * DX, i * DX)
    return X.ravel(), Z.ravel()


@pytest.mark.parametrize("kernel", list(KERNELS))
@pytest.mark.parametrize("coef_h", [0.92, 1.0, 1.2])
def test_lattice_partition_of_unity(kernel, coef_h):
    # sum_b (m_b/rho_b) W_ab = dx^2 sum_b W_ab for an interior particle: within 1% (the issue's
    # figure) for h >= 1.41 dx. At the SPHysics default h = 1.30 dx (coef_h = 0.92) the Wendland
    # lattice sum is 1.0104, a property of the kernel at that h/dx, so there the bound is 1.5%.
    # The compact Gaussian (exp(-q^2) - e^-4 (5 - q^2)) is normalised to int W = 1 as well.
    h = coef_h * np.sqrt(2.0) * DX
    x, z = lattice_offsets()
    w, _ = _core.sph_kernel(KERNELS[kernel], h, np.hypot(x, z))
    total = DX * DX * w.sum()
    tol = 0.015 if (kernel == "wendland" and coef_h < 1.0) else 0.01
    # The quadratic (SPHysics's kernel 2, offered for its cases) has a cusp at q = 0: its
    # self term is not smoothed by the lattice, so the sum is 1.050 / 1.042 / 1.021 at
    # h = 1.30 / 1.41 / 1.70 dx (a property of the kernel; the continuous integral is 1
    # below). Bound 6%.
    if kernel == "quadratic":
        tol = 0.06
    assert abs(total - 1.0) < tol, total


@pytest.mark.parametrize("kernel", list(KERNELS))
def test_lattice_gradient_sums_to_zero(kernel):
    # sum_b V_b grad_a W_ab = sum V F r_ab: zero by symmetry; compare with the size of one term.
    x, z = lattice_offsets()
    _, f = _core.sph_kernel(KERNELS[kernel], H, np.hypot(x, z))
    gx, gz = DX * DX * np.sum(f * -x), DX * DX * np.sum(f * -z)
    one_term = DX * DX * np.max(np.abs(f * np.hypot(x, z)))
    assert abs(gx) < 1e-12 * one_term * len(x) and abs(gz) < 1e-12 * one_term * len(x)


@pytest.mark.parametrize("kernel", list(KERNELS))
@pytest.mark.parametrize("coef_h", [1.0, 1.2, 1.4])
def test_lattice_first_moment(kernel, coef_h):
    # sum_b V_b x_ab dW/dx = -1 makes the SPH gradient of a linear field exact (pressure
    # gradients of the right size). Its continuum value is exactly -1 for a kernel that
    # vanishes at its support's edge; the lattice sum departs from it by a few tenths of a
    # percent to 1.6% (cubic at h = 1.41 dx) for h = 1.41-1.98 dx: bound 2% for all three.
    # (Below, at h = 1.3 dx, Wendland's own lattice sum is -0.974.) The Gaussian merely cut
    # at q = 2 would give -0.93 here whatever h: its jump at the edge is the missing term.
    h = coef_h * np.sqrt(2.0) * DX
    x, z = lattice_offsets(8)
    _, f = _core.sph_kernel(KERNELS[kernel], h, np.hypot(x, z))
    m = DX * DX * np.sum(f * x * x)
    # the quadratic's cusp (f ~ 1/q at q -> 0) makes its nearest neighbours weigh more:
    # -0.971 / -1.002 / -0.990 at h = 1.41 / 1.70 / 1.98 dx, bound 3.5%
    tol = 0.035 if kernel == "quadratic" else 0.02
    assert abs(m + 1.0) < tol, f"{kernel}, h = {h / DX:.2f} dx: first moment {m:.4f}"


# Issue 12 item 3 asks for an exact-within-2% gradient at every h >= 1.2 dx. The analytic
# normalisation (alpha_D / h^2 from int W = 1) misses it below 1.41 dx, a property of the
# lattice sums at small h/dx (python -m benchmarks.smoothing_length --moments): Wendland -0.964 /
# -0.967 / -0.974 at h = 1.20 / 1.25 / 1.30 dx, the Gaussian -1.023 at 1.30 dx. The default
# physics.kernel_gradient = "lattice" divides the gradient by that sum's size at the case's h/dx
# (python/sphflume/kernels.py). Both are checked through the compiled loops below.
# (lattice first moment, measured error of the loops' gradient below, RESULTS session 26)
ANALYTIC_MISSES = {("wendland", 1.2): (-0.964, "-3.66%"), ("wendland", 1.25): (-0.967, "-3.39%"),
                   ("wendland", 1.3): (-0.974, "-2.65%"), ("gaussian", 1.3): (-1.023, "+2.26%")}


def test_gradient_scale_is_the_brute_force_lattice_sum():
    # kernels.lattice_first_moment (compiled kernel) against the docs/equations.md formulas of
    # tests/sph_reference.py summed over a wider lattice: agreement to 1e-12 (round-off)
    from sph_reference import kernel as reference_kernel
    from sphflume.kernels import gradient_scale, lattice_first_moment
    i = np.arange(-12, 13) * DX
    x, z = np.meshgrid(i, i)
    for name in ("gaussian", "cubic", "wendland", "quadratic"):
        for h_over_dx in (1.2, 1.3, 1.7, 1.98):
            h = h_over_dx * DX
            _, f = reference_kernel(name, np.hypot(x, z) / h, h)
            want = DX * DX * np.sum(f * x * x)
            assert abs(lattice_first_moment(name, h, DX) - want) < 1e-12
            assert gradient_scale(name, h, DX) == pytest.approx(-1.0 / want, rel=1e-12)
            assert gradient_scale(name, h, DX, "analytic") == 1.0


@pytest.mark.parametrize("normalisation", ["lattice", "analytic"])
@pytest.mark.parametrize("kernel", ["gaussian", "cubic", "wendland"])
@pytest.mark.parametrize("h_over_dx", [1.2, 1.25, 1.3, 1.35, 1.41, 1.7, 1.98])
def test_loop_pressure_gradient_of_a_linear_field(kernel, h_over_dx, normalisation, request):
    # A block of water on the start lattice with p = p0 + G x (tiny G, so rho is constant to
    # 1e-8): the loops' pressure term -sum m (p_a/rho_a^2 + p_b/rho_b^2) grad W gives
    # -(G / rho) |M| at every particle 2h clear of the block's edges, M the lattice first
    # moment. Bound 2% of -G/rho (the issue's). Measured with "lattice" (RESULTS session 26):
    # -0.044% at every h for Wendland and the Gaussian (not the kernel: the symmetric form's own
    # term of order p0 / (rho0 c0^2), proportional to p0 and 5e-6 at p0 = 0), +0.11% to +0.46% for the cubic spline,
    # whose tensile term adds 0.01 (p_a + p_b) (W/W(dx))^4 grad W / rho^2; with "analytic" up to
    # -3.66% (Wendland, 1.2 dx) and +2.26% (Gaussian, 1.3 dx).
    if normalisation == "analytic" and (kernel, h_over_dx) in ANALYTIC_MISSES:
        moment, error = ANALYTIC_MISSES[(kernel, h_over_dx)]
        request.applymarker(pytest.mark.xfail(strict=True, reason=f"{kernel}, h = {h_over_dx} dx, analytic: lattice "
                                              f"first moment {moment}, pressure gradient off by {error} (bound 2%)"))
    from sphflume import layout as L
    from sphflume.core import Simulation
    from sphflume.scene import build_scene
    from conftest import make_case
    case = make_case(tank={"length": 1.0, "height": 1.0},
                     water=[{"x": 0.3, "z": 0.3, "width": 0.4, "height": 0.4}],
                     resolution={"dx": DX, "coef_h": h_over_dx / np.sqrt(2.0)},
                     physics={"kernel": kernel, "kernel_gradient": normalisation})
    sim = Simulation(build_scene(case))
    rho0, gamma, c0 = case.physics.rho0, case.physics.gamma, case.c0
    b = c0 * c0 * rho0 / gamma
    p0, grad = 100.0, 10.0
    x = sim.fluid[:, L.FX]
    sim.fluid[:, L.FRHO] = rho0 * (1.0 + (p0 + grad * (x - 0.5)) / b) ** (1.0 / gamma)
    state = sim.fluid_state()
    got = sim.rates(xsph=False)["ax"]
    reach = 2.0 * case.h + 1e-9
    inner = ((state[:, L.FX] > 0.3 + reach) & (state[:, L.FX] < 0.7 - reach)
             & (state[:, L.FZ] > 0.3 + reach) & (state[:, L.FZ] < 0.7 - reach))
    assert inner.sum() >= 25
    want = -grad / state[inner, L.FRHO]
    worst = np.max(np.abs(got[inner] / want - 1.0))
    assert worst < 0.02, f"{kernel}, h = {h_over_dx} dx, {normalisation}: pressure gradient off by {worst:.2%}"


def test_gaussian_vanishes_smoothly_at_the_edge():
    # the compact Gaussian: W and dW/dr both -> 0 as q -> 2 (no jump for a neighbour
    # crossing the support), and it stays within 5 e^-4 of exp(-q^2) times alpha_D
    h = 1.0
    q = np.array([0.0, 1.0, 1.999999, 2.0])
    w, f = _core.sph_kernel(KERNELS["gaussian"], h, q * h)
    alpha = 1.0 / (np.pi * (1.0 - 13.0 * np.exp(-4.0)))
    assert abs(w[2]) < 1e-5 * w[0] and abs(f[2]) < 1e-5 * abs(f[1])
    assert np.all(np.abs(w[:3] / alpha - np.exp(-q[:3] ** 2)) <= 5 * np.exp(-4.0) + 1e-12)


@pytest.mark.parametrize("kernel", list(KERNELS))
def test_continuous_integral_is_one(kernel):
    # int W dA = 2 pi int_0^2h W(r) r dr by the midpoint rule with 20000 points: error ~1e-8
    n = 20000
    r = (np.arange(n) + 0.5) * (2 * H / n)
    w, _ = _core.sph_kernel(KERNELS[kernel], H, r)
    assert abs(2 * np.pi * np.sum(w * r) * (2 * H / n) - 1.0) < 1e-6


@pytest.mark.parametrize("kernel", list(KERNELS))
def test_gradient_matches_finite_difference(kernel):
    # F = W'(r)/r; central differences with step 1e-7 h are good to ~1e-6 relative
    r = np.linspace(0.05, 1.95, 39) * H
    eps = 1e-7 * H
    wp, _ = _core.sph_kernel(KERNELS[kernel], H, r + eps)
    wm, _ = _core.sph_kernel(KERNELS[kernel], H, r - eps)
    _, f = _core.sph_kernel(KERNELS[kernel], H, r)
    fd = (wp - wm) / (2 * eps) / r
    scale = np.abs(fd).max()
    np.testing.assert_allclose(f, fd, atol=1e-5 * scale)


@pytest.mark.parametrize("kernel", list(KERNELS))
def test_compact_support(kernel):
    w, f = _core.sph_kernel(KERNELS[kernel], H, np.array([2.0 * H, 2.5 * H, 10 * H]))
    assert np.all(w == 0) and np.all(f == 0)
