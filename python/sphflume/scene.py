"""Geometry to particles: tank walls, water blocks on a square lattice with a
hydrostatic initial density, and the flat parameter arrays for the core.

Conventions: the tank's inner faces are x = 0, x = tank.length and z = 0.
Fluid particles sit at cell centres, (i + 1/2) dx. DBC wall particles continue
that lattice outwards in `layers` rows. Repulsive wall particles form one row
at spacing `boundary.spacing * dx`, with normals pointing into the water, also
dx/2 outside the faces: the first fluid row then starts at psi = dx from the
wall line, where the Monaghan-Kos force about balances the pressure of the
kernel-truncated rows next to it. (At psi = dx/2 the wall pushes the first two
rows up at ~30 g and the column bounces.)
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import geometry
from . import layout as L
from ._core import sph_density_for_pressure
from .case import Body, Case, lattice_count


@dataclass
class Scene:
    fluid: np.ndarray          # (nf, 5) Fortran order: x z u w rho
    boundary: np.ndarray       # (nb, 10) Fortran order: x z u w rho nx nz tx tz db
    boundary_kind: np.ndarray  # (nb,) int8, KIND_* of each boundary particle
    rp: np.ndarray             # real parameters
    ip: np.ndarray             # integer parameters
    bodies: np.ndarray = None  # (nbody, N_BODY_COLS) Fortran order, one row per floating body
    body_names: tuple[str, ...] = ()

    def __post_init__(self):
        if self.bodies is None:
            self.bodies = np.zeros((0, L.N_BODY_COLS), order="F")

    @property
    def n_fluid(self) -> int:
        return self.fluid.shape[0]

    @property
    def n_boundary(self) -> int:
        return self.boundary.shape[0]


def lattice_block(x0: float, z0: float, width: float, height: float, dx: float) -> tuple[np.ndarray, np.ndarray]:
    nx, nz = lattice_count(width, dx), lattice_count(height, dx)
    xs = x0 + (np.arange(nx) + 0.5) * dx
    zs = z0 + (np.arange(nz) + 0.5) * dx
    X, Z = np.meshgrid(xs, zs, indexing="xy")
    return X.ravel(), Z.ravel()


def hydrostatic_density(case: Case, depth_below_surface: np.ndarray) -> np.ndarray:
    ph = case.physics
    p = ph.rho0 * ph.gravity * np.maximum(depth_below_surface, 0.0)
    return sph_density_for_pressure(np.ascontiguousarray(p, dtype=np.float64), ph.rho0, case.c0, ph.gamma)


def _water_pressure_depth(case: Case, x: np.ndarray, z: np.ndarray, reach: float) -> np.ndarray:
    """Depth below the top of the water block over (or beside) each point, 0 where
    no water is near: boundary particles start at the pressure of the water they
    hold, and dry walls at rho0."""
    depth = np.zeros_like(x)
    dx = case.resolution.dx
    for b in case.water:
        top = b.filled_top(dx)
        near = (x >= b.x - reach) & (x <= b.x + b.width + reach) & (z <= top)
        depth = np.where(near, np.maximum(depth, top - z), depth)
    return depth


def _floor_behind_paddle(case: Case) -> int:
    """Extra floor columns behind a paddle, so that it never uncovers the bed."""
    if case.wavemaker.type == "none":
        return 0
    # an absorbing paddle may add up to a full stroke of correction (fortran/stepper.f90);
    # a second-order one its second harmonic
    reach = 1.5 * case.paddle_stroke if case.wavemaker.absorbing else case.paddle_excursion
    return int(np.ceil(reach / case.resolution.dx)) + 1


def tank_dbc(case: Case, ghost_rows: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """DBC wall particles and, for each, whether it belongs to the left wall (the paddle).
    "lattice": `layers` rows at spacing dx, continuing the fluid lattice. "staggered"
    (SPHysics 2D's box): two rows dx/2 apart, dx/2 and dx outside the face, the outer
    one shifted by dx/2 along the wall (twice the wall particles per unit area).
    ghost_rows > 0: that many lattice rows instead (the pressure ghosts of repulsive walls)."""
    dx = case.resolution.dx
    Lx, Hz = case.tank.length, case.tank.height
    nx = int(round(Lx / dx))
    extra = _floor_behind_paddle(case)
    if ghost_rows:
        rows = [((k + 0.5) * dx, 0.0) for k in range(ghost_rows)]
    elif case.boundary.dbc_layout == "staggered":
        rows = [(0.5 * dx, 0.0), (1.0 * dx, 0.5 * dx)]     # (distance outside the face, shift along it)
    else:
        rows = [((k + 0.5) * dx, 0.0) for k in range(case.boundary.layers)]
    n = len(rows)   # floor rows reach n columns past each side wall (the corners)
    xs, zs, left = [], [], []
    for off, shift in rows:
        # floor row k spans the corners too
        xf = (np.arange(-n - extra, nx + n) + 0.5) * dx + shift
        xs.append(xf)
        zs.append(np.full_like(xf, -off))
        left.append(np.zeros(xf.size, bool))
        zw = (np.arange(int(round(Hz / dx))) + 0.5) * dx + shift
        xs += [np.full_like(zw, -off), np.full_like(zw, nx * dx + off)]
        zs += [zw, zw]
        left += [np.ones(zw.size, bool), np.zeros(zw.size, bool)]
    return np.concatenate(xs), np.concatenate(zs), np.concatenate(left)


def wall_chain(points: np.ndarray) -> np.ndarray:
    """Tangents of a polyline of wall particles, t = (r[k+1] - r[k-1]) / |...|
    (one-sided at the ends). The water is on the left of the walking direction."""
    nxt = np.vstack([points[1:], points[-1:]])
    prv = np.vstack([points[:1], points[:-1]])
    t = nxt - prv
    return t / np.linalg.norm(t, axis=1)[:, None]


def tank_repulsive(case: Case) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """One chain, dx/2 outside the faces: down the left wall, along the floor,
    up the right wall. With a wavemaker the left wall is a separate chain (the
    paddle) and the floor starts behind it."""
    off = 0.5 * case.resolution.dx
    Lx, Hz = case.tank.length + 2 * off, case.tank.height + off
    db = case.boundary.spacing * case.resolution.dx
    nz = max(1, int(round(Hz / db)))
    nx = max(1, int(round(Lx / db)))
    dbz, dbx = Hz / nz, Lx / nx
    left = np.column_stack([np.zeros(nz), Hz - np.arange(nz) * dbz])
    floor = np.column_stack([np.arange(nx) * dbx, np.zeros(nx)])
    right = np.column_stack([np.full(nz + 1, Lx), np.arange(nz + 1) * dbz])
    if case.wavemaker.type == "none":
        pts = np.vstack([left, floor, right]) - off
        return _off_the_beach(case, pts, wall_chain(pts), min(dbx, dbz), np.zeros(len(pts), bool))
    extra = int(np.ceil(_floor_behind_paddle(case) * case.resolution.dx / dbx))
    floor = np.column_stack([np.arange(-extra, nx) * dbx, np.zeros(nx + extra)])
    fixed = np.vstack([floor, right]) - off
    # the paddle reaches down to one spacing above the floor's row (as SPHysics's reaches its
    # bed row): a chain stopped a row shorter left a 2 dx slot that the water ran out through
    paddle = left - off
    t = np.vstack([wall_chain(paddle), wall_chain(fixed)])
    return _off_the_beach(case, np.vstack([paddle, fixed]), t, min(dbx, dbz),
                          np.r_[np.ones(len(paddle), bool), np.zeros(len(fixed), bool)])


def _off_the_beach(case: Case, pts: np.ndarray, t: np.ndarray, db: float, paddle: np.ndarray):
    """The tank's chain without what a beach covers: its own row is the wall there, and the
    floor (and the foot of the right wall) under it would repel the water twice within h of
    the toe (a 1 m/s jet at SPHysics's case 7), as would a floor particle within half a
    spacing of the beach's first."""
    if case.absorber.type != "beach":
        return pts, t, db, paddle
    bed = beach_height(case, pts[:, 0])
    buried = (bed > 0) & (pts[:, 1] < bed - 0.25 * case.resolution.dx)
    at_toe = (pts[:, 1] < 0) & (pts[:, 0] > case.beach_toe - 0.5 * db * (1 - 1e-6))
    keep = ~(buried | at_toe)
    return pts[keep], t[keep], db, paddle[keep]


def build_scene(case: Case) -> Scene:
    ph, dx = case.physics, case.resolution.dx
    xs, zs, depth = [], [], []
    for b in case.water:
        x, z = lattice_block(b.x, b.z, b.width, b.height, dx)
        xs.append(x)
        zs.append(z)
        depth.append(b.filled_top(dx) - z)
    xf, zf, df = np.concatenate(xs), np.concatenate(zs), np.concatenate(depth)
    if case.absorber.type == "beach":
        # no water inside the beach: half a spacing of clearance, as on the flat bed (whose
        # first row, exactly dx/2 up, stays: a strict > dropped it before session 18)
        keep = zf >= beach_height(case, xf) + 0.5 * dx * (1.0 - 1e-9)
        xf, zf, df = xf[keep], zf[keep], df[keep]
    for o in case.obstacles:
        # the lattice points it takes are its wall particles
        keep = ~obstacle_takes(case, o, xf, zf)
        xf, zf, df = xf[keep], zf[keep], df[keep]
    for b in case.bodies:  # no water inside a body (its particles sit dx/2 inside the outline)
        bx, bz = _to_body_frame(case, b, xf, zf)
        keep = box_distance(bx, bz, b) > 0.45 * dx
        xf, zf, df = xf[keep], zf[keep], df[keep]
    fluid = np.zeros((xf.size, L.N_FLUID_COLS), order="F")
    fluid[:, L.FX], fluid[:, L.FZ] = xf, zf
    fluid[:, L.FRHO] = hydrostatic_density(case, df)

    ghost_rows = slice(0, 0)
    if case.boundary.model == "dbc":
        xb, zb, left = tank_dbc(case)
        boundary = np.zeros((xb.size, L.N_BOUNDARY_COLS), order="F")
        boundary[:, L.BX], boundary[:, L.BZ] = xb, zb
        reach = (case.boundary.layers + 1) * dx
        boundary[:, L.BRHO] = hydrostatic_density(case, _water_pressure_depth(case, xb, zb, reach))
        boundary[:, L.BDB] = dx
        boundary[:, L.BNX] = 1.0   # only a moving DBC wall uses its normal (as the paddle's tangent)
    else:
        pts, t, db, left = tank_repulsive(case)
        boundary = np.zeros((pts.shape[0], L.N_BOUNDARY_COLS), order="F")
        boundary[:, L.BX], boundary[:, L.BZ] = pts[:, 0], pts[:, 1]
        boundary[:, L.BRHO] = ph.rho0
        boundary[:, L.BTX], boundary[:, L.BTZ] = t[:, 0], t[:, 1]
        boundary[:, L.BNX], boundary[:, L.BNZ] = -t[:, 1], t[:, 0]
        boundary[:, L.BDB] = db
        if case.boundary.pressure_ghosts:
            # rows out to 2h beyond the first fluid row (dx/2 inside the face); db = 0 marks a ghost
            xg, zg, gleft = tank_dbc(case, ghost_rows=int(np.ceil(2.0 * case.h / dx - 1e-9)))
            ghosts = np.zeros((xg.size, L.N_BOUNDARY_COLS), order="F")
            ghosts[:, L.BX], ghosts[:, L.BZ], ghosts[:, L.BRHO] = xg, zg, ph.rho0
            ghost_rows = slice(boundary.shape[0], boundary.shape[0] + xg.size)
            boundary = np.vstack([boundary, ghosts])
            left = np.r_[left, gleft]
    if case.absorber.type == "beach":
        beach = beach_particles(case)
        beach_start = boundary.shape[0]
        boundary = np.vstack([boundary, beach])
        left = np.r_[left, np.zeros(len(boundary) - len(left), bool)]
    obstacle_ghosts = []   # (first row, which of its rows are pressure ghosts) per obstacle
    for o in case.obstacles:
        parts = obstacle_particles(case, o)
        obstacle_ghosts.append((boundary.shape[0], parts[:, L.BDB] <= 0))
        boundary = np.vstack([boundary, parts])
        left = np.r_[left, np.zeros(len(parts), bool)]
    boundary = np.asfortranarray(boundary)
    for rest, now in ((L.BX0, L.BX), (L.BZ0, L.BZ), (L.BNX0, L.BNX), (L.BNZ0, L.BNZ)):
        boundary[:, rest] = boundary[:, now]
    kind = np.full(boundary.shape[0], L.KIND_WALL, dtype=np.int8)
    if case.wavemaker.type != "none":
        boundary[left, L.BMOVE] = 1.0
        kind[left] = L.KIND_PADDLE
    kind[ghost_rows] = L.KIND_GHOST
    if case.absorber.type == "beach" and case.boundary.model == "repulsive":
        kind[beach_start:beach_start + len(beach)][beach[:, L.BDB] <= 0] = L.KIND_GHOST
    if case.boundary.model == "repulsive":
        for start, ghost in obstacle_ghosts:
            kind[start:start + len(ghost)][ghost] = L.KIND_GHOST

    body_rows = []
    for j, b in enumerate(case.bodies):
        parts = body_particles(case, b, j + 1)
        boundary = np.vstack([boundary, parts])
        kind = np.r_[kind, np.where(parts[:, L.BDB] > 0, L.KIND_BODY, L.KIND_GHOST).astype(np.int8)]
        body_rows.append(body_state_row(case, b))
    boundary = np.asfortranarray(boundary)
    bodies = np.asfortranarray(np.array(body_rows).reshape(-1, L.N_BODY_COLS))

    rp, ip = parameter_arrays(case, fluid, boundary)
    if case.paddle_starts_displaced:
        fluid = _paddle_at_start(case, fluid, boundary, kind, rp, ip)
        rp, ip = parameter_arrays(case, fluid, boundary)
    return Scene(fluid=fluid, boundary=boundary, boundary_kind=kind, rp=rp, ip=ip, bodies=bodies,
                 body_names=tuple(b.name for b in case.bodies))


def _paddle_at_start(case: Case, fluid: np.ndarray, boundary: np.ndarray, kind: np.ndarray,
                     rp: np.ndarray, ip: np.ndarray) -> np.ndarray:
    """A paddle that starts away from its rest position (wavemaker.start = "full_stroke", or a
    signal whose X(0) is not 0):
    its particles are placed where the core's own kinematics put them at t = 0
    (fortran/paddle.f90, so the rotation is not written twice), and the water keeps the
    stand-off it has from the face at rest, dx/2, from the displaced face; the water in
    between is not made (SPHysics's generator does the same)."""
    from ._core import sph_place_paddle
    sph_place_paddle(boundary, rp, ip, 0.0)   # in place: the array is Fortran-ordered float64
    k = int(np.flatnonzero(kind == L.KIND_PADDLE)[0])
    n = boundary[k, [L.BNX, L.BNZ]]
    # the face at rest is x = 0 with normal (1, 0) into the water; the particle stood
    # x0 n0x from it, so the displaced face passes through r - x0 n0x n
    p = boundary[k, [L.BX, L.BZ]] - boundary[k, L.BX0] * boundary[k, L.BNX0] * n
    d = (fluid[:, L.FX] - p[0]) * n[0] + (fluid[:, L.FZ] - p[1]) * n[1]
    return np.asfortranarray(fluid[d >= 0.5 * case.resolution.dx * (1.0 - 1e-9)])


# ---------------------------------------------------------------- floating bodies
def box_distance(x: np.ndarray, z: np.ndarray, b: Body, inset: float = 0.0) -> np.ndarray:
    """Signed distance (positive outside) from points (x, z), relative to the box
    centre in the body frame, to the rounded rectangle of the body shrunk by inset."""
    return geometry.box_distance(x, z, b.width, b.height, b.corner_radius, inset)


def archimedes_draft(b: Body, rho0: float) -> float:
    """Draft at which the displaced water weighs what the body does (upright)."""
    return geometry.archimedes_draft(b.width, b.height, b.corner_radius, b.body_mass(), rho0)


def _com_offset(b: Body) -> tuple[float, float]:
    return tuple(b.centre_of_mass) if b.centre_of_mass is not None else (0.0, 0.0)


def _to_body_frame(case: Case, b: Body, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World points at t = 0 in the body frame, relative to the box's geometric centre."""
    cx, cz = case.body_centre_of_mass(b)
    (ox, oz), th = _com_offset(b), np.radians(b.tilt)
    rx, rz = x - cx, z - cz
    return np.cos(th) * rx + np.sin(th) * rz + ox, -np.sin(th) * rx + np.cos(th) * rz + oz


def body_state_row(case: Case, b: Body) -> np.ndarray:
    row = np.zeros(L.N_BODY_COLS)
    mass = b.body_mass()
    row[L.YX], row[L.YZ] = case.body_centre_of_mass(b)
    row[L.YTH] = np.radians(b.tilt)
    row[L.YOM] = b.spin
    row[L.YMASS] = mass
    # its shape and friction for contact (fortran/bodies.f90 contact_forces)
    row[L.YHALF_W], row[L.YHALF_H], row[L.YRADIUS] = 0.5 * b.width, 0.5 * b.height, b.corner_radius
    row[L.YGCX], row[L.YGCZ] = -np.asarray(_com_offset(b), dtype=float)
    row[L.YFRICTION] = b.friction
    # given (a ballasted model), else uniform density about the centre of mass
    row[L.YINERTIA] = b.inertia if b.inertia is not None else geometry.uniform_inertia(
        b.width, b.height, b.corner_radius, mass, _com_offset(b))
    for col, name in ((L.YSURGE, "surge"), (L.YHEAVE, "heave"), (L.YPITCH, "pitch")):
        row[col] = L.DOF_FREE if name in b.dofs else L.DOF_FIXED
    if b.velocity is not None:
        # driven: moves at its velocity, no acceleration (fortran/bodies.f90)
        row[L.YU], row[L.YW] = float(b.velocity[0]), float(b.velocity[1])
        row[L.YSURGE] = row[L.YHEAVE] = L.DOF_DRIVEN
    if b.path is not None:
        # driven along its path: the core sets its position and velocity from the path's
        # rows (parameter_arrays, fortran/stepper.f90 follow_paths)
        row[L.YSURGE] = row[L.YHEAVE] = L.DOF_DRIVEN
    return row


def body_path_rows(case: Case) -> np.ndarray:
    """Rows (body index from 1, t, x, z of the centre of mass) of every prescribed path,
    each body's in time order: the tail of the real parameters (fortran/params.f90)."""
    rows = []
    for j, b in enumerate(case.bodies):
        if b.path is None:
            continue
        t, ddx, ddz = case.body_path(j)
        x0, z0 = case.body_centre_of_mass(b)
        rows.append(np.column_stack([np.full(t.size, j + 1.0), t, x0 + ddx, z0 + ddz]))
    return np.vstack(rows) if rows else np.zeros((0, 4))


def body_particles(case: Case, b: Body, index: int) -> np.ndarray:
    """Boundary particles of body `index` (1-based), with BX0/BZ0 their body-frame
    offsets from the centre and BNX0/BNZ0 their body-frame normals. DBC: the body's
    own square lattice, `layers` rows deep from the outline; repulsive: one chain
    dx/2 inside the outline, normals outward. Like the tank walls, the particle
    lines are dx/2 inside the solid, so the first fluid row sits dx/2 outside it."""
    dx = case.resolution.dx
    if case.boundary.model == "dbc":
        ox, oz = _body_lattice(b, dx, case.boundary.layers)
        onx, onz = np.ones_like(ox), np.zeros_like(ox)   # DBC does not use normals
        db = np.full_like(ox, dx)
    else:
        ox, oz, onx, onz, db = _repulsive_outline(b, 0.5 * dx, case.boundary.spacing * dx)
        if case.boundary.pressure_ghosts:
            # the body's own lattice 2h deep as pressure ghosts (db = 0), like the tank's
            gx, gz = _body_lattice(b, dx, int(np.ceil(2.0 * case.h / dx - 1e-9)))
            ox, oz = np.r_[ox, gx], np.r_[oz, gz]
            onx, onz, db = np.r_[onx, np.zeros_like(gx)], np.r_[onz, np.zeros_like(gx)], np.r_[db, np.zeros_like(gx)]
    # body-frame offsets from the centre of mass; the start pose turns them by the tilt
    cx, cz = case.body_centre_of_mass(b)
    mx, mz = _com_offset(b)
    ox, oz = ox - mx, oz - mz
    c, s = np.cos(np.radians(b.tilt)), np.sin(np.radians(b.tilt))
    rows = np.zeros((ox.size, L.N_BOUNDARY_COLS))
    rows[:, L.BX], rows[:, L.BZ] = cx + c * ox - s * oz, cz + s * ox + c * oz
    rows[:, L.BX0], rows[:, L.BZ0] = ox, oz
    rows[:, L.BNX], rows[:, L.BNZ] = c * onx - s * onz, s * onx + c * onz
    rows[:, L.BNX0], rows[:, L.BNZ0] = onx, onz
    rows[:, L.BTX], rows[:, L.BTZ] = rows[:, L.BNZ], -rows[:, L.BNX]
    rows[:, L.BDB] = db
    rows[:, L.BMOVE] = 1.0 + index
    depth = np.maximum(case.still_water_level - rows[:, L.BZ], 0.0)
    rows[:, L.BRHO] = hydrostatic_density(case, depth) if case.boundary.model == "dbc" else case.physics.rho0
    return rows


def _body_lattice(b: Body, dx: float, layers: int) -> tuple[np.ndarray, np.ndarray]:
    """Body-frame offsets of the body's square lattice points from dx/2 to `layers` dx inside its outline."""
    nx, nz = max(1, int(round(b.width / dx))), max(1, int(round(b.height / dx)))
    sx, sz = b.width / nx, b.height / nz
    X, Z = np.meshgrid((np.arange(nx) + 0.5) * sx - 0.5 * b.width, (np.arange(nz) + 0.5) * sz - 0.5 * b.height)
    X, Z = X.ravel(), Z.ravel()
    d = box_distance(X, Z, b)
    sel = (d <= -0.45 * min(sx, sz)) & (d >= -layers * dx)
    return X[sel], Z[sel]


def _repulsive_outline(b: Body, inset: float, spacing: float):
    """Points on the body outline shrunk by inset, about `spacing` apart, walked
    clockwise (the water on the left), with outward normals and the local spacing.
    A sharp corner gets one particle with the bisector normal."""
    a, c = 0.5 * b.width - inset, 0.5 * b.height - inset
    r = max(b.corner_radius - inset, 0.0)
    pts, nrm, dbs = [], [], []
    # corners clockwise from top-right; each side runs from one corner's arc end to the next
    centres = [(a - r, c - r), (a - r, -(c - r)), (-(a - r), -(c - r)), (-(a - r), c - r)]
    start_angle = [np.pi / 2, 0.0, -np.pi / 2, -np.pi]   # arc from this angle, clockwise by pi/2
    for i, (cx, cz) in enumerate(centres):
        th0 = start_angle[i]
        if r > 0:
            m = max(1, int(round(0.5 * np.pi * r / spacing)))
            th = th0 - (np.arange(m) + 0.5) * (0.5 * np.pi / m)
            pts += list(zip(cx + r * np.cos(th), cz + r * np.sin(th)))
            nrm += list(zip(np.cos(th), np.sin(th)))
            dbs += [0.5 * np.pi * r / m] * m
        else:
            th = th0 - 0.25 * np.pi
            pts.append((cx, cz))
            nrm.append((np.cos(th), np.sin(th)))
            dbs.append(spacing)
        # the side from the end of this arc to the start of the next one
        th_end = th0 - 0.5 * np.pi
        p0 = np.array([cx + r * np.cos(th_end), cz + r * np.sin(th_end)])
        nx_, nz_ = np.cos(th_end), np.sin(th_end)
        ncx, ncz = centres[(i + 1) % 4]
        p1 = np.array([ncx + r * np.cos(th_end), ncz + r * np.sin(th_end)])
        length = float(np.linalg.norm(p1 - p0))
        m = max(1, int(round(length / spacing)))
        s = (np.arange(1, m) if r == 0 else np.arange(m) + 0.5) / m
        for f in s:
            pts.append(tuple(p0 + f * (p1 - p0)))
            nrm.append((nx_, nz_))
            dbs.append(length / m)
    pts, nrm = np.array(pts), np.array(nrm)
    return pts[:, 0], pts[:, 1], nrm[:, 0], nrm[:, 1], np.array(dbs)


def beach_height(case: Case, x: np.ndarray) -> np.ndarray:
    """Elevation of the beach surface (0 before the toe)."""
    return np.maximum(0.0, case.absorber.slope * (x - case.beach_toe))


def _tank_lattice(case: Case) -> tuple[np.ndarray, np.ndarray]:
    """Every point of the water's lattice in the tank, (i + 1/2) dx each way, flattened."""
    dx = case.resolution.dx
    X, Z = np.meshgrid((np.arange(int(round(case.tank.length / dx))) + 0.5) * dx,
                       (np.arange(int(round(case.tank.height / dx))) + 0.5) * dx)
    return X.ravel(), Z.ravel()


def _boundary_rows(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    b = np.zeros((x.size, L.N_BOUNDARY_COLS))
    b[:, L.BX], b[:, L.BZ] = x, z
    return b


def _as_dbc(case: Case, b: np.ndarray) -> np.ndarray:
    """Fixed DBC particles: hydrostatic density at their depth, spacing dx (the normal is
    read only for a moving wall)."""
    b[:, L.BRHO] = hydrostatic_density(case, np.maximum(case.still_water_level - b[:, L.BZ], 0.0))
    b[:, L.BDB] = case.resolution.dx
    b[:, L.BNX] = 1.0
    return b


def beach_particles(case: Case) -> np.ndarray:
    """Boundary particles of a plane beach from the toe to the right wall. DBC: the
    lattice points within `layers` spacings below the slope; repulsive: one row on
    the slope (dx/2 below it, as the other walls) with normals into the water, and
    with pressure ghosts the lattice points 2h below it (db = 0)."""
    dx, Lx = case.resolution.dx, case.tank.length
    s, toe = case.absorber.slope, case.beach_toe
    cos = 1.0 / math.sqrt(1.0 + s * s)

    def lattice_below(n: int) -> np.ndarray:
        X, Z = _tank_lattice(case)
        depth = (beach_height(case, X) - Z) * cos  # perpendicular distance below the slope
        sel = (X > toe) & (depth > -0.5 * dx * cos) & (depth <= n * dx) & (beach_height(case, X) > 0)
        return _boundary_rows(X[sel], Z[sel])

    if case.boundary.model == "dbc":
        return _as_dbc(case, lattice_below(case.boundary.layers))
    db = case.boundary.spacing * dx
    length = (Lx - toe) / cos
    m = max(2, int(round(length / db)))
    u = np.arange(m) * (length / m)
    off = 0.5 * dx  # the wall line sits dx/2 inside the solid, as for the tank walls
    nx, nz = -s * cos, cos
    pts = np.column_stack([toe + u * cos - off * nx, u * s * cos - off * nz])
    b = np.zeros((m, L.N_BOUNDARY_COLS))
    b[:, L.BX], b[:, L.BZ] = pts[:, 0], pts[:, 1]
    b[:, L.BRHO] = case.physics.rho0
    b[:, L.BTX], b[:, L.BTZ] = cos, s * cos
    b[:, L.BNX], b[:, L.BNZ] = nx, nz
    b[:, L.BDB] = length / m
    if case.boundary.pressure_ghosts:
        ghosts = lattice_below(int(np.ceil(2.0 * case.h / dx - 1e-9)))
        ghosts[:, L.BRHO] = case.physics.rho0
        b = np.vstack([b, ghosts])
    return b


def bed_height(case: Case, x: np.ndarray) -> np.ndarray:
    """Elevation of the bed under the water: the beach where there is one, else 0."""
    if case.absorber.type == "beach":
        return beach_height(case, x)
    return np.zeros_like(np.asarray(x, float))


def obstacle_takes(case: Case, obstacle, x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The points an obstacle keeps from the water: inside its outline or within dx/2 of it
    (the rule that keeps the beach's water, in every direction)."""
    pts = np.array(obstacle.points, float)
    near = geometry.segments_distance(x, z, pts, np.roll(pts, -1, axis=0)) < 0.5 * case.resolution.dx * (1.0 - 1e-9)
    return geometry.polygon_contains(x, z, pts) | near


def obstacle_particles(case: Case, obstacle) -> np.ndarray:
    """Boundary particles of a fixed polygonal obstacle. Its exposed edges are those not
    lying on the bed (or the beach): a block standing on the bed gets no wall along its
    base. DBC: every lattice point not taken by the water (inside the outline or within
    dx/2 of it) and above the bed's own particles, within `layers` spacings of an exposed
    edge; repulsive: one row dx/2 inside each exposed edge (as the tank's walls), normals
    out into the water, and with pressure ghosts the lattice points within 2h (db = 0)."""
    dx = case.resolution.dx
    pts = np.array(obstacle.points, float)
    if geometry.polygon_signed_area(pts) > 0:   # clockwise: the water on each edge's left
        pts = pts[::-1]
    a, b = pts, np.roll(pts, -1, axis=0)
    on_bed = (np.abs(a[:, 1] - bed_height(case, a[:, 0])) < 1e-9) & (np.abs(b[:, 1] - bed_height(case, b[:, 0])) < 1e-9)
    ea, eb = a[~on_bed], b[~on_bed]

    def lattice_near(n: int) -> np.ndarray:
        X, Z = _tank_lattice(case)
        d = geometry.segments_distance(X, Z, ea, eb)
        sel = obstacle_takes(case, obstacle, X, Z) & (d <= n * dx) & (Z >= bed_height(case, X) + 0.5 * dx * (1.0 - 1e-9))
        return _boundary_rows(X[sel], Z[sel])

    if case.boundary.model == "dbc":
        return _as_dbc(case, lattice_near(case.boundary.layers))
    db, rows = case.boundary.spacing * dx, []
    for (xa, za), (xb, zb) in zip(ea, eb):
        length = math.hypot(xb - xa, zb - za)
        tx, tz = (xb - xa) / length, (zb - za) / length
        nx, nz = -tz, tx            # out of the solid, into the water
        m = max(2, int(round(length / db)))
        u = (np.arange(m) + 0.5) * (length / m)
        row = np.zeros((m, L.N_BOUNDARY_COLS))
        row[:, L.BX], row[:, L.BZ] = xa + u * tx - 0.5 * dx * nx, za + u * tz - 0.5 * dx * nz
        row[:, L.BTX], row[:, L.BTZ], row[:, L.BNX], row[:, L.BNZ] = tx, tz, nx, nz
        row[:, L.BDB] = length / m
        rows.append(row)
    out = np.vstack(rows) if rows else np.zeros((0, L.N_BOUNDARY_COLS))
    out[:, L.BRHO] = case.physics.rho0
    if case.boundary.pressure_ghosts:
        ghosts = lattice_near(int(np.ceil(2.0 * case.h / dx - 1e-9)))
        ghosts[:, L.BRHO] = case.physics.rho0
        out = np.vstack([out, ghosts])
    return out


def initial_dt(case: Case) -> float:
    h = case.h
    return case.time.cfl * min(math.sqrt(h / case.physics.gravity), h / case.c0)


def parameter_arrays(case: Case, fluid: np.ndarray, boundary: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ph, h = case.physics, case.h
    cell = 2.0 * h * 1.05
    allx = np.concatenate([fluid[:, L.FX], boundary[:, L.BX]])
    allz = np.concatenate([fluid[:, L.FZ], boundary[:, L.BZ]])
    margin = 2.0 * cell
    rp = np.zeros(L.N_REAL)
    rp[L.R_H] = h
    rp[L.R_DX] = case.resolution.dx
    rp[L.R_GRAD_SCALE] = case.gradient_scale
    rp[L.R_MASS] = case.particle_mass
    rp[L.R_RHO0] = ph.rho0
    rp[L.R_C0] = case.c0
    rp[L.R_GAMMA] = ph.gamma
    rp[L.R_GX] = 0.0
    rp[L.R_GZ] = -ph.gravity
    rp[L.R_ALPHA] = ph.alpha
    rp[L.R_NU0] = ph.nu
    rp[L.R_XSPH_EPS] = ph.xsph
    rp[L.R_CFL] = case.time.cfl
    rp[L.R_SWL_Z] = case.still_water_level
    rp[L.R_SWL_DEPTH] = case.still_water_level
    rp[L.R_KPERP] = case.boundary.k_perp
    rp[L.R_MK_COEF] = case.boundary.strength
    rp[L.R_XMIN] = allx.min() - margin
    rp[L.R_XMAX] = allx.max() + margin
    rp[L.R_ZMIN] = allz.min() - margin
    # room above the walls for splashes before a particle counts as lost
    rp[L.R_ZMAX] = max(allz.max(), case.tank.height) + margin + 0.5 * case.tank.height
    rp[L.R_SKIN] = cell - 2.0 * h
    rp[L.R_DT_MIN] = case.time.dt_min_fraction * initial_dt(case)
    rp[L.R_ETA2] = 0.01
    rp[L.R_DT_MAX] = 0.0
    rp[L.R_DELTA] = ph.density_diffusion
    rp[L.R_WALL_VISC] = case.boundary.wall_viscosity
    ip = np.zeros(L.N_INT, dtype=np.int32)
    ip[L.I_KERNEL] = L.KERNELS[ph.kernel]
    ip[L.I_VISC] = L.VISCOSITIES[ph.viscosity]
    ip[L.I_BC] = L.BOUNDARIES[case.boundary.model]
    ip[L.I_XSPH] = 1 if ph.xsph > 0 else 0
    ip[L.I_SHEPARD] = 0 if case.density_filter == "none" else ph.shepard_every
    ip[L.I_FILTER] = L.DENSITY_FILTERS.get(case.density_filter, L.DENSITY_FILTERS["shepard"])
    ip[L.I_DBC_EVERY] = case.boundary.dbc_update_every
    ip[L.I_SCHEME] = L.SCHEMES[case.time.scheme]
    # none, extrapolated from each fluid neighbour, or interpolated per ghost (fortran/walls.f90)
    ip[L.I_WALL_GHOSTS] = (L.GHOSTS_NONE if not (case.boundary.model == "repulsive" and case.boundary.pressure_ghosts)
                           else L.GHOSTS_INTERPOLATED if case.boundary.ghost_pressure == "interpolated"
                           else L.GHOSTS_EXTRAPOLATED)
    ip[L.I_MAX_OUT] = int(case.time.max_out_fraction * fluid.shape[0])
    ip[L.I_KGC] = 1 if ph.kernel_correction else 0
    wm = case.wavemaker
    if wm.type != "none":
        ip[L.I_PADDLE] = L.PADDLE_TYPES[wm.type]
        rp[L.R_PADDLE_STROKE] = case.paddle_stroke
        rp[L.R_PADDLE_OMEGA] = 2 * math.pi / wm.period
        rp[L.R_PADDLE_RAMP] = wm.ramp_periods * wm.period
        modes = case.paddle_modes()
        if modes is not None:   # after the slots: (amplitude, omega, phase) per mode (fortran/params.f90)
            rp = np.concatenate([rp, np.asarray(modes, dtype=float).ravel()])
        if wm.signal is not None:   # then the signal's rows (t, X), which the core follows instead
            t_sig, x_sig = case.paddle_signal()
            ip[L.I_SIGNAL_POINTS] = t_sig.size
            rp = np.concatenate([rp, np.column_stack([t_sig, x_sig]).ravel()])
        rp[L.R_HINGE_X] = 0.0
        rp[L.R_HINGE_Z] = -wm.hinge_below_bed if wm.type == "flap_offset" else 0.0
        if wm.absorbing:
            from .waves import absorption_coefficients
            gap = 2.0 * h
            # the gauge is `gap` ahead of the nominal face; the theory is that of a face
            # wavemaker.absorbing_face nearer to it
            co = absorption_coefficients(wm.period, case.still_water_level, wm.type, gap - wm.absorbing_face,
                                         wm.hinge_below_bed, ph.gravity)
            ip[L.I_ABSORB] = 1
            rp[L.R_ABSORB_GAIN], rp[L.R_ABSORB_CU], rp[L.R_ABSORB_CX] = co["gain"], co["c_u"], co["c_x"]
            rp[L.R_ABSORB_TWO_COS], rp[L.R_ABSORB_GAP] = co["two_cos_kd"], gap
            rp[L.R_ABSORB_TAU] = 10.0 * wm.period   # lock-ins and the surface's mean: tau/5; centring pull: tau/10
            rp[L.R_ABSORB_NEAR] = 1.0 if wm.absorbing_near_field else 0.0
    if case.absorber.type == "damping":
        rp[L.R_DAMP_X0], rp[L.R_DAMP_X1], rp[L.R_DAMP_RATE] = case.damping_zone
    paths = body_path_rows(case)
    if paths.size:   # after any paddle modes and signal (fortran/params.f90)
        ip[L.I_PATH_POINTS] = paths.shape[0]
        rp = np.concatenate([rp, paths.ravel()])
    if case.bodies:   # last, the faces bodies touch
        segments = contact_segments(case)
        ip[L.I_CONTACT_SEGMENTS] = segments.shape[0]
        rp = np.concatenate([rp, segments.ravel()])
    return rp, ip


def contact_segments(case: Case) -> np.ndarray:
    """Rows (columns L.SEG_*) of the fixed solid faces a body can touch
    (fortran/bodies.f90 contact_forces): the tank's outline from the top of its left wall
    (or from behind the paddle, whose moving face the core adds) down, along the bed and
    any beach, up the right wall; then each obstacle's outline. Each is walked with the
    solid on its right; SEG_CORNER = 1 where the first point is a convex corner of the
    solid (an obstacle's), which is then tested against the body's outline too. They do
    not move (velocity columns zero)."""
    L_, H = case.tank.length, case.tank.height
    if case.wavemaker.type != "none":
        chain = [(-case.paddle_stroke - 2 * case.resolution.dx, 0.0)]
    else:
        chain = [(0.0, H), (0.0, 0.0)]
    if case.absorber.type == "beach":
        toe, slope = case.beach_toe, case.absorber.slope
        top = min(H, slope * (L_ - toe))
        chain += [(toe, 0.0), (toe + top / slope, top)]
        if top < H:
            chain += [(L_, top)]
    else:
        chain += [(L_, 0.0)]
    chain += [(L_, H)]
    # the chain runs down the left wall and rightwards along the bed: solid on the right
    rows = [(x1, z1, x2, z2, 0.0) for (x1, z1), (x2, z2) in zip(chain, chain[1:]) if (x1, z1) != (x2, z2)]
    for o in case.obstacles:
        pts = np.asarray(o.points, dtype=float)
        if geometry.polygon_signed_area(pts) > 0:   # anticlockwise: walk it clockwise (solid on the right)
            pts = pts[::-1]
        n = len(pts)
        for k in range(n):
            a, b, prev = pts[k], pts[(k + 1) % n], pts[k - 1]
            # convex (clockwise walk): the turn from the edge into k to the edge out of k is to the right
            turn = (a[0] - prev[0]) * (b[1] - a[1]) - (a[1] - prev[1]) * (b[0] - a[0])
            rows.append((a[0], a[1], b[0], b[1], 1.0 if turn < 0 else 0.0))
    out = np.zeros((len(rows), L.N_SEGMENT_COLS))
    for i, (x1, z1, x2, z2, corner) in enumerate(rows):
        out[i, [L.SEG_X1, L.SEG_Z1, L.SEG_X2, L.SEG_Z2, L.SEG_CORNER]] = x1, z1, x2, z2, corner
    return out
