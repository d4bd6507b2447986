"""Analysis of regular-wave gauge records: zero-up-crossing height and period,
a least-squares harmonic fit, and the incident/reflected split of two gauges
(Goda & Suzuki 1976)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class WaveStats:
    height: float      # mean zero-up-crossing height [m]
    period: float      # mean zero-up-crossing period [s]
    count: int         # number of complete waves used


def zero_crossing_stats(t: np.ndarray, eta: np.ndarray) -> WaveStats:
    """Mean height and period of the complete waves between zero up-crossings
    (of the record minus its mean), crossing times linearly interpolated."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    ok = np.isfinite(eta)
    t, eta = t[ok], eta[ok] - np.mean(eta[ok])
    up = np.nonzero((eta[:-1] < 0) & (eta[1:] >= 0))[0]
    if up.size < 2:
        return WaveStats(float("nan"), float("nan"), 0)
    tc = t[up] - eta[up] * (t[up + 1] - t[up]) / (eta[up + 1] - eta[up])
    heights = [eta[a:b + 1].max() - eta[a:b + 1].min() for a, b in zip(up[:-1], up[1:])]
    return WaveStats(float(np.mean(heights)), float(np.mean(np.diff(tc))), len(heights))


def harmonic_fit(t: np.ndarray, eta: np.ndarray, period: float) -> complex:
    """Complex amplitude A of eta ~ Re(A exp(i w t)) + c by least squares."""
    return harmonics(t, eta, period, 1)[0]


def harmonics(t: np.ndarray, eta: np.ndarray, period: float, count: int = 2) -> list[complex]:
    """Complex amplitudes A_n of eta ~ sum_n Re(A_n exp(i n w t)) + c, n = 1..count,
    fitted jointly by least squares (the second harmonic of a Stokes wave, free or bound)."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    ok = np.isfinite(eta)
    w = 2 * math.pi / period
    cols = []
    for n in range(1, count + 1):
        cols += [np.cos(n * w * t[ok]), -np.sin(n * w * t[ok])]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols + [np.ones(ok.sum())]), eta[ok], rcond=None)
    return [complex(coef[2 * i], coef[2 * i + 1]) for i in range(count)]


def reflection_two_gauges(t: np.ndarray, eta1: np.ndarray, eta2: np.ndarray, spacing: float,
                          wavenumber: float, period: float) -> tuple[float, float, float]:
    """Incident and reflected amplitudes and the reflection coefficient from two
    gauges `spacing` apart (gauge 2 further from the paddle). With waves
    a_I exp(i(wt - kx)) + a_R exp(i(wt + kx)):  A1 = a_I + a_R,
    A2 = a_I exp(-ik dx) + a_R exp(ik dx). Ill-posed when k dx is near a multiple of pi."""
    kd = wavenumber * spacing
    if abs(math.sin(kd)) < 0.1:
        raise ValueError(f"spacing: k * spacing = {kd:.3f} is too close to a multiple of pi for the "
                         "two-gauge method")
    A1, A2 = harmonic_fit(t, eta1, period), harmonic_fit(t, eta2, period)
    e = np.exp(1j * kd)
    # [1 1; 1/e e] [aI aR] = [A1 A2]
    det = e - 1 / e
    a_i = (A1 * e - A2) / det
    a_r = (A2 - A1 / e) / det
    return abs(a_i), abs(a_r), abs(a_r) / abs(a_i)


def spatial_components(x: np.ndarray, amplitudes: np.ndarray, wavenumbers: list[float]) -> tuple[np.ndarray, float]:
    """Complex amplitudes c_j of waves exp(i(wt - kappa_j x)) that together make the complex
    amplitudes A(x) measured at gauges x (A as from `harmonics`, eta ~ Re(A exp(iwt))):
        A(x) = sum_j c_j exp(-i kappa_j x),
    by least squares over the gauges (Mansard & Funke's array method, any set of kappa:
    +k runs away from the paddle, -k back to it, 0 is a spatially uniform oscillation).
    Returns (c, the rms residual over the gauges relative to the rms of A)."""
    x, amplitudes = np.asarray(x, float), np.asarray(amplitudes, complex)
    if x.size < len(wavenumbers):
        raise ValueError(f"x: {x.size} gauges cannot separate {len(wavenumbers)} components")
    m = np.exp(-1j * np.outer(x, np.asarray(wavenumbers, float)))
    if np.linalg.cond(m) > 100.0:
        raise ValueError(f"x: the gauges do not separate wavenumbers {list(wavenumbers)} (condition "
                         f"number {np.linalg.cond(m):.3g}); spread them over more of the beat lengths")
    c, *_ = np.linalg.lstsq(m, amplitudes, rcond=None)
    resid = np.sqrt(np.mean(np.abs(m @ c - amplitudes) ** 2) / np.mean(np.abs(amplitudes) ** 2))
    return c, float(resid)


@dataclass
class SecondOrderSplit:
    """First and second harmonic along a flume, split into the waves that make them
    (complex amplitudes at x = 0, eta ~ Re(A exp(i(nwt - kappa x))))."""
    k1: float                 # first-harmonic wavenumber [1/m]
    k2: float                 # free wavenumber at twice the frequency [1/m]
    incident: complex         # first harmonic running down the flume
    reflected: complex        # first harmonic coming back
    bound: complex            # second harmonic at 2 k1, tied to the incident wave
    free: complex             # second harmonic at k2, free (what first-order generation sends)
    residual_first: float     # rms misfit / rms of the data, first harmonic
    residual_second: float    # the same, second harmonic


def second_order_split(x: np.ndarray, first: np.ndarray, second: np.ndarray, period: float,
                       depth: float) -> SecondOrderSplit:
    """Split the first-harmonic amplitudes A1(x) at gauges x into incident and reflected
    waves (+-k1), and the second-harmonic amplitudes A2(x) into the incident wave's bound
    harmonic (2 k1) and a free wave (k2, the dispersion relation's at 2w), by
    `spatial_components`. Not fitted: the reflected wave's bound harmonic (K_r^2 of the
    incident's; at gauges L/4 apart it is indistinguishable from the incident's), a free
    wave coming back, and the incident-reflected interaction (K_r of the bound wave, uniform
    along the flume). A paddle that makes only the bound harmonic gives free = 0;
    first-order generation gives a free wave that beats with the bound one over
    2 pi / (k2 - 2 k1)."""
    from .waves import wavenumber
    k1, k2 = wavenumber(period, depth), wavenumber(period / 2, depth)
    (inc, ref), r1 = spatial_components(x, first, [k1, -k1])
    (b, f), r2 = spatial_components(x, second, [2 * k1, k2])
    return SecondOrderSplit(k1, k2, complex(inc), complex(ref), complex(b), complex(f), r1, r2)


@dataclass
class PaddleFace:
    """Where the water sees a paddle: the first harmonic along a reflection-free flume
    fitted by linear wavemaker theory of a paddle whose face is `offset` ahead of the
    nominal one, A(x) = scale * A_theory(x - offset)."""
    offset: float          # m, ahead of the nominal face
    scale: float           # the wave's amplitude over theory's
    misfit: float          # rms |fit - A| / rms |A|
    lead_unshifted: float  # rad: the phase of A over theory with offset 0 (a least-squares complex ratio)
    misfit_unshifted: float


def paddle_face_fit(x: np.ndarray, amplitudes: np.ndarray, period: float, depth: float, paddle: str,
                    velocity: float, offsets: np.ndarray, hinge_below_bed: float = 0.0) -> PaddleFace:
    """The offset (from the candidates `offsets`, m) and real scale that best fit the
    complex first-harmonic amplitudes A(x) (eta ~ Re(A e^{iwt}), as from `harmonics`) of
    a paddle moving with velocity Re(velocity e^{iwt}) at the still-water level, by
    linear theory with the near field (waves.paddle_surface_transfer) at x - offset.
    A shift of the face moves the far field's phase by k offset and the near field's by
    less, so near and far gauges together tell it from a plain phase lead."""
    from .waves import paddle_surface_transfer
    x, a = np.asarray(x, float), np.asarray(amplitudes, complex)
    offsets = np.asarray(offsets, float)
    if offsets.max() >= x.min():
        raise ValueError(f"offsets: up to {offsets.max():g} m would put the face at or beyond the first gauge "
                         f"({x.min():g} m), where the theory does not hold")
    norm = float(np.sqrt(np.mean(np.abs(a) ** 2)))
    best = None
    for d in offsets:
        th = velocity * paddle_surface_transfer(x - d, period, depth, paddle, hinge_below_bed)
        scale = float(np.real(np.vdot(th, a)) / np.real(np.vdot(th, th)))
        misfit = float(np.sqrt(np.mean(np.abs(scale * th - a) ** 2))) / norm
        if best is None or misfit < best[0]:
            best = (misfit, float(d), scale)
    th0 = velocity * paddle_surface_transfer(x, period, depth, paddle, hinge_below_bed)
    c0 = np.vdot(th0, a) / np.vdot(th0, th0)
    m0 = float(np.sqrt(np.mean(np.abs(c0 * th0 - a) ** 2))) / norm
    return PaddleFace(best[1], best[2], best[0], float(np.angle(c0)), m0)
