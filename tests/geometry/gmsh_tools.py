"""gmsh helpers shared by the geometry tests."""

from __future__ import annotations

import numpy as np


def gmsh_session():
    import gmsh

    gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("test")
    return gmsh


def mesh_area(gmsh) -> float:
    """Area of the generated triangles (not of the CAD surfaces)."""
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = coords.reshape(-1, 3)
    index = {int(t): i for i, t in enumerate(tags)}
    total = 0.0
    for _, _, nodes in zip(*gmsh.model.mesh.getElements(2)):
        tri = np.array([index[int(n)] for n in nodes]).reshape(-1, 3)
        a, b, c = xyz[tri[:, 0]], xyz[tri[:, 1]], xyz[tri[:, 2]]
        total += 0.5 * np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                              - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])).sum()
    return total
