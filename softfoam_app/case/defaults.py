"""`softfoam defaults`: every key of a fracture case with its default, as commented YAML."""

from __future__ import annotations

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
        value = yaml.safe_dump(info.get_default(), default_flow_style=True)
        value = value.strip().removesuffix("...").strip()
        lines.append(f"{pad}{name}: {value}{comment}")
    return "\n".join(lines)
