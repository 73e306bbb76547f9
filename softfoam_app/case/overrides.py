"""--set KEY=VALUE overrides of a case's data."""

from __future__ import annotations

from typing import Any

import yaml

from softfoam_app.errors import CaseError


# ---------------------------------------------------------------------------- loading files
def _parse_override(item: str) -> tuple[list[str], Any]:
    if "=" not in item:
        raise CaseError(f"--set {item!r}: expected KEY=VALUE, e.g. loading.ramp_time=2")
    key, raw = item.split("=", 1)
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        raise CaseError(f"--set {key}: value {raw!r} is not valid YAML ({exc})") from None
    except ValueError:  # an integer of thousands of digits
        raise CaseError(
            f"--set {key}: value refused, a number with thousands of digits "
            f"(write large values as 1e6)"
        ) from None
    return key.strip().split("."), value


def apply_overrides(data: dict, overrides: list[str], source: str) -> dict:
    for item in overrides:
        path, value = _parse_override(item)
        node = data
        for depth, part in enumerate(path[:-1]):
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                where = ".".join(path[: depth + 1])
                raise CaseError(f"{source}: --set {'.'.join(path)}: {where} is not a section")
            node = child
        node[path[-1]] = value
    return data
