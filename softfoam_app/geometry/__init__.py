"""Geometry generators (gmsh on rank 0) and the mesh cache."""

from .cache import Domain, build_domain

__all__ = ["Domain", "build_domain"]
