"""How the DN gel's 1st network yields ahead of a running crack: cell by cell or as a zone.

    .venv/bin/python benchmarks/dn_process_zone.py CASE CHECKPOINT[,CHECKPOINT...] \
        [--set KEY=VALUE ...] [--out FILE.json]

CHECKPOINT: a level's checkpoint.h5 of a time-stepping run of CASE with the same --set
options (a run interrupted with Ctrl-C keeps it; output.checkpoint_interval sets how often
it is written). For each checkpoint, on four lines of band cells (y = 1.5-4.5 r) from
1 r to 25 r ahead of the tip, in the current I1 - 3 of each cell:
- islands: cells below half of the smaller of their two neighbours along the line while
  both neighbours are past 0.3 (an unloaded cell between two yielded ones);
- variation: the total variation along the lines over their net drop (1 for a strain that
  falls monotonically away from the tip, more for one that zigzags from cell to cell).
And behind the tip, in the history (the damage left in the wake, x from the pre-crack
+ 5 r to the tip - 5 r): the share of the cells below the damaged zone's height (per 1 r
of x) that are intact (dmg > 0.99) and partly damaged.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np
from mpi4py import MPI

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx, where present)
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.io import checkpoint
from softfoam_app.models.dn_gel import DNGelModel

LINES = (1.5, 2.5, 3.5, 4.5)
AHEAD = (1.0, 25.0)
YIELDED = 0.3


def ahead_of_tip(excess, mid, tip) -> dict:
    islands, variation, drop = 0, 0.0, 0.0
    for y0 in LINES:
        on = (np.abs(mid[:, 1] - y0) < 0.5) & (mid[:, 0] > tip + AHEAD[0])
        on &= mid[:, 0] < tip + AHEAD[1]
        e = excess[on][np.argsort(mid[on, 0])]
        if e.size < 3:
            continue
        neighbours = np.minimum(e[:-2], e[2:])
        islands += int(np.sum((e[1:-1] < 0.5 * neighbours) & (neighbours > YIELDED)))
        variation += float(np.sum(np.abs(np.diff(e))))
        drop += float(abs(e[0] - e[-1]))
    return {"islands": islands, "variation_over_drop": variation / drop if drop else None}


def wake(damage, mid, x_from, x_to) -> dict:
    inside = (mid[:, 0] > x_from) & (mid[:, 0] < x_to)
    bins = np.floor(mid[inside, 0]).astype(int)
    y, d = np.abs(mid[inside, 1]), damage[inside]
    damaged = d < 0.99
    below = intact = partial = 0
    for b in np.unique(bins):
        k = bins == b
        if not damaged[k].any():
            continue
        under = k & (y < y[k & damaged].max())
        below += int(under.sum())
        intact += int((under & ~damaged).sum())
        partial += int((under & (d > 0.05) & (d < 0.95)).sum())
    if not below:
        return {"cells": 0}
    return {"cells": below, "intact_share": intact / below, "partial_share": partial / below}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case")
    parser.add_argument("checkpoints")
    parser.add_argument("--set", action="append", default=[], dest="overrides")
    parser.add_argument("--out")
    args = parser.parse_args()
    case = load_case(args.case, args.overrides)
    if case.material.kind != "dn_gel":
        print(f"{args.case}: a dn_gel case is needed, not {case.material.kind}")
        return 2
    model = DNGelModel(build_domain(case, MPI.COMM_WORLD), case)
    excess = model.xi.copy()
    n = model.cell_midpoints.shape[0]
    mid = model.cell_midpoints
    rows = []
    for path in args.checkpoints.split(","):
        state = checkpoint.read_state(path)
        checkpoint.load(path, {"w": model.w, "xi": model.xi}, MPI.COMM_WORLD)
        excess.interpolate(model._invariant_excess)
        tip = float(state["history"]["tip"][-1])
        damage = case.material.damage(model.xi.x.array[:n])
        row = {
            "checkpoint": path,
            "t": float(state["history"]["t"][-1]),
            "tip": tip,
            "ahead": ahead_of_tip(excess.x.array[:n], mid, tip),
            "wake": wake(damage, mid, case.geometry.precrack_length + 5.0, tip - 5.0),
        }
        rows.append(row)
        a, w = row["ahead"], row["wake"]
        print(
            f"{path}: t {row['t']:.1f}, tip {tip:.1f}: ahead {a['islands']} islands, "
            f"variation/drop {a['variation_over_drop'] or float('nan'):.2f}; wake "
            f"{w['cells']} cells, intact {w.get('intact_share', float('nan')):.1%}, "
            f"partly damaged {w.get('partial_share', float('nan')):.1%}"
        )
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"case": args.case, "overrides": args.overrides, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
