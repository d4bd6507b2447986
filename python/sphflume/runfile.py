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
LAYOUT_VERSION = 5
READABLE_LAYOUTS = (1, 2, 3, 4, 5)
# the old solver inputs 'sphflume solve' brings up to date in place: from layout 4, the
# integer parameters without the tensile slot (its index then, 0-based)
UPGRADABLE_SOLVER_INPUT = {4: 6}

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
    /solver/ip changed (UPGRADABLE_SOLVER_INPUT), so that a prepared or interrupted run
    is solved or resumed, not prepared again. Returns a note saying what changed, or None
    when nothing did (already current, not upgradable, or not a readable run file: the
    check that follows names the problem)."""
    from . import layout as L
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            version = f.attrs.get("layout_version")
            status = f.attrs.get("status", b"")
            status = status.decode(errors="replace") if isinstance(status, bytes) else str(status)
            if (version is None or int(version) not in UPGRADABLE_SOLVER_INPUT or "solver/ip" not in f
                    or status == "completed"):
                return None
            old = f["solver/ip"][:]
    except (OSError, ValueError):
        return None
    version = int(version)
    drop = UPGRADABLE_SOLVER_INPUT[version]
    if old.shape != (L.N_INT + 1,):
        return None   # not what that layout wrote: leave it to the check
    try:
        f = h5py.File(path, "r+")
    except OSError as exc:
        raise CaseError(f"run_file: {str(path)!r} has layout {version}, which this sphflume brings up to date in "
                        f"place, but it cannot be opened for writing ({exc})") from None
    with f:
        attrs = dict(f["solver/ip"].attrs)
        del f["solver/ip"]
        new = f["solver"].create_dataset("ip", data=np.delete(old, drop).astype(old.dtype))
        new.attrs.update(attrs)
        f.attrs["layout_version"] = LAYOUT_VERSION
    return (f"{path}: solver input of layout {version} brought to layout {LAYOUT_VERSION} in place "
            "(the unused tensile slot removed from /solver/ip)")


def status_note(attrs: dict, path: str | Path) -> str | None:
    """A one-line note for a run that did not complete (None when it did)."""
    status = str(attrs.get("status", ""))
    if status == "completed":
        return None
    message = str(attrs.get("message", "")).strip()
    return (f"{path}: the run is {status!r}" + (f" ({message})" if message else "")
            + f"; using the {attrs['n_snapshots']} snapshot(s) it holds")
