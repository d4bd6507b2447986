"""Case description: dataclasses for every section of a case file, loading from
TOML, command-line overrides, and validation with one clear message per error.

Every field is declared once, with its type, default, allowed range and a short
description; the loader, the validator, the TOML writer and the README's field
reference all read those declarations.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import CaseError


# ---------------------------------------------------------------- field specs
def _spec(default: Any, kind: type | tuple, doc: str, *, gt=None, ge=None, lt=None, le=None,
          choices: tuple | None = None, optional: bool = False):
    return field(default=default, metadata=dict(kind=kind, doc=doc, gt=gt, ge=ge, lt=lt, le=le,
                                                 choices=choices, optional=optional))


def _check_value(path: str, value: Any, meta: dict) -> Any:
    kind = meta["kind"]
    if value is None and meta["optional"]:
        return None
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CaseError(f"{path}: expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise CaseError(f"{path}: must be a finite number, got {value!r}")
    elif kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise CaseError(f"{path}: expected a whole number, got {value!r}")
    elif kind is bool:
        if not isinstance(value, bool):
            raise CaseError(f"{path}: expected true or false, got {value!r}")
    elif kind is str:
        if not isinstance(value, str):
            raise CaseError(f"{path}: expected a string, got {value!r}")
    elif kind == "points":   # three or more [x, z] pairs of finite numbers
        def pair(v):
            return (isinstance(v, (list, tuple)) and len(v) == 2 and all(
                not isinstance(c, bool) and isinstance(c, (int, float)) and math.isfinite(c) for c in v))
        if not isinstance(value, (list, tuple)) or len(value) < 3 or not all(pair(v) for v in value):
            raise CaseError(f"{path}: expected three or more points [[x, z], ...] of finite numbers, got {value!r}")
        value = [[float(c) for c in v] for v in value]
    elif kind is list:   # a 2-vector [x, z] of finite numbers
        if (not isinstance(value, (list, tuple)) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) for v in value)):
            raise CaseError(f"{path}: expected two numbers [x, z], got {value!r}")
        value = [float(v) for v in value]
    if meta["choices"] is not None and value not in meta["choices"]:
        opts = ", ".join(repr(c) for c in meta["choices"])
        raise CaseError(f"{path}: must be one of {opts}, got {value!r}")
    for bound, ok, word in (("gt", lambda v, b: v > b, ">"), ("ge", lambda v, b: v >= b, ">="),
                            ("lt", lambda v, b: v < b, "<"), ("le", lambda v, b: v <= b, "<=")):
        b = meta[bound]
        if b is not None and not ok(value, b):
            raise CaseError(f"{path}: must be {word} {b}, got {value!r}")
    return value


def _load_section(cls, raw: Any, path: str):
    if not isinstance(raw, dict):
        raise CaseError(f"{path}: expected a table of fields, got {raw!r}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in raw:
        if key not in fields:
            known = ", ".join(fields)
            raise CaseError(f"{path}.{key}: unknown field (known fields: {known})")
    values = {}
    for name, f in fields.items():
        if name in raw:
            values[name] = _check_value(f"{path}.{name}", raw[name], f.metadata)
        elif f.default is dataclasses.MISSING:
            raise CaseError(f"{path}.{name}: required field is missing")
    return cls(**values)


# ---------------------------------------------------------------- sections
@dataclass(kw_only=True, frozen=True)
class CaseInfo:
    name: str = _spec("case", str, "short name, used for default output names")
    description: str = _spec("", str, "free text")


@dataclass(kw_only=True, frozen=True)
class Tank:
    length: float = _spec(dataclasses.MISSING, float, "inner length of the tank [m]", gt=0.0)
    height: float = _spec(dataclasses.MISSING, float, "inner height of the tank walls [m]", gt=0.0)


@dataclass(kw_only=True, frozen=True)
class WaterBlock:
    x: float = _spec(0.0, float, "left edge of the block [m]", ge=0.0)
    z: float = _spec(0.0, float, "bottom edge of the block [m]", ge=0.0)
    width: float = _spec(dataclasses.MISSING, float, "block width [m]", gt=0.0)
    height: float = _spec(dataclasses.MISSING, float, "block height [m]", gt=0.0)

    def layers(self, dx: float) -> tuple[int, int]:
        """Particle columns and rows of the block's square lattice at spacing dx."""
        return lattice_count(self.width, dx), lattice_count(self.height, dx)

    def filled_top(self, dx: float) -> float:
        """z of the surface the particles really have: the block's lattice of whole
        rows, each dx tall (the top row's centre sits dx/2 below it)."""
        return self.z + self.layers(dx)[1] * dx


def lattice_count(length: float, dx: float) -> int:
    """Whole lattice spacings that fit a length (nearest, at least one)."""
    return max(1, int(round(length / dx)))


@dataclass(kw_only=True, frozen=True)
class Resolution:
    dx: float = _spec(dataclasses.MISSING, float, "initial particle spacing [m]", gt=0.0)
    # 1.4 (h = 1.98 dx): with the Wendland kernel the square start lattice holds still at the
    # wave cases' alpha = 0.01 and with laminar viscosity, both wall models, dx = 0.02 and 0.01;
    # 1.1-1.2 (and 1.3-1.35 with laminar viscosity) let it rearrange (peak speed 2-5% of sqrt(gH)),
    # as does SPHysics's 0.92 (python -m benchmarks.smoothing_length --wave-alpha / --paper-numerics)
    coef_h: float = _spec(1.4, float, "h = coef_h * sqrt(2) * dx", gt=0.5, le=2.0)


@dataclass(kw_only=True, frozen=True)
class Physics:
    kernel: str = _spec("wendland", str, "smoothing kernel (quadratic: SPHysics's kernel 2)",
                        choices=("gaussian", "cubic", "wendland", "quadratic"))
    viscosity: str = _spec("artificial", str, "viscosity model; riemann: no viscosity, the dissipation of a "
                           "linearised Riemann solver with a low-dissipation limiter (Zhang, Hu & Adams 2017) "
                           "in the pressure and density terms (docs/equations.md)",
                           choices=("artificial", "laminar", "riemann"))
    alpha: float = _spec(0.01, float, "artificial viscosity coefficient", ge=0.0, le=1.0)
    nu: float = _spec(1.0e-6, float, "kinematic viscosity for the laminar model [m^2/s]", ge=0.0, le=1.0)
    xsph: float = _spec(0.5, float, "XSPH coefficient epsilon (0 turns XSPH off)", ge=0.0, le=1.0)
    density_diffusion: float = _spec(
        0.0, float, "delta-SPH coefficient delta (Molteni-Colagrossi with Fourtakas hydrostatic "
        "correction; 0 = off, DualSPHysics uses 0.1)", ge=0.0, le=1.0)
    kernel_gradient: str = _spec(
        "lattice", str, "normalisation of the kernel gradient: lattice (divided by the size of its first "
        "moment on the square start lattice, so that the gradient of a linear field is exact there: "
        "x 1.0011 for Wendland at h = 1.98 dx, 1.038 at 1.20 dx) or analytic (alpha_D / h^2 from int W = 1 "
        "alone, as SPHysics; docs/equations.md, Kernels)", choices=("lattice", "analytic"))
    kernel_correction: bool = _spec(
        False, bool, "kernel gradient correction (Bonet & Lok 1999, SPHysics's KGC); repulsive walls only",
        )
    shepard_every: int = _spec(30, int, "the density filter's period in steps (0 = off)", ge=0, le=100000)
    density_filter: str = _spec(
        "auto", str, "density re-initialisation every shepard_every steps: zeroth-order Shepard, "
        "first-order MLS (Colagrossi & Landrini 2003), Shepard of the densities carried hydrostatically "
        "to each particle's height (shepard_hydrostatic: no free-surface rise in long runs), or none; "
        "auto: shepard with DBC, shepard_hydrostatic with repulsive walls (their particles are not in "
        "the sum, so it is one-sided at every wall and body; docs/equations.md)",
        choices=("auto", "shepard", "mls", "shepard_hydrostatic", "none"))
    rho0: float = _spec(1000.0, float, "reference density [kg/m^3]", gt=0.0)
    coef_sound: float = _spec(10.0, float, "c0 = coef_sound * sqrt(g * still-water depth)", gt=0.0, le=1000.0)
    gamma: float = _spec(7.0, float, "Tait exponent", gt=1.0, le=20.0)
    gravity: float = _spec(9.81, float, "gravitational acceleration [m/s^2]", ge=0.0, le=100.0)
    still_water_level: float | None = _spec(
        None, float, "still-water elevation [m]; default: top of the highest water block",
        gt=0.0, optional=True)


@dataclass(kw_only=True, frozen=True)
class Boundary:
    model: str = _spec("dbc", str, "wall model: dynamic boundary particles or Monaghan-Kos repulsive",
                       choices=("dbc", "repulsive"))
    layers: int = _spec(3, int, "DBC: layers of wall particles (lattice layout)", ge=1, le=10)
    dbc_layout: str = _spec("lattice", str, "DBC tank walls: 'lattice' (layers rows at dx, continuing the "
                            "fluid lattice) or 'staggered' (SPHysics 2D: two rows dx/2 apart, offset dx/2)",
                            choices=("lattice", "staggered"))
    dbc_update_every: int = _spec(1, int, "DBC: wall densities advance only every N steps (Hughes & Graham "
                                  "2010; SPHysics's ndt_DBCPerform, 15 in its cases); 1 = every step",
                                  ge=1, le=1000)
    pressure_ghosts: bool = _spec(
        True, bool, "repulsive: the fluid lattice continued behind the tank walls and paddle as pressure ghosts "
        "(ghost_pressure sets their pressure), so that the kernel cut by the wall is completed and still "
        "water holds; the Monaghan-Kos force then only keeps the stand-off dx. false: the paper's walls")
    ghost_pressure: str = _spec(
        "interpolated", str, "repulsive, pressure ghosts: 'interpolated' (one pressure per ghost from the fluid "
        "around it, Adami et al. 2012: the water next to the floor keeps its density in waves) or "
        "'extrapolated' (each ghost at the pressure of the fluid particle it acts on, carried down "
        "hydrostatically: the water next to the floor loses density in waves and a floating body drifts down)",
        choices=("extrapolated", "interpolated"))
    spacing: float = _spec(0.5, float, "repulsive: wall-particle spacing as a fraction of dx", gt=0.0, le=2.0)
    k_perp: float = _spec(20.0, float, "repulsive: k of eps(u_perp) (paper: 20, SPHysics code: 40)",
                          ge=0.0, le=1000.0)
    strength: float = _spec(0.01, float, "repulsive: A = strength * c^2 / h (SPHysics 2D's A = 0.01 (c / beta)^2 / h "
                            "with beta = coef_sound / 10 is strength = 1 / coef_sound^2)", gt=0.0, le=10.0)
    wall_viscosity: float = _spec(0.0, float, "repulsive: wall friction, kinematic viscosity of the "
                                  "fluid-wall pairs [m^2/s] (SPHysics's visc_wall)", ge=0.0, le=10.0)


@dataclass(kw_only=True, frozen=True)
class Time:
    t_end: float = _spec(dataclasses.MISSING, float, "simulated time [s]", gt=0.0)
    cfl: float = _spec(0.2, float, "CFL number of the variable time step", gt=0.0, le=2.0)
    scheme: str = _spec("symplectic", str, "time stepping: symplectic (DualSPHysics's), "
                        "predictor_corrector (Monaghan 1989, SPHysics's default) or verlet "
                        "(one rate evaluation per step, an Euler step in every 40)",
                        choices=("symplectic", "predictor_corrector", "verlet"))
    dt_min_fraction: float = _spec(1.0e-3, float, "stop if dt falls below this fraction of the initial dt",
                                   gt=0.0, lt=1.0)
    max_out_fraction: float = _spec(0.01, float, "stop if more than this fraction of fluid leaves the domain",
                                    ge=0.0, le=1.0)


@dataclass(kw_only=True, frozen=True)
class Output:
    snapshot_every: float = _spec(0.05, float, "interval between particle snapshots [s]", gt=0.0)
    sample_every: float = _spec(0.005, float, "interval between energy / diagnostic samples [s]", gt=0.0)
    progress: bool = _spec(True, bool, "show a progress bar")
    gauge_every: float = _spec(0.02, float, "interval between wave-gauge samples [s]", gt=0.0)
    body_every: float = _spec(0.01, float, "interval between floating-body samples [s]", gt=0.0)


@dataclass(kw_only=True, frozen=True)
class Wavemaker:
    type: str = _spec("none", str, "paddle replacing the left wall: none | piston | flap (hinged at the bed) | "
                      "flap_offset (hinged hinge_below_bed under the bed)",
                      choices=("none", "piston", "flap", "flap_offset"))
    height: float | None = _spec(None, float, "target wave height H [m] (the stroke follows from "
                                 "first-order theory); give this or stroke", gt=0.0, optional=True)
    stroke: float | None = _spec(None, float, "full paddle stroke S at the still-water level [m]",
                                 gt=0.0, optional=True)
    period: float = _spec(1.0, float, "wave period T [s]", gt=0.0)
    ramp_periods: float = _spec(2.0, float, "smooth ramp-in over this many periods", ge=0.0, le=100.0)
    start: str = _spec("rest", str, "how the paddle starts: rest (at its rest position, X = S/2 sin wt under "
                       "the ramp) | full_stroke (S/2 forward at t = 0 and moving back, X = S/2 cos wt, "
                       "no ramp: SPHysics 2D's piston-flap; the water starts behind it)",
                       choices=("rest", "full_stroke"))
    signal: str | None = _spec(None, str, "paddle motion from a file instead: a CSV (relative to the case "
                               "file) of t [s], X [m] (the displacement at the still-water level), from t = 0, "
                               "followed piecewise-linearly and held at its last value (a measured or designed "
                               "group, SPHysics's prescribed-motion piston); height and period then only name "
                               "the nominal wave for the checks and the analysis; X(0) != 0 starts the paddle "
                               "there with the water filled in front", optional=True)
    signal_offset: float = _spec(0.0, float, "added to every X of wavemaker.signal [m]: e.g. to put a "
                                 "displaced start on the particle lattice (the validator says by how much)",
                                 ge=-1.0, le=1.0)
    hinge_below_bed: float = _spec(0.0, float, "flap_offset: hinge depth l below the bed [m]", ge=0.0)
    absorbing: bool = _spec(False, bool, "active absorption: the paddle also cancels the waves coming back "
                            "to it, from the surface it measures 2h in front of its face (first order, tuned to "
                            "the wave period)")
    absorbing_face: float = _spec(0.0, float, "absorbing paddle: how far ahead of its nominal face the water "
                                  "sees the paddle [m], for the theory of its own wave at its gauge (0: the "
                                  "nominal face; with DBC walls the plain paddle's wave comes from 0.7-1.1 h "
                                  "ahead: python -m benchmarks.absorbing_paddle face)", ge=0.0)
    absorbing_near_field: bool = _spec(True, bool, "absorbing paddle: also subtract the near field of its own "
                                       "correction from the surface it measures (first-order theory; false: "
                                       "only the target motion's, as before session 15)")
    order: int = _spec(1, int, "1: first-order generation; 2: the paddle also moves at twice the frequency, "
                       "by full second-order wavemaker theory with the local modes (as Schaffer 1996; "
                       "Madsen's 1971 formula is its long-wave limit), so that no free second harmonic runs "
                       "down the flume (regular waves, piston or flap)",
                       choices=(1, 2))
    spectrum: str = _spec("none", str, "irregular waves: none (regular) | jonswap | pierson_moskowitz; then "
                          "height is Hs (= Hm0) and period the peak period Tp, and the paddle is driven with "
                          "`components` first-order components of random phase", choices=("none", "jonswap",
                                                                                           "pierson_moskowitz"))
    gamma: float = _spec(3.3, float, "JONSWAP peak enhancement factor", ge=1.0, le=10.0)
    components: int = _spec(200, int, "irregular waves: number of components, equally spaced over 0.5-3 fp; "
                            "the record repeats after components x Tp / 2.5", ge=2, le=5000)
    seed: int = _spec(1, int, "irregular waves: seed of the components' random phases", ge=0)


@dataclass(kw_only=True, frozen=True)
class Absorber:
    type: str = _spec("none", str, "flume end: none | damping (velocity relaxed to zero across a zone) | "
                      "beach (a plane slope up to the right wall)", choices=("none", "damping", "beach"))
    slope: float = _spec(0.05, float, "beach: rise over run of the slope (1:20; a 1:5 beach reflected "
                         "33% of the wave height in benchmarks/RESULTS.md)", gt=0.0, le=1.0)
    toe: float | None = _spec(None, float, "beach: x of the slope's toe [m]; default so that the slope "
                              "meets the right wall 2 wave heights above still water", ge=0.0, optional=True)
    length: float | None = _spec(None, float, "damping zone length at the right end [m]; default one "
                                 "wavelength", gt=0.0, optional=True)
    rate: float | None = _spec(None, float, "damping rate at the zone's far end [1/s]; default 10/T",
                               gt=0.0, optional=True)


@dataclass(kw_only=True, frozen=True)
class Obstacle:
    points: list = _spec(dataclasses.MISSING, "points", "corners [[x, z], ...] of a fixed solid polygon on the bed "
                         "or the beach (SPHysics's rectangle and trapezoid obstacles; closed back to the first "
                         "point; edges lying on the bed get no wall particles) [m]")


@dataclass(kw_only=True, frozen=True)
class Gauge:
    name: str = _spec(dataclasses.MISSING, str, "gauge name (HDF5 group /gauges/<name>)")
    x: float = _spec(dataclasses.MISSING, float, "position along the flume [m]")


@dataclass(kw_only=True, frozen=True)
class Body:
    name: str = _spec(dataclasses.MISSING, str, "body name (HDF5 group /bodies/<name>)")
    x: float = _spec(dataclasses.MISSING, float, "x of the centre of the box [m]")
    z: float | None = _spec(None, float, "z of the centre at the start [m]; default: from draft", optional=True)
    draft: float | None = _spec(None, float, "depth of the bottom below still water at the start [m]; "
                                "default: the Archimedes draft of the body's mass", gt=0.0, optional=True)
    lift: float = _spec(0.0, float, "start this far above the position given by z or draft [m] "
                        "(free-decay tests)")
    width: float = _spec(dataclasses.MISSING, float, "box width [m]", gt=0.0)
    height: float = _spec(dataclasses.MISSING, float, "box height [m]", gt=0.0)
    corner_radius: float = _spec(0.0, float, "radius of the rounded corners [m] (0 = sharp)", ge=0.0)
    density: float | None = _spec(None, float, "body density [kg/m^3]; give this or mass", gt=0.0,
                                  optional=True)
    mass: float | None = _spec(None, float, "body mass per metre of span [kg/m]; give this or density",
                               gt=0.0, optional=True)
    dof: str = _spec("heave", str, "free degrees of freedom: any of surge, heave, pitch, separated by "
                     "spaces or commas ('heave' = the pile-supported breakwater; 'none' = fixed)")
    centre_of_mass: list | None = _spec(None, list, "[x, z] offset of the centre of mass from the box's "
                                        "geometric centre, body frame [m] (a ballasted model); default: the "
                                        "centroid", optional=True)
    inertia: float | None = _spec(None, float, "moment of inertia about the centre of mass [kg m^2/m]; default: "
                                  "that of uniform density", gt=0.0, optional=True)
    tilt: float = _spec(0.0, float, "initial pitch angle about the centre of mass [degrees], anticlockwise; "
                        "the water starts level around the turned box, with the lattice's gaps along its faces "
                        "(benchmarks/RESULTS.md, session 10)", ge=-45.0, le=45.0)
    friction: float = _spec(0.0, float, "Coulomb friction coefficient where the body touches the bed, a wall, an "
                            "obstacle or another body (contact: docs/equations.md, \"Body contact\"); 0 = "
                            "frictionless", ge=0.0, le=2.0)
    spin: float = _spec(0.0, float, "initial angular velocity [rad/s], anticlockwise: a free-roll decay "
                        "started upright, with the water at rest around the box (needs pitch free)")
    velocity: list | None = _spec(None, list, "[u, w] prescribed velocity [m/s] from t = 0: the body moves so "
                                  "whatever the water does (a gate lifted, SPHysics's case 2); needs dof = 'none' "
                                  "and z; it may stand on the bed; default: not prescribed", optional=True)
    path: str | None = _spec(None, str, "prescribed path: a CSV file (relative to the case file) of t [s], "
                             "dx, dz [m], the centre's displacement from its start, from t = 0 with dx = dz = 0; "
                             "the body follows it piecewise-linearly without turning and stays at its last "
                             "point (SPHysics's sliding wedge, case 4); needs dof = 'none' and z",
                             optional=True)

    @functools.cached_property
    def dofs(self) -> tuple[str, ...]:
        words = tuple(w for w in re.split(r"[\s,]+", self.dof.strip().lower()) if w)
        return () if words == ("none",) else words

    @functools.cached_property
    def area(self) -> float:
        r = self.corner_radius
        return self.width * self.height - (4.0 - math.pi) * r * r

    def body_mass(self) -> float:
        return self.mass if self.mass is not None else self.density * self.area


SECTIONS: dict[str, type] = {
    "case": CaseInfo, "tank": Tank, "resolution": Resolution, "physics": Physics,
    "boundary": Boundary, "time": Time, "output": Output, "wavemaker": Wavemaker, "absorber": Absorber,
}
REQUIRED_SECTIONS = ("tank", "resolution", "time")


@dataclass(kw_only=True, frozen=True)
class Case:
    """A validated case: its sections as read (frozen: nothing changes them after check()),
    and the quantities derived from them (h, c0, the still-water level, the wavelength, the
    paddle's stroke, the damping zone, the beach's toe, ...) computed once, on first use, as
    cached properties that the validator, the scene, the writer and the analysis all read.
    A variant is a new case (load_case with overrides, companion()), checked again."""
    case: CaseInfo
    tank: Tank
    water: tuple[WaterBlock, ...]
    resolution: Resolution
    physics: Physics
    boundary: Boundary
    time: Time
    output: Output
    wavemaker: Wavemaker = dataclasses.field(default_factory=Wavemaker)
    absorber: Absorber = dataclasses.field(default_factory=Absorber)
    gauges: tuple[Gauge, ...] = ()
    bodies: tuple[Body, ...] = ()
    obstacles: tuple[Obstacle, ...] = ()
    warnings: list[str] = dataclasses.field(default_factory=list)   # the validator's, appended by check()
    source: str = ""

    # ------------------------------------------------------------ derived
    def _read_table(self, name: str, where: str, columns: str):
        """Rows of numbers from the CSV file `name` (relative to the case file), checked:
        two or more rows of len(columns) finite numbers, the first column (t) strictly
        increasing from 0. Read once per case (validation, the stroke, the scene and the
        parameters all ask)."""
        import numpy as np
        cache = self.__dict__.setdefault("_tables", {})
        if (name, where) in cache:
            return cache[(name, where)]
        file = Path(name)
        if not file.is_absolute() and self.source:
            file = Path(self.source).parent / file
        ncol = len(columns.split(", "))
        try:
            data = np.loadtxt(file, delimiter=",", comments="#", ndmin=2)
        except OSError as exc:
            raise CaseError(f"{where}: {str(file)!r} cannot be read ({exc.strerror or exc})") from None
        except ValueError as exc:
            raise CaseError(f"{where}: {str(file)!r} is not a CSV of numbers {columns} ({exc})") from None
        if data.shape[1] != ncol or data.shape[0] < 2:
            raise CaseError(f"{where}: {str(file)!r} has {data.shape[0]} rows of {data.shape[1]} columns; "
                            f"it needs two or more rows of {columns}")
        if not np.all(np.isfinite(data)):
            raise CaseError(f"{where}: {str(file)!r} holds a value that is not a finite number")
        t = data[:, 0]
        if t[0] != 0.0:
            raise CaseError(f"{where}: the first row must be at t = 0, got t = {t[0]:g} s")
        if np.any(np.diff(t) <= 0):
            k = int(np.argmax(np.diff(t) <= 0)) + 1
            raise CaseError(f"{where}: t must increase strictly, but row {k + 1} has t = {t[k]:g} s after "
                            f"{t[k - 1]:g} s")
        cache[(name, where)] = data.T
        return data.T

    def paddle_signal(self):
        """(t, X) of the paddle's signal (wavemaker.signal, plus wavemaker.signal_offset), read and
        checked."""
        t, x = self._read_table(self.wavemaker.signal, "wavemaker.signal", "t, X")
        return t, x + self.wavemaker.signal_offset

    def piston_start_slot(self) -> tuple[int, float, float] | None:
        """For a piston that starts displaced, inside a water block: (the block, the slot the
        scene leaves between the water and dx/2 from the face [m], the shift of the motion that
        puts the face on that block's lattice [m]); None otherwise."""
        if self.wavemaker.type != "piston" or not self.paddle_starts_displaced:
            return None
        dx, x0 = self.resolution.dx, self.piston_start
        for i, b in enumerate(self.water):
            if b.x <= x0 < b.x + b.width:
                gap = (math.ceil((x0 - b.x) / dx - 1e-9)) * dx - (x0 - b.x)   # first column kept, less dx/2
                r = (x0 - b.x) % dx
                return i, gap, (-r if r <= 0.5 * dx else dx - r)
        return None

    @functools.cached_property
    def piston_start(self) -> float:
        """A piston's X(0) [m]: its signal's first X, or S/2 at a full-stroke start, else 0."""
        if self.wavemaker.signal is not None:
            return float(self.paddle_signal()[1][0])
        return 0.5 * self.paddle_stroke if self.wavemaker.start == "full_stroke" else 0.0

    def _check_paddle_start_on_lattice(self) -> None:
        """A piston that starts displaced (X(0) != 0) keeps the water dx/2 from its face only
        when the face lies on the water's lattice; otherwise the scene leaves a slot of up to
        dx more, into which the water runs (0.4 m/s in SPHysics's case 7 at X(0) = 0.129 m,
        dx = 0.02 m, against 0.002 m/s with the face on the lattice)."""
        slot = self.piston_start_slot()
        if slot is None or slot[1] <= 0.05 * self.resolution.dx:
            return
        i, gap, shift = slot
        b, dx = self.water[i], self.resolution.dx
        self.warnings.append(
            f"wavemaker: the piston starts at X(0) = {self.piston_start:.6g} m, off water[{i}]'s lattice (faces at "
            f"x = {b.x:g} + k dx, dx = {dx:g} m); the water starts {gap:.3g} m further from the face than "
            "the dx/2 it keeps from a wall, and runs into that slot at the start. Shift the motion "
            f"(wavemaker.signal_offset, or the block) by {shift:+.4g} m to put the face on the lattice")

    @functools.cached_property
    def paddle_starts_displaced(self) -> bool:
        """The paddle stands away from its rest position at t = 0 (full-stroke start, or a
        signal whose X(0) is not 0): the scene places it and fills the water in front."""
        wm = self.wavemaker
        return wm.type != "none" and (wm.start != "rest" or (wm.signal is not None and
                                                             self.paddle_signal()[1][0] != 0.0))

    def body_path(self, index: int):
        """(t, dx, dz) arrays of body `index`'s prescribed path (body.path, read relative
        to the case file), checked: two or more rows of finite numbers, t strictly
        increasing from 0, no displacement at t = 0."""
        t, ddx, ddz = self._read_table(self.bodies[index].path, f"body[{index}].path", "t, dx, dz")
        if ddx[0] != 0.0 or ddz[0] != 0.0:
            raise CaseError(f"body[{index}].path: the first row must be t = 0 with dx = dz = 0 (the body "
                            f"starts where the case puts it), got {[t[0], ddx[0], ddz[0]]}")
        return t, ddx, ddz

    @functools.cached_property
    def still_water_level(self) -> float:
        """The given level, else the top of the highest water block as filled: a whole
        number of particle rows, so that gauges, the body's draft and the wave theory
        all refer to the surface the particles really have."""
        if self.physics.still_water_level is not None:
            return self.physics.still_water_level
        return max(b.filled_top(self.resolution.dx) for b in self.water)

    @property
    def density_filter(self) -> str:
        """physics.density_filter with "auto" resolved: the plain Shepard filter with DBC
        (the wall particles take part in its sums), the hydrostatic one with repulsive
        walls, whose sums leave the wall out: there the plain average is one-sided at every
        wall and body and lifts a body held in still water (docs/equations.md)."""
        if self.physics.density_filter != "auto":
            return self.physics.density_filter
        return "shepard_hydrostatic" if self.boundary.model == "repulsive" else "shepard"

    @functools.cached_property
    def gradient_scale(self) -> float:
        """The factor on every kernel gradient (physics.kernel_gradient; python/sphflume/kernels.py)."""
        from .kernels import gradient_scale
        return gradient_scale(self.physics.kernel, self.h, self.resolution.dx, self.physics.kernel_gradient)

    @functools.cached_property
    def h(self) -> float:
        return self.resolution.coef_h * math.sqrt(2.0) * self.resolution.dx

    @functools.cached_property
    def c0(self) -> float:
        return self.physics.coef_sound * math.sqrt(max(self.physics.gravity, 1e-12) * self.still_water_level)

    @functools.cached_property
    def particle_mass(self) -> float:
        return self.physics.rho0 * self.resolution.dx ** 2

    # ------------------------------------------------------------ checks
    def check(self) -> None:
        """Checks that involve more than one field."""
        L, H, dx = self.tank.length, self.tank.height, self.resolution.dx
        if not self.water:
            raise CaseError("water: at least one [[water]] block is required")
        for i, b in enumerate(self.water):
            if b.x + b.width > L * (1 + 1e-9):
                raise CaseError(f"water[{i}].width: block ends at x = {b.x + b.width:g} m, "
                                f"beyond the tank (tank.length = {L:g} m)")
            if b.z + b.height > H * (1 + 1e-9):
                raise CaseError(f"water[{i}].height: block top at z = {b.z + b.height:g} m is above "
                                f"the tank walls (tank.height = {H:g} m)")
            if b.width < dx or b.height < dx:
                raise CaseError(f"resolution.dx: {dx:g} m is larger than water[{i}] "
                                f"({b.width:g} m x {b.height:g} m); no particle would fit")
            nx, nz = b.layers(dx)
            if abs(nz * dx - b.height) > 1e-6 * dx:
                self.warnings.append(
                    f"water[{i}].height: {b.height:g} m is not a whole number of particle rows at dx = {dx:g} m; "
                    f"the block is filled to z = {b.filled_top(dx):.6g} m ({nz} rows), and the still-water level, "
                    "gauges, body drafts and wave theory use that level")
            if abs(nx * dx - b.width) > 1e-6 * dx:
                self.warnings.append(f"water[{i}].width: {b.width:g} m is not a whole number of particle columns "
                                     f"at dx = {dx:g} m; the block is filled {nx * dx:.6g} m wide ({nx} columns)")
        if self.still_water_level > H:
            raise CaseError(f"physics.still_water_level: {self.still_water_level:g} m is above the tank "
                            f"(tank.height = {H:g} m)")
        n_est = sum(round(b.width / dx) * round(b.height / dx) for b in self.water)
        if n_est > 20_000_000:
            raise CaseError(f"resolution.dx: {dx:g} m gives about {n_est:,} fluid particles, "
                            "more than the 20 million this 2D code accepts")
        if self.physics.viscosity == "riemann" and self.physics.density_diffusion > 0.0:
            raise CaseError(f"physics.density_diffusion: {self.physics.density_diffusion:g} with physics.viscosity = "
                            "\"riemann\"; the Riemann solver's density flux is its own diffusion (set it to 0)")
        if self.physics.viscosity == "riemann" and self.time.scheme == "verlet":
            raise CaseError("time.scheme: \"verlet\" with physics.viscosity = \"riemann\" is unstable (measured: "
                            "the dam break at a/50 blows up by t = 0.008 s; a leapfrog step amplifies diffusion terms "
                            "such as the solver's density flux); use \"symplectic\" or \"predictor_corrector\"")
        if self.physics.kernel_correction and self.boundary.model != "repulsive":
            raise CaseError("physics.kernel_correction: true needs boundary.model = \"repulsive\" "
                            f"(DBC walls fill the kernel already), got boundary.model = {self.boundary.model!r}")
        if self.physics.gravity == 0.0:
            raise CaseError("physics.gravity: must be > 0 for a free-surface flow, got 0.0")
        for i, gauge in enumerate(self.gauges):
            if not 0.0 < gauge.x < L:
                raise CaseError(f"gauge[{i}].x: {gauge.x:g} m is outside the flume (0 < x < tank.length = {L:g} m)")
        names = [g.name for g in self.gauges]
        for name in names:
            if names.count(name) > 1:
                raise CaseError(f"gauge.name: {name!r} is used twice")
        self._check_waves()
        self._check_bodies()
        self._check_obstacles()
        self._check_gauge_clearance()
        self._check_stability()
        if self.absorber.type == "damping" and self.wavemaker.type != "none":
            k_r = self.damping_zone_reflection
            if k_r > 0.05:
                self.warnings.append(
                    f"absorber.rate: the damping zone ({self.damping_zone[1] - self.damping_zone[0]:.4g} m, "
                    f"{self.damping_zone[2]:.4g} 1/s at its end) sends back about {100 * k_r:.0f}% of the wave from "
                    "the wall behind it (K_r ~ exp(-rate length / (3 c_g)), docs/equations.md); raise "
                    "absorber.rate or absorber.length")
        if self.absorber.type == "beach":
            top = self.absorber.slope * (L - self.beach_toe)
            if top < self.still_water_level:
                raise CaseError(f"absorber.toe: the beach rises only to z = {top:.4g} m at the right wall, "
                                f"below the still-water level {self.still_water_level:g} m")
            if top > self.tank.height:
                raise CaseError(f"absorber.toe: the beach rises to z = {top:.4g} m, above the tank walls "
                                f"(tank.height = {self.tank.height:g} m)")

    def _check_gauge_clearance(self) -> None:
        """A gauge's kernel line reaches 2h to each side: nearer a wall, the paddle or a
        body it is cut by the solid (and measures the solid's own particle gap), so the
        reading is biased. Warn, naming the gauge and the clearance."""
        reach = 2.0 * self.h
        L = self.tank.length
        left = 0.5 * self.paddle_stroke if self.wavemaker.type != "none" else 0.0
        for i, g in enumerate(self.gauges):
            near = []
            if g.x - left < reach:
                near.append(("the paddle" if left else "the left wall", g.x - left))
            if L - g.x < reach:
                near.append(("the right wall", L - g.x))
            for b in self.bodies:
                gap = abs(g.x - b.x) - 0.5 * b.width
                if gap < reach:
                    near.append((f"body {b.name!r}", gap))
            for k, o in enumerate(self.obstacles):
                gap = self._obstacle_gap_near_surface(o, g.x, reach)
                if gap is not None:
                    near.append((f"obstacle[{k}]", gap))
            for what, gap in near:
                where = "inside" if gap < 0 else f"{gap:.4g} m from"
                self.warnings.append(
                    f"gauge[{i}].x: gauge {g.name!r} at x = {g.x:g} m is {where} {what}, within the kernel "
                    f"reach 2h = {reach:.4g} m; its reading is biased by the solid (move it at least 2h away)")

    def _obstacle_gap_near_surface(self, o: Obstacle, x: float, reach: float) -> float | None:
        """Horizontal distance from x to the part of obstacle o that reaches within `reach`
        of the still-water surface (negative: x is over it), None if no part does: a gauge's
        kernel line is cut only by the solid near the surface it measures."""
        import numpy as np
        pts = np.array(o.points)
        a, b = pts, np.roll(pts, -1, axis=0)
        s = np.linspace(0.0, 1.0, 50)[:, None]
        samples = (a[None, :, :] + s[..., None] * (b - a)[None, :, :]).reshape(-1, 2)
        high = samples[samples[:, 1] > self.still_water_level - reach]
        if high.size == 0:
            return None
        x0, x1 = high[:, 0].min(), high[:, 0].max()
        gap = max(x0 - x, x - x1)
        return gap if gap < reach else None

    def _check_stability(self) -> None:
        """Warnings for settings outside what the stability suite found safe
        (benchmarks/stability.py, table in benchmarks/RESULTS.md)."""
        ph, tm = self.physics, self.time
        if ph.coef_sound < 5.0:
            self.warnings.append(f"physics.coef_sound: {ph.coef_sound:g} is below the tested 5-30; the water is "
                                 "too compressible (at 1 the dam-break column falls through the bed)")
        if tm.cfl > 0.5:
            self.warnings.append(f"time.cfl: {tm.cfl:g} is above the tested 0.1-0.5; beyond ~0.5 dt is set by "
                                 "the neighbour-cell skin limit instead, so a larger CFL does not speed the run up")
        if ph.kernel == "gaussian":
            self.warnings.append("physics.kernel: the Gaussian keeps still water restless (1 m deep, 2 s: peak "
                                 "speed 2.0-2.9% of sqrt(gH) and worst layer pressure 3-5% off hydrostatic, "
                                 "against 0.3-1.1% and 2.5-2.9% with Wendland); \"wendland\" or \"cubic\" are "
                                 "the validated kernels")
        coef_h = self.resolution.coef_h
        # the Riemann solver's limiter holds the start lattice better than alpha = 0.01 (still water
        # 1 m deep, dx = 0.02, DBC, 2 s: Wendland at coef_h = 1.2 peaks at 1.5% of sqrt(gH), the cubic
        # spline at 1.4% at coef_h = 1.4 but 2.9% at 1.2, against the 2% criterion; session 22)
        weakly_damped = ph.viscosity == "laminar" or (ph.viscosity == "artificial" and ph.alpha < 0.05)
        if ph.kernel == "wendland" and (coef_h < 1.0 or (weakly_damped and 1.02 < coef_h < 1.38)):
            self.warnings.append(f"resolution.coef_h: {coef_h:g} (h = {coef_h * math.sqrt(2):.2f} dx) lets the "
                                 "square start lattice rearrange with the Wendland kernel"
                                 + (" at this little viscosity" if coef_h >= 1.0 else "")
                                 + " (still water 1 m deep, 2 s: peak speed 2-5% of sqrt(gH) at coef_h 0.92 and "
                                 "1.1-1.35); 1.4 (the default) holds it with artificial and laminar viscosity")
        if ph.kernel == "cubic" and ph.viscosity == "riemann" and coef_h < 1.4 - 1e-9:
            self.warnings.append(f"resolution.coef_h: {coef_h:g} (h = {coef_h * math.sqrt(2):.2f} dx) lets the "
                                 "cubic spline's square start lattice rearrange with the Riemann solver (still "
                                 "water 1 m deep, 2 s: peak speed 2.9% of sqrt(gH) at h = 1.70 dx, 1.4% at 1.98 dx)")
        if ph.kernel == "cubic" and weakly_damped:
            self.warnings.append("physics.kernel: with the cubic spline and this little viscosity the square start "
                                 "lattice rearranges in still water (1 m deep, 2 s, alpha = 0.01: peak speed 7.8% / "
                                 "5.5% of sqrt(gH) at h = 1.70 / 1.98 dx; Wendland at 1.98 dx: 0.7%)")
        if (self.boundary.model == "repulsive" and self.bodies and self.wavemaker.type != "none"
                and not (self.boundary.pressure_ghosts and self.boundary.ghost_pressure == "interpolated")):
            self.warnings.append("boundary.model: a floating body with Monaghan-Kos walls drifts down in waves "
                                 "with boundary.ghost_pressure = \"extrapolated\" (the paper's breakwater at dx = "
                                 "0.02: mean heave -7 cm over 9 s); \"interpolated\" (the default) holds it "
                                 "(within 0.4 cm), or use \"dbc\"")
        if self.boundary.model == "repulsive" and not self.boundary.pressure_ghosts:
            self.warnings.append("boundary.pressure_ghosts: false gives the paper's Monaghan-Kos walls, which do not "
                                 "hold still water next to side walls (worst layer 24%) and are not energy-conserving "
                                 "(+3.7% of the released potential energy on the dam break); true (the default) holds it")

    def body_centre_z(self, b: Body) -> float:
        """Initial z of a body's centre (z, else draft, else the Archimedes draft; plus lift)."""
        from .geometry import archimedes_draft
        if b.z is not None:
            z = b.z
        else:
            d = b.draft if b.draft is not None else archimedes_draft(b.width, b.height, b.corner_radius,
                                                                     b.body_mass(), self.physics.rho0)
            z = self.still_water_level - d + 0.5 * b.height
        return z + b.lift

    def body_centre_of_mass(self, b: Body) -> tuple[float, float]:
        """Initial (x, z) of a body's centre of mass: the geometric centre plus the
        centre_of_mass offset (which turns with the body: tilt is about this point)."""
        ox, oz = b.centre_of_mass if b.centre_of_mass is not None else (0.0, 0.0)
        return b.x + ox, self.body_centre_z(b) + oz

    def body_extent(self, b: Body) -> tuple[float, float, float, float]:
        """(x0, x1, z0, z1) bounding the body's outline at the start, tilt included."""
        cx, cz = self.body_centre_of_mass(b)
        ox, oz = b.centre_of_mass if b.centre_of_mass is not None else (0.0, 0.0)
        th = math.radians(b.tilt)
        xs, zs = [], []
        for sx in (-0.5, 0.5):
            for sz in (-0.5, 0.5):
                px, pz = sx * b.width - ox, sz * b.height - oz
                xs.append(cx + math.cos(th) * px - math.sin(th) * pz)
                zs.append(cz + math.sin(th) * px + math.cos(th) * pz)
        return min(xs), max(xs), min(zs), max(zs)

    def _check_bodies(self) -> None:
        L, H, dx = self.tank.length, self.tank.height, self.resolution.dx
        names = [b.name for b in self.bodies]
        boxes = []
        for i, b in enumerate(self.bodies):
            where = f"body[{i}]"
            if names.count(b.name) > 1:
                raise CaseError(f"body.name: {b.name!r} is used twice")
            if (b.density is None) == (b.mass is None):
                raise CaseError(f"{where}.density: give exactly one of {where}.density and {where}.mass")
            bad = [w for w in b.dofs if w not in ("surge", "heave", "pitch")]
            if bad or (not b.dofs and b.dof.strip().lower() != "none"):
                raise CaseError(f"{where}.dof: {b.dof!r} is not a list of surge, heave, pitch (or 'none')")
            if b.corner_radius > 0.5 * min(b.width, b.height):
                raise CaseError(f"{where}.corner_radius: {b.corner_radius:g} m is more than half the box "
                                f"({b.width:g} m x {b.height:g} m)")
            if min(b.width, b.height) < 2 * dx:
                raise CaseError(f"resolution.dx: {dx:g} m is too coarse for {where} ({b.width:g} m x "
                                f"{b.height:g} m); the box needs at least 2 particle spacings each way")
            if b.z is not None and b.draft is not None:
                raise CaseError(f"{where}.draft: give {where}.z or {where}.draft, not both")
            if b.path is not None and b.velocity is not None:
                raise CaseError(f"{where}.path: give {where}.velocity or {where}.path, not both")
            # a prescribed motion (velocity, a gate; path, a sliding wedge): no dof, a z, no turning
            for name in ("velocity", "path"):
                if getattr(b, name) is None:
                    continue
                if b.dofs:
                    raise CaseError(f"{where}.{name}: a prescribed motion needs {where}.dof = 'none' "
                                    f"(got {b.dof!r}): the body cannot be both driven and free")
                if b.z is None:
                    raise CaseError(f"{where}.z: required with {where}.{name} (a driven body has no "
                                    "floating draft)")
                if b.spin != 0.0 or b.tilt != 0.0:
                    raise CaseError(f"{where}.{name}: a prescribed body moves without turning; "
                                    f"{where}.spin and {where}.tilt must be 0")
            if b.path is not None:
                t, ddx, ddz = self.body_path(i)
                cx, cz = b.x + ddx, b.z + ddz
                out = (cx < 0) | (cx > L) | (cz < 0) | (cz > H)
                if out.any():
                    k = int(out.argmax())
                    raise CaseError(f"{where}.path: at t = {t[k]:g} s the centre is at ({cx[k]:.4g}, {cz[k]:.4g}) m, "
                                    f"outside the tank (0..{L:g} x 0..{H:g} m)")
            if b.draft is not None and b.draft >= b.height:
                raise CaseError(f"{where}.draft: {b.draft:g} m is not less than the box height {b.height:g} m")
            if b.density is None and b.mass is not None and b.mass <= 0:
                raise CaseError(f"{where}.mass: must be > 0, got {b.mass!r}")
            self._check_mass_distribution(b, where, self.warnings)
            x0, x1, z0, z1 = self.body_extent(b)
            left = 0.5 * self.paddle_stroke if self.wavemaker.type != "none" else 0.0
            if x0 < left + 2 * dx or x1 > L - 2 * dx:
                raise CaseError(f"{where}.x: the box spans x = {x0:.4g}..{x1:.4g} m, which overlaps the walls "
                                f"or the paddle (the tank is 0..{L:g} m; keep 2 dx clear)")
            # a driven body (a gate) may stand on the bed; a floating one keeps 2 dx above it
            driven = b.velocity is not None or b.path is not None
            bed_clear = -1e-9 if driven else 2 * dx
            if z0 < bed_clear or z1 > H * (1 + 1e-9):
                raise CaseError(f"{where}.z: the box spans z = {z0:.4g}..{z1:.4g} m, outside the tank "
                                f"(bed at 0, walls {H:g} m high; keep 2 dx above the bed)")
            # a driven body may ride on a beach (SPHysics's sliding wedge); a floating one may float
            # over it (SPHysics's case 6) 2 dx clear of the slope, and stays out of a damping zone
            if self.absorber.type == "beach" and not driven and self.beach_toe < x1:
                bed = self.absorber.slope * (x1 - self.beach_toe)   # the slope's highest point under the box
                if z0 < bed + 2 * dx:
                    raise CaseError(f"{where}.z: the box's bottom z = {z0:.4g} m is within 2 dx of the beach "
                                    f"(z = {bed:.4g} m under its seaward corner at x = {x1:.4g} m); a floating "
                                    "body keeps 2 dx above the bed")
            elif self.absorber.type == "damping" and self.absorber_start < x1:
                raise CaseError(f"{where}.x: the box reaches x = {x1:.4g} m, into the absorber that starts "
                                f"at x = {self.absorber_start:.4g} m")
            for j, (a0, a1, c0, c1) in enumerate(boxes):
                if x0 < a1 + 2 * dx and a0 < x1 + 2 * dx and z0 < c1 + 2 * dx and c0 < z1 + 2 * dx:
                    raise CaseError(f"{where}.x: body {b.name!r} overlaps body {self.bodies[j].name!r} "
                                    "(keep 2 dx between bodies)")
            boxes.append((x0, x1, z0, z1))

    def _check_obstacles(self) -> None:
        """Each obstacle a simple polygon of some size inside the tank, clear of the paddle
        and of every body by 2 dx."""
        import numpy as np
        from .geometry import polygon_contains, polygon_self_intersection, polygon_signed_area, segments_distance
        L, H, dx = self.tank.length, self.tank.height, self.resolution.dx
        left = 0.5 * self.paddle_stroke if self.wavemaker.type != "none" else 0.0
        for i, o in enumerate(self.obstacles):
            where = f"obstacle[{i}].points"
            pts = np.array(o.points)
            for x, z in pts:
                if not (-1e-9 <= x <= L * (1 + 1e-9) and -1e-9 <= z <= H * (1 + 1e-9)):
                    raise CaseError(f"{where}: the point [{x:g}, {z:g}] is outside the tank (0..{L:g} x 0..{H:g} m)")
            crossing = polygon_self_intersection(pts)
            if crossing is not None:
                a, b = crossing
                raise CaseError(f"{where}: the outline crosses itself (edge {a + 1} and edge {b + 1}, counting from "
                                "the first point); give the corners in order around the solid")
            span = pts.max(axis=0) - pts.min(axis=0)
            if min(span) < 2 * dx or abs(polygon_signed_area(pts)) < 2 * dx * dx:
                raise CaseError(f"resolution.dx: {dx:g} m is too coarse for obstacle[{i}] ({span[0]:.4g} m x "
                                f"{span[1]:.4g} m); it needs at least 2 particle spacings each way")
            if self.wavemaker.type != "none" and pts[:, 0].min() < left + 2 * dx:
                raise CaseError(f"{where}: the obstacle reaches x = {pts[:, 0].min():.4g} m, within 2 dx of the "
                                f"paddle's stroke (to x = {left:.4g} m)")
            a, b = pts, np.roll(pts, -1, axis=0)
            for j, body in enumerate(self.bodies):
                x0, x1, z0, z1 = self.body_extent(body)
                # the box's outline sampled at dx/4 against the polygon: overlap or a gap under 2 dx
                s = np.linspace(0.0, 1.0, max(8, int(4 * max(x1 - x0, z1 - z0) / dx)))
                bx = np.r_[x0 + s * (x1 - x0), x0 + s * (x1 - x0), np.full(s.size, x0), np.full(s.size, x1)]
                bz = np.r_[np.full(s.size, z0), np.full(s.size, z1), z0 + s * (z1 - z0), z0 + s * (z1 - z0)]
                inside = polygon_contains(pts[:, 0], pts[:, 1], np.array([[x0, z0], [x1, z0], [x1, z1], [x0, z1]]))
                if inside.any() or polygon_contains(bx, bz, pts).any() or segments_distance(bx, bz, a, b).min() < 2 * dx:
                    raise CaseError(f"{where}: obstacle[{i}] overlaps or touches body {body.name!r} (keep 2 dx "
                                    "between them)")

    @staticmethod
    def _check_mass_distribution(b: Body, where: str, warnings: list[str]) -> None:
        if b.spin != 0.0 and "pitch" not in b.dofs:
            raise CaseError(f"{where}.spin: {b.spin:g} rad/s needs pitch among {where}.dof ({b.dof!r})")
        if b.tilt != 0.0:
            warnings.append(f"{where}.tilt: the water starts level around the turned box, with the lattice's gaps "
                            "along its faces; closing them leaves a spurious force and moment (at dx = 0.02 a box "
                            "held at 1 deg feels 4.8x the hydrostatic moment, benchmarks/RESULTS.md session 10). "
                            "For a decay test start it upright with body.spin")
        """A ballasted body: the centre of mass inside the box, and an inertia that some
        mass distribution inside the box can have (at most m r_max^2)."""
        from .geometry import box_distance, farthest_extent
        about = tuple(b.centre_of_mass) if b.centre_of_mass is not None else (0.0, 0.0)
        if b.centre_of_mass is not None:
            if box_distance(about[0], about[1], b.width, b.height, b.corner_radius) >= 0.0:
                raise CaseError(f"{where}.centre_of_mass: {b.centre_of_mass} is not inside the box "
                                f"({b.width:g} m x {b.height:g} m; the offset is from its centre)")
            if "pitch" in b.dofs and b.inertia is None:
                raise CaseError(f"{where}.inertia: required when {where}.centre_of_mass is given and pitch is "
                                "free (the uniform-density inertia belongs to the centroid)")
        if b.inertia is not None:
            limit = b.body_mass() * farthest_extent(b.width, b.height, b.corner_radius, about) ** 2
            if b.inertia > limit:
                raise CaseError(f"{where}.inertia: {b.inertia:g} kg m^2/m is more than any mass distribution "
                                f"inside the box can have about its centre of mass (m r_max^2 = {limit:.4g})")

    @functools.cached_property
    def absorber_start(self) -> float:
        ab = self.absorber
        if ab.type == "beach":
            return self.beach_toe
        if ab.type == "damping":
            return self.damping_zone[0]
        return self.tank.length

    @functools.cached_property
    def damping_zone(self) -> tuple[float, float, float]:
        """(start x, end x, rate at the end [1/s]) of the damping zone: absorber.length
        (default one wavelength, or a quarter tank without a wavemaker) up to the right
        wall, absorber.rate (default 10/T)."""
        ab, wm = self.absorber, self.wavemaker
        length = ab.length if ab.length is not None else (
            self.wavelength if wm.type != "none" else 0.25 * self.tank.length)
        rate = ab.rate if ab.rate is not None else 10.0 / wm.period
        return self.tank.length - length, self.tank.length, rate

    @functools.cached_property
    def damping_zone_reflection(self) -> float:
        """Estimated amplitude the damping zone lets back from the wall behind it, for the
        wave period (Tp for a spectrum): exp(-integral of the rate / c_g) over the zone there
        and back, exp(-rate length / (3 c_g)) for its quadratic profile (docs/equations.md)."""
        from . import waves
        x0, x1, rate = self.damping_zone
        c_g = waves.group_speed(self.wavemaker.period, self.still_water_level, self.physics.gravity)
        return math.exp(-rate * (x1 - x0) / (3.0 * c_g))

    @functools.cached_property
    def beach_toe(self) -> float:
        ab = self.absorber
        if ab.toe is not None:
            return ab.toe
        rise = self.still_water_level + (2 * self.wave_height if self.wavemaker.type != "none" else 0.0)
        return max(0.0, self.tank.length - min(rise, self.tank.height) / ab.slope)

    def _check_waves(self) -> None:
        from . import waves
        wm, dx = self.wavemaker, self.resolution.dx
        if wm.type == "none":
            if wm.height is not None or wm.stroke is not None:
                raise CaseError("wavemaker.type: is 'none' but a height or stroke is given")
            return
        if wm.signal is not None:
            if wm.height is None or wm.stroke is not None:
                raise CaseError("wavemaker.height: a paddle driven by wavemaker.signal takes the nominal wave "
                                "height (for the checks and the analysis) and no stroke")
            for name, value, plain in (("order", wm.order, 1), ("spectrum", wm.spectrum, "none"),
                                       ("absorbing", wm.absorbing, False), ("start", wm.start, "rest"),
                                       ("ramp_periods", wm.ramp_periods, 0.0)):
                if value != plain:
                    raise CaseError(f"wavemaker.{name}: a paddle driven by wavemaker.signal follows the file "
                                    f"alone; set {name} = {plain!r} (got {value!r})")
            self.paddle_signal()   # read and checked now
        elif (wm.height is None) == (wm.stroke is None):
            raise CaseError("wavemaker.height: give exactly one of wavemaker.height and wavemaker.stroke")
        if wm.order == 2 and wm.spectrum != "none":
            raise CaseError("wavemaker.order: 2 is for regular waves; irregular waves (spectrum) are first order")
        if wm.absorbing and (wm.order != 1 or wm.spectrum != "none"):
            raise CaseError("wavemaker.absorbing: active absorption is tuned to one regular first-order wave; "
                            f"it cannot be combined with order = {wm.order} or spectrum = {wm.spectrum!r}")
        if wm.absorbing_face != 0.0:
            if not wm.absorbing:
                raise CaseError(f"wavemaker.absorbing_face: {wm.absorbing_face:g} is for an absorbing paddle; "
                                "set wavemaker.absorbing = true or leave it out")
            if wm.absorbing_face >= 2.0 * self.h:
                raise CaseError(f"wavemaker.absorbing_face: {wm.absorbing_face:g} m puts the face at or beyond "
                                f"the paddle's gauge, 2h = {2.0 * self.h:.4g} m ahead of the nominal face")
        if wm.start == "full_stroke":
            if wm.spectrum != "none":
                raise CaseError("wavemaker.start: 'full_stroke' is for regular waves, not a spectrum")
            if wm.ramp_periods != 0:
                raise CaseError(f"wavemaker.ramp_periods: a paddle that starts at full stroke "
                                f"(wavemaker.start = 'full_stroke') has no ramp; set 0, got {wm.ramp_periods:g}")
        if wm.spectrum != "none":
            from .irregular import repeat_period
            if wm.stroke is not None:
                raise CaseError("wavemaker.stroke: irregular waves are given by height (Hs) and period (Tp)")
            rep = repeat_period(wm.period, wm.components)
            if self.time.t_end > rep:
                self.warnings.append(f"wavemaker.components: {wm.components} components repeat after {rep:.4g} s, "
                                     f"less than time.t_end = {self.time.t_end:g} s; use more components")
        depth, L_wave = self.still_water_level, self.wavelength
        S = self.paddle_stroke
        # half the depth: the range where first-order theory's stroke stands for the wave; a
        # signal is the motion itself (SPHysics's case 7 moves its piston 0.3 m in 0.5 m of
        # water), bounded by the tank alone
        if wm.signal is not None and S / 2 > 0.25 * self.tank.length:
            raise CaseError(f"wavemaker.signal: the paddle moves {S / 2:.4g} m from its rest position, more than "
                            f"a quarter of tank.length")
        if wm.signal is None and wm.signal_offset != 0.0:
            raise CaseError(f"wavemaker.signal_offset: {wm.signal_offset:g} m shifts wavemaker.signal, "
                            "which is not given")
        self._check_paddle_start_on_lattice()
        # the excursion: S/2, with order = 2 plus the second harmonic's amplitude
        reach = self.paddle_excursion if wm.signal is None else S / 2
        extra = "" if reach == S / 2 else f" with the second-order motion's {1000 * (reach - S / 2):.3g} mm"
        if wm.signal is None and wm.type == "piston" and reach > min(0.25 * self.tank.length, 0.5 * depth):
            raise CaseError(f"wavemaker.stroke: S = {S:.4g} m is more than the flume allows (S/2{extra} must stay "
                            f"below a quarter of tank.length and half the depth)")
        # a flap: first-order theory and the swept floor behind it need a moderate tilt
        arm = depth + (wm.hinge_below_bed if wm.type == "flap_offset" else 0.0)
        if wm.type != "piston" and (reach > 0.25 * self.tank.length or reach > math.tan(math.radians(30)) * arm):
            raise CaseError(f"wavemaker.stroke: S = {S:.4g} m is more than the flume allows (S/2{extra} must stay "
                            f"below a quarter of tank.length, and the flap's tilt "
                            f"atan({'(S/2 + X2)' if extra else 'S/2'} / {arm:.4g} m) "
                            f"= {math.degrees(math.atan(reach / arm)):.3g} deg below 30 deg)")
        H = self.wave_height
        hmax = waves.miche_limit(wm.period, depth, self.physics.gravity)
        if H > hmax:
            raise CaseError(f"wavemaker.height: H = {H:.4g} m breaks (Miche limit {hmax:.4g} m for T = "
                            f"{wm.period:g} s in {depth:g} m of water, L = {L_wave:.4g} m)")
        if H / dx < 4:
            self.warnings.append(f"resolution.dx: H/dx = {H / dx:.3g} < 4, too coarse for the wave "
                                 f"(H = {H:.4g} m, dx = {dx:g} m); wave height will be damped")

    @functools.cached_property
    def wavelength(self) -> float:
        from . import waves
        return waves.wavelength(self.wavemaker.period, self.still_water_level, self.physics.gravity)

    @functools.cached_property
    def _height_to_stroke(self) -> float:
        from . import waves
        wm = self.wavemaker
        kh = 2 * math.pi / self.wavelength * self.still_water_level
        return waves.height_to_stroke(kh, wm.type, wm.hinge_below_bed / self.still_water_level)

    @functools.cached_property
    def paddle_excursion(self) -> float:
        """Largest displacement of the paddle at the still-water level either way: S/2, plus
        the second harmonic's amplitude with wavemaker.order = 2 (a bound on the sum)."""
        modes = self.paddle_modes() if self.wavemaker.order == 2 and self.wavemaker.spectrum == "none" else None
        if modes:
            return float(sum(abs(m[0]) for m in modes))
        return 0.5 * self.paddle_stroke

    @functools.cached_property
    def paddle_stroke(self) -> float:
        """Full excursion of the paddle at the still-water level: S of first-order theory for
        a regular wave; for irregular waves twice the largest |X(t)| of the components' sum."""
        wm = self.wavemaker
        if wm.signal is not None:   # twice its largest excursion either way: +-S/2 holds it
            return 2.0 * float(abs(self.paddle_signal()[1]).max())
        if wm.spectrum != "none":
            return 2.0 * self._irregular_excursion
        return wm.stroke if wm.stroke is not None else wm.height / self._height_to_stroke

    def paddle_modes(self) -> list[tuple[float, float, float]] | None:
        """The paddle's motion at the still-water level as rows (amplitude [m], omega [rad/s],
        phase [rad]), X(t) = sum a sin(omega t + phase); None for a regular first-order wave
        (the solver makes it from the stroke and period). Order 2: the first-order motion plus
        the second harmonic of full second-order wavemaker theory
        (waves.second_order_wavemaker). Irregular: each component's amplitude over H/S of
        first-order theory at its frequency."""
        from . import waves
        wm = self.wavemaker
        if wm.type == "none" or (wm.order == 1 and wm.spectrum == "none" and wm.start == "rest"):
            return None
        g, depth, w = self.physics.gravity, self.still_water_level, 2.0 * math.pi / wm.period
        if wm.spectrum == "none":
            # full_stroke: the rest start's motion a quarter period on, each mode's phase w_m T/4
            shift = 0.5 * math.pi if wm.start == "full_stroke" else 0.0
            modes = [(0.5 * self.paddle_stroke, w, shift)]
            if wm.order == 2:
                so = waves.second_order_wavemaker(self.wave_height, wm.period, depth, wm.type,
                                                  wm.hinge_below_bed / depth, g=g)
                modes.append((so.x2, 2.0 * w, so.phase2 + 2.0 * shift))
            return modes
        return self._irregular_modes

    @functools.cached_property
    def _irregular_modes(self) -> list[tuple[float, float, float]]:
        from . import irregular, waves
        wm = self.wavemaker
        g, depth = self.physics.gravity, self.still_water_level
        f, amp, phase = irregular.spectrum_components(wm.spectrum, wm.height, wm.period, wm.components, wm.seed,
                                                      wm.gamma)
        rows = []
        for fi, ai, pi in zip(f, amp, phase):
            kh = waves.wavenumber(1.0 / fi, depth, g) * depth
            rows.append((float(ai / waves.height_to_stroke(kh, wm.type, wm.hinge_below_bed / depth)),
                         2.0 * math.pi * float(fi), float(pi)))
        return rows

    @functools.cached_property
    def _irregular_excursion(self) -> float:
        """Largest |X(t)| of the irregular paddle motion over one repeat period."""
        from .irregular import repeat_period
        import numpy as np
        rows = np.array(self._irregular_modes)
        t = np.linspace(0.0, repeat_period(self.wavemaker.period, self.wavemaker.components), 20000)
        return float(np.max(np.abs(np.sin(np.outer(t, rows[:, 1]) + rows[:, 2]) @ rows[:, 0])))

    @functools.cached_property
    def wave_height(self) -> float:
        wm = self.wavemaker
        return wm.height if wm.height is not None else wm.stroke * self._height_to_stroke

    def companion(self) -> "Case":
        """The same flume without its bodies (same dx and numerics), with a gauge at
        each body's position: the run that gives the wave reaching each body."""
        if not self.bodies:
            raise CaseError("body: the case has no [[body]]; a companion run is for cases with bodies")
        taken = {g.name for g in self.gauges}
        extra = [Gauge(name=companion_gauge_name(b.name, taken), x=b.x) for b in self.bodies]
        info = CaseInfo(name=f"{self.case.name}_incident",
                        description=f"{self.case.name} without its bodies: the incident wave at each body")
        twin = dataclasses.replace(self, case=info, bodies=(), gauges=(*self.gauges, *extra), warnings=[])
        twin.check()
        return twin

    # ------------------------------------------------------------ TOML out
    def to_toml(self) -> str:
        lines: list[str] = []
        for sec in ("case", "tank", "resolution", "physics", "boundary", "time", "output", "wavemaker", "absorber"):
            lines.append(f"[{sec}]")
            lines += _toml_fields(getattr(self, sec))
            lines.append("")
        for b in self.water:
            lines.append("[[water]]")
            lines += _toml_fields(b)
            lines.append("")
        for g in self.gauges:
            lines.append("[[gauge]]")
            lines += _toml_fields(g)
            lines.append("")
        for b in self.bodies:
            lines.append("[[body]]")
            lines += _toml_fields(b)
            lines.append("")
        for o in self.obstacles:
            lines.append("[[obstacle]]")
            lines += _toml_fields(o)
            lines.append("")
        return "\n".join(lines)


def companion_gauge_name(body: str, taken: set[str]) -> str:
    name = f"at_{body}"
    while name in taken:
        name += "_"
    return name


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(v)


def _toml_fields(obj) -> list[str]:
    return [f"{f.name} = {_toml_value(getattr(obj, f.name))}" for f in dataclasses.fields(obj)
            if getattr(obj, f.name) is not None]


# ---------------------------------------------------------------- loading
def _load_array(cls, raw: dict, name: str) -> tuple:
    """An array of tables ([[name]]); a single table is accepted as one entry."""
    entries = raw.get(name, [])
    if isinstance(entries, dict):
        entries = [entries]
    if not isinstance(entries, list):
        raise CaseError(f"{name}: expected [[{name}]] entries, got {entries!r}")
    return tuple(_load_section(cls, e, f"{name}[{i}]") for i, e in enumerate(entries))


def case_from_dict(raw: dict, source: str = "") -> Case:
    if not isinstance(raw, dict):
        raise CaseError(f"case: expected a table, got {raw!r}")
    known = set(SECTIONS) | {"water", "gauge", "body", "obstacle"}
    for key in raw:
        if key not in known:
            raise CaseError(f"{key}: unknown section (known sections: {', '.join(sorted(known))})")
    for sec in REQUIRED_SECTIONS:
        if sec not in raw:
            raise CaseError(f"{sec}: required section [{sec}] is missing")
    parts = {name: _load_section(cls, raw.get(name, {}), name) for name, cls in SECTIONS.items()}
    water = _load_array(WaterBlock, raw, "water")
    gauges = _load_array(Gauge, raw, "gauge")
    bodies = _load_array(Body, raw, "body")
    obstacles = _load_array(Obstacle, raw, "obstacle")
    case = Case(water=water, gauges=gauges, bodies=bodies, obstacles=obstacles, source=source, **parts)
    case.check()
    return case


def parse_override(text: str) -> tuple[list[str | int], Any]:
    """'physics.alpha=0.1' or 'water[0].width=2' -> (['physics', 'alpha'], 0.1)."""
    if "=" not in text:
        raise CaseError(f"override {text!r}: expected SECTION.FIELD=VALUE")
    key, value = text.split("=", 1)
    path: list[str | int] = []
    for part in key.strip().split("."):
        m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?", part)
        if not m:
            raise CaseError(f"override {text!r}: cannot read the field name {key!r}")
        path.append(m.group(1))
        if m.group(2) is not None:
            path.append(int(m.group(2)))
    if len(path) < 2:
        raise CaseError(f"override {text!r}: expected SECTION.FIELD=VALUE")
    try:
        parsed = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        parsed = value.strip()
    return path, parsed


def apply_overrides(raw: dict, overrides: list[str]) -> dict:
    for text in overrides:
        path, value = parse_override(text)
        node: Any = raw
        for i, part in enumerate(path[:-1]):
            nxt = path[i + 1]
            if isinstance(part, int):
                if not isinstance(node, list) or part >= len(node):
                    raise CaseError(f"override {text!r}: there is no block {part}")
                node = node[part]
            else:
                if part not in node:
                    node[part] = [] if isinstance(nxt, int) else {}
                node = node[part]
        last = path[-1]
        if isinstance(last, int):
            raise CaseError(f"override {text!r}: must end in a field name")
        if not isinstance(node, dict):
            raise CaseError(f"override {text!r}: {'.'.join(map(str, path[:-1]))} is not a table")
        node[last] = value
    return raw


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise CaseError(f"case file {str(path)!r}: cannot be read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise CaseError(f"case file {str(path)!r}: not a text file (a case is UTF-8 TOML; a run file goes to "
                        "'sphflume plot' or 'sphflume analyse')") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"case file {str(path)!r}: not valid TOML ({exc})") from None
    raw = apply_overrides(raw, overrides or [])
    return case_from_dict(raw, source=str(path))


def field_reference() -> str:
    """Markdown table of every field (for the README)."""
    rows = ["| field | default | meaning |", "|---|---|---|"]
    for sec, cls in list(SECTIONS.items()) + [("water", WaterBlock), ("gauge", Gauge),
                                                  ("body", Body), ("obstacle", Obstacle)]:
        for f in dataclasses.fields(cls):
            d = "required" if f.default is dataclasses.MISSING else _toml_value(f.default) if f.default is not None else "auto"
            doc = f.metadata["doc"].replace("|", "\\|")   # a bar inside a cell would end it
            rows.append(f"| `{sec}.{f.name}` | {d} | {doc} |")
    return "\n".join(rows)
