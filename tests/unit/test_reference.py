"""case/reference.py: the generated case reference lists every key of every schema."""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel

from softfoam_app.case import reference
from softfoam_app.case.schema import Case

README = Path(__file__).parents[2] / "README.md"


def _keys(model: type[BaseModel], prefix: str = "") -> set[str]:
    """Every dotted key of a schema, through sections and every kind of a tagged union."""
    keys = set()
    for name, info in model.model_fields.items():
        subs = reference._models_in(info.annotation)
        if subs:
            for sub in subs:
                keys |= _keys(sub, f"{prefix}{name}.")
        else:
            keys.add(f"{prefix}{name}")
    return keys


def test_docs_generate_the_reference_at_build_time():
    # The reference is no longer pasted into the README: docs/reference/case_keys.md holds
    # a marker that docs/_ext/case_reference.py replaces with reference.markdown().
    page = README.parent / "docs" / "reference" / "case_keys.md"
    assert "<!-- case-reference -->" in page.read_text()
    assert "case reference start" not in README.read_text()


def test_every_schema_field_appears():
    text = reference.markdown()
    schemas = reference.schemas()
    assert schemas[0][2] is Case
    for scene, _, model in schemas:
        keys = _keys(model)
        assert len(keys) > 3, scene
        missing = sorted(k for k in keys if f"| `{k}` |" not in text)
        assert not missing, f"scene {scene}: keys missing from the reference: {missing}"
    # Every geometry and material kind has its own table.
    from softfoam_app.case.geometry import GEOMETRY_KINDS
    from softfoam_app.case.material import MATERIAL_KINDS

    for kind in (*GEOMETRY_KINDS, *MATERIAL_KINDS):
        assert f"`{kind}`" in text, kind
    # A sample of the columns: type, default, range, docstring.
    assert (
        "| `mesh.size_band` | number | `0.5` | > 0 | Element size in the band along the crack path"
    ) in text
    assert "| `geometry.cells_x` | integer | `12` | >= 2, <= 400 |" in text
    assert "| `geometry.path` | string | required |" in text


def test_type_text():
    from typing import Annotated, Literal

    from pydantic import Field

    assert reference.type_text(float) == "number"
    assert reference.type_text(Annotated[float, Field(gt=1)]) == "number (> 1)"
    assert reference.type_text(list[int] | None) == "list of integer or null"
    assert reference.type_text(Literal["a", "b"]) == "`a` or `b`"
    assert reference.type_text(tuple[float, float]) == "[number, number]"
    assert reference.type_text(dict[str, int]) == "mapping of string to integer"


def test_main_prints_the_reference(capsys):
    assert reference.main([]) == 0
    assert capsys.readouterr().out == reference.markdown()
