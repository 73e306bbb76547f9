"""The case reference: every key of every case schema as Markdown, generated from the schema.

    python -m softfoam_app.case.reference    # print it

The documentation site builds its case-key page from markdown() (docs/_ext/case_reference.py).
Scenes are listed from softfoam_app.case.scenes.SCENE_NAMES.
"""

from __future__ import annotations

import argparse
import sys
import types
import typing

import annotated_types
import yaml
from pydantic import BaseModel, TypeAdapter
from pydantic.fields import FieldInfo

from softfoam_app.case.scenes import SCENE_NAMES, case_model
from softfoam_app.case.schema import Case

COMMAND = "python -m softfoam_app.case.reference"

_NAMES = {float: "number", int: "integer", bool: "boolean", str: "string", type(None): "null"}


# ---------------------------------------------------------------------------- types
def _constraints(metadata) -> list[str]:
    """Range text of pydantic/annotated-types metadata, e.g. ['> 0', '<= 400']."""
    out = []
    for item in metadata:
        if isinstance(item, FieldInfo):
            out += _constraints(item.metadata)
        elif isinstance(item, annotated_types.Gt):
            out.append(f"> {item.gt:g}")
        elif isinstance(item, annotated_types.Ge):
            out.append(f">= {item.ge:g}")
        elif isinstance(item, annotated_types.Lt):
            out.append(f"< {item.lt:g}")
        elif isinstance(item, annotated_types.Le):
            out.append(f"<= {item.le:g}")
        elif isinstance(item, annotated_types.MinLen):
            out.append(f"at least {item.min_length} long")
        elif isinstance(item, annotated_types.MaxLen):
            out.append(f"at most {item.max_length} long")
    return out


def type_text(annotation) -> str:
    """A reader's name for an annotation: 'number (> 1)', 'list of number', 'A or B'."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        inner, ranges = type_text(args[0]), ", ".join(_constraints(args[1:]))
        if not ranges:
            return inner
        return f"{inner}, {ranges}" if inner.endswith(")") else f"{inner} ({ranges})"
    if origin is typing.Literal:
        return " or ".join(f"`{value}`" for value in args)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(type_text(arg) for arg in args)
    if origin is list:
        return f"list of {type_text(args[0])}"
    if origin is tuple:
        return f"[{', '.join(type_text(arg) for arg in args)}]"
    if origin is dict:
        return f"mapping of {type_text(args[0])} to {type_text(args[1])}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "section"
    return _NAMES.get(annotation, getattr(annotation, "__name__", str(annotation)))


def _models_in(annotation) -> list[type[BaseModel]]:
    """The section classes inside an annotation (through Annotated and unions)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models_in(arg)]


# ---------------------------------------------------------------------------- tables
def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _default(info: FieldInfo) -> str:
    if info.is_required():
        return "required"
    value = info.get_default(call_default_factory=True)
    dumped = TypeAdapter(info.annotation).dump_python(value, mode="json")
    text = yaml.safe_dump(dumped, default_flow_style=True, width=10_000)
    return "`" + text.strip().removesuffix("...").strip() + "`"


def _kind_title(model: type[BaseModel]) -> str | None:
    field = model.model_fields.get("kind")
    if field is None or typing.get_origin(field.annotation) is not typing.Literal:
        return None
    return ", ".join(f"`{k}`" for k in typing.get_args(field.annotation))


def _intro(model: type[BaseModel]) -> str:
    doc = (model.__doc__ or "").strip()
    if not doc or doc.startswith(("A base class", "Usage docs")):
        return ""
    return " ".join(doc.split("\n\n")[0].split())


def _section(model: type[BaseModel], prefix: str, title: str, level: int) -> list[str]:
    """A heading, the class's first paragraph, a table of its keys, then its sub-sections."""
    rows, subsections = [], []
    for name, info in model.model_fields.items():
        key = f"{prefix}{name}"
        models = _models_in(info.annotation)
        if models:
            for sub in models:
                kinds = _kind_title(sub) if len(models) > 1 else None
                heading = f"`{key}`" + (f" (kind {kinds})" if kinds else "")
                subsections += _section(sub, f"{key}.", heading, level + 1)
            continue
        ranges = ", ".join(_constraints(info.metadata))
        rows.append(
            f"| `{key}` | {_cell(type_text(info.annotation))} | {_cell(_default(info))} "
            f"| {_cell(ranges)} | {_cell(info.description or '')} |"
        )
    out = [f"{'#' * level} {title}", ""]
    intro = _intro(model)
    if intro:
        out += [intro, ""]
    if rows:
        out += ["| key | type | default | range | meaning |", "|---|---|---|---|---|", *rows, ""]
    return out + subsections


def schemas() -> list[tuple[str, str, type[BaseModel]]]:
    """(scene, module, CASE) of the fracture Case and of every importable scene."""
    found = [("fracture", "softfoam_app.case.schema", Case)]
    for scene in SCENE_NAMES:
        found.append((scene, f"softfoam_app.case.scenes.{scene}", case_model(scene)))
    return found


def markdown() -> str:
    """The case reference (without the README markers)."""
    out = [
        f"Generated from the schema by `{COMMAND}`; `softfoam defaults` prints the "
        f"fracture keys as commented YAML. A range applies to the key, or, written after "
        f"its type, to each item of a list. A section written empty (`solver: {{}}`) "
        f"takes every default.",
        "",
    ]
    for scene, module, model in schemas():
        if scene == "fracture":
            title = "Fracture cases (`scene: fracture`, the default)"
        else:
            title = f"Scene `{scene}` (`{module}`)"
        out += _section(model, "", title, 3)
    return "\n".join(out).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    """python -m softfoam_app.case.reference: print the reference (the docs build it too)."""
    argparse.ArgumentParser(
        prog="python -m softfoam_app.case.reference",
        description="Markdown reference of every case key.",
    ).parse_args(argv)
    sys.stdout.write(markdown())
    return 0


if __name__ == "__main__":
    sys.exit(main())
