"""The run file layout documented in the README, on a short run."""
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pytest

from sphflume.run import run_case

from conftest import make_case


def _head_if_source_in_checkout() -> str | None:
    """HEAD of this checkout if the sphflume being tested runs from it (an editable
    install), else None (an installed wheel records no commit)."""
    import sphflume.output
    repo = Path(__file__).resolve().parents[1]
    if repo not in Path(sphflume.output.__file__).resolve().parents:
        return None
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=repo, capture_output=True, text=True)
    return head.stdout.strip() if head.returncode == 0 else None


HEAD_AT_IMPORT = _head_if_source_in_checkout()


def test_run_file_layout(tmp_path):
    case = make_case(tank={"length": 0.4, "height": 0.4},
                     water=[{"x": 0.0, "z": 0.0, "width": 0.2, "height": 0.2}],
                     time={"t_end": 0.02}, output={"snapshot_every": 0.01, "sample_every": 0.005,
                                                   "progress": False})
    res = run_case(case, tmp_path / "run.h5")
    with h5py.File(res.path) as f:
        for key in ("case_toml", "sphflume_version", "h", "c0", "particle_mass", "status"):
            assert key in f.attrs
        assert f.attrs["status"] == "completed"
        assert 'kernel = "wendland"' in f.attrs["case_toml"]
        n = f.attrs["n_fluid"] + f.attrs["n_boundary"]
        kind = f["particles/kind"][:]
        assert kind.shape == (n,) and np.sum(kind == 0) == f.attrs["n_fluid"]
        times = f["snapshots/time"][:]
        np.testing.assert_allclose(times, [0.0, 0.01, 0.02], atol=1e-12)
        for name in ("x", "z", "u", "w", "rho", "p"):
            assert f["snapshots"][name].shape == (3, n)
        s = f["series"]
        assert s["dt"].shape == s["step_time"].shape == (res.steps,)
        assert abs(s["step_time"][-1] - 0.02) < 1e-12
        assert np.all(s["dt"][:] > 0)
        assert s["time"].shape[0] == 5 and s["kinetic"][0] == 0.0
        # the code that made the run, against git itself (asked when this module was
        # imported, with sphflume: a commit made while the suite runs does not count)
        commit = f.attrs["source_commit"]
        if HEAD_AT_IMPORT is not None:
            assert commit.split("+")[0] == HEAD_AT_IMPORT, commit
        else:
            assert commit == "", commit
    root = ET.parse(tmp_path / "run.xdmf").getroot()
    grids = root.findall(".//Grid[@GridType='Uniform']")
    assert len(grids) == 3


def test_resume_refuses_other_numerics_and_allows_a_longer_run(tmp_path):
    # a run continued with other numerics than it was started with would be an answer no
    # case describes: --resume names the first field that differs; t_end may change
    from sphflume.errors import CaseError
    from sphflume.run import _check_same_case, run_case
    from conftest import make_case
    small = dict(tank={"length": 0.2, "height": 0.3}, water=[{"width": 0.2, "height": 0.1}],
                 resolution={"dx": 0.02}, time={"t_end": 0.004})
    out = tmp_path / "r.h5"
    run_case(make_case(**small), out, progress=False)
    _check_same_case(out, make_case(**{**small, "time": {"t_end": 0.5}}))
    with pytest.raises(CaseError, match=r"physics\.alpha = 0\.01.*0\.2"):
        run_case(make_case(**small, physics={"alpha": 0.2}), out, progress=False, resume=True)


def test_a_run_started_before_the_gradient_normalisation_resumes_only_as_it_ran(tmp_path):
    # runs before physics.kernel_gradient existed used the analytic normalisation: resuming one
    # under the new default ("lattice") would change its numerics mid-run, so it is refused
    # with the --set that resumes it as it ran; with that set it passes the check
    import h5py
    from sphflume.errors import CaseError
    from sphflume.run import _check_same_case, run_case
    from conftest import make_case
    small = dict(tank={"length": 0.2, "height": 0.3}, water=[{"width": 0.2, "height": 0.1}],
                 resolution={"dx": 0.02}, time={"t_end": 0.004})
    out = tmp_path / "r.h5"
    run_case(make_case(**small, physics={"kernel_gradient": "analytic"}), out, progress=False)
    with h5py.File(out, "r+") as f:   # as a run file of layout 5 stored its case
        f.attrs["case_toml"] = "\n".join(line for line in f.attrs["case_toml"].splitlines()
                                         if not line.startswith("kernel_gradient"))
    with pytest.raises(CaseError, match=r"physics\.kernel_gradient existed and ran as 'analytic'.*--set"):
        _check_same_case(out, make_case(**small))
    _check_same_case(out, make_case(**small, physics={"kernel_gradient": "analytic"}))


def test_a_run_started_before_body_contact_resumes(tmp_path):
    # a run file and checkpoint as the sphflume before session 21 wrote them (no body.friction
    # in the stored case, 14 body columns in the checkpoint, no contact records) resume, and
    # the body follows the same track as an uninterrupted run of today's code, bit for bit
    # (the columns added are the case's shape and the contact force, recomputed each step);
    # the contact records of the samples before the resume are NaN
    import tomllib

    from sphflume.case import load_case
    from sphflume.output import checkpoint_path
    from conftest import ROOT
    sets = ["resolution.dx=0.02", "water[0].height=0.2", "body[0].draft=0.03", "output.progress=false",
            "output.snapshot_every=0.02"]
    whole = tmp_path / "whole.h5"
    run_case(load_case(ROOT / "cases" / "floating_box.toml", [*sets, "time.t_end=0.08"]), whole, progress=False)
    old = tmp_path / "old.h5"
    run_case(load_case(ROOT / "cases" / "floating_box.toml", [*sets, "time.t_end=0.04"]), old, progress=False,
             checkpoint_every=0.0, keep_checkpoint=True)
    with h5py.File(old, "r+") as f:
        case = tomllib.loads(f.attrs["case_toml"])
        for b in case["body"]:
            b.pop("friction")
        lines = []
        for sec, body in case.items():   # back to TOML, the few value kinds a case has
            for entry in (body if isinstance(body, list) else [body]):
                lines.append(f"[[{sec}]]" if isinstance(body, list) else f"[{sec}]")
                lines += [f"{k} = {v!r}".replace("'", '"').replace("True", "true").replace("False", "false")
                          for k, v in entry.items()]
        f.attrs["case_toml"] = "\n".join(lines)
        for name in ("contact_fx", "contact_fz", "contact_moment"):
            del f["bodies/box"][name]
    with h5py.File(checkpoint_path(old), "r+") as ck:
        t_ck = float(ck["clock"][0])   # the last snapshot before t_end
        bodies = ck["bodies"][:14]     # stored transposed: (columns, bodies)
        del ck["bodies"]
        ck["bodies"] = bodies
    run_case(load_case(ROOT / "cases" / "floating_box.toml", [*sets, "time.t_end=0.08"]), old, progress=False,
             resume=True)
    with h5py.File(whole, "r") as a, h5py.File(old, "r") as b:
        for name in ("time", "z", "w", "fz"):
            np.testing.assert_array_equal(b["bodies/box"][name][:], a["bodies/box"][name][:])
        cfz, t = b["bodies/box/contact_fz"][:], b["bodies/box/time"][:]
        assert 0 < t_ck < 0.04
        assert np.isnan(cfz[t <= t_ck + 1e-9]).all() and (cfz[t > t_ck + 1e-9] == 0).all()
