"""Every case and sweep file the project ships is valid as shipped (nothing is run)."""

from pathlib import Path

import pytest

from softfoam_app.case.loading import load_case
from softfoam_app.studies.sweep import load_sweep

ROOT = Path(__file__).resolve().parents[2]
CASES = sorted((ROOT / "cases").rglob("*.yaml"))
SWEEPS = sorted((ROOT / "sweeps").glob("*.yaml"))


def test_there_is_something_to_check():
    assert len(CASES) >= 15 and len(SWEEPS) >= 9


@pytest.mark.parametrize("path", CASES, ids=[str(p.relative_to(ROOT)) for p in CASES])
def test_case_file_is_valid(path):
    load_case(path)


@pytest.mark.parametrize("path", SWEEPS, ids=[p.name for p in SWEEPS])
def test_sweep_file_and_every_point_are_valid(path, tmp_path):
    sweep = load_sweep(path, out=str(tmp_path / "out"))
    assert len(sweep.points) >= 2
