"""The path policy of a case file: relative paths stay inside the working directory."""

from __future__ import annotations

import os
from pathlib import Path

from softfoam_app.errors import CaseError


def _inside(target: str, folder: Path) -> bool:
    """target lies in folder, judged on the normalised paths (symbolic links not followed)."""
    folder_text = os.path.abspath(folder)
    target_text = os.path.normpath(os.path.join(folder_text, target))
    return os.path.commonpath([folder_text, target_text]) == folder_text


def check_paths(data: dict, case_file: Path, cwd: Path | None = None) -> None:
    """The path policy of a case file's own data (before --set): relative paths stay home.

    output.directory and mesh.cache_dir are relative to the working directory and must
    not lead outside it (the results folder after {name} is filled in); a mesh_file's
    geometry.path is relative to the case file's folder and must stay inside that folder
    or the working directory. Absolute paths are taken as written: whoever writes one
    chooses where it points. Folders outside are reached with --out or --set.
    """
    cwd = Path.cwd() if cwd is None else cwd
    source = str(case_file)
    fix = "give the folder on the command line (--out, or --set KEY=PATH) or as an absolute path"
    output, mesh, geometry = (data.get(k) for k in ("output", "mesh", "geometry"))
    name = data.get("name")
    if isinstance(output, dict) and isinstance(output.get("directory"), str):
        pattern = output["directory"]
        try:
            folder = pattern.format(name=name) if isinstance(name, str) else pattern
        except (KeyError, IndexError, ValueError):
            folder = pattern  # the schema says what is wrong with the pattern
        if not Path(folder).is_absolute() and not _inside(folder, cwd):
            where = "" if folder == pattern else f" (with name {name!r}: {folder!r})"
            raise CaseError(
                f"{source}: output.directory: {pattern!r}{where} leads outside "
                f"the working directory {cwd}; {fix}"
            )
    if isinstance(mesh, dict) and isinstance(mesh.get("cache_dir"), str):
        cache = mesh["cache_dir"]
        if not Path(cache).is_absolute() and not _inside(cache, cwd):
            raise CaseError(
                f"{source}: mesh.cache_dir: {cache!r} leads outside the working "
                f"directory {cwd}; {fix}"
            )
    if (
        isinstance(geometry, dict)
        and geometry.get("kind") == "mesh_file"
        and isinstance(geometry.get("path"), str)
    ):
        mesh_path = geometry["path"]
        if (
            not Path(mesh_path).expanduser().is_absolute()
            and not _inside(mesh_path, case_file.parent)
            and not _inside(os.path.join(case_file.parent, mesh_path), cwd)
        ):
            raise CaseError(
                f"{source}: geometry.path: {mesh_path!r} leads outside the case "
                f"file's folder and the working directory; move the mesh file "
                f"there, or write its absolute path"
            )


def resolve_relative_paths(data: dict, folder: Path) -> dict:
    """Make a mesh_file's relative geometry.path relative to folder (the case file's).

    Called on the file's own data, before --set overrides: a path given with --set is
    relative to the working directory, as on any command line.
    """
    geometry = data.get("geometry")
    if (
        isinstance(geometry, dict)
        and geometry.get("kind") == "mesh_file"
        and isinstance(geometry.get("path"), str)
        and not Path(geometry["path"]).expanduser().is_absolute()
    ):
        geometry["path"] = str(folder / geometry["path"])
    return data
