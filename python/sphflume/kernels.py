"""Facts about the smoothing kernels measured on the square start lattice, at set-up.

The SPH gradient of a linear field is exact when the kernel's first moment
M = sum_b V_b x_ab dW/dx_a is -1. Its continuum value is -1 for every kernel here,
but the sum over the lattice departs from it, most at small h/dx (Wendland -0.964 at
h = 1.20 dx, the Gaussian -1.023 at 1.30 dx). `physics.kernel_gradient = "lattice"`
(the default) divides every kernel gradient by |M| at the case's h and dx, so that the
pressure gradient is exact on the start lattice (docs/equations.md, "Kernels").
"""
from __future__ import annotations

import math

import numpy as np

from . import layout as L
from ._core import sph_kernel


def lattice_first_moment(kernel: str, h: float, dx: float) -> float:
    """sum_b dx^2 x_ab^2 F(r_ab) over a square lattice of spacing dx (F = W'(r)/r, the
    analytic normalisation): -1 for an exact gradient of a linear field."""
    n = int(math.ceil(2.0 * h / dx)) + 1
    i = np.arange(-n, n + 1, dtype=float) * dx
    x, z = np.meshgrid(i, i)
    _, f = sph_kernel(L.KERNELS[kernel], h, np.ascontiguousarray(np.hypot(x, z).ravel()))
    return float(dx * dx * np.sum(f * x.ravel() ** 2))


def gradient_scale(kernel: str, h: float, dx: float, normalisation: str = "lattice") -> float:
    """The factor every kernel gradient is multiplied by: 1 / |lattice first moment| for
    "lattice", 1 for "analytic" (alpha_D / h^2 from int W = 1 alone)."""
    if normalisation == "analytic":
        return 1.0
    return -1.0 / lattice_first_moment(kernel, h, dx)
