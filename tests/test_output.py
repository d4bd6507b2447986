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
