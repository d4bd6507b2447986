"""Irregular waves: target spectra (JONSWAP, Pierson-Moskowitz), the regular components
a paddle is driven with, and the analysis of a gauge record into a spectrum with its
significant height Hm0 and peak period Tp.

    >>> from sphflume.irregular import spectrum_components, welch_spectrum, hm0
    >>> f, a, phase = spectrum_components("jonswap", hs=0.04, tp=1.0, count=200, seed=1)

Spectra are in frequency f [Hz], S(f) in m^2/Hz, scaled so that the zeroth moment
m0 = integral of S df equals (Hs / 4)^2 over the band generated."""
from __future__ import annotations

import math

import numpy as np

SPECTRA = ("jonswap", "pierson_moskowitz")
# the band the paddle is driven over, in units of the peak frequency: below 0.5 fp a
# JONSWAP / PM spectrum holds under 1e-6 of its energy, above 3 fp about 1% (f^-5 tail)
BAND = (0.5, 3.0)


def spectrum_shape(kind: str, f: np.ndarray, tp: float, gamma: float = 3.3) -> np.ndarray:
    """Unscaled spectral shape at frequencies f: Pierson-Moskowitz f^-5 exp(-5/4 (fp/f)^4),
    JONSWAP the same times gamma^r, r = exp(-(f - fp)^2 / (2 sigma^2 fp^2)),
    sigma = 0.07 (f <= fp) or 0.09 (f > fp) (Hasselmann et al. 1973)."""
    f = np.asarray(f, dtype=float)
    fp = 1.0 / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = np.where(f > 0, f ** -5.0 * np.exp(-1.25 * (fp / np.where(f > 0, f, 1.0)) ** 4), 0.0)
    if kind == "pierson_moskowitz":
        return s
    if kind == "jonswap":
        sigma = np.where(f <= fp, 0.07, 0.09)
        return s * gamma ** np.exp(-((f - fp) ** 2) / (2.0 * sigma ** 2 * fp ** 2))
    raise ValueError(f"spectrum: must be one of {', '.join(SPECTRA)}, got {kind!r}")


def spectrum_components(kind: str, hs: float, tp: float, count: int, seed: int,
                        gamma: float = 3.3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f [Hz], amplitude [m], phase [rad]) of `count` components equally spaced over
    BAND x fp (midpoints), amplitudes sqrt(2 S(f) df) scaled so that sum a^2 / 2 = (Hs/4)^2,
    random phases from the seed. The record repeats after 1 / df."""
    f_lo, f_hi = BAND[0] / tp, BAND[1] / tp
    df = (f_hi - f_lo) / count
    f = f_lo + (np.arange(count) + 0.5) * df
    s = spectrum_shape(kind, f, tp, gamma)
    a = np.sqrt(2.0 * s * df)
    a *= (hs / 4.0) / math.sqrt(0.5 * float(np.sum(a ** 2)))
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, count)
    return f, a, phase


def repeat_period(tp: float, count: int) -> float:
    """The components' common period 1 / df: a record longer than this repeats itself."""
    return count * tp / (BAND[1] - BAND[0])


def target_spectrum(kind: str, f: np.ndarray, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """S(f) [m^2/Hz] of the target, scaled over BAND to m0 = (Hs/4)^2 (as generated)."""
    n = 4000
    df = (BAND[1] - BAND[0]) / tp / n
    fine = BAND[0] / tp + (np.arange(n) + 0.5) * df     # midpoint rule
    m0 = float(np.sum(spectrum_shape(kind, fine, tp, gamma))) * df
    inside = (np.asarray(f) >= BAND[0] / tp) & (np.asarray(f) <= BAND[1] / tp)
    return np.where(inside, spectrum_shape(kind, f, tp, gamma) * (hs / 4.0) ** 2 / m0, 0.0)


def welch_spectrum(t: np.ndarray, eta: np.ndarray, segment: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided spectral density (f [Hz], S [m^2/Hz]) of a uniformly sampled record by
    Welch's method: Hann-windowed segments of `segment` seconds overlapping by half, the
    mean removed; normalised so that sum S df equals the record's variance (Parseval)."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    dt = float(np.median(np.diff(t)))
    n = int(round(segment / dt))
    if n < 8 or n > eta.size:
        raise ValueError(f"segment: {segment:g} s is not between 8 samples and the record ({eta.size * dt:.4g} s)")
    step = n // 2
    window = np.hanning(n)
    scale = 1.0 / (np.sum(window ** 2) / dt)          # density: m^2/Hz
    spectra = []
    for start in range(0, eta.size - n + 1, step):
        piece = eta[start:start + n] - np.mean(eta[start:start + n])
        spectra.append(np.abs(np.fft.rfft(piece * window)) ** 2 * scale)
    s = np.mean(spectra, axis=0)
    s[1:-1 if n % 2 == 0 else None] *= 2.0            # one-sided: fold the negative frequencies
    return np.fft.rfftfreq(n, dt), s


def hm0(f: np.ndarray, s: np.ndarray) -> float:
    """Spectral significant height 4 sqrt(m0)."""
    df = float(f[1] - f[0])
    return 4.0 * math.sqrt(float(np.sum(s)) * df)


def peak_period(f: np.ndarray, s: np.ndarray) -> float:
    """Tp from the spectral peak, refined by the parabola through it and its neighbours."""
    i = int(np.argmax(s[1:])) + 1
    if 1 <= i < len(s) - 1:
        a, b, c = s[i - 1], s[i], s[i + 1]
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den != 0 else 0.0
    else:
        shift = 0.0
    return 1.0 / (f[i] + shift * (f[1] - f[0]))


def record_start(ramp_time: float, tp: float, depth: float, x: float) -> float:
    """When the irregular record at x is fully developed: the ramp, then the travel of
    the slowest (highest-frequency) component of the band at its group speed."""
    from .waves import group_speed
    return ramp_time + x / group_speed(tp / BAND[1], depth)


def linear_surface(x: float, t: np.ndarray, kind: str, hs: float, tp: float, count: int, seed: int,
                   gamma: float, depth: float) -> np.ndarray:
    """The first-order far-field surface at x of the components a paddle is driven with,
    eta = sum a cos(w t + phase - k x) (a paddle X = sum (a / (H/S)) sin(w t + phase): the
    surface in phase with the paddle velocity, as waves.paddle_wave), without the ramp:
    the sea this seed and record would show if the flume were exact."""
    from .waves import wavenumber
    f, a, phase = spectrum_components(kind, hs, tp, count, seed, gamma)
    k = np.array([wavenumber(1.0 / fi, depth) for fi in f])
    t = np.asarray(t, dtype=float)
    return np.cos(np.outer(t, 2.0 * math.pi * f) + (phase - k * x)) @ a


def gauge_sea_states(run_file, segment_periods: float = 16.0) -> list[dict]:
    """Per gauge of an irregular-wave run: name, x, the analysed record (from record_start
    to the end), Welch spectrum (f, S), Hm0 and Tp; and hm0_linear, tp_linear: the same
    analysis of linear_surface over the same samples. A record shorter than the components'
    repeat period does not hold the target's variance (its Hm0 differs from Hs by the
    phases' beating over the window, ~10% for 57 s of an 80 s period): measured against
    hm0_linear, that sampling error is taken out and what is left is the flume's."""
    import h5py
    with h5py.File(run_file, "r") as f:
        attrs = dict(f.attrs)
        recs = sorted([(n, float(f["gauges"][n].attrs["x"]), f["gauges"][n]["time"][:], f["gauges"][n]["eta"][:])
                       for n in f.get("gauges", {})], key=lambda r: r[1])
    tp = float(attrs["wave_period"])
    depth = float(attrs["still_water_level"])
    out = []
    for name, x, t, eta in recs:
        sel = t >= record_start(float(attrs["ramp_time"]), tp, depth, x)
        if sel.sum() < 2 or t[sel][-1] - t[sel][0] < segment_periods * tp:
            out.append(dict(name=name, x=x, duration=float(t[sel][-1] - t[sel][0]) if sel.sum() > 1 else 0.0,
                            f=None, s=None, hm0=float("nan"), tp=float("nan"), hm0_linear=float("nan"),
                            tp_linear=float("nan")))
            continue
        fr, s = welch_spectrum(t[sel], eta[sel], segment_periods * tp)
        lin = linear_surface(x, t[sel], str(attrs["spectrum"]), float(attrs["wave_height"]), tp,
                             int(attrs["spectrum_components"]), int(attrs["spectrum_seed"]),
                             float(attrs["spectrum_gamma"]), depth)
        fl, sl = welch_spectrum(t[sel], lin, segment_periods * tp)
        out.append(dict(name=name, x=x, duration=float(t[sel][-1] - t[sel][0]), f=fr, s=s, hm0=hm0(fr, s),
                        tp=peak_period(fr, s), hm0_linear=hm0(fl, sl), tp_linear=peak_period(fl, sl)))
    return out
