"""solver.active_set reduced_kept against PETSc's vinewtonrsls on every rank of the MPI
run (2 under the README's command): the same Newton iterations to the same phase field,
with the kept submatrix analysed again only where the free set changed on some rank
(tests/verification/test_active_set.py holds the same serially)."""

from pathlib import Path

import numpy as np
import pytest
from conftest import fixed_steps, tiny_strip
from mpi4py import MPI

pytestmark = pytest.mark.mpi


def test_reduced_kept_takes_the_same_iterations_parallel(tmp_path):
    folder = Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))
    runs = {}
    for active_set in ("reduced", "reduced_kept"):
        case = tiny_strip(folder, {"active_set": active_set})
        _, integrator, history = fixed_steps(case, f"as_parallel_{active_set}_")
        runs[active_set] = (integrator.stats, history)
    (reduced, phi_reduced), (kept, phi_kept) = runs["reduced"], runs["reduced_kept"]
    moved = float((phi_reduced[0] - phi_reduced[-1]).max(initial=0.0))
    assert MPI.COMM_WORLD.allreduce(moved, op=MPI.MAX) > 1e-3  # the damage moved
    for k, (a, b) in enumerate(zip(phi_reduced, phi_kept)):
        assert np.abs(a - b).max(initial=0.0) < 1e-10, k
    assert kept.newton_iterations == reduced.newton_iterations > 6
    assert 1 < kept.analyses < kept.newton_iterations
