"""What the test modules share: the tiny bulk strip, the tiny honeycomb, fixed-step runs, a
gmsh session, and the collective garbage collection of the MPI runs.

Test modules import helpers from here (``from conftest import tiny_strip``) and otherwise
only from the package.
"""

from __future__ import annotations

import gc
import sys
from pathlib import Path

import numpy as np
import pytest
from mpi4py import MPI

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.case.loading import case_from_dict, load_case

CASES = Path(__file__).parent / "cases"
TINY_HONEYCOMB = CASES / "tiny_honeycomb.yaml"
TINY_STRIP = CASES / "tiny_strip.yaml"

# The tiny bulk strip of the verification tests: 8 x 4 r, a 2 r pre-crack, 1-2 r elements.
STRETCH = 2.5
DT = 0.05
STEPS = 6


def softfoam(*args) -> list[str]:
    """The argv of `softfoam ARGS...` in a fresh interpreter of this environment."""
    return [sys.executable, "-m", "softfoam_app.cli", *map(str, args)]


def set_args(*settings: str) -> list[str]:
    """--set KEY=VALUE for each setting."""
    return [a for s in settings for a in ("--set", s)]


def tiny_strip(cache_dir, solver=None, *, material=None, loading=None, output=None):
    """The tiny bulk strip as a Case: held at STRETCH after a 0.1 ramp, no field output.
    solver, material, loading and output replace those sections (a dict each)."""
    return case_from_dict(
        {
            "geometry": {"kind": "bulk_strip", "height": 4, "length": 8, "precrack_length": 2},
            "mesh": {
                "size_band": 1,
                "size_far": 2,
                "band_half_height": 1,
                "cache_dir": str(cache_dir),
            },
            "material": dict(material or {}),
            "loading": {"hold_stretches": [STRETCH], "ramp_time": 0.1}
            if loading is None
            else dict(loading),
            "solver": dict(solver or {}),
            "output": {"fields": False} if output is None else dict(output),
        }
    )


# The tiny honeycomb as a reduced strip whose band ends 4 cells ahead of the pre-crack's
# tip (geometry.resolved_ahead), on a treadmill: tests/cli/test_treadmill.py and
# tests/mpi/test_treadmill_parallel.py.
TREADMILL_AHEAD = [
    "geometry.cells_y=4",
    "geometry.resolved_rows=2",
    "geometry.resolved_behind=2",
    "geometry.precrack_cells=4",
    "geometry.cells_x=14",
    "geometry.resolved_ahead=4",
    "mesh.periodic=true",
    "loading.treadmill_path=40",
    "loading.hold_stretches=[2.7]",
    "loading.max_time=200",
    "output.fields=false",
]


def tiny_honeycomb(cache_dir, overrides=()):
    """tests/cases/tiny_honeycomb.yaml with its mesh cache in cache_dir and --set overrides."""
    return load_case(TINY_HONEYCOMB, [f"mesh.cache_dir={cache_dir}", *overrides])


def fixed_steps(case, prefix, steps=STEPS):
    """`steps` steps of size DT with integrator.step (no step control): the phi history."""
    from softfoam_app.geometry.cache import build_domain
    from softfoam_app.models.foam import FoamModel
    from softfoam_app.solve.integrator import TimeIntegrator

    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix=prefix)
    model.initial_state()
    history = []
    for k in range(steps):
        model.w_old.x.array[:] = model.w.x.array
        converged, _ = integrator.step(k * DT, DT, STRETCH)
        assert converged, k
        history.append(model.w.x.array[model.phi_dofs].copy())
    return model, integrator, history


# The intact strip in homogeneous tension (tests/verification: discretisations, staggered).
INTACT_STRETCH = 1.5
INTACT_STEPS = 6


def intact_case(cache_dir, solver):
    """A 6 x 4 r strip whose phase field solve_intact holds at 1: homogeneous tension."""
    return case_from_dict(
        {
            "geometry": {
                "kind": "bulk_strip",
                "height": 4,
                "length": 6,
                "precrack_length": 2,
                "half_model": False,
            },
            "mesh": {
                "size_band": 1,
                "size_far": 2,
                "band_half_height": 1,
                "cache_dir": str(cache_dir),
            },
            "material": {"viscosity": 0.0, "scatter": {"relative_std": 0.0}},
            # the ramp alone runs: stop_before_end below the crack path only to be a valid case
            "loading": {
                "hold_stretches": [INTACT_STRETCH],
                "ramp_time": 1.0,
                "stop_before_end": 1.0,
            },
            "solver": solver,
            "output": {"fields": False},
        }
    )


def solve_intact(case, prefix):
    """INTACT_STEPS steps through the ramp to INTACT_STRETCH with phi = 1 everywhere."""
    from softfoam_app.geometry.cache import build_domain
    from softfoam_app.models.foam import FoamModel
    from softfoam_app.solve.integrator import TimeIntegrator

    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix=prefix)
    model.initial_state()
    model.w.x.array[model.phi_dofs] = 1.0  # intact, pre-crack included: g = 1, g' = 0
    model.w.x.scatter_forward()
    dt = case.loading.ramp_time / INTACT_STEPS
    for k in range(INTACT_STEPS):
        model.w_old.x.array[:] = model.w.x.array
        converged, _ = integrator.step(k * dt, dt, INTACT_STRETCH)
        assert converged, k
    return model, integrator


def gmsh_session():
    """gmsh initialised, quiet, with an empty model; the caller finalises it."""
    import gmsh

    gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("test")
    return gmsh


def mesh_area(gmsh) -> float:
    """Area of the generated triangles (not of the CAD surfaces)."""
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = coords.reshape(-1, 3)
    index = {int(t): i for i, t in enumerate(tags)}
    total = 0.0
    for _, _, nodes in zip(*gmsh.model.mesh.getElements(2)):
        tri = np.array([index[int(n)] for n in nodes]).reshape(-1, 3)
        a, b, c = xyz[tri[:, 0]], xyz[tri[:, 1]], xyz[tri[:, 2]]
        total += (
            0.5
            * np.abs(
                (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
            ).sum()
        )
    return total


# The CSR-assembled Jacobian checks of tests/unit/test_assembly.py, also run on 2 ranks.
def deformed_model(comm, tmp_path):
    """The tiny strip's model at a smooth, non-homogeneous state: u and phi vary from cell
    to cell, so every block of the Jacobian is non-trivial."""
    from dolfinx import fem

    from softfoam_app.case.loading import load_case
    from softfoam_app.geometry.cache import build_domain
    from softfoam_app.models.foam import FoamModel

    case = load_case(TINY_STRIP, [f"mesh.cache_dir={tmp_path / 'meshes'}"])
    model = FoamModel(build_domain(case, comm), case)
    model.initial_state()
    model.set_time(0.0, 1.3)
    for name, values in (
        ("u", lambda x: np.stack([0.02 * x[0] * x[1], 0.05 * x[1] ** 2])),
        ("phi", lambda x: 1.0 - 0.3 * np.exp(-(x[0] ** 2 + x[1] ** 2) / 4)),
    ):
        sub = model.W.sub(model.fields[name])
        space, dofs = sub.collapse()
        f = fem.Function(space)
        f.interpolate(values)
        model.w.x.array[dofs] = f.x.array
    model.w.x.scatter_forward()
    assert model.bcs
    return model


def check_csr_jacobian_equals_petsc_assembly(comm, tmp_path):
    from dolfinx import fem
    from dolfinx.fem import petsc as fem_petsc

    from softfoam_app.solve.assembly import CsrJacobian

    model = deformed_model(comm, tmp_path)
    form = fem.form(model.jacobian)
    reference = fem_petsc.assemble_matrix(form, bcs=model.bcs, diag=1.0)
    reference.assemble()
    A = fem_petsc.create_matrix(form)
    x = fem_petsc.create_vector(model.W)
    fem_petsc.assign(model.w, x)
    callback = CsrJacobian(form, model.bcs, model.w, A)
    for _ in range(2):  # a second call overwrites, it does not add
        callback(None, x, A, A)
    assert A.getSize() == reference.getSize()
    assert A.getInfo()["nz_used"] == reference.getInfo()["nz_used"]
    difference = A.copy()
    difference.axpy(-1.0, reference)
    assert reference.norm() > 1.0
    assert difference.norm() <= 1e-12 * reference.norm()


def check_lifting_free_residual(comm, tmp_path):
    """The integrator's residual (solve.assembly.LiftingFreeResidual) is dolfinx's
    assemble_residual: without its lifting at a state that holds the Dirichlet conditions
    (holds_bcs), with it at one that does not (where leaving it out would differ)."""
    from dolfinx import fem
    from dolfinx.fem import petsc as fem_petsc

    from softfoam_app.solve.assembly import LiftingFreeResidual, holds_bcs

    model = deformed_model(comm, tmp_path)
    model.set_time(model.case.loading.ramp_time, 1.3)  # the top's condition is not zero
    residual, jacobian = fem.form(model.residual), fem.form(model.jacobian)
    x = fem_petsc.create_vector(model.W)
    reference, ours = x.duplicate(), x.duplicate()
    callback = LiftingFreeResidual(residual, model.bcs, model.w, jacobian)

    def difference(lift: bool) -> float:
        fem_petsc.assign(model.w, x)
        fem_petsc.assemble_residual(None, x, reference, model.w, residual, jacobian, model.bcs)
        callback.lift = lift
        callback(None, x, ours)
        ours.axpy(-1.0, reference)
        return ours.norm() / reference.norm()

    assert not holds_bcs(model.w, model.bcs)
    assert difference(lift=False) > 1e-3
    assert difference(lift=True) <= 1e-14
    for bc in model.bcs:
        bc.set(model.w.x.array)
    assert holds_bcs(model.w, model.bcs)
    assert difference(lift=False) <= 1e-14


def check_nan_state_gives_nan_residual(comm, tmp_path):
    from dolfinx import fem
    from dolfinx.fem import petsc as fem_petsc
    from petsc4py import PETSc

    from softfoam_app.models.kernels import JIT_OPTIONS

    model = deformed_model(comm, tmp_path)
    residual = fem.form(model.residual, jit_options=JIT_OPTIONS)
    b = fem_petsc.assemble_vector(residual)
    assert np.isfinite(b.norm())
    u_dofs = np.asarray(model.W.sub(model.fields["u"]).collapse()[1])
    owned = u_dofs[u_dofs < model.W.dofmap.index_map.size_local]
    if comm.rank == 0:
        model.w.x.array[owned[0]] = np.nan
    model.w.x.scatter_forward()
    b = fem_petsc.assemble_vector(residual)
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    assert not np.isfinite(b.norm())


@pytest.fixture(autouse=True)
def collective_garbage_collection():
    """Under MPI, collect garbage on every rank at once between tests: PETSc objects left by
    one test must not be destroyed by one rank's collector while the others run the next."""
    comm = MPI.COMM_WORLD
    if comm.size == 1:
        yield
        return
    gc.collect()
    comm.Barrier()
    yield
    gc.collect()
    comm.Barrier()
