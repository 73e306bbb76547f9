"""The building blocks of every case schema: a strict, frozen section and common ranges.

A leaf module (it imports nothing of softfoam), so that materials and scenes can define
their own sections without importing config.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Fraction = Annotated[float, Field(gt=0, lt=1)]


class Section(BaseModel):
    """One section of a case file: unknown keys are errors, values cannot change later."""

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


class SceneOutput(Section):
    """Where a scene writes its results (summary.json and PNG plots)."""

    directory: str = "results/{name}"
    """Results folder; {name} is replaced by the case name (the file's stem)."""
