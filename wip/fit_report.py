"""The reduced strip's continuum fit for a case: knots, g(s), f(s), errors."""
import sys
import time

from mpi4py import MPI

from softfoam_app.case.loading import load_case
from softfoam_app.measure.effective import hold_levels
from softfoam_app.measure.homogenise import fit_for_case

case = load_case(sys.argv[1])
t0 = time.perf_counter()
fit = fit_for_case(case, hold_levels(case)[0], MPI.COMM_WORLD)
print(f"fit in {time.perf_counter() - t0:.1f} s, {len(fit.law.knots)} knots; errors {fit.errors}")
law = fit.law
for s in (1.0, 1.1, 1.2, 1.3, 1.4, 1.6, 2.0, 2.4, 2.85, 3.2, 3.42, 4.0, 6.0, 10.0):
    f = law.functions([s])
    print(f"s {s:5.2f} l {f['l'][0]:.4f} g {f['g'][0]:.4g} f {f['v'][0]:.4g}")
