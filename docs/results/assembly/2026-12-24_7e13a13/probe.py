# The timing loop behind probe_72x32_*.txt: PYTHONPATH=<a checkout> .venv/bin/python probe.py CASE KEY=VALUE ...
# (the commit named in each file name; the checkout of 5a8e415 as a git worktree).
import sys, time
import numpy as np
import softfoam_app  # dolfinx_solver first
import ufl
from mpi4py import MPI
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from petsc4py import PETSc
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.effective import hold_levels
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.models import make_model
from softfoam_app.models.kernels import JIT_OPTIONS

comm = MPI.COMM_WORLD
ov = sys.argv[2:]
ov2 = [x for o in ov for x in ("--set", o)]
case = load_case(sys.argv[1], ov)
stretches, _ = hold_levels(case, comm)
cont = fit_for_case(case, stretches, comm)
domain = build_domain(case, comm)
model = make_model(domain, case, cont.law)
model.initial_state()
model.set_time(1.0, stretches[0])
for bc in model.bcs:  # top at the hold stretch
    bc.set(model.w.x.array)
print("dofs", model.W.dofmap.index_map.size_global * model.W.dofmap.index_map_bs)
tags = domain.cell_tags
for v in np.unique(tags.values):
    print("tag", v, "cells", int((tags.values == v).sum()))
x = fem_petsc.create_vector(model.W); fem_petsc.assign(model.w, x)
def timed(f, n=10):
    f(); t = time.perf_counter()
    for _ in range(n): f()
    return 1e3 * (time.perf_counter() - t) / n
J = fem.form(model.jacobian, jit_options=JIT_OPTIONS)
F = fem.form(model.residual, jit_options=JIT_OPTIONS)
csr = fem.create_matrix(J)
def jac(form=J, bcs=model.bcs):
    csr.set_value(0.0); fem.assemble_matrix(csr, form, bcs, diag=1.0)
b = fem_petsc.create_vector(model.W)
def res():
    with b.localForm() as l: l.set(0.0)
    fem_petsc.assemble_vector(b, F)
def lift():
    fem_petsc.apply_lifting(b, [J], bcs=[model.bcs], x0=[x], alpha=-1.0)
print("J full ms", timed(jac))
print("J no bcs ms", timed(lambda: jac(bcs=[])))
print("F ms", timed(res))
print("lifting ms", timed(lift))
print("bcs", [len(bc.dof_indices()[0]) for bc in model.bcs])
uJ = model.jacobian
for sid in sorted({itg.subdomain_id() for itg in uJ.integrals()}, key=str):
    sub = ufl.Form([itg for itg in uJ.integrals() if itg.subdomain_id() == sid])
    f = fem.form(sub, jit_options=JIT_OPTIONS)
    c2 = fem.create_matrix(f)
    def jj():
        c2.set_value(0.0); fem.assemble_matrix(c2, f, [], diag=1.0)
    print("J subdomain", sid, [ (i.integral_type(), i.metadata()) for i in sub.integrals()], "ms", timed(jj))
# a deformed state across the law's knots: compare old/new law
L = case.geometry.length if hasattr(case.geometry, "length") else None
xs = model.mesh.geometry.x
Lx = xs[:, 0].max(); Hy = xs[:, 1].max()
ui = model.fields["u"]
Vu, par = model.W.sub(ui).collapse()
g = fem.Function(Vu)
g.interpolate(lambda p: np.vstack([0.01 * np.sin(p[0] / 30.0) * p[1] / Hy, p[1] * (0.2 + 1.2 * p[0] / Lx)]))
model.w.x.array[np.asarray(par)] = g.x.array
from softfoam_app.models.foam import CONTINUUM_TAG
dxc = ufl.Measure("dx", domain=model.mesh, subdomain_data=tags)(CONTINUUM_TAG, metadata={"quadrature_degree": 1})
F2 = ufl.Identity(2) + ufl.grad(ufl.split(model.w)[ui])
Ec = fem.form(cont.law.density(F2) * dxc)
print("continuum energy %.15e" % model.assemble_scalar(Ec))
fem_petsc.assign(model.w, x)
res(); print("residual norm %.15e" % b.norm())
jac(); print("jacobian sq-norm %.15e" % float(np.sum(csr.data**2)))
