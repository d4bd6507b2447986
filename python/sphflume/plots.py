"""Figures from a run file: particle snapshots coloured by pressure or speed,
and the energy / time-step history."""
from __future__ import annotations

from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_snapshots(run_file: str | Path, out: str | Path, field: str = "p", count: int = 6) -> Path:
    with h5py.File(run_file, "r") as f:
        times = f["snapshots/time"][:]
        kind = f["particles/kind"][:]
        idx = np.unique(np.linspace(0, len(times) - 1, min(count, len(times))).round().astype(int))
        frames = [(times[i], f["snapshots/x"][i], f["snapshots/z"][i],
                   f["snapshots/p"][i] if field == "p" else np.hypot(f["snapshots/u"][i], f["snapshots/w"][i]))
                  for i in idx]
        name = f.attrs.get("case_toml", "").split('name = "')[-1].split('"')[0]
    fluid = kind == 0
    solid = (kind != 0) & (kind != 4)   # walls, paddle, bodies; not the pressure ghosts behind them
    allv = np.concatenate([v[fluid] for *_, v in frames])
    vmin, vmax = (0.0, float(np.percentile(allv, 99.5))) if allv.size else (0.0, 1.0)
    ncol = min(3, len(frames))
    nrow = int(np.ceil(len(frames) / ncol))
    xs = np.concatenate([x for _, x, _, _ in frames])
    zs = np.concatenate([z for _, _, z, _ in frames])
    aspect = (np.ptp(zs) + 1e-9) / (np.ptp(xs) + 1e-9)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 4.2 * nrow * min(max(aspect, 0.3), 1.5) + 0.6),
                             squeeze=False, constrained_layout=True)
    label = "pressure [Pa]" if field == "p" else "speed [m/s]"
    sc = None
    for ax, (t, x, z, v) in zip(axes.flat, frames):
        ax.scatter(x[solid], z[solid], s=0.5, c="0.4", linewidths=0)
        sc = ax.scatter(x[fluid], z[fluid], s=1.0, c=v[fluid], cmap="viridis", vmin=vmin, vmax=vmax, linewidths=0)
        ax.set_title(f"t = {t:.3f} s")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
    for ax in list(axes.flat)[len(frames):]:
        ax.axis("off")
    if sc is not None:
        fig.colorbar(sc, ax=axes, label=label, shrink=0.8)
    fig.suptitle(f"{name}: particles coloured by {label}")
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_energy(run_file: str | Path, out: str | Path) -> Path:
    with h5py.File(run_file, "r") as f:
        s = {k: f["series"][k][:] for k in f["series"]}
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, constrained_layout=True)
    e0 = s["total"][0] if s["total"].size else 1.0
    for key, lab in (("kinetic", "kinetic"), ("potential", "potential"), ("elastic", "elastic"), ("total", "total")):
        a1.plot(s["time"], s[key] - (s[key][0] if key in ("potential", "total") else 0.0), label=lab)
    a1.set_ylabel("energy change [J/m]")
    a1.legend()
    a1.set_title(f"energy (potential and total relative to t = 0; E0 = {e0:.4g} J/m)")
    a2.semilogy(s["step_time"], s["dt"], lw=0.8)
    a2.set_xlabel("t [s]")
    a2.set_ylabel("dt [s]")
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_front(run_file: str | Path, reference_csv: str | Path, column_width: float, out: str | Path) -> Path:
    from .diagnostics import load_reference_csv, surge_front

    T, Z = surge_front(run_file, column_width)
    ref = load_reference_csv(reference_csv)
    fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    ax.plot(T, Z, label="sphflume")
    ax.plot(ref["T"], ref["Z"], "ko", label="Koshizuka & Oka (1996)")
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x_front / a")
    ax.set_xlim(0, 3.5)
    ax.legend()
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_gauges(run_file: str | Path, out: str | Path) -> Path | None:
    """Each gauge record against first-order theory with its theoretical phase,
    eta = (H/2) ramp cos(wt - kx) (no fit: a lag shows as a lag); the +-H/2 envelope
    is shown throughout."""
    with h5py.File(run_file, "r") as f:
        if "gauges" not in f or not len(f["gauges"]) or "wave_height" not in f.attrs:
            return None
        attrs = dict(f.attrs)
        rec = [(n, f["gauges"][n].attrs["x"], f["gauges"][n]["time"][:], f["gauges"][n]["eta"][:])
               for n in f["gauges"]]
    rec.sort(key=lambda r: r[1])
    H, L = attrs["wave_height"], attrs["wavelength"]
    fig, axes = plt.subplots(len(rec), 1, figsize=(9, 2.3 * len(rec) + 0.5), sharex=True, squeeze=False,
                             constrained_layout=True)
    for ax, (name, x, t, eta) in zip(axes[:, 0], rec):
        ax.plot(t, eta, lw=1.0, label="sphflume")
        tt, theory = _theory_wave(attrs, x, t)
        if tt.size:
            ax.plot(tt, theory, "k--", lw=0.8,
                    label="first-order theory, ramped paddle (theoretical phase, nothing fitted)")
        ax.axhline(0.5 * H, color="0.6", lw=0.6)
        ax.axhline(-0.5 * H, color="0.6", lw=0.6)
        ax.set_ylabel("eta [m]")
        ax.set_title(f"{name}: x = {x:g} m = {x / L:.2f} L", fontsize=9)
    axes[0, 0].legend(loc="upper left", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_gauge_spectra(run_file: str | Path, out: str | Path) -> Path | None:
    """Irregular waves: each gauge's spectrum (Welch, from when the slowest component of
    the band could have arrived, irregular.gauge_sea_states) against the target, with Hm0 and Tp."""
    from .irregular import BAND, gauge_sea_states, target_spectrum
    with h5py.File(run_file, "r") as f:
        if "gauges" not in f or not len(f["gauges"]) or f.attrs.get("spectrum", "none") == "none":
            return None
        attrs = dict(f.attrs)
    hs, tp = attrs["wave_height"], attrs["wave_period"]
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    fgrid = np.linspace(0.0, 1.2 * BAND[1] / tp, 600)
    ax.plot(fgrid, target_spectrum(attrs["spectrum"], fgrid, hs, tp, attrs.get("spectrum_gamma", 3.3)), "k--",
            lw=1.0, label=f"target {attrs['spectrum']} (Hs {100 * hs:.2f} cm, Tp {tp:g} s)")
    for g in gauge_sea_states(run_file):
        if g["f"] is not None:
            ax.plot(g["f"], g["s"], lw=1.0, label=f"{g['name']} (x = {g['x']:g} m, {g['duration']:.0f} s): "
                                                  f"Hm0 {100 * g['hm0']:.2f} cm, Tp {g['tp']:.3f} s")
    ax.set_xlim(0, 1.2 * BAND[1] / tp)
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("S(f) [m$^2$/Hz]")
    ax.legend(fontsize=8)
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


# ---------------------------------------------------------------- floating bodies
def _theory_wave(attrs, x: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First-order theory at x with its theoretical phase (nothing fitted). For a piston or
    a bed-hinged flap: the ramped paddle's wave train with its dispersing front
    (waves.ramped_paddle_wave), from t = 0; otherwise the steady wave whose ramp travels at
    the group speed (waves.paddle_wave), from the front's arrival. attrs: the run file's
    root attributes."""
    from .waves import group_speed, paddle_wave, ramped_paddle_wave
    H, T, depth = attrs["wave_height"], attrs["wave_period"], attrs["still_water_level"]
    if attrs.get("spectrum", "none") != "none":   # irregular: compared as spectra (plot_gauge_spectra)
        return t[:0], t[:0]
    if str(attrs.get("paddle_signal", "")):       # a paddle signal: no regular wave to draw
        return t[:0], t[:0]
    paddle = str(attrs.get("wavemaker", ""))
    phase = 0.5 * np.pi if str(attrs.get("paddle_start", "rest")) == "full_stroke" else 0.0
    if paddle in ("piston", "flap"):
        return t, ramped_paddle_wave(x, t, H, T, depth, attrs["ramp_time"], paddle, phase=phase)
    sel = t >= x / group_speed(T, depth)
    tt = t[sel]
    return tt, paddle_wave(x, tt, H, T, depth, attrs["ramp_time"], phase=phase)


def plot_wave_at_body(run_files: list, labels: list[str], out: str | Path, gauge: str | None = None,
                      incident: str | Path | None = None) -> Path | None:
    """The paper's figure 5: the wave at the body's position against first-order theory
    with its theoretical phase. With `incident` (a companion run without the body) that
    is the companion's record at the body; otherwise the gauge ahead of the body
    nearest it, which also carries the body's reflection (said in the title)."""
    fig, ax = plt.subplots(figsize=(9, 3.5), constrained_layout=True)
    drawn = False
    title = ""
    for k, (run, lab) in enumerate(zip(run_files, labels)):
        with h5py.File(run, "r") as f:
            if ("gauges" not in f or not len(f["gauges"]) or "wave_height" not in f.attrs
                    or "bodies" not in f or not len(f["bodies"])):
                continue
            body = next(iter(f["bodies"].values()))
            x_body, half = body.attrs["x0"], 0.5 * body.attrs["width"]
            attrs = dict(f.attrs)
            if k == 0 and incident is not None:
                with h5py.File(incident, "r") as fc:
                    name = min(fc["gauges"], key=lambda n: abs(fc["gauges"][n].attrs["x"] - x_body))
                    g = fc["gauges"][name]
                    t, eta, x = g["time"][:], g["eta"][:], g.attrs["x"]
                ax.plot(t, eta, lw=1.1, color="C0", label=f"{lab}: incident wave (run without the body)")
                title = f"incident wave at the body (x = {x:g} m, companion run '{Path(incident).name}')"
            else:
                names = list(f["gauges"])
                if gauge is None or gauge not in names:
                    ahead = [n for n in names if f["gauges"][n].attrs["x"] < x_body - half - 2 * attrs["h"]] or names
                    gauge = max(ahead, key=lambda n: f["gauges"][n].attrs["x"])
                g = f["gauges"][gauge]
                t, eta, x = g["time"][:], g["eta"][:], g.attrs["x"]
                ax.plot(t, eta, lw=1.0, label=f"{lab}: gauge '{gauge}'")
                if k == 0:
                    title = (f"wave at gauge '{gauge}' (x = {x:g} m, {x_body - half - x:.3g} m ahead of the body: "
                             "incident + reflected)")
            if k == 0:
                tt, th = _theory_wave(attrs, x, t)
                ax.plot(tt, th, "k--", lw=0.9,
                        label="first-order theory, ramped paddle (theoretical phase, nothing fitted)")
                H = attrs["wave_height"]
                ax.axhline(0.5 * H, color="0.6", lw=0.6)
                ax.axhline(-0.5 * H, color="0.6", lw=0.6)
                ax.set_title(title, fontsize=9)
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("t [s]")
    ax.set_ylabel("eta [m]")
    ax.legend(fontsize=8, loc="upper left")
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_heave(run_files: list, labels: list[str], out: str | Path, body: str | None = None) -> Path | None:
    """The paper's figures 6 and 7: heave displacement and heave velocity of a body."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, constrained_layout=True)
    drawn = False
    for run, lab in zip(run_files, labels):
        with h5py.File(run, "r") as f:
            if "bodies" not in f or not len(f["bodies"]):
                continue
            name = body if body is not None and body in f["bodies"] else next(iter(f["bodies"]))
            g = f["bodies"][name]
            t = g["time"][:]
            a1.plot(t, g["z"][:] - g.attrs["z0"], lw=1.0, label=lab)
            a2.plot(t, g["w"][:], lw=1.0, label=lab)
            H = f.attrs.get("wave_height")
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    if H is not None:
        for v in (0.5 * H, -0.5 * H):
            a1.axhline(v, color="0.6", lw=0.6)
        a1.set_title(f"heave of '{name}' (grey: +-H/2 of the target wave, H = {H:g} m)")
    a1.set_ylabel("heave displacement [m]")
    a2.set_ylabel("heave velocity [m/s]")
    a2.set_xlabel("t [s]")
    a1.legend(fontsize=8, loc="upper left")
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_body_fields(run_file: str | Path, out: str | Path, snapshot: int | None = None,
                     reach: float = 0.5) -> Path | None:
    """The paper's figure 8: speed, u and w of the water around the body at the
    moment of largest heave (steady state)."""
    from .body_analysis import largest_heave_snapshot
    with h5py.File(run_file, "r") as f:
        if "bodies" not in f or not len(f["bodies"]):
            return None
        i = largest_heave_snapshot(run_file) if snapshot is None else snapshot
        g = next(iter(f["bodies"].values()))
        x0, hw = g.attrs["x0"], 0.5 * g.attrs["width"]
        kind = f["particles/kind"][:]
        t = f["snapshots/time"][i]
        x, z, u, w = (f["snapshots"][k][i] for k in ("x", "z", "u", "w"))
        swl = f.attrs.get("still_water_level", float(np.max(z[kind == 0])))
    win = (np.abs(x - x0) < hw + reach) & (z > swl - 2 * reach * 0.6) & (z < swl + 0.3 * reach)
    fluid = win & (kind == 0)
    solid = win & (kind != 0)
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True, constrained_layout=True)
    speed = np.hypot(u, w)
    for ax, (v, lab, cmap, sym) in zip(axes, ((speed, "|v| [m/s]", "viridis", False), (u, "u [m/s]", "RdBu_r", True),
                                            (w, "w [m/s]", "RdBu_r", True))):
        lim = float(np.percentile(np.abs(v[fluid]), 99.8)) if fluid.any() else 1.0
        sc = ax.scatter(x[fluid], z[fluid], c=v[fluid], s=6, cmap=cmap, vmin=-lim if sym else 0.0, vmax=lim,
                        linewidths=0)
        ax.scatter(x[solid], z[solid], s=6, c="0.3", linewidths=0)
        ax.set_aspect("equal")
        ax.set_ylabel("z [m]")
        fig.colorbar(sc, ax=ax, label=lab, shrink=0.9)
        if not sym and fluid.any():
            j = np.argmax(np.where(fluid, speed, -1.0))
            ax.plot(x[j], z[j], "r+", ms=12, mew=2)
            ax.set_title(f"t = {t:.3f} s (largest heave); max |v| = {speed[j]:.3f} m/s at "
                         f"({x[j]:.3f}, {z[j]:.3f}) m", fontsize=9)
    axes[-1].set_xlabel("x [m]")
    out = Path(out)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_response_curves(rows: list[dict], out: str | Path) -> dict[str, int] | None:
    """A sweep's response curves: heave RAO (against the incident wave, else the target),
    K_t and K_r against the wave period and against B/L, one line per body variant (the
    varied values other than the wave's). Returns {variant: points}, or None (and writes
    nothing) when no completed case has a body."""
    import json
    wave_fields = ("wavemaker.period", "wavemaker.height")
    groups: dict[str, list[dict]] = {}
    for r in rows:
        if r.get("status") != "completed" or r.get("heave_height") in ("", None):
            continue
        values = json.loads(r["values"]) if isinstance(r.get("values"), str) and r["values"] else {}
        label = ", ".join(f"{k} = {v}" for k, v in sorted(values.items()) if k not in wave_fields) or "case"
        groups.setdefault(label, []).append(r)
    if not groups:
        return None

    def num(r, key):
        v = r.get(key, "")
        return float(v) if v not in ("", None) else float("nan")

    quantities = (("RAO (heave / incident H)", lambda r: num(r, "rao_incident") if num(r, "rao_incident") == num(r, "rao_incident")
                   else num(r, "rao_target")), ("K_t", lambda r: num(r, "transmission")),
                  ("K_r", lambda r: num(r, "reflection")))
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), constrained_layout=True)
    for col, (name, get) in enumerate(quantities):
        for row, (xkey, xlabel) in enumerate((("wave_period", "wave period T [s]"), ("body_width_over_L", "B / L"))):
            ax = axes[row, col]
            for label, rs in groups.items():
                rs = sorted(rs, key=lambda r: num(r, xkey))
                ax.plot([num(r, xkey) for r in rs], [get(r) for r in rs], "o-", label=label)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("sweep response curves (RAO against the companion run's wave at the body where there is one)")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return {k: len(v) for k, v in groups.items()}
