"""Case validation: one clear message naming the field and value; CLI exit 2."""
import pytest

from sphflume.case import apply_overrides, case_from_dict, load_case
from sphflume.cli import main
from sphflume.errors import CaseError

from conftest import ROOT, base_case_dict


@pytest.mark.parametrize("section,field,value,fragment", [
    ("tank", "length", -1.0, "tank.length: must be > 0.0, got -1.0"),
    ("tank", "height", "tall", "tank.height: expected a number"),
    ("resolution", "dx", 0.0, "resolution.dx: must be > 0"),
    ("physics", "kernel", "quartic", "physics.kernel: must be one of"),
    ("physics", "alpha", float("nan"), "physics.alpha: must be a finite number"),
    ("physics", "shepard_every", 2.5, "physics.shepard_every: expected a whole number"),
    ("boundary", "model", "ghost", "boundary.model: must be one of"),
    ("time", "cfl", 3.0, "time.cfl: must be <= 2.0"),
    ("time", "colour", 1, "time.colour: unknown field"),
])
def test_bad_field_names_field_and_value(section, field, value, fragment):
    raw = base_case_dict()
    raw.setdefault(section, {})[field] = value
    with pytest.raises(CaseError) as err:
        case_from_dict(raw)
    assert fragment in str(err.value)
    assert repr(value) in str(err.value) or "unknown" in str(err.value)


def test_riemann_solver_refuses_density_diffusion():
    # the Riemann solver's density flux is its own diffusion: delta-SPH beside it is refused
    # (its loops are not compiled), naming the field and its value
    raw = base_case_dict()
    raw.setdefault("physics", {}).update(viscosity="riemann", density_diffusion=0.1)
    with pytest.raises(CaseError, match=r"physics\.density_diffusion: 0\.1 with physics\.viscosity = \"riemann\""):
        case_from_dict(raw)
    raw["physics"]["density_diffusion"] = 0.0
    assert case_from_dict(raw).physics.viscosity == "riemann"
    # and not with Verlet's leapfrog, which amplifies the solver's density diffusion (measured:
    # the dam break at a/50 blows up by 0.008 s; tests/test_stability.py runs it symplectic)
    raw.setdefault("time", {})["scheme"] = "verlet"
    with pytest.raises(CaseError, match=r"time\.scheme: \"verlet\" with physics\.viscosity = \"riemann\""):
        case_from_dict(raw)


def test_riemann_solver_lattice_warnings_follow_the_measurements():
    # the validator's start-lattice warnings with the Riemann solver follow what was measured
    # (benchmarks.smoothing_length --set physics.viscosity="riemann", RESULTS session 22: peak
    # speed over sqrt(gH) against the 2% criterion): the cubic spline 2.9% at coef_h 1.2 (warned),
    # 1.4% at 1.4; Wendland 1.5% at 1.2 (not warned, unlike alpha = 0.01 there)
    def lattice_warnings(kernel, coef_h):
        raw = base_case_dict()
        raw.setdefault("physics", {}).update(viscosity="riemann", kernel=kernel)
        raw.setdefault("resolution", {})["coef_h"] = coef_h
        return [w for w in case_from_dict(raw).warnings if "start lattice" in w]
    assert lattice_warnings("cubic", 1.2) and "Riemann" in lattice_warnings("cubic", 1.2)[0]
    assert not lattice_warnings("cubic", 1.4)
    assert not lattice_warnings("wendland", 1.2)


def test_missing_section_and_unknown_section():
    raw = base_case_dict()
    del raw["time"]
    with pytest.raises(CaseError, match=r"time: required section"):
        case_from_dict(raw)
    with pytest.raises(CaseError, match=r"tanks: unknown section"):
        case_from_dict({**base_case_dict(), "tanks": {}})


def test_water_outside_tank():
    raw = base_case_dict(water=[{"x": 0.5, "z": 0.0, "width": 0.8, "height": 0.5}])
    with pytest.raises(CaseError, match=r"water\[0\]\.width: block ends at x = 1\.3"):
        case_from_dict(raw)


def test_defaults():
    # SPHysics's settings (XSPH 0.5, Shepard every 30, CFL 0.2, k = 20 as in the paper), except
    # h = 1.4 sqrt(2) dx: SPHysics's 0.92, and 1.1-1.35 with little viscosity, let the Wendland
    # start lattice rearrange in still water (benchmarks.smoothing_length; a warning)
    case = case_from_dict(base_case_dict())
    assert case.physics.kernel == "wendland" and case.physics.xsph == 0.5
    assert case.physics.shepard_every == 30 and case.time.cfl == 0.2 and case.boundary.k_perp == 20
    assert case.h == pytest.approx(1.4 * 2 ** 0.5 * 0.02)
    assert not any("coef_h" in w for w in case.warnings)
    low = case_from_dict(base_case_dict(resolution={"dx": 0.02, "coef_h": 0.92}))
    assert any(w.startswith("resolution.coef_h: 0.92") for w in low.warnings), low.warnings
    band = case_from_dict(base_case_dict(resolution={"dx": 0.02, "coef_h": 1.2}, physics={"alpha": 0.01}))
    assert any(w.startswith("resolution.coef_h: 1.2") for w in band.warnings), band.warnings
    damped = case_from_dict(base_case_dict(resolution={"dx": 0.02, "coef_h": 1.2}, physics={"alpha": 0.3}))
    assert not any("coef_h" in w for w in damped.warnings), damped.warnings
    # the cubic spline does not hold still water at small viscosity at either h (a warning)
    cubic = case_from_dict(base_case_dict(physics={"kernel": "cubic", "alpha": 0.01}))
    assert any(w.startswith("physics.kernel: with the cubic spline") for w in cubic.warnings), cubic.warnings
    cubic_damped = case_from_dict(base_case_dict(physics={"kernel": "cubic", "alpha": 0.1}))
    assert not any(w.startswith("physics.kernel") for w in cubic_damped.warnings), cubic_damped.warnings
    assert case.c0 == pytest.approx(10 * (9.81 * 1.0) ** 0.5)


def test_default_density_filter_follows_the_wall_model():
    # "auto": the plain Shepard filter with DBC (its sums include the wall particles), the
    # hydrostatic one with repulsive walls (their particles are not in the sums, which are
    # then one-sided at every wall and body: tests/test_bodies.py, the held box); a filter
    # the case names is kept, and it is what the solver is given
    from sphflume import layout as L
    from sphflume.scene import build_scene
    expect = {("dbc", "auto"): ("shepard", L.FILTER_SHEPARD),
              ("repulsive", "auto"): ("shepard_hydrostatic", L.FILTER_SHEPARD_HYDRO),
              ("repulsive", "shepard"): ("shepard", L.FILTER_SHEPARD),
              ("dbc", "mls"): ("mls", L.FILTER_MLS)}
    for (model, given), (name, code) in expect.items():
        case = case_from_dict(base_case_dict(boundary={"model": model}, physics={"density_filter": given}))
        assert case.density_filter == name, (model, given, case.density_filter)
        assert build_scene(case).ip[L.I_FILTER] == code, (model, given)
    assert case_from_dict(base_case_dict()).physics.density_filter == "auto"


def test_overrides_and_round_trip():
    raw = apply_overrides(base_case_dict(), ["physics.alpha=0.2", 'physics.kernel="cubic"', "water[0].height=0.5"])
    case = case_from_dict(raw)
    assert case.physics.alpha == 0.2 and case.physics.kernel == "cubic" and case.water[0].height == 0.5
    import tomllib
    again = case_from_dict(tomllib.loads(case.to_toml()))
    assert again.to_toml() == case.to_toml()


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "cases").glob("*.toml")))
def test_shipped_cases_are_valid(name):
    # every case in cases/ loads and its scene builds (no particle outside the tank)
    from sphflume.scene import build_scene
    case = load_case(ROOT / "cases" / f"{name}.toml", ["resolution.dx=0.05"])  # coarse: the build only
    build_scene(case)


def test_cli_exit_status_2_and_message(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text((ROOT / "cases" / "still_water.toml").read_text().replace("dx = 0.02", "dx = -0.02"))
    out = tmp_path / "out.h5"
    assert main(["run", str(bad), "-o", str(out)]) == 2
    assert "resolution.dx: must be > 0.0, got -0.02" in capsys.readouterr().err
    assert not out.exists()
    assert main(["run", str(ROOT / "cases" / "still_water.toml"), "--kernel", "nope", "-o", str(out)]) == 2
    assert "physics.kernel" in capsys.readouterr().err


def test_papers_walls_are_warned_about_and_ghosted_walls_are_not():
    from conftest import make_case
    ghosted = make_case(boundary={"model": "repulsive"})
    assert not any(w.startswith("boundary.") for w in ghosted.warnings), ghosted.warnings
    paper = make_case(boundary={"model": "repulsive", "pressure_ghosts": False})
    assert any(w.startswith("boundary.pressure_ghosts") for w in paper.warnings), paper.warnings


def test_repulsive_body_in_waves_is_warned_about():
    # the body drifts down in waves with Monaghan-Kos walls whose ghosts take their fluid
    # neighbour's pressure (boundary.ghost_pressure = "extrapolated"; session 6)
    from sphflume.case import load_case
    case = load_case(ROOT / "cases" / "floating_breakwater_paper.toml", ['boundary.ghost_pressure="extrapolated"'])
    assert any(w.startswith("boundary.model") and "drifts down" in w for w in case.warnings), case.warnings
    assert not any("drifts down" in w for w in load_case(ROOT / "cases" / "floating_breakwater.toml").warnings)
    # the interpolated ghost pressure (the default) holds the body (benchmarks/RESULTS.md, session 8)
    held = load_case(ROOT / "cases" / "floating_breakwater_paper.toml")
    assert not any("drifts down" in w for w in held.warnings), held.warnings


def test_readme_field_reference_is_the_declarations():
    # the README's field table is generated from the field declarations
    # (sphflume.case.field_reference), so a field added or reworded in one is in both
    from sphflume.case import field_reference
    text = (ROOT / "README.md").read_text()
    assert field_reference() in text, "README field reference is stale: paste sphflume.case.field_reference()"


def test_a_floating_body_may_float_over_a_beach_but_not_on_it():
    # SPHysics's case 6 floats its squares over the slope: allowed 2 dx clear of it; a
    # box whose bottom comes within 2 dx of the slope under its seaward corner is refused
    path = ROOT / "cases" / "sphysics" / "case6.toml"
    case = load_case(path)
    x1 = case.bodies[2].x + 0.5 * case.bodies[2].width
    bed = case.absorber.slope * (x1 - case.beach_toe)
    assert case.body_extent(case.bodies[2])[2] > bed + 2 * case.resolution.dx
    low = bed + case.resolution.dx + 0.5 * case.bodies[2].height   # its bottom 1 dx above the slope
    with pytest.raises(CaseError, match=r"body\[2\]\.z: the box's bottom z = .* is within 2 dx of the beach"):
        load_case(path, [f"body[2].z={low}"])
    # a damping zone still takes no body
    with pytest.raises(CaseError, match=r"body\[0\]\.x: the box reaches .* into the absorber"):
        load_case(path, ["absorber.type=damping", "absorber.length=2.5"])


def test_a_validated_case_is_frozen_and_derives_each_quantity_once():
    # the resolved case (issue 17): nothing changes a section after check(), so the derived
    # quantities the scene, the writer and the analysis read cannot go stale; each is computed
    # once (the same object on every read) and a variant is a new, checked case
    import dataclasses
    case = load_case(ROOT / "cases" / "floating_breakwater.toml")
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.physics.alpha = 0.1
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.bodies[0].density = 900.0
    with pytest.raises(AttributeError):
        case.gauges.append(case.gauges[0])     # a tuple
    for name in ("still_water_level", "h", "c0", "wavelength", "paddle_stroke", "damping_zone", "wave_height"):
        assert getattr(case, name) is getattr(case, name), name
    # the cached values are the ones computed from the fields
    assert case.h == pytest.approx(case.resolution.coef_h * 2 ** 0.5 * case.resolution.dx)
    twin = case.companion()
    assert twin.bodies == () and twin.still_water_level == case.still_water_level
    finer = load_case(ROOT / "cases" / "floating_breakwater.toml", ["resolution.dx=0.01"])
    assert finer.h == pytest.approx(0.5 * case.h)
