"""First-order wavemaker theory (Dean & Dalrymple 2000, ch. 6): the linear
dispersion relation and the height-to-stroke transfer functions of piston and
flap wavemakers. S is the full paddle excursion at the still-water level.

    >>> from sphflume.waves import wavelength, stroke_for_height
    >>> L = wavelength(0.87, 1.17)                      # m
    >>> S = stroke_for_height(0.05, 0.87, 1.17, "flap")  # m
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

G = 9.81
PADDLES = ("piston", "flap", "flap_offset")
# the absorbing paddle's high-pass of its correction displacement cuts off at this many
# times the design frequency (fortran/stepper.f90 absorb_high_pass; docs/equations.md)
ABSORB_HIGH_PASS = 2.0


def _check(name: str, value: float, *, allow_zero: bool = False) -> float:
    value = float(value)
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise ValueError(f"{name}: must be a finite number > 0, got {value!r}")
    return value


def wavenumber(period: float, depth: float, g: float = G) -> float:
    """k solving w^2 = g k tanh(k h), w = 2 pi / T, to machine precision (Newton
    from Fenton & McKee's explicit approximation)."""
    period, depth, g = _check("period", period), _check("depth", depth), _check("g", g)
    w2 = (2.0 * math.pi / period) ** 2
    k0h = w2 * depth / g
    kh = k0h / math.tanh(k0h ** 0.75) ** (2.0 / 3.0)
    for _ in range(50):
        t = math.tanh(kh)
        f = kh * t - k0h
        df = t + kh * (1.0 - t * t)
        step = f / df
        kh -= step
        if abs(step) <= 4 * math.ulp(kh):
            break
    return kh / depth


def wavelength(period: float, depth: float, g: float = G) -> float:
    return 2.0 * math.pi / wavenumber(period, depth, g)


def phase_speed(period: float, depth: float, g: float = G) -> float:
    return wavelength(period, depth, g) / period


def group_velocity(wavelength_m: float, period: float, depth: float) -> float:
    """Linear group speed c_g = c (1 + 2kh / sinh 2kh) / 2 of a wave of known length."""
    kh = 2.0 * math.pi / wavelength_m * depth
    return 0.5 * (1.0 + 2.0 * kh / math.sinh(2.0 * kh)) * wavelength_m / period


def group_speed(period: float, depth: float, g: float = G) -> float:
    return group_velocity(wavelength(period, depth, g), period, depth)


def height_to_stroke(kh: float, paddle: str = "piston", hinge_depth_ratio: float = 0.0) -> float:
    """H/S for a wavemaker in water of relative depth kh.
    piston:       4 sinh^2(kh) / (sinh 2kh + 2kh)
    flap:         hinged at the bed (the paper's eq. 29)
    flap_offset:  hinged l below the bed, hinge_depth_ratio = l/h (SPHysics paddle type 2)"""
    kh = _check("kh", kh)
    # divided through by sinh^2(kh), so that deep water (kh in the hundreds, as the high
    # frequencies of a ramped or irregular signal reach) does not overflow:
    # (sinh 2kh + 2kh) / sinh^2 kh = 2 / tanh kh + 2 kh / sinh^2 kh
    den = 2.0 / math.tanh(kh) + (2.0 * kh / math.sinh(kh) ** 2 if kh < 300.0 else 0.0)
    if paddle == "piston":
        return 4.0 / den
    if paddle in ("flap", "flap_offset"):
        ratio = 0.0 if paddle == "flap" else _check("hinge_depth_ratio", hinge_depth_ratio, allow_zero=True)
        # (cosh kh - 1) / sinh kh = tanh(kh / 2)
        return 4.0 * (1.0 - math.tanh(0.5 * kh) / (kh * (1.0 + ratio))) / den
    raise ValueError(f"paddle: must be one of {', '.join(PADDLES)}, got {paddle!r}")


def stroke_for_height(height: float, period: float, depth: float, paddle: str = "piston",
                      hinge_depth_ratio: float = 0.0, g: float = G) -> float:
    """Full paddle stroke S at the still-water level that makes a wave of height H."""
    height = _check("height", height)
    kh = wavenumber(period, depth, g) * depth
    return height / height_to_stroke(kh, paddle, hinge_depth_ratio)


def height_for_stroke(stroke: float, period: float, depth: float, paddle: str = "piston",
                      hinge_depth_ratio: float = 0.0, g: float = G) -> float:
    stroke = _check("stroke", stroke)
    kh = wavenumber(period, depth, g) * depth
    return stroke * height_to_stroke(kh, paddle, hinge_depth_ratio)


def miche_limit(period: float, depth: float, g: float = G) -> float:
    """Largest height of a non-breaking wave: H/L = 0.142 tanh(kh)."""
    k = wavenumber(period, depth, g)
    return 0.142 * math.tanh(k * depth) * 2.0 * math.pi / k


def paddle_wave(x: float, t, height: float, period: float, depth: float, ramp_time: float = 0.0, g: float = G,
                phase: float = 0.0):
    """First-order far-field wave of a paddle whose displacement at the still-water
    level is X(t) = ramp(t) (S/2) sin(w t) (fortran/paddle.f90): the surface is in
    phase with the paddle velocity, eta = (H/2) cos(w t - k x), and the ramp travels
    at the linear group speed. This is the theoretical phase: nothing is fitted. phase: of
    the paddle's motion, X(t) = ramp(t) (S/2) sin(w t + phase)."""
    import numpy as np
    t = np.asarray(t, float)
    k, w = wavenumber(period, depth, g), 2.0 * math.pi / period
    tau = t - x / group_speed(period, depth, g)
    if ramp_time > 0:
        ramp = np.where(tau <= 0, 0.0, np.where(tau < ramp_time, 0.5 * (1 - np.cos(math.pi * np.clip(tau, 0, ramp_time)
                                                                                    / ramp_time)), 1.0))
    else:
        ramp = (tau > 0).astype(float)
    return 0.5 * height * ramp * np.cos(w * t + phase - k * x)


def ramped_paddle_wave(x: float, t, height: float, period: float, depth: float, ramp_time: float,
                       paddle: str = "piston", hinge_depth_ratio: float = 0.0, g: float = G,
                       phase: float = 0.0):
    """First-order surface elevation at distance x from a paddle started from rest with
    the ramp of fortran/paddle.f90, X(t) = ramp(t) (S/2) sin(w t), ramp = (1 - cos(pi t /
    t_ramp)) / 2: each frequency of the paddle's velocity goes through its own transfer
    function (H/S)(k h) / w with its own wavenumber, e^{-i k x} (the propagating mode; the
    local modes have decayed a wavelength out), so the wave train's front disperses as
    linear theory says. Unlike paddle_wave, whose envelope travels rigidly at the group
    speed, this shows the front's overshoot and the periods it takes to settle: the
    reference for a wave height measured while the train is still arriving, and the way to
    know when it has arrived (steady_wave_time). Fourier synthesis of the paddle signal,
    sampled every period/64 from t = 0 and zero-padded; t may be any times >= 0. phase:
    X(t) = ramp(t) (S/2) sin(w t + phase) (pi/2 for a paddle that starts at full stroke:
    the water sees it start there, at rest)."""
    import numpy as np
    t = np.asarray(t, float)
    stroke = stroke_for_height(height, period, depth, paddle, hinge_depth_ratio, g)
    w0 = 2.0 * math.pi / period
    dt = period / 64.0
    span = max(float(t.max(initial=0.0)), ramp_time) + 40.0 * period
    n = 1 << int(math.ceil(math.log2(2.0 * span / dt)))   # padded: the periodic image stays outside
    ts = np.arange(n) * dt
    r = np.where(ts < ramp_time, 0.5 * (1.0 - np.cos(math.pi * np.clip(ts, 0.0, ramp_time) / max(ramp_time, 1e-300))),
                 1.0) if ramp_time > 0 else np.ones(n)
    dr = np.where(ts < ramp_time, 0.5 * math.pi / max(ramp_time, 1e-300) * np.sin(math.pi * ts / max(ramp_time, 1e-300)),
                  0.0) if ramp_time > 0 else np.zeros(n)
    vel = 0.5 * stroke * (dr * np.sin(w0 * ts + phase) + r * w0 * np.cos(w0 * ts + phase))
    vel[ts > span] = 0.0          # the paddle stops long after the times asked for
    spec = np.fft.rfft(vel)
    freqs = np.fft.rfftfreq(n, dt)
    transfer = np.zeros(freqs.size, complex)
    band = (freqs > 0.05 / period) & (freqs < 8.0 / period)   # where the ramped signal has its energy
    for i in np.flatnonzero(band):
        T_i = 1.0 / freqs[i]
        k = wavenumber(T_i, depth, g)
        transfer[i] = height_to_stroke(k * depth, paddle, hinge_depth_ratio) / (2.0 * math.pi * freqs[i]) \
            * np.exp(-1j * k * x)
    eta = np.fft.irfft(transfer * spec, n)
    return np.interp(t, ts, eta)


def steady_wave_time(x: float, height: float, period: float, depth: float, ramp_time: float,
                     paddle: str = "piston", hinge_depth_ratio: float = 0.0, tolerance: float = 0.01,
                     g: float = G) -> float:
    """When the first-order wave train of a ramped paddle (ramped_paddle_wave) has arrived
    at x: the start of the first wave (zero up-crossing) from which every wave's height is
    within `tolerance` of the steady height. A measured height is compared with the target
    only after it, so the front's dispersion is not counted as loss or gain."""
    import numpy as np
    cg = group_speed(period, depth, g)
    t = np.arange(0.0, ramp_time + x / cg + 60.0 * period, period / 200.0)
    eta = ramped_paddle_wave(x, t, height, period, depth, ramp_time, paddle, hinge_depth_ratio, g)
    up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
    heights = np.array([eta[a:b].max() - eta[a:b].min() for a, b in zip(up[:-1], up[1:])])
    bad = np.flatnonzero(np.abs(heights / height - 1.0) > tolerance)
    first = 0 if bad.size == 0 else bad[-1] + 1
    if first >= heights.size - 5:
        raise ValueError(f"the wave train at x = {x:g} m does not settle within {tolerance:.0%} in 60 periods")
    return float(t[up[first]])


def _paddle_profile(paddle: str, depth: float, hinge_below_bed: float, z):
    """Horizontal paddle velocity at heights z (-h..0), per unit velocity at the still-water level."""
    if paddle == "piston":
        return z * 0.0 + 1.0
    arm = depth + (hinge_below_bed if paddle == "flap_offset" else 0.0)
    return (arm + z) / arm


def evanescent_wavenumbers(period: float, depth: float, count: int = 60, g: float = G) -> list[float]:
    """k_n (n = 1..count) of the local modes cos(k_n (h + z)) e^{-k_n x}, the roots of
    w^2 = -g k_n tan(k_n h) with k_n h in ((n - 1/2) pi, n pi), by bisection."""
    w2 = (2.0 * math.pi / period) ** 2
    out = []
    for n in range(1, count + 1):
        lo, hi = (n - 0.5) * math.pi + 1e-12, n * math.pi - 1e-12
        f = lambda q: w2 * depth / g + q * math.tan(q)  # noqa: E731  (q = k_n h)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if f(lo) * f(mid) <= 0:
                hi = mid
            else:
                lo = mid
        out.append(0.5 * (lo + hi) / depth)
    return out


def paddle_surface_transfer(x, period: float, depth: float, paddle: str = "piston",
                            hinge_below_bed: float = 0.0, modes: int = 60, g: float = G):
    """Complex ratio of the surface elevation at distance x in front of a paddle to the
    paddle's velocity at the still-water level, for motion at the wave period, from
    linear wavemaker theory with the local (evanescent) modes: with velocity
    U(t) = Re(U e^{iwt}), eta(x, t) = Re(T U e^{iwt}). Modes Z_m(z) (cosh k(h+z) and
    cos k_n(h+z)) are fitted to the paddle's velocity profile by orthogonality;
    eta = -(1/g) d(phi)/dt at z = 0. Far from the paddle |T| w = H/S. x >= 0, a number
    (gives a complex) or an array (gives an array)."""
    import numpy as np
    xs = np.asarray(x, dtype=float)
    if np.any(xs < 0):
        raise ValueError(f"x: the theory holds in front of the paddle, x >= 0 (got {xs.min():g})")
    w = 2.0 * math.pi / period
    k = wavenumber(period, depth, g)
    zq, wq = np.polynomial.legendre.leggauss(400)
    z = 0.5 * depth * (zq - 1.0)          # -h..0
    wz = 0.5 * depth * wq
    f = _paddle_profile(paddle, depth, hinge_below_bed, z)
    Z0 = np.cosh(k * (depth + z))
    total = (1j * w / g) * np.sum(wz * f * Z0) * math.cosh(k * depth) / (1j * k * np.sum(wz * Z0 * Z0)) \
        * np.exp(-1j * k * xs)
    for kn in evanescent_wavenumbers(period, depth, modes, g):
        Zn = np.cos(kn * (depth + z))
        total = total + (1j * w / g) * np.sum(wz * f * Zn) * math.cos(kn * depth) / (kn * np.sum(wz * Zn * Zn)) \
            * np.exp(-kn * xs)
    return complex(total) if xs.ndim == 0 else total


def absorption_coefficients(period: float, depth: float, paddle: str, gap: float, hinge_below_bed: float = 0.0,
                            g: float = G) -> dict[str, float]:
    """Coefficients of first-order active absorption at the design frequency
    (docs/equations.md, "Absorbing paddle"): the surface measured `gap` in front of
    the face the theory assumes (the caller subtracts wavemaker.absorbing_face), eta_m,
    minus what the paddle's own motion makes there,
    eta_self = c_u U + c_x X (the transfer above, near field included), is the incoming
    wave plus its reflection off a fixed paddle, 2 a cos(k gap); the paddle cancels
    the reflection by moving -G a more, G = w S/H. The stepper solves for the
    correction velocity (fortran/stepper.f90 absorb_update), with eta_hp the surface less
    its slow mean and X_c,w the design-frequency part of the correction's displacement
    (from its high-pass at ABSORB_HIGH_PASS w, exact at w):
        U_c = -G (eta_hp - c_u U_target - c_x (X_target + X_c,w)) / (2 cos(k gap) - G c_u)
              - (X_c - X_c,w) / T."""
    w = 2.0 * math.pi / period
    k = wavenumber(period, depth, g)
    far = paddle_surface_transfer(1e3 * 2 * math.pi / k, period, depth, paddle, hinge_below_bed, g=g)
    gain = 1.0 / abs(far)                     # w S / H: paddle velocity per unit surface elevation
    t = paddle_surface_transfer(gap, period, depth, paddle, hinge_below_bed, g=g)
    return dict(gain=gain, c_u=t.real, c_x=-w * t.imag, two_cos_kd=2.0 * math.cos(k * gap))


# ---------------------------------------------------------------- second order (regular waves)
def stokes_second_harmonic(height: float, period: float, depth: float, g: float = G) -> float:
    """Amplitude of the bound second harmonic of a Stokes wave of height H,
    a2 = (H^2 k / 16) cosh kh (2 + cosh 2kh) / sinh^3 kh (Dean & Dalrymple 2000), so that
    eta = (H/2) cos(theta) + a2 cos(2 theta): crests sharpened, troughs flattened."""
    height = _check("height", height)
    k = wavenumber(period, depth, g)
    kh = k * depth
    return height ** 2 * k / 16.0 * math.cosh(kh) * (2.0 + math.cosh(2.0 * kh)) / math.sinh(kh) ** 3


def paddle_swept_depth(depth: float, paddle: str = "piston", hinge_depth_ratio: float = 0.0) -> float:
    """The depth integral of the paddle's shape f(z) (its displacement per unit displacement
    at the still-water level): h for a piston, h (1/2 + r) / (1 + r) for a flap hinged r h
    below the bed (h/2 hinged at the bed): the volume it sweeps per unit stroke."""
    depth = _check("depth", depth)
    if paddle == "piston":
        return depth
    if paddle in ("flap", "flap_offset"):
        r = 0.0 if paddle == "flap" else _check("hinge_depth_ratio", hinge_depth_ratio, allow_zero=True)
        return depth * (0.5 + r) / (1.0 + r)
    raise ValueError(f"paddle: must be one of {', '.join(PADDLES)}, got {paddle!r}")


def second_order_paddle_amplitude(height: float, period: float, depth: float, paddle: str = "piston",
                                  hinge_depth_ratio: float = 0.0, g: float = G) -> float:
    """Amplitude X2 of the paddle's second-harmonic motion at the still-water level: with
    X(t) = (S/2) sin(w t) + X2 sin(2 w t) the paddle makes the Stokes wave's bound second
    harmonic and no free one, in the long-wave (depth-integrated, flux) approximation of
    Madsen (1971):
        X2 = H^2 / (32 h_f) (3 cosh kh / sinh^3 kh - 2 / m1),
    m1 = H/S of first-order theory for this paddle, h_f = paddle_swept_depth. For a piston
    (h_f = h) it is Madsen's formula; for a flap the same flux balance over the flap's
    shape, whose second-order boundary terms integrate to their surface value
    (docs/equations.md). In shallow water it tends to a2 / (2 k h_f), the bound wave's flux."""
    height = _check("height", height)
    kh = wavenumber(period, depth, g) * depth
    m1 = height_to_stroke(kh, paddle, hinge_depth_ratio)
    h_f = paddle_swept_depth(depth, paddle, hinge_depth_ratio)
    return height ** 2 / (32.0 * h_f) * (3.0 * math.cosh(kh) / math.sinh(kh) ** 3 - 2.0 / m1)


def second_order_piston_amplitude(height: float, period: float, depth: float, g: float = G) -> float:
    """Madsen's (1971) piston correction: second_order_paddle_amplitude for a piston."""
    return second_order_paddle_amplitude(height, period, depth, "piston", g=g)


def _depth_quadrature(depth: float, panels: int):
    """Points and weights over -depth..0: `panels` equal panels of 32-point Gauss-Legendre
    (a single rule of this many points costs seconds in numpy's eigenvalue solver)."""
    import numpy as np
    zq, wq = _gauss_legendre(32)
    edges = np.linspace(-depth, 0.0, panels + 1)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    return (mid[:, None] + half[:, None] * zq[None, :]).ravel(), (half[:, None] * wq[None, :]).ravel()


@functools.lru_cache(maxsize=None)
def _gauss_legendre(n: int):
    import numpy as np
    return np.polynomial.legendre.leggauss(n)


@dataclass(frozen=True)
class SecondOrderWavemaker:
    """Complex amplitudes (eta ~ Re(A e^{2iwt}) at the paddle's mean position) of the
    superharmonic waves a regular first-order paddle motion X(t) = (S/2) sin(wt) makes,
    from the full second-order wavemaker theory with the first-order local modes (as
    Schaffer 1996; our derivation, docs/equations.md), and the second-harmonic paddle motion
    that cancels the free one."""
    first: complex      # first-order progressive wave, |first| = H/2
    bound: complex      # bound (Stokes) second harmonic, |bound| = a2
    free: complex       # free second harmonic left by first-order motion
    per_unit_x2: complex  # free wave per unit complex amplitude of the paddle's 2w motion
    x2: float           # X(t) = (S/2) sin(wt) + x2 sin(2wt + phase2) makes no free wave
    phase2: float


def second_order_wavemaker(height: float, period: float, depth: float, paddle: str = "piston",
                           hinge_depth_ratio: float = 0.0, modes: int = 80, g: float = G,
                           quadrature: int = 40) -> SecondOrderWavemaker:
    """The superharmonic (2w) part of the second-order wavemaker problem, solved by
    eigenfunction expansion (docs/equations.md, "Second-order generation"):
    first order phi1 = Re(sum_j A_j cosh k_j(h+z) e^{-i k_j x} e^{iwt}) over the progressive
    (k_0) and `modes` local modes (k_j = -i kappa_j), fitted to the paddle profile f(z);
    second order: for every pair (j, l) of first-order modes the free-surface forcing
    makes a forced wave of wavenumber k_j + k_l, and the free waves at 2w (progressive K_0
    and local modes) take up what the paddle's second-order condition
        u2(0, z) = f X2' - X1 d(u1)/dx + w1 dX1/dz
    leaves after the forced waves' flux. The free progressive amplitude is the
    projection on cosh K_0(h+z). Returns the waves at x = 0 and the second-harmonic
    paddle motion that cancels the free wave."""
    import numpy as np
    height = _check("height", height)
    w = 2.0 * math.pi / period
    nu = w * w / g
    h = _check("depth", depth)
    r = hinge_depth_ratio if paddle == "flap_offset" else 0.0
    if paddle not in PADDLES:
        raise ValueError(f"paddle: must be one of {', '.join(PADDLES)}, got {paddle!r}")
    arm = h * (1.0 + r)
    z, wz = _depth_quadrature(h, quadrature)
    f = np.ones_like(z) if paddle == "piston" else (arm + z) / arm
    fz = np.zeros_like(z) if paddle == "piston" else np.full_like(z, 1.0 / arm)
    k = np.array([wavenumber(period, h, g)] + [-1j * q for q in evanescent_wavenumbers(period, h, modes, g)],
                 dtype=complex)
    stroke = height / height_to_stroke(k[0].real * h, paddle, r)
    xi = -0.5j * stroke                         # X1(t) = Re(xi e^{iwt}) = (S/2) sin wt
    Z = np.cosh(np.outer(z + h, k))            # (nz, modes)
    N = (wz[:, None] * Z * Z).sum(axis=0)
    A = -w * xi * (wz[:, None] * f[:, None] * Z).sum(axis=0) / (k * N)
    a = A * np.cosh(k * h)                      # phi1 at z = 0 per mode
    first = complex(-1j * w / g * a[0])          # eta1 = -(1/g) phi1_t
    # free-surface forcing at 2w, pair (j from phi, l from the bracket), summed both ways
    kj, kl = k[:, None], k[None, :]
    q = a[:, None] * a[None, :] * (-1j * w * (nu * nu - kj * kl) + 0.5j * w * (kl * kl - nu * nu))
    q = q + q.T
    kap = kj + kl
    P = 0.5 * q / (g * kap * np.sinh(kap * h) - 4.0 * w * w * np.cosh(kap * h))   # 0.5: each pair twice
    # bound wave: the (0, 0) pair's eta2 = -(1/g)(phi2_t + |grad phi1|^2 / 2 + eta1 phi1_tz), each
    # product's 2w amplitude half the product of the amplitudes
    bound = complex(-(1.0 / g) * (2j * w * P[0, 0] * np.cosh(2 * k[0] * h)
                                  + 0.25 * a[0] ** 2 * (nu * nu - k[0] ** 2) + 0.5 * nu * nu * a[0] ** 2))
    K0 = wavenumber(period / 2.0, h, g)
    Z2 = np.cosh(K0 * (z + h))
    N2 = float(np.sum(wz * Z2 * Z2))
    # the forced waves' flux through x = 0 on cosh K0(h+z), analytically per pair
    def proj(kk):
        return 0.5 * (np.sinh((kk + K0) * h) / (kk + K0) + np.sinh((kk - K0) * h) / (kk - K0))
    forced = np.sum(-1j * kap * P * proj(kap))
    # the paddle's second-order condition at 2w (half of each product's amplitude)
    phi_z = (np.sinh(np.outer(z + h, k)) * (A * k)[None, :]).sum(axis=1)
    phi_xx = (Z * (-(k * k) * A)[None, :]).sum(axis=1)
    rhs = 0.5 * xi * (fz * phi_z - f * phi_xx)
    d0 = (np.sum(wz * rhs * Z2) - forced) / (-1j * K0 * N2)
    free = complex(-(2j * w / g) * d0 * math.cosh(K0 * h))
    # a paddle motion Re(xi2 e^{2iwt}) f(z) adds rhs = 2iw xi2 f
    per = complex(-(2j * w / g) * (2j * w * np.sum(wz * f * Z2)) / (-1j * K0 * N2) * math.cosh(K0 * h))
    xi2 = -free / per
    # Re(xi2 e^{2iwt}) = |xi2| sin(2wt + phase2) with phase2 = arg(i xi2)
    return SecondOrderWavemaker(first, bound, free, per, abs(xi2), float(np.angle(1j * xi2)))
