"""Every discretisation of solver.elements (and the P1P1 pressure stabilisation) against
closed forms and against the P1P1 answer.

1. Intact strip (phi = 1 everywhere, no viscosity) in plane-strain uniaxial tension,
   stepped with the real FoamModel and TimeIntegrator: the state is homogeneous, so every
   option must reproduce closed_form.uniaxial_state (energy, pressure, lateral stretch) to
   solver precision. The stabilisation acts on Grad p only, which vanishes here; the
   displacement-only variant is the same continuum energy with p eliminated.
2. tests/cases/tiny_strip.yaml end to end: each option's Gamma_0 over the P1P1 value
   lies within a stated tolerance of its measured ratio (a coarse mesh: the options
   differ by their crack-tip error and P1P1's pressure oscillation, docs/stability.md).

The tests marked mpi pass under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi FILE`.
"""

import json
import subprocess
from pathlib import Path

import pytest
import ufl
from conftest import intact_case, set_args, softfoam, solve_intact
from dolfinx import fem

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.geometry.cache import build_domain
from softfoam_app.materials import closed_form
from softfoam_app.models.foam import FoamModel

STRETCH = 1.5
STEPS = 6
OPTIONS = {
    "P1P1": {"elements": "P1P1"},
    "P2P1": {"elements": "P2P1"},
    "MINI": {"elements": "MINI"},
    "MINI_degree_6": {"elements": "MINI", "quadrature_degree": 6},
    "P1P1_stabilised": {"elements": "P1P1", "pressure_stabilisation": 0.5},
    "P1_compressible": {"elements": "P1_compressible"},
}


@pytest.mark.mpi
@pytest.mark.parametrize("name", list(OPTIONS))
def test_intact_uniaxial_state_is_exact(tmp_path, name):
    case = intact_case(tmp_path, OPTIONS[name])
    model, _ = solve_intact(case, f"disc_{name}_")
    mat = case.material
    exact = closed_form.uniaxial_state(STRETCH, mat.shear_modulus, mat.bulk_modulus)
    parts = ufl.split(model.w)
    u = parts[model.fields["u"]]
    dx = ufl.dx(model.mesh)

    def mean(expr):
        return model.assemble_scalar(fem.form(expr * dx)) / area

    area = model.assemble_scalar(fem.form(fem.Constant(model.mesh, 1.0) * dx))
    assert mean(model.strain_density) == pytest.approx(exact["energy_density"], rel=1e-7)
    assert mean(model.pressure) == pytest.approx(exact["pressure"], rel=1e-7)
    assert 1 + mean(u[0].dx(0)) == pytest.approx(exact["lateral_stretch"], rel=1e-8)
    assert 1 + mean(u[1].dx(1)) == pytest.approx(STRETCH, rel=1e-10)
    assert model.max_healing() <= 0.0


@pytest.mark.mpi
def test_field_layout():
    """fields says which sub-space holds what; no p field for the displacement-only form."""
    from softfoam_app.models.base import DISPLACEMENT_FIELDS, MIXED_FIELDS

    assert MIXED_FIELDS == {"u": 0, "p": 1, "phi": 2}
    assert DISPLACEMENT_FIELDS == {"u": 0, "p": None, "phi": 1}


@pytest.mark.mpi
def test_dof_counts(tmp_path):
    """MINI adds two bubble dofs a cell to P1P1; P1_compressible drops the p dofs."""
    counts, cells = {}, None
    for name in ("P1P1", "MINI", "P1_compressible"):
        case = intact_case(tmp_path, OPTIONS[name])
        model = FoamModel(build_domain(case), case)
        counts[name], cells = model.num_dofs(), model.num_cells()
    assert counts["MINI"] == counts["P1P1"] + 2 * cells
    assert counts["P1_compressible"] == counts["P1P1"] * 3 // 4


def test_stabilisation_only_for_p1p1():
    from softfoam_app.case.schema import Solver

    with pytest.raises(ValueError, match="P1P1 only"):
        Solver(elements="P2P1", pressure_stabilisation=0.1)


# ------------------------------------------------------------------ end to end
CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
# Gamma_0 of each option over P1P1's on tiny_strip (h = 0.5 r at the crack), measured
# (docs/stability.md): MINI 0.958, P2P1 0.858, P1P1 stabilised (0.1) 0.948, all below P1P1
# (whose pressure oscillates at K/mu = 1000 and stiffens the tip); P1_compressible locks at
# K/mu = 1000 (one steady level only, no Gamma_0), so it is compared at K/mu = 10, where it
# gave 1.006. Each option is held to (expected ratio, tolerance).
SOFT = "material.bulk_modulus=2"
END_TO_END = {
    "MINI": (["solver.elements=MINI"], [], 0.958, 0.04),
    "P2P1": (["solver.elements=P2P1"], [], 0.858, 0.05),
    "P1P1_stabilised": (["solver.pressure_stabilisation=0.1"], [], 0.948, 0.03),
    "P1_compressible": (["solver.elements=P1_compressible", SOFT], [SOFT], 1.006, 0.03),
}


def run_tiny(out: Path, sets: list[str]) -> dict:
    cache = f"mesh.cache_dir={out.parent / 'meshes'}"
    cmd = softfoam(
        "run", CASE, "--out", out, "--quiet", *set_args(cache, "output.fields=false", *sets)
    )
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    return json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def p1p1_gamma(tmp_path_factory):
    """Gamma_0 of P1P1 for a list of extra --set options (each run once)."""
    cache = {}

    def gamma(sets):
        key = tuple(sets)
        if key not in cache:
            summary = run_tiny(tmp_path_factory.mktemp("p1p1") / "res", list(sets))
            assert summary["gamma_0"] is not None
            cache[key] = summary["gamma_0"]
        return cache[key]

    return gamma


@pytest.mark.slow
@pytest.mark.parametrize("name", list(END_TO_END))
def test_gamma0_close_to_p1p1(tmp_path, p1p1_gamma, name):
    sets, reference, ratio, tolerance = END_TO_END[name]
    summary = run_tiny(tmp_path / "res", sets)
    assert [lv["status"] for lv in summary["levels"]] == ["arrested", "steady", "steady"]
    assert summary["gamma_0"] / p1p1_gamma(reference) == pytest.approx(ratio, abs=tolerance)
