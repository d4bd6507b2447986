"""Floating-body records: steady-state heave amplitude, peak speeds, and the water
speed around the body (the paper's figures 6-8)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .wave_analysis import harmonic_fit, reflection_two_gauges, zero_crossing_stats
from .waves import group_velocity, wavenumber


@dataclass
class BodyResponse:
    name: str
    window: tuple[float, float]   # steady-state window used [s]
    heave_height: float           # mean peak-to-trough heave (zero crossings) [m]
    heave_amplitude: float        # first-harmonic amplitude at the wave period [m]
    heave_period: float           # zero-crossing period of the heave [s]
    peak_heave_speed: float       # max |w| in the window [m/s]
    wave_height: float            # target wave height H (the wavemaker's) [m]


@dataclass
class PeakWaterSpeed:
    speed: float                  # max fluid speed near the body over the window [m/s]
    time: float
    x: float
    z: float
    where: str                    # "bottom corner", "top corner", "bottom", "side", ...
    snapshot: int


def _wave_attrs(f: h5py.File) -> tuple[float, float, float, float]:
    """Period, wavelength, depth and the linear group speed of a run's wave."""
    T, L, depth = f.attrs["wave_period"], f.attrs["wavelength"], f.attrs["still_water_level"]
    return float(T), float(L), float(depth), group_velocity(L, T, depth)


def absorbing_paddle(f: h5py.File) -> bool:
    return bool(f.attrs.get("absorbing_paddle", False))


def steady_window(f: h5py.File, x: float) -> tuple[float, float]:
    """The steady state at a body at x: from when the fully ramped wave has reached x
    (linear group speed) plus one period, to when the wave the body reflects, sent
    back by the paddle, can first be back (the front of the wave train, 3 x / c_g),
    or the end of the record with an absorbing paddle."""
    T, _, _, cg = _wave_attrs(f)
    t_end = float(f["snapshots/time"][-1])
    lo = min(f.attrs["ramp_time"] + x / cg + T, t_end)
    hi = t_end if absorbing_paddle(f) else min(t_end, 3.0 * x / cg)
    return lo, max(lo, hi)


def body_response(run_file: str | Path, name: str | None = None) -> BodyResponse:
    with h5py.File(run_file, "r") as f:
        name = name or next(iter(f["bodies"]))
        g = f["bodies"][name]
        t, z, w = g["time"][:], g["z"][:], g["w"][:]
        x0 = g.attrs["x0"]
        T, H = f.attrs["wave_period"], f.attrs["wave_height"]
        lo, hi = steady_window(f, x0)
    sel = (t >= lo) & (t <= hi)
    if sel.sum() < 4:   # the run ended before the steady state
        nan = float("nan")
        return BodyResponse(name, (lo, hi), nan, nan, nan, nan, float(H))
    stats = zero_crossing_stats(t[sel], z[sel])
    amp = abs(harmonic_fit(t[sel], z[sel], T)) if sel.sum() > 3 else float("nan")
    return BodyResponse(name, (lo, hi), stats.height, amp, stats.period,
                        float(np.abs(w[sel]).max()) if sel.any() else float("nan"), float(H))


# ---------------------------------------------------------------- the wave that reaches the body
@dataclass
class IncidentWave:
    method: str                   # "companion" or "two-gauge split"
    height: float                 # incident wave height at the body: 2 x first-harmonic amplitude [m]
    window: tuple[float, float]   # window of the records used [s]
    source: str                   # companion file and gauge, or the two gauges
    reflection: float = float("nan")   # K_r (split only)
    amplitude: complex = complex("nan")   # complex first harmonic, Re(A exp(i w t)) (companion only)


def companion_incident(companion: str | Path, x_body: float, window: tuple[float, float]) -> IncidentWave:
    """The wave at the body's position in a run of the same flume without the body:
    the gauge at x_body (written by 'sphflume run --companion' as at_<body>), over the
    body's steady window."""
    with h5py.File(companion, "r") as f:
        if "gauges" not in f or not len(f["gauges"]):
            raise ValueError(f"companion run {str(companion)!r} has no gauges")
        if "bodies" in f and len(f["bodies"]):
            raise ValueError(f"companion run {str(companion)!r} has bodies; it must be the flume without them")
        name = min(f["gauges"], key=lambda n: abs(f["gauges"][n].attrs["x"] - x_body))
        g = f["gauges"][name]
        if abs(g.attrs["x"] - x_body) > float(f.attrs["dx"]):
            raise ValueError(f"companion run {str(companion)!r} has no gauge at the body's x = {x_body:g} m "
                             f"(nearest: {name!r} at {g.attrs['x']:g} m)")
        t, eta, T = g["time"][:], g["eta"][:], float(f.attrs["wave_period"])
    sel = (t >= window[0]) & (t <= window[1])
    # a record that stops inside the window (a run interrupted there) would give the height
    # over a shorter window under the window's name: refused
    step = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    if sel.sum() < 4 or t[0] > window[0] + step or t[-1] < window[1] - step:
        raise ValueError(f"companion run {str(companion)!r} does not cover the window {window[0]:.2f}-{window[1]:.2f} s "
                         f"(its record: {t[0]:.2f}-{t[-1]:.2f} s)" if t.size else
                         f"companion run {str(companion)!r} has an empty gauge record")
    amp = harmonic_fit(t[sel], eta[sel], T)
    return IncidentWave("companion", 2.0 * abs(amp), window, f"{Path(companion).name}:{name}", amplitude=amp)


def phase_lag(t: np.ndarray, heave: np.ndarray, wave: complex, period: float) -> float:
    """How far the heave's first harmonic lags the wave's (complex amplitude `wave`,
    same convention and time origin), in degrees in (-180, 180]; 0 for a body that
    rides the wave, positive when its crest comes later."""
    lag = np.angle(wave) - np.angle(harmonic_fit(t, heave, period))
    return float(np.degrees((lag + np.pi) % (2 * np.pi) - np.pi)) if lag == lag else float("nan")


def transmission(t: np.ndarray, eta_lee: np.ndarray, t_free: np.ndarray, eta_free: np.ndarray,
                 period: float) -> float:
    """K_t: the first-harmonic height behind the body over the height at the same place
    without it (the companion run), so the wave's own decay along the flume cancels."""
    return float(abs(harmonic_fit(t, eta_lee, period)) / abs(harmonic_fit(t_free, eta_free, period)))


def lee_transmission(run_file: str | Path, companion: str | Path, x_body: float, half_width: float,
                     window: tuple[float, float]) -> tuple[float, str] | None:
    """K_t at the first gauge behind the body (clear of it by 2h) that the companion run
    also has, over the body's steady window; None if there is no such gauge."""
    with h5py.File(run_file, "r") as f, h5py.File(companion, "r") as c:
        reach, T = 2.0 * float(f.attrs["h"]), float(f.attrs["wave_period"])
        lee = sorted((float(f["gauges"][n].attrs["x"]), n) for n in f.get("gauges", {})
                     if float(f["gauges"][n].attrs["x"]) > x_body + half_width + reach)
        for x, n in lee:
            free = next((m for m in c.get("gauges", {}) if abs(float(c["gauges"][m].attrs["x"]) - x) < 1e-9), None)
            if free is None:
                continue
            t, e = f["gauges"][n]["time"][:], f["gauges"][n]["eta"][:]
            tc, ec = c["gauges"][free]["time"][:], c["gauges"][free]["eta"][:]
            s, sc = (t >= window[0]) & (t <= window[1]), (tc >= window[0]) & (tc <= window[1])
            if s.sum() < 4 or sc.sum() < 4:
                return None
            return transmission(t[s], e[s], tc[sc], ec[sc], T), n
    return None


def split_gauge_pair(f: h5py.File, x_body: float, half_width: float) -> tuple[str, str] | None:
    """The two gauges ahead of the body, clear of it and of the paddle by 2h, whose
    spacing is 0.05-0.45 wavelengths (where the two-gauge split is well posed),
    nearest the body."""
    _, L, _, _ = _wave_attrs(f)
    reach = 2.0 * float(f.attrs["h"])
    left = 0.5 * float(f.attrs.get("paddle_stroke", 0.0)) + reach
    gs = sorted(((float(f["gauges"][n].attrs["x"]), n) for n in f["gauges"]), reverse=True)
    ahead = [(x, n) for x, n in gs if left < x < x_body - half_width - reach]
    for i, (x2, n2) in enumerate(ahead):
        for x1, n1 in ahead[i + 1:]:
            if 0.05 <= (x2 - x1) / L <= 0.45:
                return n1, n2
    return None


def split_incident(run_file: str | Path, x_body: float, half_width: float) -> IncidentWave | None:
    """Incident wave at the body from two gauges ahead of it (Goda & Suzuki), over the
    window in which both the incident wave and the body's reflection are steady at the
    gauges and the reflection has not come back off the paddle (unless it absorbs)."""
    with h5py.File(run_file, "r") as f:
        if "gauges" not in f or "wave_period" not in f.attrs:
            return None
        pair = split_gauge_pair(f, x_body, half_width)
        if pair is None:
            return None
        T, L, depth, cg = _wave_attrs(f)
        (n1, n2) = pair
        g1, g2 = f["gauges"][n1], f["gauges"][n2]
        x1, x2 = float(g1.attrs["x"]), float(g2.attrs["x"])
        t, e1, e2 = g1["time"][:], g1["eta"][:], g2["eta"][:]
        t_end = float(t[-1])
        face = x_body - half_width
        lo = f.attrs["ramp_time"] + (2 * face - x1) / cg + T
        hi = t_end if absorbing_paddle(f) else min(t_end, (2 * face + x1) / cg)
    sel = (t >= lo) & (t <= hi)
    if sel.sum() < 4 or hi - lo < T:
        return None
    a_i, a_r, kr = reflection_two_gauges(t[sel], e1[sel], e2[sel], x2 - x1, wavenumber(T, depth), T)
    return IncidentWave("two-gauge split", 2.0 * a_i, (float(lo), float(hi)), f"{n1} ({x1:g} m), {n2} ({x2:g} m)", kr)


@dataclass
class BodyRAO:
    """Heave response normalised by the target wave and by the wave that reaches the body;
    with a companion run also the heave's phase lag behind that wave and K_t."""
    response: BodyResponse
    incident: list[IncidentWave]
    phase_lag_deg: float = float("nan")
    transmission: float = float("nan")
    transmission_gauge: str = ""

    @property
    def rao_target(self) -> float:
        """First-harmonic heave height over the wavemaker's target H."""
        return 2.0 * self.response.heave_amplitude / self.response.wave_height

    def rao(self, wave: IncidentWave) -> float:
        return 2.0 * self.response.heave_amplitude / wave.height


def analyse_body(run_file: str | Path, companion: str | Path | None = None, name: str | None = None,
                 store: bool = True) -> BodyRAO:
    """Heave RAO of a body against the target wave, the companion run's wave at the
    body (if given) and the two-gauge split ahead of it; with store, written to the
    run file's /analysis/<body> (attributes; replaced on every call)."""
    resp = body_response(run_file, name)
    with h5py.File(run_file, "r") as f:
        g = f["bodies"][resp.name]
        x_body, half_width = float(g.attrs["x0"]), 0.5 * float(g.attrs["width"])
    waves = []
    lag, kt, kt_gauge = float("nan"), float("nan"), ""
    if companion is not None:
        inc = companion_incident(companion, x_body, resp.window)
        waves.append(inc)
        with h5py.File(run_file, "r") as f:
            g, T = f["bodies"][resp.name], float(f.attrs["wave_period"])
            t, z = g["time"][:], g["z"][:]
        sel = (t >= resp.window[0]) & (t <= resp.window[1])
        if sel.sum() > 3:
            lag = phase_lag(t[sel], z[sel], inc.amplitude, T)
        lee = lee_transmission(run_file, companion, x_body, half_width, resp.window)
        if lee is not None:
            kt, kt_gauge = lee
    split = split_incident(run_file, x_body, half_width)
    if split is not None:
        waves.append(split)
    out = BodyRAO(resp, waves, lag, kt, kt_gauge)
    if store:
        with h5py.File(run_file, "r+") as f:
            grp = f.require_group("analysis").require_group(resp.name)
            grp.attrs.clear()
            grp.attrs.update(dict(
                window=np.array(resp.window), heave_height_zero_crossing=resp.heave_height,
                heave_height=2.0 * resp.heave_amplitude, heave_period=resp.heave_period,
                peak_heave_speed=resp.peak_heave_speed, target_wave_height=resp.wave_height,
                rao_target=out.rao_target, phase_lag_deg=out.phase_lag_deg, transmission=out.transmission,
                transmission_gauge=out.transmission_gauge))
            for w in waves:
                key = "companion" if w.method == "companion" else "split"
                grp.attrs.update({f"incident_height_{key}": w.height, f"rao_incident_{key}": out.rao(w),
                                  f"incident_window_{key}": np.array(w.window), f"incident_source_{key}": w.source})
                if key == "split":
                    grp.attrs["reflection_split"] = w.reflection
    return out


def _classify(dxb: float, dzb: float, half_w: float, half_h: float) -> str:
    """The body feature nearest a point given relative to the body centre (waves
    travel in +x, so x < 0 is the upstream side): a corner, or the middle of a face,
    with the distance to it."""
    side = "upstream" if dxb < 0 else "downstream"
    vert = "bottom" if dzb < 0 else "top"
    cx, cz = math.copysign(half_w, dxb), math.copysign(half_h, dzb)
    d_corner = math.hypot(dxb - cx, dzb - cz)
    # distance to the nearest face, measured from that face's mid-segment
    d_side = abs(abs(dxb) - half_w) if abs(dzb) <= half_h else float("inf")
    d_flat = abs(abs(dzb) - half_h) if abs(dxb) <= half_w else float("inf")
    if d_corner <= min(d_side, d_flat) + 0.25 * min(half_w, half_h):
        return f"{side} {vert} corner, {100 * d_corner:.1f} cm from it"
    if d_side < d_flat:
        return f"{side} face, {100 * d_side:.1f} cm from it"
    return f"{vert} face, {100 * d_flat:.1f} cm from it"


def peak_water_speed(run_file: str | Path, name: str | None = None, reach: float = 0.1) -> PeakWaterSpeed:
    """Largest fluid speed within `reach` of the body's outline (a box around it)
    over the snapshots in the steady window."""
    with h5py.File(run_file, "r") as f:
        name = name or next(iter(f["bodies"]))
        g = f["bodies"][name]
        bt, bz = g["time"][:], g["z"][:]
        x0, hw, hh = g.attrs["x0"], 0.5 * g.attrs["width"], 0.5 * g.attrs["height"]
        # the records follow the centre of mass; the box's centre is offset from it (upright body)
        com_x, com_z = g.attrs.get("centre_of_mass", (0.0, 0.0))
        x0, bz = x0 - com_x, bz - com_z
        lo, hi = steady_window(f, x0)
        times = f["snapshots/time"][:]
        fluid = f["particles/kind"][:] == 0
        best = PeakWaterSpeed(0.0, float("nan"), float("nan"), float("nan"), "", -1)
        for i in np.nonzero((times >= lo) & (times <= hi))[0]:
            x, z = f["snapshots/x"][i][fluid], f["snapshots/z"][i][fluid]
            zc = float(np.interp(times[i], bt, bz))
            near = (np.abs(x - x0) < hw + reach) & (np.abs(z - zc) < hh + reach)
            if not near.any():
                continue
            sp = np.hypot(f["snapshots/u"][i][fluid][near], f["snapshots/w"][i][fluid][near])
            j = int(np.argmax(sp))
            if sp[j] > best.speed:
                xj, zj = float(x[near][j]), float(z[near][j])
                best = PeakWaterSpeed(float(sp[j]), float(times[i]), xj, zj,
                                      _classify(xj - x0, zj - zc, hw, hh), int(i))
    return best


def largest_heave_snapshot(run_file: str | Path, name: str | None = None) -> int:
    """Index of the steady-window snapshot nearest the largest heave displacement."""
    with h5py.File(run_file, "r") as f:
        name = name or next(iter(f["bodies"]))
        g = f["bodies"][name]
        bt, bz = g["time"][:], g["z"][:]
        lo, hi = steady_window(f, g.attrs["x0"])
        times = f["snapshots/time"][:]
    sel = np.nonzero((times >= lo) & (times <= hi))[0]
    if sel.size == 0:
        sel = np.arange(times.size)
    disp = np.interp(times[sel], bt, bz) - bz[0]
    return int(sel[np.argmax(disp)])
