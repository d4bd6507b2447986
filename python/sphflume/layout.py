"""The calling convention shared with the Fortran core: the one table of every slot,
column, status code, particle kind and option code that crosses the Python/Fortran seam.

The Fortran side is generated from this file at build time
(fortran/generate_layout.py writes the module `layout` into the build directory), so the
two cannot disagree; `digest()` of the table is compiled in and compared at import
(sphflume/core.py). Indices are 0-based here and 1-based in Fortran; codes (status,
kinds, option values) are the same numbers on both sides. Keep this file free of
imports beyond the standard library: the build runs it without the package.
To change the layout: edit the table, bump runfile.LAYOUT_VERSION if run files change."""
from __future__ import annotations

import zlib

# Index groups: name -> (Fortran size constant, slot names in order). Python gets
# PREFIX + name = 0-based index and the size constant; Fortran gets PREFIX + name =
# 1-based index and the same size constant.
INDEX_GROUPS: dict[str, tuple[str, str, tuple[str, ...]]] = {
    # real parameters rp(:) (fortran/params.f90 reads them into sim_params)
    "real parameters": ("R_", "N_REAL", (
        "H", "DX", "MASS", "RHO0", "C0", "GAMMA", "GX", "GZ", "ALPHA", "NU0",
        "XSPH_EPS", "CFL", "SWL_Z", "KPERP", "XMIN", "XMAX", "ZMIN", "ZMAX",
        "SKIN", "DT_MIN", "ETA2", "SWL_DEPTH", "MK_COEF", "DT_MAX", "DELTA", "WALL_VISC",
        "PADDLE_STROKE", "PADDLE_OMEGA", "PADDLE_RAMP", "HINGE_X", "HINGE_Z", "DAMP_X0", "DAMP_X1",
        "DAMP_RATE", "ABSORB_GAIN", "ABSORB_CU", "ABSORB_CX", "ABSORB_TWO_COS", "ABSORB_GAP", "ABSORB_TAU",
        "ABSORB_NEAR", "GRAD_SCALE")),
    # integer parameters ip(:)
    "integer parameters": ("I_", "N_INT", (
        "KERNEL", "VISC", "BC", "XSPH", "SHEPARD", "MAX_OUT", "KGC", "PADDLE", "ABSORB",
        "FILTER", "DBC_EVERY", "SCHEME", "WALL_GHOSTS", "PATH_POINTS", "SIGNAL_POINTS", "CONTACT_SEGMENTS")),
    # fluid state columns
    "fluid columns": ("F", "N_FLUID_COLS", ("X", "Z", "U", "W", "RHO")),
    # boundary state columns; X0..NZ0 are the rest position and normal of a paddle
    # particle (for a body particle: its body-frame offset from the centre of mass and
    # its body-frame normal); MOVE is 0 for fixed walls, 1 for paddle particles and
    # 1 + j for a particle of body j
    "boundary columns": ("B", "N_BOUNDARY_COLS", (
        "X", "Z", "U", "W", "RHO", "NX", "NZ", "TX", "TZ", "DB", "X0", "Z0", "NX0", "NZ0", "MOVE")),
    # floating-body state columns (fortran/bodies.f90): position of the centre of mass,
    # angle, velocities, mass [kg/m], moment of inertia [kg m], degree-of-freedom flags
    # (DOF_FREE, DOF_FIXED, or DOF_DRIVEN: moves at its given velocity, no acceleration)
    # and the fluid force and moment at the last rate evaluation; for contact with the
    # walls and other bodies (fortran/bodies.f90 contact_forces) its shape (half width,
    # half height, corner radius, the geometric centre's body-frame offset from the centre
    # of mass), its friction coefficient and the contact force and moment at the last evaluation
    "body columns": ("Y", "N_BODY_COLS", (
        "X", "Z", "TH", "U", "W", "OM", "MASS", "INERTIA", "SURGE", "HEAVE", "PITCH", "FX", "FZ", "MOM",
        "HALF_W", "HALF_H", "RADIUS", "GCX", "GCZ", "FRICTION", "CFX", "CFZ", "CMOM")),
    # a contact segment (fortran/bodies.f90 contact_forces; the tail of the real parameters):
    # its end points, whether the first is a convex corner of the solid (1) or not (0), and
    # the end points' velocities (the paddle's face moves; the tank's and obstacles' do not)
    "contact segment columns": ("SEG_", "N_SEGMENT_COLS", ("X1", "Z1", "X2", "Z2", "CORNER", "U1", "W1", "U2", "W2")),
    # paddle state (advance() argument ps): correction displacement and velocity of an
    # absorbing paddle at the still-water level, the surface it last measured, the first
    # stage of that surface's running mean (less its design-frequency part), the
    # correction's high-passed displacement and its design-frequency estimate at the last
    # update (recorded, not read back; until session 32 these two slots held a lock-in
    # estimate of the correction velocity's complex amplitude), the complex amplitude of
    # the surface at the design frequency (a running lock-in estimate, real and imaginary
    # parts) and the mean's second stage (fortran/stepper.f90 absorb_update)
    "paddle state": ("PS_", "N_PADDLE_STATE", ("XC", "UC", "ETA", "ETA_MEAN", "XC_HP", "XC_W",
                                              "ETA_RE", "ETA_IM", "ETA_MEAN2")),
    # info(:) returned by advance()
    "advance info": ("INFO_", "N_INFO", (
        "DT_F", "DT_CV", "NOUT", "VMAX", "BAD_ID", "BAD_X", "BAD_Z", "BAD_T", "DT_NEXT", "NACT", "SHEPARD",
        "DT_SKIN")),
}

# Code groups: prefix -> {name: code}; the same numbers on both sides.
CODE_GROUPS: dict[str, dict[str, int]] = {
    # advance() status
    "STATUS_": {"DONE": 0, "MAX_STEPS": 1, "NONFINITE": 2, "DT_COLLAPSE": 3, "LOST": 4},
    # particle kinds in output files (/particles/kind)
    "KIND_": {"FLUID": 0, "WALL": 1, "PADDLE": 2, "BODY": 3, "GHOST": 4},
    # option codes in ip(:)
    "KERNEL_": {"GAUSSIAN": 1, "CUBIC": 2, "WENDLAND": 3, "QUADRATIC": 4},  # ip(I_KERNEL)
    "VISC_": {"ARTIFICIAL": 1, "LAMINAR": 2, "RIEMANN": 3},                # ip(I_VISC)
    "BC_": {"DBC": 1, "REPULSIVE": 2},                                     # ip(I_BC)
    "FILTER_": {"SHEPARD": 1, "MLS": 2, "SHEPARD_HYDRO": 3},               # ip(I_FILTER); period ip(I_SHEPARD), 0 = off
    "SCHEME_": {"SYMPLECTIC": 1, "PC": 2, "VERLET": 3},                    # ip(I_SCHEME)
    "PADDLE_": {"NONE": 0, "PISTON": 1, "FLAP": 2},                        # ip(I_PADDLE)
    "GHOSTS_": {"NONE": 0, "EXTRAPOLATED": 1, "INTERPOLATED": 2},          # ip(I_WALL_GHOSTS)
    # what both drivers record with: the most steps one advance() call may take (the
    # length of its dt log), and the gauges' vertical sampling step dx / GAUGE_DZ_DIVISOR
    "ADVANCE_": {"MAX_STEPS": 200_000},
    "GAUGE_": {"DZ_DIVISOR": 5},
    # a body's degree-of-freedom flags (body columns SURGE, HEAVE, PITCH)
    "DOF_": {"FIXED": 0, "FREE": 1, "DRIVEN": 2},
}


def _define() -> dict[str, int]:
    names: dict[str, int] = {}
    for prefix, size_name, slots in INDEX_GROUPS.values():
        for i, slot in enumerate(slots):
            names[prefix + slot] = i
        names[size_name] = len(slots)
    for prefix, codes in CODE_GROUPS.items():
        for name, code in codes.items():
            names[prefix + name] = code
    return names


globals().update(_define())

# case-file words -> codes
KERNELS = {"gaussian": KERNEL_GAUSSIAN, "cubic": KERNEL_CUBIC, "wendland": KERNEL_WENDLAND,  # noqa: F821
           "quadratic": KERNEL_QUADRATIC}  # noqa: F821
VISCOSITIES = {"artificial": VISC_ARTIFICIAL, "laminar": VISC_LAMINAR, "riemann": VISC_RIEMANN}  # noqa: F821
BOUNDARIES = {"dbc": BC_DBC, "repulsive": BC_REPULSIVE}  # noqa: F821
DENSITY_FILTERS = {"shepard": FILTER_SHEPARD, "mls": FILTER_MLS,  # noqa: F821  ("none": period 0)
                   "shepard_hydrostatic": FILTER_SHEPARD_HYDRO}  # noqa: F821
SCHEMES = {"symplectic": SCHEME_SYMPLECTIC, "predictor_corrector": SCHEME_PC, "verlet": SCHEME_VERLET}  # noqa: F821
PADDLE_TYPES = {"none": PADDLE_NONE, "piston": PADDLE_PISTON, "flap": PADDLE_FLAP,  # noqa: F821
                "flap_offset": PADDLE_FLAP}  # noqa: F821
DOFS = ("surge", "heave", "pitch")


def fortran_constants(index_groups=None, code_groups=None) -> list[tuple[str, int]]:
    """(name, value) of every constant as Fortran sees it (indices 1-based)."""
    out: list[tuple[str, int]] = []
    for prefix, size_name, slots in (index_groups or INDEX_GROUPS).values():
        out += [(prefix + slot, i + 1) for i, slot in enumerate(slots)]
        out.append((size_name, len(slots)))
    for prefix, codes in (code_groups or CODE_GROUPS).items():
        out += [(prefix + name, code) for name, code in codes.items()]
    return out


def digest(index_groups=None, code_groups=None) -> int:
    """A 31-bit checksum of every name and its Fortran value, in order: compiled into the
    core as LAYOUT_DIGEST, so that a core built from another table is refused at import."""
    text = ";".join(f"{n}={v}" for n, v in fortran_constants(index_groups, code_groups))
    return zlib.crc32(text.encode()) & 0x7FFFFFFF


def fortran_module() -> str:
    """The Fortran module `layout` generated from this table."""
    lines = ["! Generated by fortran/generate_layout.py from python/sphflume/layout.py: do not edit.",
             "! The calling convention shared with Python (indices 1-based).",
             "module layout",
             "  implicit none",
             "  public"]
    for group, (prefix, size_name, slots) in INDEX_GROUPS.items():
        lines.append(f"  ! {group}")
        lines += [f"  integer, parameter :: {prefix}{slot} = {i + 1}" for i, slot in enumerate(slots)]
        lines.append(f"  integer, parameter :: {size_name} = {len(slots)}")
    for prefix, codes in CODE_GROUPS.items():
        lines += [f"  integer, parameter :: {prefix}{name} = {code}" for name, code in codes.items()]
    lines.append(f"  integer, parameter :: LAYOUT_DIGEST = {digest()}")
    lines.append("end module layout")
    return "\n".join(lines) + "\n"
