"""W(t, s) of the mirror cell on a grid of ln(t / l(s)) offsets."""
import json, sys, time
import numpy as np
import dolfinx_solver  # noqa
from mpi4py import MPI
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.effective import MirrorCell, Balancer, mirror_rectangle
case = load_case(sys.argv[1])
cellm = build_domain(case, MPI.COMM_WORLD, part="cell")
_, _, a, b = mirror_rectangle(case.geometry)
cell = MirrorCell(cellm.mesh, cellm.facet_tags, cellm.markers, 0.2, 200.0, (a, b), "P1P1")
bal = Balancer(cell, 0.05); bal.start()
offsets = [float(x) for x in sys.argv[2].split(",")]
out = []
t0 = time.time()
for s in np.round(np.arange(1.05, float(sys.argv[3]) + 1e-9, 0.05), 6):
    bal.advance_to(s)
    st, c, state = bal.history[-1]
    lx = (a + c) / a
    rows = []
    for side in (+1, -1):
        cell.w.x.array[:] = state
        for r in sorted([o for o in offsets if o * side > 0], key=abs):
            t = lx * np.exp(r)
            ok = cell.solve(s, (t - 1) * a)
            if not ok:
                break
            rows.append((r, t, cell.energy_density()))
    cell.w.x.array[:] = state
    cell.solve(s, c)
    rows.append((0.0, lx, cell.energy_density()))
    rows.sort()
    out.append({"s": float(s), "l": lx, "rows": rows})
print("seconds", time.time() - t0)
json.dump(out, open(sys.argv[4], "w"))
