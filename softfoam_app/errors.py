"""Typed errors; the CLI turns each into one clear line and a non-zero exit."""


class SoftfoamError(Exception):
    """Base class of every error softfoam reports to the user."""


class CaseError(SoftfoamError):
    """A case file is malformed: syntax, unknown key, wrong type or inconsistent value."""


class MeshError(SoftfoamError):
    """A mesh could not be generated or read."""


class SolverError(SoftfoamError):
    """The time integration cannot go on (step size fell below its minimum)."""
