"""Scenes that need no fracture mesh: a material point, one-dimensional chains.

A case file chooses its scene with the top-level key `scene` (default: fracture, the
phase-field strip of config.Case). Every other scene is a module here that defines

    CASE      a pydantic model (schema.Section) of the whole case file, with
              `scene: Literal[NAME]`, `name: str` and `output: schema.SceneOutput`;
    run(case, folder: pathlib.Path) -> dict
              computes the scene on rank 0, writes its PNG plots (and any data files)
              into folder, which exists, and returns the summary, with "status": "done"
              when the scene completed; run_scene adds the case and timings and writes
              it to folder/summary.json.

Modules are imported only when a case names them.
"""

from __future__ import annotations

import importlib
import time
from pathlib import Path

from mpi4py import MPI

from softfoam_app import log
from softfoam_app.io import results

SCENES = {
    "uniaxial": "softfoam_app.scenes.uniaxial",
    "magnet_chain": "softfoam_app.scenes.magnet_chain",
    "dn_composite": "softfoam_app.scenes.dn_composite",
    "neck": "softfoam_app.scenes.neck",
}


def run_scene(case, out: str | None = None) -> dict:
    """Run a non-fracture scene into its results folder; summary.json is written there."""

    comm = MPI.COMM_WORLD
    folder = Path(out) if out else Path(case.output.directory.format(name=case.name))
    with results.locked_folder(folder, comm):
        return _run_scene(case, folder, comm)


def _run_scene(case, folder: Path, comm) -> dict:
    results.prepare_folder(folder, case.model_dump(mode="json"), comm, fresh=True)
    start = time.perf_counter()
    summary: dict = {}
    if comm.rank == 0:  # a material point or a chain: nothing to distribute
        module = importlib.import_module(SCENES[case.scene])
        summary = module.run(case, folder)
        summary.setdefault("softfoam_summary_version", 1)
        summary.setdefault("scene", case.scene)
        summary.setdefault("case", case.model_dump(mode="json"))
        summary["wall_seconds"] = {"total": time.perf_counter() - start}
    summary = comm.bcast(summary, root=0)
    results.write_json_atomic(folder / "summary.json", summary, comm)
    log.info(f"{case.scene}: {summary.get('status')}; results in {folder}")
    return summary
