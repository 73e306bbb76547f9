"""Collect garbage on every rank at once between tests: PETSc objects left by one test
must not be destroyed by one rank's collector while the others run the next."""

import gc

import pytest
from mpi4py import MPI


@pytest.fixture(autouse=True)
def collective_garbage_collection():
    gc.collect()
    MPI.COMM_WORLD.Barrier()
    yield
    gc.collect()
    MPI.COMM_WORLD.Barrier()
