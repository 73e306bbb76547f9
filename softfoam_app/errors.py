"""Typed errors; the CLI turns each into one clear line and its exit code (docs/errors.md).

Exit codes: 0 done; 2 bad input (case, sweep, option, path, results folder); 3 a run that
finished without every level (solver failure); 4 the environment failed (disk full, file
system read-only or failing, out of memory); 128 + N stopped by signal N (130: Ctrl-C).
"""

from __future__ import annotations

import errno

EXIT_BAD_INPUT = 2
EXIT_INCOMPLETE = 3
EXIT_ENVIRONMENT = 4


class SoftfoamError(Exception):
    """Base class of every error softfoam reports to the user."""

    exit_code = EXIT_BAD_INPUT
    resumable = False
    """Whether `--resume` goes on after it (the run's files are sound; the cause was outside)."""


class CaseError(SoftfoamError):
    """A case file is malformed: syntax, unknown key, wrong type or inconsistent value."""


class MeshError(SoftfoamError):
    """A mesh could not be generated or read."""


class SolverError(SoftfoamError):
    """The time integration cannot go on (step size fell below its minimum)."""


class PathError(SoftfoamError):
    """A path given on the command line or in a case cannot be used (exit 2)."""


class FolderInUse(SoftfoamError):
    """Another run holds the results folder's lock (exit 2: choose another folder)."""


class DamagedResults(SoftfoamError):
    """A results folder's files cannot be read back (exit 2: resuming it cannot work)."""


class EnvironmentFailure(SoftfoamError):
    """The machine failed the run: disk full, read-only or failing file system, no memory."""

    exit_code = EXIT_ENVIRONMENT
    resumable = True


# errno values that say the environment failed, not the path the user gave
_ENVIRONMENT_ERRNOS = {
    errno.ENOSPC,
    errno.EDQUOT,
    errno.EIO,
    errno.ENOMEM,
    errno.EMFILE,
    errno.ENFILE,
    errno.ESTALE,
    errno.EFBIG,
}


def from_os_error(exc: OSError, what: str) -> SoftfoamError:
    """The project's error for an OSError met while doing `what` (e.g. "cannot write X").

    Disk full, quota, I/O errors and the like are EnvironmentFailure (exit 4); a path that
    names a file where a folder is needed, a folder without write permission, a name too
    long and so on are PathError (exit 2).
    """
    reason = exc.strerror or str(exc) or type(exc).__name__
    if exc.errno in _ENVIRONMENT_ERRNOS:
        hint = {
            errno.ENOSPC: "; free some space, then --resume the run",
            errno.EDQUOT: "; free some space, then --resume the run",
        }.get(exc.errno, "")
        return EnvironmentFailure(f"{what}: {reason}{hint}")
    return PathError(f"{what}: {reason}")
