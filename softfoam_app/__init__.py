"""softfoam: finite-strain phase-field fracture of soft foams and gels."""

try:  # The PyPI FEniCSx wheel orders its MPI libraries on import, before dolfinx loads.
    import dolfinx_solver  # noqa: F401
except ImportError:  # the official Docker image has no such module and needs none
    pass

__version__ = "0.1.0"
