"""The reduced strip's case keys: refused where they cannot be used, and a run's own
case.resolved.yaml (every default written out) read back as the same case."""

import pytest
from conftest import TINY_HONEYCOMB

from softfoam_app.case.loading import case_from_dict, load_case
from softfoam_app.errors import CaseError


def test_the_resolved_case_of_a_fully_resolved_lattice_reads_back_as_itself():
    case = load_case(str(TINY_HONEYCOMB))
    assert case.geometry.resolved_rows is None
    dump = case.model_dump(mode="json")
    assert "continuum" in dump["geometry"]  # the defaults, as case.resolved.yaml has them
    assert case_from_dict(dump) == case


def test_fit_settings_without_a_reduced_strip_are_refused_with_the_key():
    with pytest.raises(CaseError, match=r"geometry\.continuum: .* never used; give resolved_rows"):
        load_case(str(TINY_HONEYCOMB), ["geometry.continuum.max_stretch=2.4"])


@pytest.mark.parametrize("rows", [0, 99])
def test_a_band_of_no_rows_or_taller_than_the_strip_is_refused(rows):
    with pytest.raises(CaseError, match=r"geometry\.resolved_rows"):
        load_case(str(TINY_HONEYCOMB), [f"geometry.resolved_rows={rows}"])
