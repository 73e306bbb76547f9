"""Cells graded towards a bulk strip's crack line: the band's nodes moved towards y = 0.

On the symmetry line the crack opens by stretching the first row of cells above it
(u_y = 0 on the whole line, as the symmetric solution has it), and the strain energy that
row keeps in the wake is most of G's error on slow cracks: at band size 0.5 r the steady
G(0.01) is 29 % above the 1D closed form ungraded and 6.8 % above it with a first row 16
times thinner (docs/steady_state.md). Making the first rows thinner costs no dofs: every
node of the band keeps its place in the mesh and moves along y by

    y -> Y s(|y| / Y) sign(y),   s(t) = t - (1 - a) t (1 - t)^2,

Y the band's half height. s(0) = 0 and s(1) = 1 (the crack line and the band's edges stay
where they are), s'(0) = a (the first row is a times as high), s'(1) = 1 (the band joins
the coarser mesh without a kink), and s' rises to at most 1 + (1 - a) / 3 in between.
"""

from __future__ import annotations

import numpy as np


def line_grading(t, a: float):
    """s(t) of the module's map, for t in [0, 1]."""
    t = np.asarray(t, dtype=float)
    return t - (1 - a) * t * (1 - t) ** 2


def grade_towards_line(msh, half_height: float, a: float) -> None:
    """Move the mesh's band nodes (|y| <= half_height) towards y = 0 in place."""
    if a == 1.0:
        return
    x = msh.geometry.x
    inside = np.abs(x[:, 1]) <= half_height
    y = x[inside, 1]
    x[inside, 1] = np.sign(y) * half_height * line_grading(np.abs(y) / half_height, a)
