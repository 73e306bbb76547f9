"""The building blocks of every case schema: a strict, frozen section and common ranges.

A leaf module (it imports nothing of softfoam), so that materials and scenes can define
their own sections without importing config.
"""

from __future__ import annotations

import string
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Fraction = Annotated[float, Field(gt=0, lt=1)]


MAX_NAME = 120


def _plain_name(value: str) -> str:
    """A case name becomes a folder name: one path component, printable, not . or .."""
    if not value or value in (".", "..") or len(value) > MAX_NAME:
        raise ValueError(f"a case name must be 1 to {MAX_NAME} characters, not . or ..")
    bad = sorted({c for c in value if c in "/\\" or not c.isprintable()})
    if bad:
        raise ValueError(f"a case name names a folder: no {' '.join(map(repr, bad))} in it")
    return value


def _results_pattern(value: str) -> str:
    """A results folder pattern: not empty, no placeholder but {name}, no ~ to expand."""
    if not value.strip():
        raise ValueError("the results folder must not be empty")
    try:
        fields = [f for _, f, _, _ in string.Formatter().parse(value) if f is not None]
    except ValueError as exc:
        raise ValueError(f"{exc} (write {{{{ and }}}} for literal braces)") from None
    unknown = [f for f in fields if f != "name"]
    if unknown:
        raise ValueError(f"the only placeholder is {{name}}, not {{{unknown[0]}}}")
    return _no_tilde(value)


def _no_tilde(value: str) -> str:
    if value.startswith("~"):
        raise ValueError("~ is not expanded here; write the absolute path")
    return value


CaseName = Annotated[str, AfterValidator(_plain_name)]
"""The case's name: it names the results folder, so it is one plain path component."""
ResultsFolder = Annotated[str, AfterValidator(_results_pattern)]
"""output.directory: a folder, with {name} replaced by the case name."""
Folder = Annotated[str, Field(min_length=1), AfterValidator(_no_tilde)]
"""A folder the case names, e.g. mesh.cache_dir."""


class Section(BaseModel):
    """One section of a case file: unknown keys are errors, values cannot change later.

    Floats must be finite: .nan and .inf are refused everywhere.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True,
                              allow_inf_nan=False)


class SceneOutput(Section):
    """Where a scene writes its results (summary.json and PNG plots)."""

    directory: ResultsFolder = "results/{name}"
    """Results folder; {name} is replaced by the case name (the file's stem)."""
