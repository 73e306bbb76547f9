"""The case file of the dn_composite scene: mesh/tape shear lag (scenes/dn_composite.py)."""

from __future__ import annotations

import re
from typing import Literal

from pydantic import Field, field_validator

from softfoam_app.case.fields import Positive, SceneOutput, Section


class Mesh(Section):
    """The fabric mesh (the sacrificial 1st network), per unit width of one layer."""

    stiffness: Positive = 1170.0
    """Tensile stiffness k, force per width, N/m."""
    strength: Positive = 420.0
    """Membrane force at rupture f*, N/m."""


class Tape(Section):
    """The VHB tape (the ductile 2nd network): incompressible neo-Hookean in uniaxial tension."""

    shear_modulus: Positive = 38.0e3
    """Initial shear modulus mu, Pa."""
    strength: Positive = 0.26e6
    """Nominal stress at which the tape breaks, Pa (0.26 MPa in the source)."""
    layer_thickness: Positive = 1.0e-3
    """Thickness of one tape layer, m; ratio a:b gives H = (b/a) layer_thickness."""


class Sliding(Section):
    """The interlayer sliding after the mesh breaks."""

    fit: Positive = 0.01
    """alpha L_s / D, the source's fit of the plateau stresses (Fig. 3.10)."""
    shape_factor: Positive = 1.0 / 6.0
    """alpha in lambda_s = alpha f*/(mu H): 1/6 for a linear force transfer into a tape of
    small-strain modulus 3 mu (docs/scenes/dn_composite.md)."""
    sample_length: Positive = 0.05
    """Gauge length D, m (25 mm x 50 mm samples in the source)."""
    stress: Positive | None = None
    """Sliding stress tau, Pa. Unset: f*/L_s with L_s = (fit / shape_factor) D."""


class Composite(Section):
    """The compositions: mesh-to-tape ratios a:b (a layers of mesh for b layers of tape)."""

    ratios: list[str] = ["2:3", "1:2", "1:3", "1:4", "1:5"]
    """One curve per ratio, as in Figs. 3.3 and 3.11."""

    @field_validator("ratios")
    @classmethod
    def _ratios_are_a_b(cls, value: list[str]) -> list[str]:
        if not value:
            raise ValueError("give at least one mesh-to-tape ratio, e.g. ['1:2']")
        for item in value:
            match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*:\s*(\d+(?:\.\d+)?)\s*", str(item))
            if not match or float(match[1]) <= 0 or float(match[2]) <= 0:
                raise ValueError(f"a ratio is 'a:b' with a, b > 0, e.g. '1:2' (got {item!r})")
        return value


class Curves(Section):
    """Sampling of the stress-stretch curves."""

    stage_iii_points: int = Field(200, ge=10, le=100000)
    """Points on each stage-III curve."""


class CASE(Section):
    """A DN-composite (mesh/tape shear-lag) case file."""

    scene: Literal["dn_composite"] = "dn_composite"
    name: str = "dn_composite"
    mesh: Mesh = Mesh()
    tape: Tape = Tape()
    sliding: Sliding = Sliding()
    composite: Composite = Composite()
    curves: Curves = Curves()
    output: SceneOutput = SceneOutput()
