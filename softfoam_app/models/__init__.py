"""The phase-field models of the pre-cracked strip, one per material kind.

Every model is a StripModel (models/base.py); the runner and the integrator use only that
interface, and make_model is the one place that picks a model for a case.
"""

from __future__ import annotations

from softfoam_app.models.base import StripModel
from softfoam_app.models.dn_gel import DNGelModel
from softfoam_app.models.foam import FoamModel

MODELS: dict[str, type[StripModel]] = {"foam": FoamModel, "dn_gel": DNGelModel}


def model_class(case) -> type[StripModel]:
    """The model class of the case's material (material.kind)."""
    return MODELS[case.material.kind]


def make_model(domain, case, continuum=None) -> StripModel:
    """The phase-field model of the case's material on domain; continuum: a reduced
    strip's fitted law (measure.homogenise), foam only."""
    if continuum is not None:
        return FoamModel(domain, case, continuum)
    return model_class(case)(domain, case)


__all__ = ["MODELS", "DNGelModel", "FoamModel", "StripModel", "make_model", "model_class"]
