"""A brute-force O(N^2) numpy implementation of the rate equations in
docs/equations.md, written independently of the Fortran loops, to test them against."""
from __future__ import annotations

import numpy as np

from sphflume import layout as L


def kernel(name: str, q: np.ndarray, h: float):
    """W and F = W'(r)/r written from the docs/equations.md table (full formulas, no shape/scale split)."""
    if name == "gaussian":
        # the compact Gaussian: exp(-q^2) - e^-4 (5 - q^2), zero with zero slope at q = 2
        e4 = np.exp(-4.0)
        ad = 1.0 / (np.pi * h * h) / (1.0 - 13.0 * e4)
        w = ad * (np.exp(-q * q) - e4 * (5.0 - q * q))
        dw = ad * (-2.0 * q) * (np.exp(-q * q) - e4)
    elif name == "cubic":
        ad = 10.0 / (7.0 * np.pi * h * h)
        w = ad * np.where(q <= 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3, 0.25 * (2 - q) ** 3)
        dw = ad * np.where(q <= 1, -3 * q + 2.25 * q ** 2, -0.75 * (2 - q) ** 2)
    elif name == "quadratic":
        ad = 3.0 / (2.0 * np.pi * h * h)
        w = ad * (0.25 * q * q - q + 1.0)
        dw = ad * (0.5 * q - 1.0)
    else:
        ad = 7.0 / (4.0 * np.pi * h * h)
        w = ad * (1 - q / 2) ** 4 * (2 * q + 1)
        dw = ad * (-5.0 * q * (1 - q / 2) ** 3)
    inside = q < 2
    w = np.where(inside, w, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(inside & (q > 0), dw / (q * h) / h, 0.0)
    return w, f


def rates(fluid: np.ndarray, boundary: np.ndarray, rp: np.ndarray, ip: np.ndarray, kernel_name: str,
          viscosity: str, bc: str):
    h, m, rho0, c0, gam = rp[L.R_H], rp[L.R_MASS], rp[L.R_RHO0], rp[L.R_C0], rp[L.R_GAMMA]
    alpha, nu, eps = rp[L.R_ALPHA], rp[L.R_NU0], rp[L.R_XSPH_EPS]
    eta2 = rp[L.R_ETA2] * h * h
    B = c0 ** 2 * rho0 / gam
    x, z, u, w, rho = (fluid[:, k] for k in (L.FX, L.FZ, L.FU, L.FW, L.FRHO))
    p = B * ((rho / rho0) ** gam - 1)
    c = c0 * (rho / rho0) ** ((gam - 1) / 2)
    n = len(x)
    if bc == "dbc":
        xb, zb, ub, wb, rhob = (boundary[:, k] for k in (L.BX, L.BZ, L.BU, L.BW, L.BRHO))
        pb = B * ((rhob / rho0) ** gam - 1)
        cb = c0 * (rhob / rho0) ** ((gam - 1) / 2)
        X, Z, U, W, R, P, C = (np.concatenate(v) for v in ((x, xb), (z, zb), (u, ub), (w, wb), (rho, rhob),
                                                            (p, pb), (c, cb)))
    else:
        X, Z, U, W, R, P, C = x, z, u, w, rho, p, c
    dx = x[:, None] - X[None, :]
    dz = z[:, None] - Z[None, :]
    r2 = dx ** 2 + dz ** 2
    q = np.sqrt(r2) / h
    Wk, F = kernel(kernel_name, q, h)
    F = F * rp[L.R_GRAD_SCALE]   # the case's gradient normalisation (docs/equations.md, Kernels)
    if ip[L.I_KGC] and bc == "repulsive":
        # L_a = M_a^-1, M_a = -sum_b (m/rho_b) F r_ab (x) r_ab over the neighbours in the sums
        V = m / R[None, :]
        m11 = -np.sum(V * F * dx * dx, axis=1)
        m12 = -np.sum(V * F * dx * dz, axis=1)
        m22 = -np.sum(V * F * dz * dz, axis=1)
        det = m11 * m22 - m12 ** 2
        ok = det > 0.25
        l11 = np.where(ok, m22 / np.where(ok, det, 1), 1.0)[:, None]
        l12 = np.where(ok, -m12 / np.where(ok, det, 1), 0.0)[:, None]
        l22 = np.where(ok, m11 / np.where(ok, det, 1), 1.0)[:, None]
    else:
        l11, l12, l22 = 1.0, 0.0, 1.0
    gx = (l11 * dx + l12 * dz) * F
    gz = (l12 * dx + l22 * dz) * F
    du = u[:, None] - U[None, :]
    dw_ = w[:, None] - W[None, :]
    vdr = du * dx + dw_ * dz
    Pa, Pb = (p / rho ** 2)[:, None], (P / R ** 2)[None, :]
    press = Pa + Pb
    if viscosity == "riemann":
        press, riemann_drho = riemann_pair(x, z, u, w, rho, p, c, X, Z, U, W, R, P, C, F, l11, l12, l22,
                                           rp, m)
    if kernel_name == "cubic":  # Monaghan (2000)
        def tens(pp, rr):
            return np.where(pp < 0, 0.2 * np.abs(pp) / rr ** 2, 0.01 * pp / rr ** 2)
        wdx, _ = kernel(kernel_name, np.array([rp[L.R_DX] / h]), h)
        fab = Wk / wdx[0]
        press = press + (tens(p, rho)[:, None] + tens(P, R)[None, :]) * fab ** 4
    ax = np.zeros(n)
    az = np.zeros(n)
    if viscosity == "artificial":
        mu = h * vdr / (r2 + eta2)
        cab = 0.5 * (c[:, None] + C[None, :])
        rab = 0.5 * (rho[:, None] + R[None, :])
        Pi = np.where(vdr < 0, -alpha * cab * mu / rab, 0.0)
        press = press + Pi
    elif viscosity == "laminar":
        visc = m * 4 * nu * (dx * gx + dz * gz) / ((rho[:, None] + R[None, :]) * (r2 + eta2))
        ax += np.sum(visc * du, axis=1)
        az += np.sum(visc * dw_, axis=1)
    ax += -np.sum(m * press * gx, axis=1) + rp[L.R_GX]
    az += -np.sum(m * press * gz, axis=1) + rp[L.R_GZ]
    drho = riemann_drho if viscosity == "riemann" else np.sum(m * (du * gx + dw_ * gz), axis=1)
    delta = rp[L.R_DELTA]
    if delta > 0:  # Molteni-Colagrossi diffusion with Fourtakas' hydrostatic correction, fluid pairs
        g = np.hypot(rp[L.R_GX], rp[L.R_GZ])
        drho_h = -(rho0 * g / c0 ** 2) * dz[:, :n]      # rho^H_a - rho^H_b
        diff = (rho[:, None] - rho[None, :]) - drho_h
        rg = dx[:, :n] * gx[:, :n] + dz[:, :n] * gz[:, :n]
        drho += 2 * delta * h * c0 * np.sum(m / rho[None, :] * diff * rg / (r2[:, :n] + eta2), axis=1)
    # XSPH over fluid neighbours only
    nf = n
    wf = Wk[:, :nf]
    rab_f = 0.5 * (rho[:, None] + rho[None, :])
    xsx = eps * np.sum(m / rab_f * (u[None, :] - u[:, None]) * wf, axis=1)
    xsz = eps * np.sum(m / rab_f * (w[None, :] - w[:, None]) * wf, axis=1)
    drhob = np.zeros(boundary.shape[0])
    if bc == "dbc":
        ddx = xb[:, None] - x[None, :]
        ddz = zb[:, None] - z[None, :]
        qb = np.sqrt(ddx ** 2 + ddz ** 2) / h
        _, Fb = kernel(kernel_name, qb, h)
        Fb = Fb * rp[L.R_GRAD_SCALE]
        drhob = np.sum(m * ((ub[:, None] - u[None, :]) * ddx + (wb[:, None] - w[None, :]) * ddz) * Fb, axis=1)
    else:
        fx, fz = repulsive(fluid, boundary, rp, c, [ip[L.I_KERNEL]], ghosts=bool(ip[L.I_WALL_GHOSTS]))
        ax += fx
        az += fz
        if ip[L.I_WALL_GHOSTS]:
            gax, gaz, gdrho = pressure_ghosts(fluid, boundary, rp, p, c, kernel_name, viscosity,
                                              interpolated=ip[L.I_WALL_GHOSTS] == 2)
            ax += gax
            az += gaz
            drho += gdrho
    return dict(ax=ax, az=az, drho=drho, xsph_x=xsx, xsph_z=xsz, drho_boundary=drhob)


KERNEL_NAMES = {v: k for k, v in L.KERNELS.items()}


def riemann_star(ul, ur, pl, pr, zl, zr, cl, cr):
    """The linearised Riemann solver between a left and a right state along the pair's
    direction (docs/equations.md, "Riemann solver"): (P*, U*), P* with Zhang, Hu & Adams's
    (2017) low-dissipation limiter beta = min(3 max(U_L - U_R, 0), (c_L + c_R)/2), U* with
    the pressure difference as given (the caller removes its hydrostatic part)."""
    beta = np.minimum(3.0 * np.maximum(ul - ur, 0.0), 0.5 * (cl + cr))
    pstar = (zl * pr + zr * pl + zl * zr * beta * (ul - ur)) / (zl + zr)
    ustar = (zl * ul + zr * ur + pl - pr) / (zl + zr)
    return pstar, ustar


def riemann_pair(x, z, u, w, rho, p, c, X, Z, U, W, R, P, C, F, l11, l12, l22, rp, m):
    """Momentum factor 2 P* / (rho_a rho_b) and density rate 2 rho_a sum_b (m / rho_b)
    (v_a - v*).grad_a W of the Riemann-solver option, written out with vectors: e points
    from a to b, v* = U* e + (vbar - Ubar e), and U* sees the pressure difference less its
    hydrostatic part p^H_b - p^H_a = rho0 g.(r_b - r_a). DBC wall particles (the columns after
    the fluid's) take part in P* without the limiter's dissipation, and the density rate with
    them is the classical m v_ab.grad W (no flux, as delta-SPH: fluid pairs only)."""
    rho0 = rp[L.R_RHO0]
    ex = X[None, :] - x[:, None]
    ez = Z[None, :] - z[:, None]
    r = np.hypot(ex, ez)
    with np.errstate(invalid="ignore", divide="ignore"):
        ex, ez = np.where(r > 0, ex / r, 0.0), np.where(r > 0, ez / r, 0.0)
    ul = u[:, None] * ex + w[:, None] * ez
    ur = U[None, :] * ex + W[None, :] * ez
    hyd = rho0 * (rp[L.R_GX] * (X[None, :] - x[:, None]) + rp[L.R_GZ] * (Z[None, :] - z[:, None]))
    pl = p[:, None] + 0.0 * ex
    pr = P[None, :] - hyd
    zl, zr = (rho * c)[:, None], (R * C)[None, :]
    n = len(x)
    # the limiter's sound speed: none with a DBC wall particle (the columns after the fluid's),
    # whose pairs get no dissipation
    cl = np.broadcast_to(c[:, None], ex.shape).copy()
    cr = np.broadcast_to(C[None, :], ex.shape).copy()
    cl[:, n:] = 0.0
    cr[:, n:] = 0.0
    pstar, ustar = riemann_star(ul, ur, pl, pr, zl, zr, cl, cr)
    # P* from the pressures themselves (the hydrostatic part is removed in U* only)
    pstar, _ = riemann_star(ul, ur, pl, P[None, :] + 0.0 * ex, zl, zr, cl, cr)
    ubar = 0.5 * (ul + ur)
    vsx = 0.5 * (u[:, None] + U[None, :]) + (ustar - ubar) * ex
    vsz = 0.5 * (w[:, None] + W[None, :]) + (ustar - ubar) * ez
    dx = x[:, None] - X[None, :]
    dz = z[:, None] - Z[None, :]
    gx = (l11 * dx + l12 * dz) * F
    gz = (l12 * dx + l22 * dz) * F
    fluid_pairs = 2 * rho[:, None] * m / R[None, :n] * ((u[:, None] - vsx[:, :n]) * gx[:, :n]
                                                      + (w[:, None] - vsz[:, :n]) * gz[:, :n])
    # DBC wall particles: the classical m v_ab.grad W, no density flux
    wall_pairs = m * ((u[:, None] - U[None, n:]) * gx[:, n:] + (w[:, None] - W[None, n:]) * gz[:, n:])
    drho = fluid_pairs.sum(axis=1) + wall_pairs.sum(axis=1)
    return 2 * pstar / (rho[:, None] * R[None, :]), drho


def pressure_ghosts(fluid, boundary, rp, p, c, kernel_name, viscosity, interpolated=False):
    """The pressure ghosts' terms (docs/equations.md, "Pressure ghosts"): boundary
    particles with db = 0 stand for fluid at the neighbour's hydrostatically
    extrapolated pressure p_g = p_a + rho0 g.(r_g - r_a) (none where p_g < 0), with
    its density and sound speed and the wall's velocity, in the pressure, artificial
    viscosity and continuity sums. interpolated: p_g is instead the ghost's own,
    sum_f W_gf (p_f + rho_f g.(r_g - r_f)) / sum_f W_gf over all fluid particles
    (boundary.ghost_pressure = "interpolated"), -1 without fluid neighbours."""
    h, m, rho0, alpha = rp[L.R_H], rp[L.R_MASS], rp[L.R_RHO0], rp[L.R_ALPHA]
    eta2 = rp[L.R_ETA2] * h * h
    g = boundary[:, L.BDB] <= 0
    x, z, u, w, rho = (fluid[:, k] for k in (L.FX, L.FZ, L.FU, L.FW, L.FRHO))
    gx_, gz_, gu, gw = (boundary[g, k] for k in (L.BX, L.BZ, L.BU, L.BW))
    dx = x[:, None] - gx_[None, :]
    dz = z[:, None] - gz_[None, :]
    r2 = dx ** 2 + dz ** 2
    _, F = kernel(kernel_name, np.sqrt(r2) / h, h)
    F = F * rp[L.R_GRAD_SCALE]
    if interpolated:
        Wg, _ = kernel(kernel_name, np.sqrt(r2) / h, h)   # [fluid, ghost]
        hydro = rho[:, None] * (rp[L.R_GX] * (gx_[None, :] - x[:, None]) + rp[L.R_GZ] * (gz_[None, :] - z[:, None]))
        sw = Wg.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            pgi = np.where(sw > 0, np.sum(Wg * (p[:, None] + hydro), axis=0) / sw, -1.0)
        pg = np.broadcast_to(pgi[None, :], r2.shape)
    else:
        pg = p[:, None] + rho0 * (rp[L.R_GX] * (gx_[None, :] - x[:, None]) + rp[L.R_GZ] * (gz_[None, :] - z[:, None]))
    on = pg >= 0
    vdr = (u[:, None] - gu[None, :]) * dx + (w[:, None] - gw[None, :]) * dz
    press = (p[:, None] + pg) / rho[:, None] ** 2
    if viscosity == "artificial":
        mu = h * vdr / (r2 + eta2)
        press = press + np.where(vdr < 0, -alpha * c[:, None] * mu / rho[:, None], 0.0)
    if viscosity == "riemann":
        # the ghost has a's density and sound speed, the wall's velocity and pressure p_g
        press, drho_pairs = _riemann_ghost(x, z, u, w, rho, p, c, gx_, gz_, gu, gw, pg, F, rp, m)
        drho = np.sum(np.where(on, drho_pairs, 0.0), axis=1)
    else:
        drho = np.sum(np.where(on, m * F * vdr, 0.0), axis=1)
    ax = -np.sum(np.where(on, m * press * F * dx, 0.0), axis=1)
    az = -np.sum(np.where(on, m * press * F * dz, 0.0), axis=1)
    return ax, az, drho


def _riemann_ghost(x, z, u, w, rho, p, c, gx_, gz_, gu, gw, pg, F, rp, m):
    """riemann_pair's terms between each fluid particle and each pressure ghost (per pair)."""
    ex = gx_[None, :] - x[:, None]
    ez = gz_[None, :] - z[:, None]
    r = np.hypot(ex, ez)
    ex, ez = ex / r, ez / r
    ul = u[:, None] * ex + w[:, None] * ez
    ur = gu[None, :] * ex + gw[None, :] * ez
    hyd = rp[L.R_RHO0] * (rp[L.R_GX] * (gx_[None, :] - x[:, None]) + rp[L.R_GZ] * (gz_[None, :] - z[:, None]))
    zl = (rho * c)[:, None] + 0.0 * ex
    cl = c[:, None] + 0.0 * ex
    # no limiter dissipation with a wall: its sound speed is given as 0
    pstar, _ = riemann_star(ul, ur, p[:, None] + 0.0 * ex, pg, zl, zl, 0 * cl, 0 * cl)
    _, ustar = riemann_star(ul, ur, p[:, None] + 0.0 * ex, pg - hyd, zl, zl, cl, cl)
    ubar = 0.5 * (ul + ur)
    vsx = 0.5 * (u[:, None] + gu[None, :]) + (ustar - ubar) * ex
    vsz = 0.5 * (w[:, None] + gw[None, :]) + (ustar - ubar) * ez
    dx, dz = -ex * r, -ez * r
    drho = 2 * m * ((u[:, None] - vsx) * F * dx + (w[:, None] - vsz) * F * dz)   # 2 rho_a m / rho_g, rho_g = rho_a
    return 2 * pstar / rho[:, None] ** 2, drho


def repulsive(fluid, boundary, rp, c_fluid, ip_kernel, ghosts=False):
    """Monaghan-Kos force per unit mass on each fluid particle (docs/equations.md, "Walls: repulsive force");
    with pressure ghosts its range is dx and its factor 1. Pressure ghosts (db = 0) feel none of it."""
    h, c0, h0 = rp[L.R_H], rp[L.R_C0], rp[L.R_SWL_DEPTH]
    k, coef = rp[L.R_KPERP], rp[L.R_MK_COEF]
    x, z, u, w = (fluid[:, i] for i in (L.FX, L.FZ, L.FU, L.FW))
    bx, bz, bu, bw, nx, nz, tx, tz, db = (boundary[:, i] for i in (L.BX, L.BZ, L.BU, L.BW, L.BNX, L.BNZ,
                                                                   L.BTX, L.BTZ, L.BDB))
    dx = x[:, None] - bx[None, :]
    dz = z[:, None] - bz[None, :]
    psi = dx * nx + dz * nz
    xi = dx * tx + dz * tz
    q = psi / (rp[L.R_DX] if ghosts else 2 * h)
    reach = (q > -0.25) & (q < 1) & (np.abs(xi) < db)
    qe = np.clip(q, 0.02, 1.0)
    R = coef * c_fluid[:, None] ** 2 / h * (1 - qe) / np.sqrt(qe)
    with np.errstate(divide="ignore", invalid="ignore"):
        P = 0.5 * (1 + np.cos(np.pi * np.minimum(np.abs(xi) / db, 1.0)))
    zr = (z - rp[L.R_SWL_Z])[:, None] * np.ones_like(psi)
    ez = np.where(zr >= 0, 0.02, np.where(zr >= -h0, np.abs(zr / h0) + 0.02, 1.0))
    up = (u[:, None] - bu[None, :]) * nx + (w[:, None] - bw[None, :]) * nz
    eu = np.where(up >= 0, 0.0, np.minimum(np.abs(k * up) / c0, 1.0))
    f = np.where(reach, R * P * (1.0 if ghosts else ez + eu), 0.0)
    fx, fz = np.sum(f * nx, axis=1), np.sum(f * nz, axis=1)
    # wall friction: nu_w V_k (r.gradW)/(r^2 + eta^2) (v_a - v_k), V_k = db dx
    nu_w, eta2 = rp[L.R_WALL_VISC], rp[L.R_ETA2] * h * h
    r2 = dx ** 2 + dz ** 2
    _, F = kernel(KERNEL_NAMES[int(ip_kernel[0])], np.sqrt(r2) / h, h)
    F = F * rp[L.R_GRAD_SCALE]
    t = nu_w * db[None, :] * rp[L.R_DX] * r2 * F / (r2 + eta2)
    fx += np.sum(t * (u[:, None] - bu[None, :]), axis=1)
    fz += np.sum(t * (w[:, None] - bw[None, :]), axis=1)
    return fx, fz


def density_filter(fluid: np.ndarray, boundary: np.ndarray, rp: np.ndarray, kernel_name: str, bc: str,
                   method: str) -> np.ndarray:
    """Shepard (rho_a = sum W / sum W/rho_b), the hydrostatic Shepard (the same average of
    rho_b + (rho0/c0^2) g.(r_a - r_b)) or MLS (rho_a = sum rho_b V_b W^MLS_ab with
    W^MLS = (beta . (1, x_ab, z_ab)) W, beta = A^-1 e_1, A = sum V_b W (1, x, z)(1, x, z)^T)
    over fluid neighbours and, with DBC, boundary neighbours; brute force, with the
    moment matrix solved by numpy, not by cofactors."""
    h, m = rp[L.R_H], rp[L.R_MASS]
    x, z, rho = fluid[:, L.FX], fluid[:, L.FZ], fluid[:, L.FRHO]
    if bc == "dbc":
        X, Z, R = (np.concatenate(v) for v in ((x, boundary[:, L.BX]), (z, boundary[:, L.BZ]),
                                               (rho, boundary[:, L.BRHO])))
    else:
        X, Z, R = x, z, rho
    dx = x[:, None] - X[None, :]
    dz = z[:, None] - Z[None, :]
    Wk, _ = kernel(kernel_name, np.sqrt(dx ** 2 + dz ** 2) / h, h)
    V = m / R[None, :]
    shepard = np.sum(m * Wk, axis=1) / np.sum(V * Wk, axis=1)
    if method == "shepard":
        return shepard
    if method == "shepard_hydrostatic":
        # each rho_b carried to a's height along the hydrostatic gradient rho0 g / c0^2
        carried = R[None, :] + rp[L.R_RHO0] / rp[L.R_C0] ** 2 * (rp[L.R_GX] * dx + rp[L.R_GZ] * dz)
        return np.sum(V * Wk * carried, axis=1) / np.sum(V * Wk, axis=1)
    out = np.empty(len(x))
    for a in range(len(x)):
        P = np.stack([np.ones_like(dx[a]), dx[a], dz[a]])          # (3, n)
        A = (P * (V[0] * Wk[a])) @ P.T
        beta = np.linalg.solve(A, [1.0, 0.0, 0.0])
        out[a] = np.sum(m * (beta @ P) * Wk[a])
    return out
