"""FoamModel.jacobian against central finite differences of FoamModel.residual."""

import numpy as np
import pytest
from conftest import tiny_strip
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from petsc4py import PETSc

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.geometry.cache import build_domain
from softfoam_app.models.foam import FoamModel


@pytest.fixture(scope="module", params=["P1P1", "P2P1"])
def model(request, tmp_path_factory):
    case = tiny_strip(
        tmp_path_factory.mktemp("meshes"), {"elements": request.param}, loading={}, output={}
    )
    m = FoamModel(build_domain(case), case)
    m.dt.value = 0.05
    return m


def smooth_state(model):
    """u small but finite strain, p ~ O(1), phi in (0.3, 1); w_old a different state."""
    w, w_old = model.w, model.w_old
    w.sub(0).interpolate(
        lambda x: np.vstack(
            [
                0.15 * np.sin(0.7 * x[0] + 0.3) * (0.5 + x[1]),
                0.25 * x[1] + 0.1 * np.cos(0.9 * x[0] - 0.4 * x[1]),
            ]
        )
    )
    w.sub(1).interpolate(lambda x: 0.4 + 0.3 * np.sin(x[0] + 2 * x[1]))
    w.sub(2).interpolate(lambda x: 0.65 + 0.3 * np.sin(0.8 * x[0]) * np.cos(1.1 * x[1]))
    w.x.scatter_forward()
    w_old.x.array[:] = 0.9 * w.x.array
    w_old.sub(2).interpolate(lambda x: 0.97 + 0.02 * np.cos(x[0]))
    w_old.x.scatter_forward()


def residual_array(model, R_form):
    b = fem_petsc.assemble_vector(R_form)
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    out = b.getArray().copy()
    b.destroy()
    return out


def test_jacobian_matches_finite_differences(model):
    smooth_state(model)
    phi = model.w.x.array[model.phi_dofs]
    assert 0.3 < phi.min() and phi.max() < 1.0
    R_form = fem.form(model.residual)
    J_form = fem.form(model.jacobian)
    A = fem_petsc.assemble_matrix(J_form)
    A.assemble()

    rng = np.random.default_rng(42)
    n_owned = model.W.dofmap.index_map.size_local * model.W.dofmap.index_map_bs
    w0 = model.w.x.array.copy()
    direction = fem.Function(model.W)
    direction.x.array[:n_owned] = rng.uniform(-1.0, 1.0, n_owned)
    direction.x.scatter_forward()
    d = direction.x.array.copy()

    Ad = A.createVecLeft()
    A.mult(direction.x.petsc_vec, Ad)
    jd = Ad.getArray().copy()

    eps = 1e-6
    model.w.x.array[:] = w0 + eps * d
    r_plus = residual_array(model, R_form)
    model.w.x.array[:] = w0 - eps * d
    r_minus = residual_array(model, R_form)
    model.w.x.array[:] = w0
    fd = (r_plus - r_minus) / (2 * eps)

    rel = np.linalg.norm(jd - fd) / np.linalg.norm(fd)
    size = np.linalg.norm(fd)
    print(
        f"{model.case.solver.elements}: {model.num_dofs()} dofs, rel = {rel:.2e}, |fd| = {size:.3g}"
    )
    assert rel < 1e-5, rel
    # Not vacuous: the residual changes along d, and a 1e-4 error in J is caught.
    assert np.linalg.norm(fd) > 1.0
    A.scale(1 + 1e-4)
    A.mult(direction.x.petsc_vec, Ad)
    assert np.linalg.norm(Ad.getArray() - fd) / np.linalg.norm(fd) > 5e-5
    A.destroy()
    Ad.destroy()


def test_jacobian_is_symmetric(model):
    """Hessian of one energy plus the (symmetric) viscous and lumped kinetic terms."""
    smooth_state(model)
    A = fem_petsc.assemble_matrix(fem.form(model.jacobian))
    A.assemble()
    assert A.isSymmetric(tol=1e-10 * A.norm())
    A.destroy()
