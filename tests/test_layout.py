"""The calling convention has one source, python/sphflume/layout.py: the Fortran module
`layout` is generated from it at build time and the core carries its checksum."""
import numpy as np
import pytest

from sphflume import _core
from sphflume import layout as L
from sphflume.case import load_case
from sphflume.core import Simulation
from sphflume.scene import build_scene

from conftest import ROOT


def test_core_was_built_from_this_table():
    assert int(_core.sph_layout()) == L.digest()


def test_swapping_two_slots_changes_the_checksum():
    # the import check compares names and values, not sizes: two slots exchanged keep
    # every size and must still be refused
    prefix, size, slots = L.INDEX_GROUPS["real parameters"]
    swapped = dict(L.INDEX_GROUPS)
    swapped["real parameters"] = (prefix, size, (slots[1], slots[0]) + slots[2:])
    assert L.digest(swapped) != L.digest()
    codes = {k: dict(v) for k, v in L.CODE_GROUPS.items()}
    codes["STATUS_"]["LOST"], codes["STATUS_"]["DT_COLLAPSE"] = 3, 4
    assert L.digest(None, codes) != L.digest()


def test_names_are_unique_for_fortran():
    # Fortran names are case-insensitive and share one module
    names = [n.upper() for n, _ in L.fortran_constants()]
    assert len(names) == len(set(names))
    for prefix, size, slots in L.INDEX_GROUPS.values():
        assert getattr(L, size) == len(slots)
        assert [getattr(L, prefix + s) for s in slots] == list(range(len(slots)))


@pytest.mark.parametrize("gz", [-9.81, -3.0])
def test_gravity_slot_round_trips_through_the_solver(gz):
    # a named slot written by Python is the one the solver reads: with DBC walls gravity
    # enters the acceleration as an added term only, so the rates with rp[R_GZ] = gz and
    # with 0 differ by gz exactly (to round-off) at a particle in the middle of the water
    case = load_case(ROOT / "cases" / "still_water.toml", ["output.progress=false", 'boundary.model="dbc"'])
    sim = Simulation(build_scene(case))
    sim.rp[L.R_GZ] = gz
    r = sim.rates()
    f = sim.fluid_state()
    mid = np.argmin(np.hypot(f[:, L.FX] - case.tank.length / 2, f[:, L.FZ] - 0.5))
    sim.rp[L.R_GZ] = 0.0
    r0 = sim.rates()
    assert r["az"][mid] - r0["az"][mid] == pytest.approx(gz, rel=1e-12, abs=1e-12)


def test_every_parameter_slot_is_read_by_the_solver_and_used():
    # a slot that Python sets and the solver never reads, or reads into a field nothing
    # uses, is a setting that does nothing (the tensile slot was one: the correction is
    # compiled into the cubic kernel's loops). Read from the Fortran sources: params.f90
    # fills sim_params from the slots, every other file (and the loop generator, whose
    # dispatch selects on prm%...) must use each field
    import re
    fortran = ROOT / "fortran"
    params = (fortran / "params.f90").read_text()
    rest = "".join(p.read_text() for p in sorted(fortran.iterdir())
                   if p.suffix in (".f90", ".F90", ".inc", ".py") and p.name != "params.f90")
    for group in ("real parameters", "integer parameters"):
        prefix, _, slots = L.INDEX_GROUPS[group]
        for slot in slots:
            assert re.search(rf"\b{prefix}{slot}\b", params + rest), f"{prefix}{slot} is never read by the solver"
    filled = re.findall(r"prm%(\w+)\s*=[^\n]*\b([RI]_\w+)", params)
    assert len(filled) > 40
    for field, slot in filled:
        assert re.search(rf"%{field}\b", rest), f"prm%{field} (from {slot}) is filled but never used"
