"""Double-network gel (chapter 5, MODEL.md section 2): the material section.

Convention of this material: phi = 0 intact, phi = 1 broken.
"""

from __future__ import annotations

from typing import Literal

from ..schema import NonNegative, Positive, Section


class DNGel(Section):
    """Neo-Hookean 1st network damaged by the history of I1 - 3, Yeoh 2nd network."""

    kind: Literal["dn_gel"]
    first_network_modulus: Positive = 1.0
    """mu1 of W1st = mu1/2 (I1 - 3)."""
    second_network_modulus: Positive = 0.05
    """mu2 of the Yeoh 2nd network."""
    fracture_energy_density: Positive = 1.0
    """Wc, the energy density that breaking the 2nd network costs."""
    intrinsic_length: Positive = 1.0
    """r = sqrt(kappa / Wc)."""
    mobility: Positive = 1.0
    """m of the phase kinetics."""
    viscosity: NonNegative = 1.0e-4
    """eta of the viscous stress."""

    @property
    def kappa(self) -> float:
        return self.fracture_energy_density * self.intrinsic_length**2
