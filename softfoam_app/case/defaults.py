"""`softfoam defaults`: every key of a fracture case with its default, as commented YAML.

An optional section whose default is null (steady) is printed as null, with its keys and
their defaults commented out underneath: uncommented, they give the section's defaults.
"""

from __future__ import annotations

import types
import typing

import yaml
from pydantic import BaseModel

from softfoam_app.case.geometry import BulkStrip
from softfoam_app.case.material import Foam
from softfoam_app.case.schema import Case


def describe_defaults(model: type[BaseModel] = Case, indent: int = 0) -> str:
    """Every key with its default and its description, as commented YAML."""
    lines = []
    pad = "  " * indent
    for name, info in model.model_fields.items():
        sub = {"geometry": BulkStrip, "material": Foam}.get(name) if model is Case else None
        sub = sub or info.annotation
        # one line: a description's own line breaks would end the YAML comment
        text = " ".join(info.description.split()) if info.description else ""
        comment = f"  # {text}" if text else ""
        if isinstance(sub, type) and issubclass(sub, BaseModel):
            lines.append(f"{pad}{name}:{comment}")
            lines.append(describe_defaults(sub, indent + 1))
            continue
        optional = _optional_section(info.annotation)
        if optional is not None and info.get_default() is None:
            lines.append(f"{pad}{name}: null{comment}")
            for line in describe_defaults(optional, indent + 1).splitlines():
                lines.append(f"{pad}# {line[len(pad) :]}")
            continue
        value = yaml.safe_dump(info.get_default(), default_flow_style=True)
        value = value.strip().removesuffix("...").strip()
        lines.append(f"{pad}{name}: {value}{comment}")
    return "\n".join(lines)


def _optional_section(annotation) -> type[BaseModel] | None:
    """X of an annotation X | None where X is a section, else None."""
    if typing.get_origin(annotation) not in (typing.Union, types.UnionType):
        return None
    members = [a for a in typing.get_args(annotation) if a is not type(None)]
    if len(members) == 1 and isinstance(members[0], type) and issubclass(members[0], BaseModel):
        return members[0]
    return None
