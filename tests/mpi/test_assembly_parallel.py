"""The CSR-assembled Jacobian, the lifting-free residual and the NaN check of
tests/unit/test_assembly.py, on every rank of the MPI run (2 under the README's command)."""

from pathlib import Path

import pytest
from conftest import (
    check_csr_jacobian_equals_petsc_assembly,
    check_lifting_free_residual,
    check_nan_state_gives_nan_residual,
)
from mpi4py import MPI

pytestmark = pytest.mark.mpi


def test_csr_jacobian_equals_petsc_assembly_parallel(tmp_path):
    folder = Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))
    check_csr_jacobian_equals_petsc_assembly(MPI.COMM_WORLD, folder)


def test_lifting_free_residual_parallel(tmp_path):
    folder = Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))
    check_lifting_free_residual(MPI.COMM_WORLD, folder)


def test_nan_state_gives_nan_residual_parallel(tmp_path):
    folder = Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))
    check_nan_state_gives_nan_residual(MPI.COMM_WORLD, folder)
