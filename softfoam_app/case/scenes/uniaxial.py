"""The case file of the uniaxial scene: the DN gel's material point (scenes/uniaxial.py)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, ValidationError, model_validator

from softfoam_app.case.fields import Positive, SceneOutput, Section
from softfoam_app.case.material import DNGel


class UniaxialLoading(Section):
    """Monotone loading to a turning stretch, then (optionally) unloading to l = 1."""

    max_stretch: Annotated[float, Field(gt=1)] | None = None
    """Turning stretch of every curve. None: each curve turns where its fully damaged
    branch reaches max_stress (or at full damage, if that is higher)."""
    max_stress: Positive = 1.5
    """Nominal stress (units of mu1) at which a curve turns when max_stretch is None."""
    points: Annotated[int, Field(ge=50, le=200000)] = 4001
    """Stretches sampled on each branch (uniform, plus dmg's onset and final stretches)."""
    unload: bool = True
    """Unload back to l = 1 at the frozen damage (needed for the area form of W_hys)."""


class CASE(Section):
    """The uniaxial stress-stretch curves of the DN gel, from its material law alone."""

    scene: Literal["uniaxial"]
    """uniaxial: this scene (homogeneous incompressible uniaxial tension of a DN gel)."""
    name: str = "dn_gel_uniaxial"
    """Case name; names the default results folder."""
    material: DNGel = DNGel()
    """The DN-gel law (material.kind may be left out: dn_gel is the only kind here)."""
    second_network_moduli: Annotated[list[Positive], Field(max_length=64)] = []
    """mu2 of each curve, e.g. Fig. 5.8's [0.5, 0.05, 0.005, 0.0005]; each curve is the
    material with only mu2 replaced (and its dmg onset calibrated again when
    material.damage_onset is None). Empty: one curve, material.second_network_modulus."""
    loading: UniaxialLoading = UniaxialLoading()
    """How far each curve is loaded, how finely sampled, and whether it is unloaded."""
    output: SceneOutput = SceneOutput()
    """Where summary.json and the PNGs go."""

    @model_validator(mode="after")
    def _every_curve_has_a_law(self):
        for mu2 in self.second_network_moduli:  # the onset is calibrated per curve
            try:
                self.material_of(mu2)
            except ValidationError as exc:
                message = exc.errors()[0]["msg"].removeprefix("Value error, ")
                raise ValueError(f"mu2 = {mu2:g} of second_network_moduli: {message}") from None
        return self

    def material_of(self, mu2: float) -> DNGel:
        """The material of one curve: material with only mu2 replaced (validated again)."""
        return DNGel.model_validate({**self.material.model_dump(), "second_network_modulus": mu2})
