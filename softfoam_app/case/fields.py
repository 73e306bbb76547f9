"""The building blocks of every case schema: a strict, frozen section and common ranges.

A leaf module (it imports nothing of softfoam), so that materials and scenes can define
their own sections without importing config.
"""

from __future__ import annotations

import string
import typing
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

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


NAME_MAX = 255
"""Longest file or folder name (one path component, in bytes) of the usual file systems."""


def path_problem(value: str) -> str | None:
    """Why value cannot be a path on any usual file system (None: it can): a NUL byte, a
    control character, or a component longer than NAME_MAX bytes."""
    if "\0" in value:
        return "a path cannot contain a NUL byte"
    bad = sorted({c for c in value if not c.isprintable() and c != " "})
    if bad:
        return f"a path should not contain the control character(s) {' '.join(map(repr, bad))}"
    for part in value.split("/"):
        if len(part.encode("utf-8", "surrogateescape")) > NAME_MAX:
            return (
                f"the name {part[:20]}... is {len(part.encode())} bytes long, more than "
                f"the {NAME_MAX} a file system allows"
            )
    return None


def _path(value: str) -> str:
    problem = path_problem(value)
    if problem:
        raise ValueError(problem)
    return value


def _results_pattern(value: str) -> str:
    """A results folder pattern: not empty, no placeholder but {name}, no ~ to expand."""
    if not value.strip():
        raise ValueError("the results folder must not be empty")
    _path(value)
    try:
        fields = [f for _, f, _, _ in string.Formatter().parse(value) if f is not None]
    except ValueError as exc:
        raise ValueError(f"{exc} (write {{{{ and }}}} for literal braces)") from None
    unknown = [f for f in fields if f != "name"]
    if unknown:
        raise ValueError(f"the only placeholder is {{name}}, not {{{unknown[0]}}}")
    return _no_tilde(value)


def _no_tilde(value: str) -> str:
    _path(value)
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

    model_config = ConfigDict(
        extra="forbid", frozen=True, use_attribute_docstrings=True, allow_inf_nan=False
    )

    @model_validator(mode="before")
    @classmethod
    def _no_boolean_numbers(cls, data):
        """true/false is not a number: pydantic would read `shear_modulus: true` as 1.0."""
        if not isinstance(data, dict):
            return data
        for key, value in data.items():
            field = cls.model_fields.get(key) if isinstance(key, str) else None
            if field is not None and _holds_bool(value) and not _takes_bool(field.annotation):
                raise PydanticCustomError(
                    "bool_not_number",
                    "{key}: expected a number, not {got}",
                    {"key": key, "got": str(_first_bool(value)).lower()},
                )
        return data


def _holds_bool(value) -> bool:
    return _first_bool(value) is not None


def _first_bool(value):
    if isinstance(value, bool):
        return value
    if isinstance(value, (list, tuple)):
        return next((v for v in value if isinstance(v, bool)), None)
    return None


def _takes_bool(annotation) -> bool:
    """Whether a field's type admits a boolean anywhere (bool, Literal[True], Any...)."""
    if annotation is bool or annotation is typing.Any:
        return True
    if typing.get_origin(annotation) is typing.Literal:
        return any(isinstance(a, bool) for a in typing.get_args(annotation))
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return True  # a section validates its own keys
    return any(_takes_bool(a) for a in typing.get_args(annotation) if not isinstance(a, str))


class SceneOutput(Section):
    """Where a scene writes its results (summary.json and PNG plots)."""

    directory: ResultsFolder = "results/{name}"
    """Results folder; {name} is replaced by the case name (the file's stem)."""
