"""The case files of the scenes that need no fracture mesh, one module a scene.

A case file chooses its scene with the top-level key `scene` (default: fracture, the
phase-field strip of case.schema.Case). Each scene's module here defines CASE, a pydantic
model of the whole case file with `scene: Literal[NAME]`, `name` and `output`; the scene's
computation is the module of the same name in softfoam_app/scenes/.

A scene's schema is imported when a case names it: some calibrate their defaults (the DN
gel's damage onset) when the class is defined, which fracture cases need not wait for.
"""

from __future__ import annotations

import importlib

SCENE_NAMES = ("uniaxial", "magnet_chain", "dn_composite", "neck")


def case_model(scene: str):
    """The schema (CASE) of a scene's case file."""
    if scene not in SCENE_NAMES:
        raise KeyError(scene)
    return importlib.import_module(f"softfoam_app.case.scenes.{scene}").CASE
