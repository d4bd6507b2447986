"""The run file: one HDF5 file per run, plus an XDMF sidecar that ParaView
opens directly. This module is the one place that knows the layout
(documented in the README, "Output layout").

    /                       attrs: layout_version (runfile.LAYOUT_VERSION), case_toml, sphflume_version,
                                   source_commit (git, "+modified" if changed),
                                   h, c0, gradient_scale (physics.kernel_gradient's factor), particle_mass, dx,
                                   n_fluid, n_boundary, kernel, viscosity, boundary_model,
                                   status, message
    /particles/kind         [N] int8   0 fluid, 1 wall, 2 paddle, 3 floating body, 4 pressure ghost
    /particles/zero         [N] float32 zeros (the XDMF y coordinate)
    /snapshots/time         [S]
    /snapshots/{x,z,u,w,rho,p}  [S, N] float32, fluid first, then boundary particles
    /series/step_time, /series/dt             [steps]  every time step
    /series/time, kinetic, potential, elastic, total, front_x, top_z   [samples]
    /gauges/<name>/time, eta  [samples]  attrs: x   (free-surface elevation above still water)
    /bodies/<name>/time, x, z, theta, u, w, omega, fx, fz, moment   [samples]
                            (centre of mass, angle, velocities; fluid force and moment about
                            the centre of mass, per metre of span, at the last half step)
                            attrs: mass, inertia (about the centre of mass), width, height,
                            corner_radius, dof, x0, z0 (the centre of mass at t = 0),
                            centre_of_mass (its offset from the box's centre), tilt [deg], spin [rad/s]
    /analysis/<body>        attrs: heave RAO against the target and the incident wave
                            (body_analysis.analyse_body; written by 'sphflume run/analyse')
Every append is flushed, so a killed run leaves a readable file."""
from __future__ import annotations

import subprocess
from pathlib import Path

import h5py
import numpy as np

from . import __version__
from . import layout as L
from .case import Case
from .core import Simulation
from .errors import CaseError
from .runfile import LAYOUT_VERSION

SNAPSHOT_FIELDS = ("x", "z", "u", "w", "rho", "p")
SERIES_FIELDS = ("time", "kinetic", "potential", "elastic", "total", "front_x", "top_z")
# fx, fz, moment: the water's force on the body; contact_*: the walls' and other bodies' (zero
# unless it touches them: fortran/bodies.f90 contact_forces)
BODY_FIELDS = dict(x=L.YX, z=L.YZ, theta=L.YTH, u=L.YU, w=L.YW, omega=L.YOM, fx=L.YFX, fz=L.YFZ,
                   moment=L.YMOM, contact_fx=L.YCFX, contact_fz=L.YCFZ, contact_moment=L.YCMOM)


def _appendable(group: h5py.Group, name: str, shape_tail: tuple = (), dtype="f8", chunk_rows: int = 1024):
    return group.create_dataset(name, shape=(0, *shape_tail), maxshape=(None, *shape_tail), dtype=dtype,
                                chunks=(chunk_rows, *shape_tail) if shape_tail == () else (1, *shape_tail),
                                compression=None if shape_tail == () else "gzip",
                                compression_opts=None if shape_tail == () else 1)


def _append(ds: h5py.Dataset, rows: np.ndarray) -> None:
    rows = np.asarray(rows)
    n = ds.shape[0]
    ds.resize(n + rows.shape[0], axis=0)
    ds[n:] = rows


def source_commit() -> str:
    """The git commit of the source this package runs from ("+modified" when its Fortran or
    Python differs from that commit), so a run file says which code made it; "" outside a
    git checkout (an installed wheel: sphflume_version says it then). Read once, when this
    module is imported: the code a process runs is the code it loaded then, whatever is
    committed later."""
    here = Path(__file__).resolve().parent
    try:
        def git(*args: str) -> subprocess.CompletedProcess:
            return subprocess.run(["git", *args], cwd=here, capture_output=True, text=True, timeout=10)
        head = git("rev-parse", "--short", "HEAD")
        if head.returncode != 0:
            return ""
        dirty = git("diff", "--quiet", "HEAD", "--", "../../fortran", "../../python").returncode != 0
        return head.stdout.strip() + ("+modified" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return ""


SOURCE_COMMIT = source_commit()


class RunWriter:
    def __init__(self, path: str | Path, case: Case, sim: Simulation, resume_counts: list[int] | None = None):
        """A new run file; or, with resume_counts, the existing one with every record cut
        back to those row counts (snapshots, steps, samples, gauge samples, body samples)."""
        self.path = Path(path)
        self.case = case
        if resume_counts is not None:
            self.file = open_for_writing(self.path, "r+")
            truncate_records(self.file, resume_counts)
            # a run started by an older sphflume lacks the body records added since (the
            # contact force, session 21): they start here, NaN for the samples before
            for grp in self.file["bodies"].values():
                for name in BODY_FIELDS:
                    if name not in grp:
                        _append(_appendable(grp, name), np.full(resume_counts[4], np.nan))
            self.n = self.file["particles/kind"].shape[0]
            self.file.attrs["status"] = "running"
            self.file.flush()
            return
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.file = open_for_writing(self.path, "w")
        f = self.file
        nf, nb = sim.fluid.shape[0], sim.boundary.shape[0]
        self.n = nf + nb
        f.attrs.update(dict(
            layout_version=LAYOUT_VERSION, case_toml=case.to_toml(), sphflume_version=__version__,
            source_commit=SOURCE_COMMIT,
            h=case.h, c0=case.c0, gradient_scale=case.gradient_scale,
            particle_mass=case.particle_mass, dx=case.resolution.dx, n_fluid=nf, n_boundary=nb,
            kernel=case.physics.kernel, viscosity=case.physics.viscosity,
            boundary_model=case.boundary.model, still_water_level=case.still_water_level,
            status="running", message=""))
        parts = f.create_group("particles")
        parts["kind"] = np.concatenate([np.full(nf, L.KIND_FLUID, np.int8), sim.boundary_kind])
        parts["kind"].attrs["legend"] = "0 fluid, 1 wall, 2 paddle, 3 floating body, 4 pressure ghost"
        parts["zero"] = np.zeros(self.n, np.float32)
        snaps = f.create_group("snapshots")
        _appendable(snaps, "time")
        for name in SNAPSHOT_FIELDS:
            _appendable(snaps, name, (self.n,), dtype="f4")
        series = f.create_group("series")
        for name in ("step_time", "dt") + SERIES_FIELDS:
            _appendable(series, name, chunk_rows=4096)
        gauges = f.create_group("gauges")
        for g in case.gauges:
            grp = gauges.create_group(g.name)
            grp.attrs["x"] = g.x
            _appendable(grp, "time")
            _appendable(grp, "eta")
        bodies = f.create_group("bodies")
        for j, b in enumerate(case.bodies):
            grp = bodies.create_group(b.name)
            grp.attrs.update(dict(mass=sim.bodies[j, L.YMASS], inertia=sim.bodies[j, L.YINERTIA], width=b.width,
                                  height=b.height, corner_radius=b.corner_radius, dof=" ".join(b.dofs),
                                  x0=sim.bodies[j, L.YX], z0=sim.bodies[j, L.YZ], index=np.int32(j),
                                  centre_of_mass=np.array(b.centre_of_mass or (0.0, 0.0)),
                                  tilt=b.tilt, spin=b.spin))
            for name in ("time",) + tuple(BODY_FIELDS):
                _appendable(grp, name)
        if case.wavemaker.type != "none":
            f.attrs.update(dict(wave_height=case.wave_height, wave_period=case.wavemaker.period,
                                wavelength=case.wavelength, paddle_stroke=case.paddle_stroke,
                                ramp_time=case.wavemaker.ramp_periods * case.wavemaker.period,
                                paddle_start=case.wavemaker.start,
                                paddle_signal=case.wavemaker.signal or "",
                                wavemaker=case.wavemaker.type,
                                absorbing_paddle=case.wavemaker.absorbing,
                                wave_order=np.int32(case.wavemaker.order), spectrum=case.wavemaker.spectrum))
            if case.wavemaker.spectrum != "none":
                f.attrs.update(dict(spectrum_gamma=case.wavemaker.gamma,
                                    spectrum_components=np.int32(case.wavemaker.components),
                                    spectrum_seed=np.int32(case.wavemaker.seed)))
        self.case = case
        f.flush()

    # ------------------------------------------------------------------
    def snapshot(self, sim: Simulation) -> None:
        fl, bd = sim.fluid_state(), sim.boundary_state()
        cols = dict(x=(L.FX, L.BX), z=(L.FZ, L.BZ), u=(L.FU, L.BU), w=(L.FW, L.BW), rho=(L.FRHO, L.BRHO))
        s = self.file["snapshots"]
        _append(s["time"], [sim.t])
        for name, (cf, cb) in cols.items():
            _append(s[name], np.concatenate([fl[:, cf], bd[:, cb]])[None, :].astype(np.float32))
        p = np.concatenate([sim.eos(fl[:, L.FRHO])[0], sim.eos(bd[:, L.BRHO])[0]])
        _append(s["p"], p[None, :].astype(np.float32))
        self.file.flush()
        write_xdmf(self.path)

    def steps(self, t_start: float, dts: np.ndarray) -> None:
        if dts.size:
            s = self.file["series"]
            _append(s["step_time"], t_start + np.cumsum(dts))
            _append(s["dt"], dts)

    def sample(self, sim: Simulation) -> None:
        ke, pe, el = sim.energies()
        fl = sim.fluid
        act = sim.active_mask()
        row = dict(time=sim.t, kinetic=ke, potential=pe, elastic=el, total=ke + pe + el,
                   front_x=float(fl[act, L.FX].max()), top_z=float(fl[act, L.FZ].max()))
        s = self.file["series"]
        for name in SERIES_FIELDS:
            _append(s[name], [row[name]])
        self.file.flush()

    def gauges(self, sim: Simulation) -> None:
        if not self.case.gauges:
            return
        from .gauges import surface_elevation
        fl = sim.fluid
        act = sim.active_mask()
        x, z = fl[act, L.FX], fl[act, L.FZ]
        vol = sim.mass / fl[act, L.FRHO]
        case = self.case
        for g in case.gauges:
            eta = surface_elevation(x, z, vol, g.x, case.h, L.KERNELS[case.physics.kernel],
                                    case.still_water_level, case.resolution.dx / L.GAUGE_DZ_DIVISOR)
            grp = self.file["gauges"][g.name]
            _append(grp["time"], [sim.t])
            _append(grp["eta"], [eta])
        self.file.flush()

    def bodies(self, sim: Simulation) -> None:
        if not self.case.bodies:
            return
        for j, b in enumerate(self.case.bodies):
            grp = self.file["bodies"][b.name]
            _append(grp["time"], [sim.t])
            for name, col in BODY_FIELDS.items():
                _append(grp[name], [sim.bodies[j, col]])
        self.file.flush()

    def finish(self, status: str, message: str = "", **attrs) -> None:
        self.file.attrs["status"] = status
        self.file.attrs["message"] = message
        self.file.attrs.update(attrs)
        self.file.flush()
        self.file.close()
        write_xdmf(self.path)


def interruption_message(signum: int, t: float) -> str:
    """The one wording of a run stopped by a signal (both drivers; for the standalone
    solver, `sphflume solve` writes it from the signal number the solver records)."""
    import signal
    return f"interrupted by {signal.Signals(signum).name} at t = {t:.6g} s"


def open_for_writing(path: Path, mode: str) -> h5py.File:
    """The run file opened to write ("w": new, "r+": resume), or a CaseError that says why not:
    HDF5 locks a file while a process writes it, so a second run to the same -o fails here
    (rather than deep inside h5py), and so does a directory without write permission."""
    try:
        return h5py.File(path, mode)
    except BlockingIOError as exc:
        raise CaseError(f"-o: {str(path)!r} is open in another process (another run writing the same file?); "
                        f"wait for it, stop it, or choose another -o ({exc.strerror or exc})") from None
    except OSError as exc:
        raise CaseError(f"-o: {str(path)!r} cannot be opened for writing ({exc})") from None


# ---------------------------------------------------------------- checkpoints
# The same file as the standalone solver's (fortran/standalone.f90): arrays in the
# stepper's own particle order, 2D arrays stored transposed (C order), so either
# driver can resume the other's run.
def record_counts(f: h5py.File) -> list[int]:
    first = lambda grp: next(iter(grp.values()))["time"].shape[0] if len(grp) else 0  # noqa: E731
    return [f["snapshots/time"].shape[0], f["series/step_time"].shape[0], f["series/time"].shape[0],
            first(f["gauges"]), first(f["bodies"])]


def truncate_records(f: h5py.File, counts: list[int]) -> None:
    n_snap, n_steps, n_samples, n_gauge, n_body = counts
    for name in ("time",) + SNAPSHOT_FIELDS:
        f["snapshots"][name].resize(n_snap, axis=0)
    for name in ("step_time", "dt"):
        f["series"][name].resize(n_steps, axis=0)
    for name in SERIES_FIELDS:
        f["series"][name].resize(n_samples, axis=0)
    for grp in f["gauges"].values():
        for ds in grp.values():
            ds.resize(n_gauge, axis=0)
    for grp in f["bodies"].values():
        for ds in grp.values():
            ds.resize(n_body, axis=0)


def checkpoint_path(run_file: str | Path) -> Path:
    run_file = Path(run_file)
    return run_file.with_name(run_file.name + ".checkpoint")


def write_checkpoint(writer: "RunWriter", sim: Simulation, next_times: tuple[float, float, float, float],
                     wall_seconds: float) -> Path:
    path = checkpoint_path(writer.path)
    tmp = path.with_name(path.name + ".tmp")
    counts = record_counts(writer.file)
    with h5py.File(tmp, "w") as ck:
        ck["fluid"] = np.ascontiguousarray(sim.fluid.T)
        ck["fluid_id"] = sim.fluid_id
        ck["boundary"] = np.ascontiguousarray(sim.boundary.T)
        ck["boundary_id"] = sim.boundary_id
        ck["bodies"] = np.ascontiguousarray(sim.bodies.T)
        ck["paddle"] = sim.paddle
        ck["counts"] = np.asarray(counts, np.int32)
        ck["step"] = np.asarray([sim.step], np.int32)
        ck["clock"] = np.asarray([sim.t, sim.dt, *next_times, wall_seconds])
    tmp.replace(path)  # atomic: a kill mid-write leaves the previous checkpoint
    return path


def read_checkpoint(run_file: str | Path) -> dict:
    with h5py.File(checkpoint_path(run_file), "r") as ck:
        clock = ck["clock"][:]
        return dict(fluid=np.asfortranarray(ck["fluid"][:].T), fluid_id=ck["fluid_id"][:].astype(np.int32),
                    boundary=np.asfortranarray(ck["boundary"][:].T),
                    boundary_id=ck["boundary_id"][:].astype(np.int32),
                    bodies=np.asfortranarray(ck["bodies"][:].T),
                    paddle=ck["paddle"][:] if "paddle" in ck else np.zeros(L.N_PADDLE_STATE), counts=[int(c) for c in ck["counts"][:]],
                    step=int(ck["step"][0]), t=float(clock[0]), dt=float(clock[1]),
                    next_times=tuple(float(c) for c in clock[2:6]), wall_seconds=float(clock[6]))


def write_xdmf(h5_path: str | Path) -> Path:
    """An XDMF (v2) file that ParaView reads as a time series of point clouds;
    it points into the HDF5 file, so it holds no data itself."""
    h5_path = Path(h5_path)
    with h5py.File(h5_path, "r") as f:
        times = f["snapshots/time"][:]
        n = f["particles/kind"].shape[0]
    name = h5_path.name
    grids = []
    for i, t in enumerate(times):
        def slab(field: str) -> str:
            return (f'<DataItem ItemType="HyperSlab" Dimensions="1 {n}" Type="HyperSlab">'
                    f'<DataItem Dimensions="3 2" Format="XML">{i} 0 1 1 1 {n}</DataItem>'
                    f'<DataItem Dimensions="{len(times)} {n}" NumberType="Float" Precision="4" '
                    f'Format="HDF">{name}:/snapshots/{field}</DataItem></DataItem>')
        attrs = "".join(
            f'<Attribute Name="{a}" AttributeType="Scalar" Center="Node">{slab(a)}</Attribute>'
            for a in ("u", "w", "rho", "p"))
        kind = (f'<Attribute Name="kind" AttributeType="Scalar" Center="Node"><DataItem Dimensions="{n}" '
                f'NumberType="Int" Precision="1" Format="HDF">{name}:/particles/kind</DataItem></Attribute>')
        grids.append(
            f'<Grid Name="t{i}" GridType="Uniform"><Time Value="{t:.9g}"/>'
            f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>'
            f'<Geometry GeometryType="X_Y_Z">{slab("x")}'
            f'<DataItem Dimensions="{n}" NumberType="Float" Precision="4" Format="HDF">{name}:/particles/zero'
            f'</DataItem>{slab("z")}</Geometry>{attrs}{kind}</Grid>')
    text = ('<?xml version="1.0" ?>\n<Xdmf Version="2.0"><Domain>'
            '<Grid Name="particles" GridType="Collection" CollectionType="Temporal">\n'
            + "\n".join(grids) + "\n</Grid></Domain></Xdmf>\n")
    out = h5_path.with_suffix(".xdmf")
    out.write_text(text)
    return out
