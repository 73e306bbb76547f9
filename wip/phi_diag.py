"""Where the phase field damages during the reduced strip's hold, and an optional hold of
phi = 1 (intact) in the lattice near the band edge.

python wip/phi_diag.py CASE.yaml T_END
env: HOLD_EDGE=d  hold phi at its initial phase at the lattice nodes within d of the
     band edge (y >= y_edge - d); EVERY=n report every n steps (25); SF_S hold stretch.
"""
import os, sys, time, json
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

S = float(os.environ.get("SF_S", 2.85))
case = load_case(sys.argv[1])
T_END = float(sys.argv[2])
reduced = bool(getattr(case.geometry, "reduced", False))
t0 = time.perf_counter()
law = fit_for_case(case, [S], MPI.COMM_WORLD).law if reduced else None
model = make_model(build_domain(case), case, law) if reduced else make_model(build_domain(case), case)
msh = model.mesh
Vphi, phimap = model.W.sub(model.fields["phi"]).collapse()
phimap = np.asarray(phimap).reshape(-1)
X = Vphi.tabulate_dof_coordinates()[:, :2]
V0 = fem.functionspace(msh, ("DG", 0))
if reduced:
    lat_cells = model.resolved.x.array[V0.dofmap.list[:, 0]] > 0.5
else:
    lat_cells = np.ones(msh.topology.index_map(2).size_local, dtype=bool)
lat_nodes = np.unique(Vphi.dofmap.list[lat_cells])
y_edge = X[lat_nodes, 1].max()
print("dofs", model.W.dofmap.index_map.size_global * model.W.dofmap.index_map_bs,
      "lattice y max (band edge) %.3f" % y_edge, "domain y max %.3f" % X[:, 1].max())
hold = os.environ.get("HOLD_EDGE")
if hold is not None:
    d = float(hold)
    own = lat_nodes[X[lat_nodes, 1] >= y_edge - d]
    model.bcs.append(fem.dirichletbc(fem.Constant(msh, case.material.initial_phase),
                                     phimap[own].astype(np.int32), model.W.sub(model.fields["phi"])))
    print("HOLD_EDGE %.3f: phi held at %d lattice nodes (y >= %.3f)" % (d, own.size, y_edge - d))
integ = TimeIntegrator(model)
model.initial_state(); integ.reset()
phi0 = model.w.x.array[phimap].copy()
intact = phi0 > 0.5  # not on the pre-crack


def phi_report(tag):
    phi = model.w.x.array[phimap]
    cand = lat_nodes[intact[lat_nodes]]
    k = cand[np.argmin(phi[cand])]
    near = cand[X[cand, 1] >= y_edge - 1.5]
    kn = near[np.argmin(phi[near])] if near.size else k
    low = cand[X[cand, 1] <= 1.0]
    kl = low[np.argmin(phi[low])]
    broken = np.sum(phi[cand] < 0.5)
    print(f"{tag}: phi min {phi[k]:.4f} at ({X[k,0]:.2f}, {X[k,1]:.2f}); "
          f"within 1.5 of edge: {phi[kn]:.4f} at ({X[kn,0]:.2f}, {X[kn,1]:.2f}); "
          f"y<=1: {phi[kl]:.4f} at ({X[kl,0]:.2f}, {X[kl,1]:.2f}); nodes phi<0.5: {broken}", flush=True)
    # five lowest-phi nodes
    order = cand[np.argsort(phi[cand])[:5]]
    print("   lowest:", "; ".join(f"({X[i,0]:.2f},{X[i,1]:.2f}) {phi[i]:.3f}" for i in order))


u_ = ufl.split(model.w)[model.fields["u"]]
F2_ = ufl.Identity(2) + ufl.grad(u_); C_ = F2_.T * F2_
cexprs = {n: fem.Expression(e, V0.element.interpolation_points) for n, e in (
    ("s", ufl.sqrt(C_[1, 1])), ("t", ufl.sqrt(C_[0, 0])), ("q", C_[0, 1]**2 / (C_[0, 0] * C_[1, 1])),
    ("J", ufl.det(F2_)), ("W", model.strain_density))}
mid = V0.tabulate_dof_coordinates()[:, :2]
cont = ~lat_cells


def cell_diag(tag):
    out = {}
    for nme, e in cexprs.items():
        f = fem.Function(V0); f.interpolate(e); out[nme] = f.x.array.copy()
    bad = ~np.isfinite(out["W"])
    print(f"{tag}: cells with non-finite W: {bad.sum()} (continuum {np.sum(bad & cont)})")
    for k in np.nonzero(bad)[0][:5]:
        print("    at", mid[k].round(2), "cont" if cont[k] else "lattice", " ".join(f"{n} {out[n][k]:.3g}" for n in ("s", "t", "q", "J")))
    if reduced:
        c = cont
        print(f"   continuum: s {out['s'][c].min():.3f}-{out['s'][c].max():.3f} t {out['t'][c].min():.3f}-{out['t'][c].max():.3f} "
              f"q max {out['q'][c].max():.3f} J {out['J'][c].min():.3f}-{out['J'][c].max():.3f}")
        inv = np.nonzero(c & (out["J"] <= 0))[0]
        fan = model.lateral_weight.x.array[V0.dofmap.list[:, 0]] < 0.5
        print(f"   continuum cells with J <= 0: {inv.size} (fan cells {np.sum(fan[inv])}); at",
              "; ".join(f"({mid[k,0]:.1f},{mid[k,1]:.1f}) J {out['J'][k]:.2f}" for k in inv[:6]))
        k = np.argmax(np.where(c, out["s"], -1)); print("   s max at", mid[k].round(2))
        k = np.argmin(np.where(c, out["t"], 1e9)); print("   t min at", mid[k].round(2))
    print(f"   lattice: J {out['J'][lat_cells].min():.3f}-{out['J'][lat_cells].max():.3f} s max {out['s'][lat_cells].max():.3f}")


def tip():
    x, p = model.phi_on_crack_line()
    broken = x[p < 0.5]
    return broken.max() if broken.size else 0.0


EVERY = int(os.environ.get("EVERY", 25))
t = 0.0; n = 0; good = model.w.x.array.copy(); hist = []
status = "reached"
try:
    while t < T_END - 1e-12:
        t, dt = integ.advance(t, S, T_END); n += 1
        good = model.w.x.array.copy()
        E = model.assemble_scalar(model.strain_energy_form)
        hist.append((t, dt, tip(), E, model.assemble_scalar(model.crack_energy_form)))
        if n % EVERY == 0:
            print(f"t {t:.4f} dt {dt:.2e} tip {hist[-1][2]:.2f} wall {time.perf_counter()-t0:.0f}s", flush=True)
            phi_report("  ")
            if os.environ.get("CELLS"): cell_diag("  cells")
except Exception as e:
    status = f"FAIL {e}"
    print(status)
    model.w.x.array[:] = good
    phi_report("last good")
    at = integ.attempts
    print("last attempts (t, dt, accepted, converged, its, drop, error):")
    for row in list(zip(*[at[k] for k in at]))[-12:]:
        print("   ", " ".join(f"{v:.4g}" for v in row))
    # residual of one failing try at the last dt, from the last good state
    model.w_old.x.array[:] = good
    integ._predict(integ.dt * 4)
    ok, its = integ.step(t, integ.dt * 4, S)
    print("   SNES reason", integ.snes.getConvergedReason())
    Fv = integ.snes.getFunction()[0].getArray()
    print("   nonfinite residual entries", int((~np.isfinite(Fv)).sum()), "of", Fv.size,
          "; nonfinite state entries", int((~np.isfinite(model.w.x.array)).sum()))
    cell_diag("failing try")
    model.w.x.array[:] = good
    cell_diag("last good")
    Vu, umap = model.W.sub(model.fields["u"]).collapse()
    umap = np.asarray(umap).reshape(-1)
    Xu = Vu.tabulate_dof_coordinates()[:, :2]
    ku = np.argmax(np.abs(Fv[umap]))
    print(f"retry dt {integ.dt*4:.2e}: converged {ok} its {its}; |F_u| max {abs(Fv[umap][ku]):.3e} at "
          f"({Xu[ku//2 if len(Xu) < len(umap) else ku,0]:.2f}, {Xu[ku//2 if len(Xu) < len(umap) else ku,1]:.2f})")
    # phi residual at dofs not at a bound
    phi_new = model.w.x.array[phimap]
    free = (phi_new > 1e-6) & (phi_new < good[phimap] - 1e-9)
    Fp = Fv[phimap]
    if free.any():
        kp = np.argmax(np.where(free, np.abs(Fp), 0))
        print(f"   |F_phi| (free dofs) max {abs(Fp[kp]):.3e} at ({X[kp,0]:.2f}, {X[kp,1]:.2f})")
    model.w.x.array[:] = good
wall = time.perf_counter() - t0
print(f"END t {t:.4f} steps {n} wall {wall:.0f}s status {status}")
np.savetxt(os.environ.get("HIST", "/tmp/sfc/hist.txt"), np.array(hist), header="t dt tip strain_energy crack_energy")
