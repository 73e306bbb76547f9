"""softfoam: finite-strain phase-field fracture of soft foams and gels."""

__version__ = "0.1.0"
