"""Reading a case: YAML within safe limits, --set overrides, the path policy, validation."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from softfoam_app.case import safe_yaml
from softfoam_app.case.geometry import GEOMETRY_KINDS
from softfoam_app.case.messages import _arithmetic, _collapse_unions, _format_error
from softfoam_app.case.overrides import apply_overrides
from softfoam_app.case.paths import check_paths, resolve_relative_paths
from softfoam_app.case.scenes import SCENE_NAMES, case_model
from softfoam_app.case.schema import SECTIONS, Case
from softfoam_app.errors import CaseError


def case_from_dict(data: Any, source: str = "<case>", overrides: list[str] | None = None):
    """Validate a case's data: a fracture Case, or the CASE of the scene it names."""
    if isinstance(data, dict) and data.get("scene", "fracture") != "fracture":
        return _scene_from_dict(data, source, overrides)
    if not isinstance(data, dict):
        raise CaseError(
            f"{source}: expected a mapping of sections {', '.join(SECTIONS)}"
            f" (got {type(data).__name__})"
        )
    for item in overrides or []:  # report a bad --set as FILE: KEY: ..., on one line
        key, eq, raw = item.partition("=")
        if not eq or not key.strip():
            raise CaseError(
                f"{source}: {key.strip() or '(no key)'}: --set expects KEY=VALUE, "
                f"e.g. --set loading.ramp_time=2 (got {item!r})"
            )
        try:
            yaml.safe_load(raw)
        except yaml.YAMLError as exc:
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise CaseError(
                f"{source}: {key.strip()}: --set value is not valid YAML, {problem} (got {raw!r})"
            ) from None
        except ValueError as exc:
            shown = raw if len(raw) <= 40 else raw[:30] + "..."
            raise CaseError(
                f"{source}: {key.strip()}: --set value refused, "
                f"{safe_yaml.number_problem(exc)} (got {shown!r})"
            ) from None
    try:
        data = apply_overrides(data, list(overrides or []), source)
    except CaseError as exc:
        text = str(exc)
        raise CaseError(text if text.startswith(f"{source}: ") else f"{source}: {text}") from None
    missing = [s for s in SECTIONS if s not in data]
    foreign = [k for k in data if k not in Case.model_fields]
    kindless = isinstance(data.get("geometry"), dict) and "kind" not in data["geometry"]
    if missing and (foreign or kindless) and "scene" not in data:  # a scene without scene:
        strange = ", ".join(map(str, foreign[:3])) or "geometry without kind"
        raise CaseError(
            f"{source}: scene: not given, so the file is read as a fracture case, "
            f"which has no {strange} and needs "
            f"{', '.join(missing)}; a scene's file names it, scene: one of "
            f"{', '.join(SCENE_NAMES)}"
        )
    if missing:
        raise CaseError(
            "\n".join(
                f"{source}: {s}: required section is missing (write `{s}: {{}}` to take every "
                f"default)"
                for s in missing
            )
        )
    for section in SECTIONS:
        if data[section] is None:
            data[section] = {}
    if isinstance(data["geometry"], dict) and "kind" not in data["geometry"]:
        kinds = ", ".join(GEOMETRY_KINDS)
        raise CaseError(f"{source}: geometry.kind: required key is missing (one of {kinds})")
    try:
        return Case.model_validate(data)
    except ValidationError as exc:
        lines = [_format_error(source, e) for e in _collapse_unions(exc.errors())]
        raise CaseError("\n".join(lines)) from None
    except (ArithmeticError, RuntimeError) as exc:  # a check computing with absurd values
        raise CaseError(_arithmetic(source, exc)) from None


def _scene_from_dict(data: dict, source: str, overrides: list[str] | None):
    scene = data["scene"]
    if not isinstance(scene, str) or scene not in SCENE_NAMES:
        raise CaseError(
            f"{source}: scene: unknown scene, expected one of fracture, "
            f"{', '.join(SCENE_NAMES)} (got {scene!r})"
        )
    try:
        data = apply_overrides(data, list(overrides or []), source)
    except CaseError as exc:
        text = str(exc)
        raise CaseError(text if text.startswith(f"{source}: ") else f"{source}: {text}") from None
    model = case_model(scene)
    for section, info in model.model_fields.items():  # `section:` alone takes its defaults
        if (
            data.get(section, 0) is None
            and isinstance(info.annotation, type)
            and issubclass(info.annotation, BaseModel)
        ):
            data[section] = {}
    try:
        return model.model_validate(data)
    except (ArithmeticError, RuntimeError) as exc:
        raise CaseError(_arithmetic(source, exc)) from None
    except ValidationError as exc:
        raise CaseError(
            "\n".join(_format_error(source, e, model) for e in _collapse_unions(exc.errors()))
        ) from None


def load_case(path: str | Path, overrides: list[str] | None = None):
    """Read, override and validate a case file. Raises CaseError with file and key path.

    The file is read within the limits of safe_yaml (size, aliases, nesting, duplicate
    keys) and its paths must follow check_paths; --set values are not restricted.
    """
    path = Path(path)
    data = safe_yaml.load(path)
    if data is None:
        raise CaseError(
            f"{path}: the case file is empty (expected the sections "
            f"{', '.join(SECTIONS)}, or a scene)"
        )
    if isinstance(data, dict):
        data.setdefault("name", path.stem)
        check_paths(data, path)
        resolve_relative_paths(data, path.parent)
    return case_from_dict(data, str(path), overrides)
