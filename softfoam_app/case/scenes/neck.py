"""The case file of the neck scene: a DN-gel strip that necks (scenes/neck.py)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from softfoam_app.case.fields import Positive, SceneOutput, Section
from softfoam_app.case.material import DNGel


class NeckGeometry(Section):
    """The strip, in any unit of length (the model has no intrinsic length here)."""

    width: Positive = 1.0
    """W, across the load."""
    length: Positive = 6.0
    """L, along the load (y)."""
    cell_size: Positive = 0.1
    """Edge of the structured mesh's squares (each cut into four triangles)."""

    @model_validator(mode="after")
    def _resolvable(self):
        for key in ("width", "length"):
            cells = getattr(self, key) / self.cell_size
            if cells < 2:
                raise ValueError(
                    f"cell_size {self.cell_size} leaves fewer than 2 cells "
                    f"across {key} {getattr(self, key)}"
                )
            if cells > 2000:
                raise ValueError(
                    f"cell_size {self.cell_size} gives {cells:.0f} cells along "
                    f"{key}: more than 2000 (this scene runs on one rank)"
                )
        return self


class NeckLoading(Section):
    """The ends pulled apart at a constant rate of stretch."""

    max_stretch: Annotated[float, Field(gt=1, le=20)] = 2.2
    """Overall stretch at which the run ends."""
    stretch_rate: Positive = 1.0
    """d lambda / dt; with material.viscosity it sets how far the response is from
    quasi-static (the viscous stress is about eta/2 times this rate)."""
    step: Positive = 0.005
    """Largest stretch increment of a step (steps shrink where Newton struggles)."""
    min_step: Positive = 1.0e-7
    """Smallest stretch increment before the run stops and reports it."""
    snapshots: Annotated[list[Annotated[float, Field(gt=1)]], Field(max_length=8)] = [
        1.3,
        1.5,
        1.7,
        1.9,
    ]
    """Overall stretches at which the dmg map of the strip is drawn (neck.png)."""

    @model_validator(mode="after")
    def _consistent(self):
        if self.min_step >= self.step:
            raise ValueError(f"min_step {self.min_step} must be smaller than step {self.step}")
        late = [s for s in self.snapshots if s > self.max_stretch]
        if late:
            raise ValueError(f"snapshots {late} lie beyond max_stretch {self.max_stretch}")
        return self


class CASE(Section):
    """A DN-gel strip in plane-strain tension: the neck its descending branch makes."""

    scene: Literal["neck"]
    """neck: this scene (a 2D strip of DN gel necking in plane-strain tension)."""
    name: str = "dn_gel_neck"
    """Case name; names the default results folder."""
    material: DNGel = DNGel(viscosity=0.01)
    """The DN-gel law; its scatter seeds the neck. Wc, r and the mobility play no part
    (the 2nd network stays intact: no phase field)."""
    geometry: NeckGeometry = NeckGeometry()
    """Size of the strip and of its mesh."""
    loading: NeckLoading = NeckLoading()
    """How far and how fast the strip is stretched."""
    output: SceneOutput = SceneOutput()
    """Where summary.json, curve.csv and the PNGs go."""
