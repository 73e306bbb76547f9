"""The material sections: the chapter-2 foam, the chapter-5 DN gel and their scatter."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from softfoam_app.case.fields import NonNegative, Positive, Section
from softfoam_app.materials.dn_gel import (
    StepShape,
    _max,
    calibrated_onset,
    damage,
    damage_slope,
    pressure_term,
    pressure_term_finite,
)


class Scatter(Section):
    """Spatial scatter of mu and of the intrinsic fracture energy sqrt(kappa Wc)."""

    relative_std: Annotated[float, Field(ge=0, le=0.25)] = 0.01
    """Standard deviation of both fields relative to their mean; at most 0.25, so that the
    factor 1 + relative_std f(x) stays positive (f has unit variance)."""
    correlation_length: Positive = 1.0
    """Correlation length of the Gaussian covariance (in the units of lengths)."""
    seed: Annotated[int, Field(ge=0)] = 1
    """Same seed, same fields, on any mesh and any number of ranks."""
    modes: Annotated[int, Field(ge=16, le=4096)] = 256
    """Number of random Fourier modes that synthesise each field."""


# ---------------------------------------------------------------------------- material
class Foam(Section):
    """Chapter-2 model: neo-Hookean solid, g = 4 phi^3 - 3 phi^4, phi = 1 intact."""

    kind: Literal["foam"] = "foam"
    """foam (chapter 2, the default) or dn_gel (chapter 5)."""
    shear_modulus: Positive = 0.2
    """mu, initial shear modulus of the intact solid."""
    bulk_modulus: Positive = 200.0
    """K of the pressure term -p g (J - 1) - p^2/(2K); K >> mu makes it nearly incompressible."""
    fracture_energy_density: Positive = 1.0
    """Wc, the energy density that breaking costs."""
    intrinsic_length: Positive = 1.0
    """r = sqrt(kappa / Wc)."""
    mobility: Positive = 1.0
    """m in dphi/dt = -m <dW/dphi - kappa Lap phi>_+."""
    viscosity: NonNegative = 1.0e-4
    """eta in s = dW/dF + (eta/2) Grad(dx/dt)."""
    initial_phase: Annotated[float, Field(gt=0, le=1)] = 0.999
    """phi everywhere at t = 0; exactly 1 can never nucleate damage (g'(1) = 0)."""
    scatter: Scatter = Scatter()

    @property
    def kappa(self) -> float:
        return self.fracture_energy_density * self.intrinsic_length**2


# ------------------------------------------------------------------------------ section
class DNGel(Section):
    """Neo-Hookean 1st network damaged by the history of I1 - 3, Yeoh 2nd network."""

    kind: Literal["dn_gel"] = "dn_gel"
    """dn_gel (chapter 5); in a fracture case material.kind selects it."""
    first_network_modulus: Positive = 1.0
    """mu1 of W1st = mu1/2 (I1 - 3); the unit of stresses in chapter 5."""
    second_network_modulus: Positive = 0.05
    """mu2 of the Yeoh 2nd network; Fig. 5.8 runs 0.5 to 0.0005 (with mu1 = 1)."""
    yeoh_c2: float = 2.0
    """C2 of W2nd = mu2/2 [x + C2 x^2 + C3 x^3], x = I1 - 3. Not given in the source: chosen,
    with yeoh_c3, so that at yield 0.75 mu1 the transformation strain spans 14 % (mu2 = 0.5)
    to 443 % (mu2 = 0.0005), the source's 15 % to 400 % (docs/scenes/uniaxial.md)."""
    yeoh_c3: NonNegative = 0.05
    """C3 of the Yeoh 2nd network (the stiffening at large stretch); a documented choice."""
    damage_onset: Positive | None = None
    """xi = max(I1 - 3) at which dmg starts to fall. None: calibrated from yield_stress (the
    onset whose uniaxial loading curve peaks at yield_stress; see damage_onset_value)."""
    damage_final_ratio: Annotated[float, Field(gt=1)] = 2.0
    """xi_final / xi_onset: dmg reaches 0 at this multiple of the onset (a documented choice:
    short enough that the 1st network is gone before the plateau ends at every mu2)."""
    damage_shape: StepShape = "cubic"
    """The smooth step of dmg between onset and final: linear, cubic (C1) or quintic (C2)."""
    yield_stress: Positive = 0.75
    """Nominal uniaxial yield stress (the loading curve's peak) that the onset is calibrated
    to when damage_onset is None; 0.75 mu1 in Fig. 5.8."""
    fracture_energy_density: Positive = 1.0
    """Wc, the energy density that breaking the 2nd network costs; Wc/mu1 = 1 is a
    documented choice (the source leaves it undefined)."""
    intrinsic_length: Positive = 1.0
    """r = sqrt(kappa / Wc)."""
    mobility: Positive = 1.0
    """m of the phase kinetics (chapter 2's value)."""
    viscosity: NonNegative = 1.0e-4
    """eta of the viscous stress (chapter 2's eta m = 1e-4)."""
    pressure_law: Literal["degrading", "finite_bulk"] = "degrading"
    """degrading: (5.10), -p g (J - 1) - phi^2 p^2 / (2 ((1 - phi)^4 + floor)), incompressible
    where intact; finite_bulk: -p g (J - 1) - p^2 / (2 K) with bulk_modulus, for comparison."""
    compliance_floor: Positive = 1.0e-6
    """floor added to (1 - phi)^4 in the degrading pressure law, where it is singular (phi = 1)."""
    bulk_modulus: Positive = 1000.0
    """K of the finite_bulk pressure law (used only there), in units of mu1."""
    scatter: Scatter = Scatter()
    """Scatter of both moduli (one field) and of sqrt(kappa Wc) (another), as the foam's;
    used by the scenes on a mesh (fracture, neck), not by the material-point scene."""

    @model_validator(mode="after")
    def _onset_can_be_calibrated(self):
        if self.damage_onset is None:
            try:
                self.damage_onset_value
            except ValueError as exc:
                raise ValueError(f"{exc}; give damage_onset instead") from None
        return self

    @property
    def kappa(self) -> float:
        return self.fracture_energy_density * self.intrinsic_length**2

    @property
    def yeoh(self) -> tuple[float, float, float]:
        """(mu2, C2, C3)."""
        return self.second_network_modulus, self.yeoh_c2, self.yeoh_c3

    @property
    def damage_onset_value(self) -> float:
        """The onset in use: damage_onset, or the one calibrated from yield_stress."""
        if self.damage_onset is not None:
            return self.damage_onset
        return calibrated_onset(
            self.first_network_modulus,
            *self.yeoh,
            self.yield_stress,
            self.damage_final_ratio,
            self.damage_shape,
        )

    @property
    def damage_final_value(self) -> float:
        return self.damage_final_ratio * self.damage_onset_value

    def damage(self, xi):
        """dmg(xi) with this section's onset, final value and shape."""
        return damage(xi, self.damage_onset_value, self.damage_final_value, self.damage_shape)

    def history_damage(self, I1, xi_previous):
        """dmg(max(xi_n, I1 - 3)): the damage of the current step given the last accepted
        history xi_n. For stresses and residuals only, never inside a differentiated energy."""
        return self.damage(_max(xi_previous, I1 - 3))

    def damage_slope(self, xi):
        return damage_slope(xi, self.damage_onset_value, self.damage_final_value, self.damage_shape)

    def pressure(self, J, p, phi):
        """The pressure term of the chosen pressure_law."""
        if self.pressure_law == "finite_bulk":
            return pressure_term_finite(J, p, phi, self.bulk_modulus)
        return pressure_term(J, p, phi, self.compliance_floor)


def _material_kind(value: Any) -> str:
    """The material's kind; a material section without one is the chapter-2 foam."""
    if isinstance(value, dict):
        return value.get("kind", "foam")
    return getattr(value, "kind", "foam")


Material = Annotated[
    Annotated[Foam, Tag("foam")] | Annotated[DNGel, Tag("dn_gel")], Discriminator(_material_kind)
]


MATERIAL_KINDS = ("foam", "dn_gel")
