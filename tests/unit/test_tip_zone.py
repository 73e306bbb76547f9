"""benchmarks/tip_zone.py: the zone ahead of the tip where the strip is stretched beyond
its hold stretch, on fields whose zone length is known in closed form."""

import json
import math

import h5py
import numpy as np
import pytest
import yaml

from benchmarks import tip_zone

LAMBDA, PEAK, DECAY, TIP = 1.6, 1.2, 15.0, 40.0


def _field(n: int = 400, height: float = 50.0):
    """Nodes on a grid over [0, 200] x [0, height]; ahead of the tip the mean stretch below
    a node is lambda + PEAK exp(-(x - TIP)/DECAY); phi broken on the line behind the tip."""
    x, y = np.meshgrid(np.linspace(0.0, 200.0, n), np.linspace(0.0, height, 41))
    x, y = x.ravel(), y.ravel()
    s = LAMBDA + PEAK * np.exp(-np.clip(x - TIP, 0.0, None) / DECAY)
    uy = (s - 1.0) * y
    phi = np.where((y == 0) & (x <= TIP), 0.0, 1.0)
    return x, y, uy, phi


def _exact(excess: float) -> float:
    return DECAY * math.log(PEAK / (excess * LAMBDA))


def test_tip_and_zone_length_against_the_closed_form():
    x, y, uy, phi = _field()
    tip = tip_zone.tip_position(x, y, phi, 0.5)
    assert tip == pytest.approx(TIP, abs=0.5)
    c, v = tip_zone.stretch_profile(x, y, uy, 6.3, 1.0, tip, 2.0, 200.0)
    for excess in (0.05, 0.1, 0.5):
        got = tip_zone.zone_length(c, v, tip, (1 + excess) * LAMBDA)
        # bins of 2 (of a decay length 15): the linear reading lies within a bin's error
        assert got == pytest.approx(_exact(excess), abs=1.0)
    # never above the threshold, or never back below it: no length
    assert tip_zone.zone_length(c, v, tip, 10.0) is None
    assert tip_zone.zone_length(c, v + 5.0, tip, LAMBDA) is None


def test_checkpoint_reads_u_y_and_phi_by_coordinates(tmp_path):
    x, y, uy, phi = _field(n=200)
    run = tmp_path / "run"
    (run / "level_00").mkdir(parents=True)
    case = {
        "scene": "fracture",
        "geometry": {
            "kind": "honeycomb_zigzag",
            "cells_x": 12,
            "cells_y": 4,
            "precrack_cells": 2,
        },
        **{section: {} for section in ("mesh", "material", "loading", "solver", "output")},
    }
    (run / "case.resolved.yaml").write_text(yaml.safe_dump(case))
    # the checkpoint's layout (io.checkpoint): keys (field id, x, y), u_x 110, u_y 120,
    # phi 30, p 20, in an order of their own
    n = x.size
    ids = np.repeat([110.0, 120.0, 20.0, 30.0], n)
    keys = np.column_stack([ids, np.tile(x, 4), np.tile(y, 4)])
    values = np.concatenate([np.zeros(n), uy, np.zeros(n), phi])
    shuffle = np.random.default_rng(0).permutation(4 * n)
    with h5py.File(run / "level_00" / "checkpoint.h5", "w") as f:
        f.attrs["state"] = json.dumps({"t": 3.0, "stretch": LAMBDA})
        f["functions/w/keys"] = keys[shuffle]
        f["functions/w/values"] = values[shuffle]
    result = tip_zone.measure_level([run / "level_00" / "checkpoint.h5"], [0.1])
    row = result["lines"]["one row"]
    assert result["stretch"] == LAMBDA and result["frames"] == 1
    assert row["peak"] == pytest.approx(LAMBDA + PEAK, rel=0.2)
    # one cell (7.27 r) wide bins: the linear reading within about half a bin
    assert row["zones"]["0.1"]["mean"] == pytest.approx(_exact(0.1), abs=4.0)
    # a state whose tip lies outside the steady window (here 36.6-76.0 r) is not measured
    case["geometry"]["cells_x"] = 28
    (run / "case.resolved.yaml").write_text(yaml.safe_dump(case))
    assert tip_zone.measure_level([run / "level_00" / "checkpoint.h5"], [0.1])["frames"] == 0
