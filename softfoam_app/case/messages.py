"""Validation errors as one line each: the file, the key path, what was expected."""

from __future__ import annotations

import difflib
import re
import typing

from pydantic import BaseModel

from softfoam_app.case.geometry import GEOMETRY_KINDS
from softfoam_app.case.material import MATERIAL_KINDS
from softfoam_app.case.schema import Case


def _models_in(annotation) -> list[type[BaseModel]]:
    """The section classes inside an annotation (through Annotated and unions)."""

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models_in(arg)]


def _format_error(source: str, err: dict, root: type[BaseModel] | None = None) -> str:
    """One line per pydantic error: "FILE: dotted.key: what was expected (got X)".

    root is the schema of the whole file (Case, or a scene's CASE).
    """

    root = root or Case
    loc = [str(p) for p in err["loc"] if not str(p).startswith("function-after")]
    # Drop the discriminator tag pydantic inserts into the path of tagged unions.
    tag = None
    if len(loc) >= 2 and (
        (loc[0] == "geometry" and loc[1] in GEOMETRY_KINDS)
        or (loc[0] == "material" and loc[1] in MATERIAL_KINDS)
    ):
        tag, loc = loc[1], [loc[0]] + loc[2:]

    def model_at(path: list[str]) -> type[BaseModel] | None:
        """The section class that the dotted path points into (None: not a section)."""
        cls: type[BaseModel] = root
        given = err.get("input")
        for part in path:
            field = cls.model_fields.get(part)
            if field is None:
                return None
            ann = field.annotation
            subs = _models_in(ann)
            given = given.get(part) if isinstance(given, dict) else None
            # a tagged union: pick the kind written (in the path, or in the section given)
            kind = tag if tag is not None else (given or {}).get("kind")
            if len(subs) > 1 and isinstance(kind, str):
                subs = [
                    t
                    for t in subs
                    if t.model_fields.get("kind")
                    and kind in typing.get_args(t.model_fields["kind"].annotation)
                ] or subs
            if not subs:
                return None
            cls = subs[0]
        return cls

    msg = err["msg"].removeprefix("Value error, ")
    kind = err["type"]
    if kind == "bool_not_number":  # raised for the section; name its key
        loc.append(err["ctx"]["key"])
        msg = f"expected a number, not {err['ctx']['got']}"
    elif kind == "missing" and loc and loc[-1].isdigit():
        msg = "missing: too few items"
    elif kind == "missing":
        msg = "required key is missing"
    elif kind == "extra_forbidden":
        parent = model_at(loc[:-1])
        allowed = list(parent.model_fields) if parent else []
        close = difflib.get_close_matches(loc[-1], allowed, n=1)
        msg = "unknown key"
        if close:
            msg += f"; did you mean {close[0]!r}?"
        if allowed:
            msg += f" (allowed: {', '.join(allowed)})"
    elif kind == "union_tag_invalid" and loc == ["geometry"]:
        loc.append("kind")
        msg = (
            f"unknown geometry kind, expected one of {', '.join(GEOMETRY_KINDS)} "
            f"(got {err['ctx']['tag']!r})"
        )
    elif kind == "union_tag_invalid" and loc == ["material"]:
        loc.append("kind")
        msg = (
            f"unknown material kind, expected one of {', '.join(MATERIAL_KINDS)} "
            f"(got {err['ctx']['tag']!r})"
        )
    elif kind == "value_error" and isinstance(err.get("input"), dict):
        # A cross-field check of a whole section: name the key it is about, preferring
        # one the file sets itself, e.g. solver.dt_min for "need dt_min <= dt_initial".
        section = model_at(loc)
        given = err["input"]
        candidates = []
        for word in re.findall(r"[A-Za-z_][A-Za-z0-9_.]*[A-Za-z0-9_]", msg):
            parts = word.split(".")
            if section and len(parts) == 1 and parts[0] in section.model_fields:
                candidates.append((parts[0] in given, loc + parts))
            elif len(parts) > 1:  # a dotted key, e.g. mesh.band_half_height at the top
                parent = model_at(loc + parts[:-1])
                if parent is None or parts[-1] not in parent.model_fields:
                    continue
                node = given
                for part in parts:
                    node = node.get(part) if isinstance(node, dict) else None
                candidates.append((node is not None, loc + parts))
        if candidates:
            loc = next((c for written, c in candidates if written), candidates[0][1])
        # "key: what is wrong" from the check, the key now in the path: not twice
        if loc:
            msg = msg.removeprefix(f"{'.'.join(loc)}: ").removeprefix(f"{loc[-1]}: ")
    elif "input" in err and not isinstance(err["input"], dict):
        got = repr(err["input"])
        msg += f" (got {got if len(got) <= 300 else got[:200] + ' ...'})"
    key = ".".join(loc) or "(top level)"
    return f"{source}: {key}: {msg}"


_SCALAR_MEMBERS = ("str", "int", "float", "bool")


def _collapse_unions(errors: list[dict]) -> list[dict]:
    """One error per key whose value fits no member of a scalar union (petsc_options).

    pydantic reports each member (KEY.str, KEY.int, ...) on its own; one line says it all.
    """
    out, seen = [], set()
    for err in errors:
        loc = tuple(err["loc"])
        if loc and loc[-1] in _SCALAR_MEMBERS:
            if loc[:-1] not in seen:
                seen.add(loc[:-1])
                out.append(
                    {
                        **err,
                        "loc": loc[:-1],
                        "type": "union",
                        "msg": "Input should be a string, an integer, a finite number or a boolean",
                    }
                )
            continue
        out.append(err)
    return out


def _arithmetic(source: str, exc: Exception) -> str:
    """A check that computes (lattice walls, a material's calibration) failed on the values.

    Seen with values far outside the model's units, e.g. ligament_length 1e300 (overflow)
    or a dn_gel yeoh_c2 of 1e300 (its calibration's root finder does not converge).
    """
    return (
        f"{source}: (top level): the case's numbers are too large or too small to compute "
        f"with ({type(exc).__name__}: {exc}); check the lengths, sizes and moduli for "
        f"values far outside the model's units"
    )
