"""Thin typed wrapper over the f2py module: a Simulation owns the particle
arrays and calls the Fortran stepper, which advances many steps per call.
Two Simulation objects share nothing, so they can live in one process."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from . import layout as L
from .scene import Scene

STATUS_TEXT = {
    L.STATUS_NONFINITE: "a non-finite (NaN or Inf) rate appeared",
    L.STATUS_DT_COLLAPSE: "the time step collapsed",
    L.STATUS_LOST: "too many particles left the domain",
}


def _check_layout() -> None:
    # the core's constants are generated from layout.py at build time; a core built from
    # another table (a stale build) carries another checksum of names and values
    got, want = int(_core.sph_layout()), L.digest()
    if got != want:
        raise RuntimeError(f"sphflume: the compiled core's layout (checksum {got}) is not layout.py's ({want}); "
                           "rebuild (pip install -e . or ./quickstart.sh setup)")


_check_layout()


@dataclass
class StepReport:
    status: int
    nsteps: int
    dts: np.ndarray
    info: np.ndarray

    @property
    def failed(self) -> bool:
        return self.status >= L.STATUS_NONFINITE


class Simulation:
    def __init__(self, scene: Scene, dt: float = 0.0):
        self.fluid = np.asfortranarray(scene.fluid.copy())
        self.boundary = np.asfortranarray(scene.boundary.copy())
        self.fluid_id = np.arange(1, self.fluid.shape[0] + 1, dtype=np.int32)
        self.boundary_id = np.arange(1, self.boundary.shape[0] + 1, dtype=np.int32)
        self.boundary_kind = scene.boundary_kind.copy()
        self.bodies = np.asfortranarray(scene.bodies.copy())
        self.body_names = tuple(scene.body_names)
        self.paddle = np.zeros(L.N_PADDLE_STATE)   # absorbing paddle state, layout.PS_* (checkpointed)
        self.rp = np.ascontiguousarray(scene.rp, dtype=np.float64)
        self.ip = np.ascontiguousarray(scene.ip, dtype=np.int32)
        self._t = np.array(0.0)
        self._dt = np.array(float(dt))
        self._step = np.array(0, dtype=np.int32)
        self.last_info = np.zeros(L.N_INFO)

    # state ----------------------------------------------------------------
    @property
    def t(self) -> float:
        return float(self._t)

    @property
    def dt(self) -> float:
        return float(self._dt)

    @property
    def step(self) -> int:
        return int(self._step)

    @property
    def mass(self) -> float:
        return float(self.rp[L.R_MASS])

    def fluid_state(self) -> np.ndarray:
        """Fluid columns in the original (scene) particle order."""
        out = np.empty_like(self.fluid)
        out[self.fluid_id - 1] = self.fluid
        return out

    def boundary_state(self) -> np.ndarray:
        out = np.empty_like(self.boundary)
        out[self.boundary_id - 1] = self.boundary
        return out

    def restore(self, state: dict) -> None:
        """Take the state of a checkpoint (arrays in the stepper's order, t, dt, step)."""
        self.fluid = np.asfortranarray(state["fluid"], dtype=np.float64)
        self.fluid_id = np.ascontiguousarray(state["fluid_id"], dtype=np.int32)
        self.boundary = np.asfortranarray(state["boundary"], dtype=np.float64)
        self.boundary_id = np.ascontiguousarray(state["boundary_id"], dtype=np.int32)
        # older checkpoints hold fewer body columns (before session 21 none from HALF_W on: the
        # body's shape and friction, which come from the case, and the contact force, which
        # the next step computes); the columns they have are the same
        old = np.asarray(state["bodies"], dtype=np.float64)
        bodies = self.bodies.copy()
        if old.ndim == 2 and old.shape[0] == bodies.shape[0] and old.shape[1] < bodies.shape[1]:
            bodies[:, :old.shape[1]] = old
        else:
            bodies = old.reshape(bodies.shape)
        self.bodies = np.asfortranarray(bodies)
        # older checkpoints hold fewer slots (before session 15 no slots 4 and 5; before
        # session 16 no ETA_RE, ETA_IM, ETA_MEAN2: those start again from zero). Slots 4 and
        # 5 (XC_HP, XC_W) held the lock-in amplitude of U_c until session 32: a checkpoint
        # of that code resumes with a wrong high-passed displacement, forgotten within T/2
        self.paddle = np.zeros(L.N_PADDLE_STATE)
        old = np.asarray(state.get("paddle", []), dtype=np.float64)[:L.N_PADDLE_STATE]
        self.paddle[:old.size] = old
        self._t = np.array(float(state["t"]))
        self._dt = np.array(float(state["dt"]))
        self._step = np.array(int(state["step"]), dtype=np.int32)

    # stepping ---------------------------------------------------------------
    def advance(self, t_end: float, max_steps: int = L.ADVANCE_MAX_STEPS) -> StepReport:
        dtlog, nsteps, status, info = _core.sph_advance(
            self.fluid, self.fluid_id, self.boundary, self.boundary_id, self.bodies, self.paddle, self.rp, self.ip,
            self._t, self._dt, self._step, float(t_end), int(max_steps), L.N_INFO)
        self.last_info = info
        return StepReport(int(status), int(nsteps), dtlog[:nsteps].copy(), info)

    # diagnostics ------------------------------------------------------------
    def eos(self, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pressure, sound speed and elastic energy per unit mass."""
        return _core.sph_eos(np.ascontiguousarray(rho, dtype=np.float64), self.rp[L.R_RHO0],
                             self.rp[L.R_C0], self.rp[L.R_GAMMA])

    def energies(self) -> tuple[float, float, float]:
        """Kinetic, potential (above z = 0) and elastic energy of the fluid [J/m]."""
        f = self.fluid
        active = self.active_mask()
        m, g = self.mass, -self.rp[L.R_GZ]
        ke = 0.5 * m * float(np.sum(f[active, L.FU] ** 2 + f[active, L.FW] ** 2))
        pe = m * g * float(np.sum(f[active, L.FZ]))
        el = m * float(np.sum(self.eos(f[active, L.FRHO])[2]))
        return ke, pe, el

    def active_mask(self) -> np.ndarray:
        """Fluid particles inside the domain box (the rest are frozen and out of the run)."""
        f = self.fluid
        return ((f[:, L.FX] >= self.rp[L.R_XMIN]) & (f[:, L.FX] <= self.rp[L.R_XMAX])
                & (f[:, L.FZ] >= self.rp[L.R_ZMIN]) & (f[:, L.FZ] <= self.rp[L.R_ZMAX]))

    def rates(self, xsph: bool = True) -> dict[str, np.ndarray]:
        """Every rate at the current state, in the original particle order. xsph=False
        runs the loop variant without the XSPH sums (the stepper's evaluation at n+1/2);
        its xsph_x, xsph_z are then zero."""
        ax, az, drho, xsx, xsz, drhob, bforce = _core.sph_rates(
            self.fluid_state(), self.boundary_state(), self.bodies, self.rp, self.ip, 1 if xsph else 0)
        return dict(ax=ax, az=az, drho=drho, xsph_x=xsx, xsph_z=xsz, drho_boundary=drhob, body_force=bforce)

    def filtered_density(self) -> np.ndarray:
        """The density the case's filter (physics.density_filter) would give each fluid
        particle at the current state, in the original particle order; nothing is changed."""
        return _core.sph_density_filter(self.fluid_state(), self.boundary_state(), self.rp, self.ip)

    def failure_message(self, report: StepReport) -> str:
        return failure_text(report.status, report.info, float(self.rp[L.R_DT_MIN]))


def failure_text(status: int, info, dt_min: float) -> str:
    """What went wrong, where, and what to try, from advance()'s status and info: the one
    wording of a numerical failure, for both drivers (the standalone solver records the
    numbers, `sphflume solve` writes this)."""
    what = STATUS_TEXT.get(status, f"status {status}")
    where = (f"particle {int(info[L.INFO_BAD_ID])} at x = {info[L.INFO_BAD_X]:.4g} m, "
             f"z = {info[L.INFO_BAD_Z]:.4g} m, t = {info[L.INFO_BAD_T]:.6g} s")
    if status == L.STATUS_NONFINITE:
        hint = "lower time.cfl or raise physics.coef_sound / physics.alpha"
    elif status == L.STATUS_DT_COLLAPSE:
        where = (f"t = {info[L.INFO_BAD_T]:.6g} s, dt = {min(info[L.INFO_DT_NEXT], info[L.INFO_DT_SKIN]):.3g} s "
                 f"below the limit {dt_min:.3g} s (peak speed {info[L.INFO_VMAX]:.3g} m/s)")
        hint = "lower time.cfl, raise physics.alpha, or relax time.dt_min_fraction"
    else:
        where = (f"{int(info[L.INFO_NOUT])} fluid particles are outside the domain at t = "
                 f"{info[L.INFO_BAD_T]:.6g} s, e.g. particle {int(info[L.INFO_BAD_ID])} at "
                 f"x = {info[L.INFO_BAD_X]:.4g} m, z = {info[L.INFO_BAD_Z]:.4g} m")
        hint = ("check the walls (boundary.model), time.cfl and physics.coef_sound (too compressible a fluid "
                "sinks through walls), or raise time.max_out_fraction")
    return f"{what}: {where}. Try: {hint}."
