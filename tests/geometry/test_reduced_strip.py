"""The reduced strip's model (FoamModel with a continuum law): each energy over its own
cells. At a homogeneous state F = diag(t, s) the strain energy is the lattice's density
over the lattice's cells plus the law's W(t, s) times the continuum's area, and the
residual is finite. The fit measures the continuum's viscous fraction f(s), which falls
with the stretch as the walls swing upright."""

from __future__ import annotations

import numpy as np
import pytest
import ufl
from conftest import tiny_honeycomb
from dolfinx import fem
from mpi4py import MPI

from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.lattice_layout import CONTINUUM_TAG, SOLID_TAG
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.models.foam import FoamModel


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    case = tiny_honeycomb(
        tmp_path_factory.mktemp("meshes"),
        [
            "geometry.cells_y=2",
            "geometry.resolved_rows=1",
            "geometry.continuum.max_stretch=1.5",
            "geometry.continuum.stretch_step=0.025",
            "loading.hold_stretches=[1.4]",
        ],
    )
    fit = fit_for_case(case, [1.4], MPI.COMM_WORLD)
    return FoamModel(build_domain(case), case, fit.law), fit.law


def total(form):
    return MPI.COMM_WORLD.allreduce(fem.assemble_scalar(fem.form(form)), op=MPI.SUM)


def test_each_energy_over_its_own_cells(reduced):
    model, law = reduced
    s = 1.3
    t = float(law.functions([s])["l"][0])
    model.w.x.array[:] = 0.0
    model.w.sub(model.fields["u"]).interpolate(
        lambda x: np.vstack([(t - 1) * x[0], (s - 1) * x[1]])
    )
    model.w.x.array[model.phi_dofs] = 1.0
    model.w.x.scatter_forward()
    dx = ufl.Measure("dx", domain=model.mesh, subdomain_data=model.domain.cell_tags)
    lattice = total(model.strain_density * dx(SOLID_TAG))
    area = total(fem.Constant(model.mesh, 1.0) * dx(CONTINUUM_TAG))
    assert area > 0
    expected = lattice + float(law.energy_at(t, s)) * area
    strain = MPI.COMM_WORLD.allreduce(fem.assemble_scalar(model.strain_energy_form), op=MPI.SUM)
    assert strain == pytest.approx(expected, rel=1e-10)
    b = fem.assemble_vector(fem.form(model.residual))
    assert np.all(np.isfinite(b.array))


def test_continuum_viscosity_is_the_measured_fraction(reduced):
    _, law = reduced
    assert law.viscosity, "the fit measures f(s)"
    f = law.functions([1.0, 1.4])["v"]
    assert f[0] > f[1] > 0
