"""First-order wavemaker theory (Dean & Dalrymple 2000, ch. 6): the linear
dispersion relation and the height-to-stroke transfer functions of piston and
flap wavemakers. S is the full paddle excursion at the still-water level.

    >>> from sphflume.waves import wavelength, stroke_for_height
    >>> L = wavelength(0.87, 1.17)                      # m
    >>> S = stroke_for_height(0.05, 0.87, 1.17, "flap")  # m
"""
from __future__ import annotations

import math

G = 9.81
PADDLES = ("piston", "flap", "flap_offset")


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
    den = math.sinh(2 * kh) + 2 * kh
    if paddle == "piston":
        return 4.0 * math.sinh(kh) ** 2 / den
    if paddle in ("flap", "flap_offset"):
        ratio = 0.0 if paddle == "flap" else _check("hinge_depth_ratio", hinge_depth_ratio, allow_zero=True)
        s, c = math.sinh(kh), math.cosh(kh)
        return 4.0 * s * (s - (c - 1.0) / (kh * (1.0 + ratio))) / den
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
