"""benchmarks/band_edge_stretch.py: the principal stretches of P1 triangles."""

import numpy as np
import pytest

from benchmarks.band_edge_stretch import principal_stretches


def test_a_homogeneous_stretch_and_rotation_gives_its_principal_stretches():
    points = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    cells = np.array([[0, 1, 2], [1, 3, 2]])
    angle = 0.3
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    F = rotation @ np.diag([0.5, 2.0])  # stretched 2x along y, shrunk sideways, then turned
    u = points @ F.T - points
    assert principal_stretches(points, cells, u) == pytest.approx(np.array([[2.0, 0.5]] * 2))
