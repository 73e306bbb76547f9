import sys, time
import numpy as np
from mpi4py import MPI
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.effective import MirrorCell, Balancer, mirror_rectangle, shear_response
from softfoam_app.measure.homogenise import fit_continuum, LATERAL_OFFSETS
case = load_case(sys.argv[1])
cellm = build_domain(case, MPI.COMM_WORLD, part="cell")
_, _, a, b = mirror_rectangle(case.geometry)
mat = case.material
cell = MirrorCell(cellm.mesh, cellm.facet_tags, cellm.markers, mat.shear_modulus, mat.bulk_modulus, (a, b), "P1P1")
bal = Balancer(cell, 0.05); bal.start()
t0 = time.time()
for s in [1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4, 2.6, 2.8, 2.85, 3.0, 3.2, 3.42]:
    if s > 1: bal.advance_to(s)
    st, c, _ = bal.history[-1]
    out = shear_response(cell, st, c)
    print(f"s {st:.3f} t {(a+c)/a:.4f} P22 {cell.nominal_stress():.4g} g {out['shear_modulus']:.5g} g_top {out['shear_modulus_top']:.5g} g_cross {out['shear_modulus_cross']:.5g}", flush=True)
print("seconds", time.time() - t0)
