"""Checks on a run file before any command reads it: that it is there, is HDF5, is a
sphflume run of the layout this version reads, and is not cut short. Every failure
is a CaseError naming the input (the CLI prints it on one line and exits 2)."""
from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from .errors import CaseError

# The run-file layout (output.py's docstring and the README's "Output layout"). Raise it
# whenever a reader of an older file would misread a new one.
# 2: /solver/ip gained the density-filter, DBC-update and time-scheme slots; the records are as in 1, so readers take
# both (READABLE_LAYOUTS) and only the solver's input needs the current layout.
# 3: body contact (the contact segments, the bodies' shape and friction); 4: segments move;
# 5: /solver/ip lost its tensile slot (the tensile correction is compiled into the cubic
# kernel's loops; the slot was set and never read), records as in 4
# 6: /solver/rp gained the GRAD_SCALE slot (physics.kernel_gradient; a file of layout 5
# ran with the analytic normalisation, 1.0), records as in 5
LAYOUT_VERSION = 6
READABLE_LAYOUTS = (1, 2, 3, 4, 5, 6)
# the old solver inputs 'sphflume solve' brings up to date in place, a layout at a time:
# 4 -> 5 drops the unused tensile slot (this 0-based index) from /solver/ip; 5 -> 6 inserts
# GRAD_SCALE = 1.0 into /solver/rp (the analytic normalisation such a file ran with) and
# names physics.kernel_gradient = "analytic" in its case_toml
TENSILE_SLOT_OF_LAYOUT_4 = 6
UPGRADABLE_SOLVER_INPUT = (4, 5)

# statuses a run file can carry ("prepared": written by 'sphflume prepare', not yet solved)
STATUSES = ("running", "completed", "failed", "interrupted", "prepared")


def check_run_file(path: str | Path, field: str = "run_file", need_solver_input: bool = False) -> dict:
    """Validate a run file and return its root attributes (status, message, ...).
    need_solver_input: it must hold the standalone solver's /solver group (from 'prepare')."""
    path = Path(path)
    label = f"{field}: {str(path)!r}"
    if not path.exists():
        raise CaseError(f"{label} does not exist")
    if not path.is_file():
        raise CaseError(f"{label} is not a file")
    try:
        is_hdf5 = h5py.is_hdf5(path)
    except OSError as exc:
        raise CaseError(f"{label} cannot be read ({exc})") from None
    if not is_hdf5:
        raise CaseError(f"{label} is not an HDF5 file (expected a run file written by 'sphflume run' or "
                        "'sphflume prepare')")
    try:
        with h5py.File(path, "r") as f:
            # the standalone solver writes fixed-length strings, which h5py gives as bytes
            attrs = {k: (v.decode(errors="replace") if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
            groups = set(f.keys())
            n_snap = f["snapshots/time"].shape[0] if "snapshots/time" in f else None
    except OSError as exc:
        raise CaseError(f"{label} cannot be opened as HDF5 (truncated or damaged? {exc})") from None
    if "case_toml" not in attrs or "particles" not in groups or n_snap is None:
        raise CaseError(f"{label} is an HDF5 file but not a sphflume run (no case_toml, /particles or /snapshots)")
    version = attrs.get("layout_version")
    if version is None:
        raise CaseError(f"{label} was written before run files carried a layout version (this sphflume reads "
                        f"layout {LAYOUT_VERSION}); run the case again")
    if int(version) not in READABLE_LAYOUTS or (need_solver_input and int(version) != LAYOUT_VERSION):
        newer = "a newer" if int(version) > LAYOUT_VERSION else "an older"
        what = "solves" if need_solver_input else "reads"
        layouts = LAYOUT_VERSION if need_solver_input else " and ".join(map(str, READABLE_LAYOUTS))
        raise CaseError(f"{label} has layout version {int(version)}, from {newer} sphflume (this one {what} "
                        f"layout {layouts})" + ("; prepare it again" if int(version) < LAYOUT_VERSION else ""))
    status = str(attrs.get("status", ""))
    if status not in STATUSES:
        raise CaseError(f"{label} has an unknown status {status!r}")
    if need_solver_input and "solver" not in groups:
        raise CaseError(f"{label} holds no solver input (/solver); write it with 'sphflume prepare'")
    if n_snap == 0:
        raise CaseError(f"{label} holds no snapshot (the run stopped before its first record)")
    attrs["n_snapshots"] = n_snap
    return attrs


def upgrade_solver_input(path: str | Path) -> str | None:
    """Bring an older run file's solver input up to this layout in place, where only
    /solver/ip or /solver/rp changed (UPGRADABLE_SOLVER_INPUT), so that a prepared or
    interrupted run is solved or resumed, not prepared again, with the numerics it was
    prepared with. Returns a note saying what changed, or None when nothing did (already
    current, not upgradable, or not a readable run file: the check that follows names the
    problem)."""
    from . import layout as L
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            version = f.attrs.get("layout_version")
            status = f.attrs.get("status", b"")
            status = status.decode(errors="replace") if isinstance(status, bytes) else str(status)
            if (version is None or int(version) not in UPGRADABLE_SOLVER_INPUT or "solver/ip" not in f
                    or "solver/rp" not in f or status == "completed"):
                return None
            ip_size = f["solver/ip"].shape
            rp_size = f["solver/rp"].shape[0]
    except (OSError, ValueError):
        return None
    version = int(version)
    # what that layout wrote, or leave it to the check
    if ip_size != (L.N_INT + (1 if version == 4 else 0),) or rp_size < L.N_REAL - 1:
        return None
    try:
        f = h5py.File(path, "r+")
    except OSError as exc:
        raise CaseError(f"run_file: {str(path)!r} has layout {version}, which this sphflume brings up to date in "
                        f"place, but it cannot be opened for writing ({exc})") from None
    done = []
    with f:
        if version == 4:
            _replace(f, "solver/ip", np.delete(f["solver/ip"][:], TENSILE_SLOT_OF_LAYOUT_4))
            done.append("the unused tensile slot removed from /solver/ip")
        _replace(f, "solver/rp", np.insert(f["solver/rp"][:], L.R_GRAD_SCALE, 1.0))
        toml = f.attrs.get("case_toml", "")
        toml = toml.decode() if isinstance(toml, bytes) else str(toml)
        f.attrs["case_toml"] = _named_analytic_gradient(toml)
        done.append("the analytic kernel-gradient normalisation it was prepared with written into /solver/rp "
                    "and case_toml")
        f.attrs["layout_version"] = LAYOUT_VERSION
    return (f"{path}: solver input of layout {version} brought to layout {LAYOUT_VERSION} in place "
            f"({'; '.join(done)})")


def _replace(f: h5py.File, name: str, data: np.ndarray) -> None:
    attrs = dict(f[name].attrs)
    dtype = f[name].dtype
    del f[name]
    f.create_dataset(name, data=data.astype(dtype)).attrs.update(attrs)


def _named_analytic_gradient(toml: str) -> str:
    """case_toml with physics.kernel_gradient = "analytic" (unchanged if it cannot be read)."""
    import tomllib
    from .case import case_from_dict
    try:
        raw = tomllib.loads(toml)
        raw.setdefault("physics", {})["kernel_gradient"] = "analytic"
        return case_from_dict(raw).to_toml()
    except Exception:   # noqa: BLE001 - an unreadable case is left as it was; the solver uses /solver/rp
        return toml


def status_note(attrs: dict, path: str | Path) -> str | None:
    """A one-line note for a run that did not complete (None when it did)."""
    status = str(attrs.get("status", ""))
    if status == "completed":
        return None
    message = str(attrs.get("message", "")).strip()
    return (f"{path}: the run is {status!r}" + (f" ({message})" if message else "")
            + f"; using the {attrs['n_snapshots']} snapshot(s) it holds")
