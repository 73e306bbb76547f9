"""Rank-0 logging: every rank calls, only rank 0 prints."""

from __future__ import annotations

import sys
import time

from mpi4py import MPI

_START = time.perf_counter()
_QUIET = False


def set_quiet(quiet: bool) -> None:
    global _QUIET
    _QUIET = quiet


def info(message: str) -> None:
    if MPI.COMM_WORLD.rank == 0 and not _QUIET:
        print(f"[{time.perf_counter() - _START:8.1f}s] {message}", file=sys.stderr, flush=True)


def error(message: str) -> None:
    """One line per problem, each prefixed, so every line can be read on its own."""
    if MPI.COMM_WORLD.rank == 0:
        for line in message.splitlines():
            print(f"softfoam: error: {line}", file=sys.stderr, flush=True)


def warn(message: str) -> None:
    """A warning is printed even with --quiet: it says the run is not what was asked."""
    if MPI.COMM_WORLD.rank == 0:
        print(f"softfoam: warning: {message}", file=sys.stderr, flush=True)
