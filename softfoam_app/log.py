"""Rank-0 logging: every rank calls, only rank 0 prints (and writes the --log-file)."""

from __future__ import annotations

import shutil
import sys
import time
from pathlib import Path

from mpi4py import MPI

from softfoam_app.errors import PathError, from_os_error

_START = time.perf_counter()
_QUIET = False
_FILE = None
_LIVE = False  # a progress line is on the terminal, without its newline yet


def set_quiet(quiet: bool) -> None:
    global _QUIET
    _QUIET = quiet


def quiet() -> bool:
    return _QUIET


def set_file(path: str | None) -> None:
    """Also append every message (and the plain progress lines) to path, on rank 0."""
    global _FILE
    if _FILE is not None:
        _FILE.close()
        _FILE = None
    if not path:
        return
    comm = MPI.COMM_WORLD
    error = None
    if comm.rank == 0:
        try:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            _FILE = open(path, "a", buffering=1)
        except OSError as exc:
            error = from_os_error(exc, f"--log-file {path}: cannot open it")
        except ValueError as exc:  # a NUL byte
            error = PathError(f"--log-file {path!r}: {exc}")
    error = comm.bcast(error, root=0) if comm.size > 1 else error
    if error is not None:
        raise error


def _emit(line: str, to_terminal: bool = True) -> None:
    global _LIVE
    if to_terminal:
        if _LIVE:
            sys.stderr.write("\r\033[K")
            _LIVE = False
        print(line, file=sys.stderr, flush=True)
    if _FILE is not None:
        _FILE.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {line}\n")


def _stamp(message: str) -> str:
    return f"[{time.perf_counter() - _START:8.1f}s] {message}"


def info(message: str) -> None:
    if MPI.COMM_WORLD.rank == 0:
        _emit(_stamp(message), to_terminal=not _QUIET)


def error(message: str) -> None:
    """One line per problem, each prefixed, so every line can be read on its own."""
    if MPI.COMM_WORLD.rank == 0:
        for line in message.splitlines():
            _emit(f"softfoam: error: {line}")


def warn(message: str) -> None:
    """A warning is printed even with --quiet: it says the run is not what was asked."""
    if MPI.COMM_WORLD.rank == 0:
        _emit(f"softfoam: warning: {message}")


def live(message: str) -> None:
    """Redraw the one progress line of a terminal (rank 0; nothing with --quiet)."""
    global _LIVE
    if MPI.COMM_WORLD.rank == 0 and not _QUIET:
        sys.stderr.write("\r\033[K" + message[: _width()])
        sys.stderr.flush()
        _LIVE = True


def progress(message: str) -> None:
    """A plain progress line: the terminal unless --quiet, and the log file."""
    if MPI.COMM_WORLD.rank == 0:
        _emit(_stamp(message), to_terminal=not _QUIET)


def _width() -> int:

    return max(shutil.get_terminal_size((100, 20)).columns - 1, 20)
