"""Box geometry on plain numbers (width, height, corner radius, mass): the rounded
rectangle's signed distance, its area samples and the Archimedes draft. Used by the case
validator and the scene builder alike, so neither imports the other for it."""
from __future__ import annotations

import numpy as np


def box_distance(x: np.ndarray, z: np.ndarray, width: float, height: float, corner_radius: float,
                 inset: float = 0.0) -> np.ndarray:
    """Signed distance (positive outside) from points (x, z), relative to the box centre
    in the body frame, to the rounded rectangle shrunk by inset."""
    a, c = 0.5 * width - inset, 0.5 * height - inset
    r = max(corner_radius - inset, 0.0)
    qx, qz = np.abs(x) - (a - r), np.abs(z) - (c - r)
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qz, 0.0))
    return outside + np.minimum(np.maximum(qx, qz), 0.0) - r


def box_samples(width: float, height: float, corner_radius: float,
                n: int = 600) -> tuple[np.ndarray, np.ndarray, float]:
    """Midpoint samples (body frame) of the box's area and the area of one, for its moments."""
    xs = (np.arange(n) + 0.5) / n * width - 0.5 * width
    zs = (np.arange(n) + 0.5) / n * height - 0.5 * height
    X, Z = np.meshgrid(xs, zs)
    inside = box_distance(X, Z, width, height, corner_radius) <= 0.0
    return X[inside], Z[inside], width * height / n ** 2


def archimedes_draft(width: float, height: float, corner_radius: float, mass: float, rho0: float) -> float:
    """Draft at which the displaced water weighs what the box does (upright); the box's
    height if it sinks (the validator reports that)."""
    X, Z, dA = box_samples(width, height, corner_radius)
    depth = np.sort(Z + 0.5 * height)          # height of each area sample above the bottom
    need = mass / rho0 / dA                    # samples to submerge
    if need >= depth.size:
        return height
    return float(depth[int(need)])
