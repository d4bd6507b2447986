"""Wave gauges: the free-surface elevation at a fixed x from the particles.

eta is where the kernel-interpolated fluid fraction phi(z) = sum_b V_b W(r - r_b)
along a vertical line through the gauge crosses 1/2 for the last time going up
(linearly interpolated), minus the still-water level. Unlike the top particle,
this does not jump with single splashing particles or with the lattice.
The computation is in the Fortran core (fortran/diagnostics.f90), shared with
the standalone program so that both write the same gauge records."""
from __future__ import annotations

import numpy as np

from . import _core


def surface_elevation(x: np.ndarray, z: np.ndarray, volume: np.ndarray, x_gauge: float, h: float,
                      kernel_id: int, swl: float, dz: float) -> float:
    as_f8 = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
    return float(_core.sph_surface_elevation(as_f8(x), as_f8(z), as_f8(volume), float(x_gauge), float(h),
                                             int(kernel_id), float(swl), float(dz)))
