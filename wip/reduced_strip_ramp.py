import sys, time, dataclasses
import numpy as np
import dolfinx_solver  # noqa
from mpi4py import MPI
import ufl
from dolfinx import fem
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.models import make_model
from softfoam_app.solve.integrator import TimeIntegrator
case = load_case(sys.argv[1])
law = fit_for_case(case, [float(__import__("os").environ.get("SF_S", 2.85))], MPI.COMM_WORLD).law
if len(sys.argv) > 3: law = dataclasses.replace(law, shear=(float(sys.argv[3]),) * len(law.knots), shear_slope=(0.0,) * len(law.knots))
model = make_model(build_domain(case), case, law)
integ = TimeIntegrator(model)
model.initial_state(); integ.reset()
u = ufl.split(model.w)[model.fields["u"]]
F2 = ufl.Identity(2) + ufl.grad(u); C = F2.T * F2
V0 = fem.functionspace(model.mesh, ("DG", 0))
exprs = {n: fem.Expression(e, V0.element.interpolation_points) for n, e in (("s", ufl.sqrt(C[1, 1])), ("t", ufl.sqrt(C[0, 0])), ("q", C[0, 1]**2 / (C[0, 0] * C[1, 1])))}
mid = V0.tabulate_dof_coordinates()
cont = model.resolved.x.array < 0.5
def report(tag):
    out = {}
    for n, e in exprs.items():
        f = fem.Function(V0); f.interpolate(e); out[n] = f.x.array[cont]
    gap = np.log(out["t"] / law.functions(out["s"])["l"])
    print(tag, "s %.3f-%.3f r %.2f-%.2f q max %.3f" % (out["s"].min(), out["s"].max(), gap.min(), gap.max(), out["q"].max()))
    for k in np.argsort(-np.abs(gap))[:3]:
        print("   at", mid[cont][k, :2].round(2), "s %.3f t %.3f r %.2f q %.3f" % (out["s"][k], out["t"][k], gap[k], out["q"][k]))
t = 0.0; n = 0; good = model.w.x.array.copy()
try:
    while t < float(sys.argv[2]):
        t, dt = integ.advance(t, float(__import__("os").environ.get("SF_S", 2.85)), 150.0); n += 1
        if n % 25 == 0: report(f"t {t:.4f} dt {dt:.1e}")
        good = model.w.x.array.copy()
except Exception as e:
    print("FAIL", e)
    model.w.x.array[:] = good; report("last good")
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
msh = model.mesh
Vu, umap = model.W.sub(model.fields["u"]).collapse()
uu = fem.Function(Vu); uu.x.array[:] = model.w.x.array[np.asarray(umap).reshape(-1)]
V1 = fem.functionspace(msh, ("Lagrange", 1, (2,)))
u1 = fem.Function(V1); u1.interpolate(uu)
X = V1.tabulate_dof_coordinates()[:, :2]
U = u1.x.array.reshape(-1, 2)
cells = V1.dofmap.list
polys = (X + U)[cells]
fig, ax = plt.subplots(1, 2, figsize=(16, 8))
for a, deformed in zip(ax, (False, True)):
    P = (X + U)[cells] if deformed else X[cells]
    col = PolyCollection(P, facecolors=np.where(cont[:, None], [[0.6, 0.8, 1, 1]], [[0.8, 0.5, 0.3, 1]]), edgecolors="k", linewidths=0.2)
    a.add_collection(col); a.autoscale(); a.set_aspect("equal")
plt.savefig("/tmp/sf/fail.png", dpi=110)
fig, ax = plt.subplots(1, 2, figsize=(16, 9))
for a, (x0, x1, y0, y1) in zip(ax, ((40, 52, 25, 60), (52, 59, 20, 45))):
    P = (X + U)[cells]
    qf = fem.Function(V0); qf.interpolate(exprs["q"])
    colors = plt.cm.viridis(qf.x.array)
    colors[~cont] = [0.8, 0.5, 0.3, 1]
    a.add_collection(PolyCollection(P, facecolors=colors, edgecolors="k", linewidths=0.3))
    a.set_xlim(x0, x1); a.set_ylim(y0, y1); a.set_aspect("equal")
plt.savefig("/tmp/sf/fail2.png", dpi=100)
