"""Seeded random fields with a correlation length, independent of mesh and ranks.

A field is a sum of random Fourier modes, f(x) = sqrt(2/N) sum_i cos(k_i . x + theta_i),
with k_i drawn from a Gaussian of standard deviation 1/correlation_length per component
(covariance exp(-|d|^2 / (2 l^2)), unit variance). It is a function of position only, so
every partition and number of ranks sees the same values at the same points.
"""

from __future__ import annotations

import numpy as np


class RandomField:
    def __init__(self, seed: int, correlation_length: float, modes: int, stream: int = 0):
        rng = np.random.default_rng([seed, stream])
        self.wavevectors = rng.normal(0.0, 1.0 / correlation_length, size=(modes, 2))
        self.phases = rng.uniform(0.0, 2 * np.pi, size=modes)
        self.amplitude = np.sqrt(2.0 / modes)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Values at points x of shape (3, n) or (2, n), as dolfinx interpolation passes them."""
        k = self.wavevectors
        # Elementwise, summed per point over a contiguous row: bitwise independent of how
        # many points are passed and in which order (a BLAS product is not).
        arg = x[0][:, None] * k[None, :, 0] + x[1][:, None] * k[None, :, 1] + self.phases[None, :]
        return self.amplitude * np.cos(arg).sum(axis=1)


def scatter_factor(
    seed: int, correlation_length: float, modes: int, relative_std: float, stream: int
):
    """x -> 1 + relative_std * f(x); stream separates independent fields of one seed."""
    field = RandomField(seed, correlation_length, modes, stream)
    return lambda x: 1.0 + relative_std * field(x)
