"""Ligament rupture detection on a real lattice mesh with prescribed damage fields."""

from __future__ import annotations

import numpy as np
import pytest

from softfoam_app.case.loading import case_from_dict
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.crack import front_events
from softfoam_app.measure.ruptures import RuptureTracker
from softfoam_app.models.foam import FoamModel


@pytest.fixture(scope="module")
def zigzag(tmp_path_factory):
    cache = tmp_path_factory.mktemp("meshes")
    case = case_from_dict(
        {
            "geometry": {
                "kind": "honeycomb_zigzag",
                "cells_x": 4,
                "cells_y": 1,
                "precrack_cells": 1,
                "volume_fraction": 0.15,
            },
            "mesh": {"band_half_height": 1.5, "cache_dir": str(cache)},
            "material": {},
            "loading": {},
            "solver": {},
            "output": {},
        }
    )
    model = FoamModel(build_domain(case), case)
    return model


def phi_coordinates(model):
    V, _ = model.W.sub(2).collapse()
    return V.tabulate_dof_coordinates()[:, :2]


def set_phi(model, values):
    model.w.x.array[model.phi_dofs] = values
    model.w.x.scatter_forward()


def test_cut_through_the_wall_is_a_rupture(zigzag):
    model = zigzag
    tracker = RuptureTracker(model, threshold=0.5, band=1.5)
    X = phi_coordinates(model)
    l = model.case.geometry.ligament_length
    wall_x = 1.5 * np.sqrt(3) * l  # the second wall on the crack line beyond the pre-crack
    # Intact everywhere: nothing ruptures.
    set_phi(model, np.ones(len(X)))
    assert tracker.update(0.0) == []
    # A slab across that wall, above the crack line, broken across the whole thickness.
    slab = (np.abs(X[:, 0] - wall_x) < 1.0) & (np.abs(X[:, 1] - 0.6) < 0.15)
    set_phi(model, np.where(slab, 0.1, 1.0))
    events = tracker.update(1.0)
    assert len(events) == 1
    assert events[0]["x"] == pytest.approx(wall_x)
    assert events[0]["t"] == 1.0 and not events[0]["precracked"]
    assert tracker.tip() == pytest.approx(wall_x)
    # Recorded once only.
    assert tracker.update(2.0) == []


def test_half_the_thickness_is_not_a_rupture(zigzag):
    model = zigzag
    tracker = RuptureTracker(model, threshold=0.5, band=1.5)
    X = phi_coordinates(model)
    l = model.case.geometry.ligament_length
    wall_x = 1.5 * np.sqrt(3) * l
    half = (X[:, 0] < wall_x) & (np.abs(X[:, 0] - wall_x) < 1.0) & (np.abs(X[:, 1] - 0.6) < 0.15)
    set_phi(model, np.where(half, 0.0, 1.0))
    assert tracker.update(1.0) == []
    assert tracker.tip() == pytest.approx(model.case.geometry.precrack_length)


def test_front_events_keep_only_advances():
    events = [
        {"t": 0.0, "x": 5.0},
        {"t": 1.0, "x": 3.0},
        {"t": 2.0, "x": 8.0},
        {"t": 3.0, "x": 7.0},
        {"t": 4.0, "x": 9.0},
    ]
    assert [e["x"] for e in front_events(events)] == [5.0, 8.0, 9.0]
