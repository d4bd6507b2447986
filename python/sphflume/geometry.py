"""Box geometry on plain numbers (width, height, corner radius, mass): the rounded
rectangle's signed distance, its area samples, the Archimedes draft, moments of inertia
and the roll hydrostatics. Used by the case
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


def uniform_inertia(width: float, height: float, corner_radius: float, mass: float,
                    about: tuple[float, float] = (0.0, 0.0)) -> float:
    """Moment of inertia [kg m^2/m] of the box at uniform density about the point `about`
    (body frame, relative to the centre): mass / area * integral of r^2 dA."""
    X, Z, dA = box_samples(width, height, corner_radius)
    return mass / X.size * float(np.sum((X - about[0]) ** 2 + (Z - about[1]) ** 2))


def farthest_extent(width: float, height: float, corner_radius: float, about: tuple[float, float]) -> float:
    """Largest distance from `about` to a point of the box: a mass m inside the box can
    have at most m times its square as moment of inertia about that point."""
    a, c, r = 0.5 * width, 0.5 * height, corner_radius
    # the farthest point of a rounded rectangle lies on a corner arc, along the ray from the arc's centre
    return max(float(np.hypot(sx * (a - r) - about[0], sz * (c - r) - about[1])) + r
               for sx in (-1, 1) for sz in (-1, 1))


def roll_hydrostatics(width: float, height: float, corner_radius: float, mass: float, rho0: float,
                      centre_of_mass_z: float = 0.0) -> tuple[float, float]:
    """(GM [m], restoring moment per radian C = m g GM / g [kg m]) of the upright box floating
    at its Archimedes draft: GM = KB + BM - KG, with KB the submerged area's centroid above
    the keel, BM = B_wl^3 / 12 / A_sub (the waterplane's second moment over the displaced
    area, per metre of span) and KG the centre of mass above the keel (centre_of_mass_z is
    its offset from the geometric centre). Multiply C by g for N m/rad; the undamped roll
    period without added inertia is 2 pi sqrt(I / (g C))."""
    X, Z, dA = box_samples(width, height, corner_radius)
    draft = archimedes_draft(width, height, corner_radius, mass, rho0)
    zk = Z + 0.5 * height                      # height above the keel
    wet = zk < draft
    area = wet.sum() * dA
    kb = float(zk[wet].mean())
    if draft < corner_radius or draft > height - corner_radius:   # the waterplane is then narrower
        raise ValueError("roll_hydrostatics: the waterline cuts a rounded corner")
    bm = width ** 3 / 12.0 / area
    kg = 0.5 * height + centre_of_mass_z
    gm = kb + bm - kg
    return float(gm), float(mass * gm)


def hydrostatic_load(width: float, height: float, corner_radius: float, centre: tuple[float, float],
                     theta: float, about: tuple[float, float], swl: float, rho0: float,
                     gravity: float) -> tuple[float, float]:
    """(vertical force, moment about `about`, anticlockwise) [N/m, N m/m] of still water
    up to z = swl on the box whose geometric centre is at `centre` (world) turned by
    theta [rad]: the buoyancy rho g A_sub acting up through the submerged area's centroid."""
    X, Z, dA = box_samples(width, height, corner_radius)
    c, s = np.cos(theta), np.sin(theta)
    x, z = centre[0] + c * X - s * Z, centre[1] + s * X + c * Z
    wet = z < swl
    fz = rho0 * gravity * wet.sum() * dA
    return float(fz), float(fz * (x[wet].mean() - about[0]))


# ---------------------------------------------------------------- polygons (obstacles)
def polygon_signed_area(points: np.ndarray) -> float:
    """Shoelace area of the closed polygon through points (n x 2): > 0 counter-clockwise."""
    x, z = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z))


def polygon_contains(x: np.ndarray, z: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (x, z) strictly inside the closed polygon (even-odd rule; a point on an edge
    may fall either way, which the callers' clearances absorb)."""
    x, z = np.asarray(x, float), np.asarray(z, float)
    inside = np.zeros(np.broadcast(x, z).shape, bool)
    a, b = points, np.roll(points, -1, axis=0)
    for (xa, za), (xb, zb) in zip(a, b):
        crosses = (za > z) != (zb > z)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = xa + (z - za) * (xb - xa) / (zb - za)
        inside ^= crosses & (x < xc)
    return inside


def segments_distance(x: np.ndarray, z: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points (x, z) to the nearest of the segments a[k] -> b[k] (k x 2 each)."""
    x, z = np.asarray(x, float), np.asarray(z, float)
    best = np.full(np.broadcast(x, z).shape, np.inf)
    for (xa, za), (xb, zb) in zip(a, b):
        ex, ez = xb - xa, zb - za
        s = np.clip(((x - xa) * ex + (z - za) * ez) / max(ex * ex + ez * ez, 1e-300), 0.0, 1.0)
        best = np.minimum(best, np.hypot(x - xa - s * ex, z - za - s * ez))
    return best


def polygon_self_intersection(points: np.ndarray) -> tuple[int, int] | None:
    """The first pair of non-adjacent edges (i, j) of the closed polygon that touch or
    cross, else None (edge k runs from point k to point k + 1)."""
    n = len(points)

    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    def on_segment(p, q, r):
        return min(p[0], q[0]) - 1e-12 <= r[0] <= max(p[0], q[0]) + 1e-12 and \
            min(p[1], q[1]) - 1e-12 <= r[1] <= max(p[1], q[1]) + 1e-12

    for i in range(n):
        p1, p2 = points[i], points[(i + 1) % n]
        for j in range(i + 1, n):
            if j == i or (j + 1) % n == i or (i + 1) % n == j:
                continue     # adjacent edges share a point
            q1, q2 = points[j], points[(j + 1) % n]
            d1, d2, d3, d4 = orient(q1, q2, p1), orient(q1, q2, p2), orient(p1, p2, q1), orient(p1, p2, q2)
            if ((d1 > 0) != (d2 > 0) and (d3 > 0) != (d4 > 0) and d1 * d2 != 0 and d3 * d4 != 0) or \
                    (d1 == 0 and on_segment(q1, q2, p1)) or (d2 == 0 and on_segment(q1, q2, p2)) or \
                    (d3 == 0 and on_segment(p1, p2, q1)) or (d4 == 0 and on_segment(p1, p2, q2)):
                return i, j
    return None
