import sys
from mpi4py import MPI
import numpy as np, ufl
from dolfinx import fem
from mpi4py import MPI
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.effective import MirrorCell, Balancer, mirror_rectangle
case = load_case(sys.argv[1])
cellm = build_domain(case, MPI.COMM_WORLD, part="cell")
_, _, a, b = mirror_rectangle(case.geometry)
mat = case.material
cell = MirrorCell(cellm.mesh, cellm.facet_tags, cellm.markers, mat.shear_modulus, mat.bulk_modulus, (a, b), "P1P1")
bal = Balancer(cell, 0.05); bal.start()
rate = fem.Function(cell.W)
ur, _ = ufl.split(rate)
form = fem.form(ufl.inner(ufl.grad(ur), ufl.grad(ur)) * ufl.dx(cellm.mesh))
area_form = fem.form(fem.Constant(cellm.mesh, 1.0) * ufl.dx(cellm.mesh))
phis = fem.assemble_scalar(area_form) / (a * b)
print("solid fraction", phis)
ds = 0.01
for s in [1.05, 1.2, 1.4, 1.6, 2.0, 2.4, 2.85, 3.2]:
    bal.advance_to(s); s0, c0, w0 = bal.history[-1]
    bal.advance_to(s + ds); s1, c1, w1 = bal.history[-1]
    rate.x.array[:] = (w1 - w0) / (s1 - s0)
    cellv = fem.assemble_scalar(form) / (a * b)
    dl = (c1 - c0) / a / (s1 - s0)
    cont = phis * (dl**2 + 1)
    print(f"s {s:.2f} cell {cellv:.4g} continuum phi_s(l'^2+1) {cont:.4g} ratio {cellv/cont:.3f}", flush=True)
