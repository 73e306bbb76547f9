"""A lattice strip's stored energy per unit area, in boxes away from its crack, against the
mirror cell's W_eff that sets its G = W_eff H.

    .venv/bin/python benchmarks/far_field_energy.py CASE --box X0 X1 Y0 Y1 [--box ...]
        [--set KEY=VALUE ...] --out FOLDER [--json JSON] [--figure PNG --window X0 X1 Y0 Y1]

Runs CASE (its first hold level) to the end of its loading ramp, in this process, and
there, in each box (lengths in r; give whole periods of the lattice, so that where a box
starts does not matter), integrates the strain energy and measures the box's mean
stretches: s, vertical, from the mean u_y over thin strips along its top and bottom edges,
and t, lateral, from the mean u_x along its left and right edges. The mirror cell's W_eff
at s is W_eff(hold) + P(hold) (s - hold) (P its nominal stress, both from the run's own
mirror-cell solve). A box lies wholly in the lattice or, in a reduced strip
(`geometry.resolved_rows`), wholly in its continuum, whose energy is its fitted law's; a box
across the band's edge is refused. Prints a line a box and writes the JSON. With
--figure, draws the deformed solid whose undeformed points lie in the window (serial runs).

If the strip stores less than W_eff(s), its walls are softer than the mirror cell's (for
example meshed differently: docs/theory/reduced_strip.md, "The armchair's far field").
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

BOX_EDGE_STRIP = 0.6  # half-width (r) of the strips whose mean displacement gives a box's edge


def region(box, edge: float | None) -> str:
    """Where a box (x0, x1, y0, y1) lies: "lattice" or "continuum" (beyond a reduced
    strip's band edge |y| = edge; None: every row resolved). SystemExit across the edge."""
    _, _, y0, y1 = box
    far = max(abs(y0), abs(y1))
    near = min(abs(y0), abs(y1)) if y0 * y1 > 0 else 0.0
    if edge is None or far <= edge:
        return "lattice"
    if near >= edge:
        return "continuum"
    raise SystemExit(f"box {list(box)} crosses the band's edge |y| = {edge:.4g}: split it there")


def _measure(model, law, boxes, edge) -> list[dict]:
    """Each box's energy per unit area and mean stretches (s, t) in the model's state."""
    import ufl
    from dolfinx import fem
    from mpi4py import MPI

    from softfoam_app.geometry.lattice_layout import CONTINUUM_TAG, SOLID_TAG

    msh = model.mesh
    u = ufl.split(model.w)[model.fields["u"]]
    X = ufl.SpatialCoordinate(msh)

    def total(form) -> float:
        return msh.comm.allreduce(fem.assemble_scalar(fem.form(form)), op=MPI.SUM)

    def inside(x0, x1, y0, y1):
        return ufl.conditional(
            ufl.And(
                ufl.And(ufl.ge(X[0], x0), ufl.le(X[0], x1)),
                ufl.And(ufl.ge(X[1], y0), ufl.le(X[1], y1)),
            ),
            1.0,
            0.0,
        )

    if law is None:
        solid, continuum = ufl.dx, None
    else:
        dx = ufl.Measure("dx", domain=msh, subdomain_data=model.domain.cell_tags)
        solid = dx(SOLID_TAG)
        continuum = dx(CONTINUUM_TAG, metadata={"quadrature_degree": 1})
    rows = []
    for x0, x1, y0, y1 in boxes:
        in_continuum = region((x0, x1, y0, y1), edge) == "continuum"
        measure = continuum if in_continuum else solid
        box = inside(x0, x1, y0, y1)
        area = (x1 - x0) * (y1 - y0)
        if in_continuum:
            F2 = ufl.Identity(2) + ufl.grad(u)
            density = total(law.density(F2, model.lateral_weight) * box * measure) / total(
                box * measure
            )
        else:
            density = total(model.strain_density * box * measure) / area

        def mean(component, a0, a1, b0, b1):
            strip = inside(a0, a1, b0, b1)
            return total(u[component] * strip * measure) / total(strip * measure)

        d = BOX_EDGE_STRIP
        s = 1 + (mean(1, x0, x1, y1 - d, y1 + d) - mean(1, x0, x1, y0 - d, y0 + d)) / (y1 - y0)
        t = 1 + (mean(0, x1 - d, x1 + d, y0, y1) - mean(0, x0 - d, x0 + d, y0, y1)) / (x1 - x0)
        # the box's mean shears: F12 from u_x along its top and bottom, F21 from u_y
        # along its sides (zero in a strip that deforms as the mirror cell does)
        F12 = (mean(0, x0, x1, y1 - d, y1 + d) - mean(0, x0, x1, y0 - d, y0 + d)) / (y1 - y0)
        F21 = (mean(1, x1 - d, x1 + d, y0, y1) - mean(1, x0 - d, x0 + d, y0, y1)) / (x1 - x0)
        rows.append(
            {
                "box": [x0, x1, y0, y1],
                "in": "continuum" if in_continuum else "lattice",
                "density": density,
                "s": s,
                "t": t,
                "F12": F12,
                "F21": F21,
            }
        )
    return rows


def _draw(model, window, path: Path) -> None:
    """The deformed solid of the cells whose undeformed vertices all lie in window."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from dolfinx import fem
    from matplotlib.tri import Triangulation

    msh = model.mesh
    if msh.comm.size > 1:
        raise SystemExit("--figure needs a serial run")
    V = fem.functionspace(msh, ("Lagrange", 1, (2,)))
    u = fem.Function(V)
    u.interpolate(model.w.sub(model.fields["u"]).collapse())
    X = msh.geometry.x[:, :2]
    cells = msh.geometry.dofmap
    x0, x1, y0, y1 = window
    inside = (X[:, 0] >= x0) & (X[:, 0] <= x1) & (X[:, 1] >= y0) & (X[:, 1] <= y1)
    keep = cells[inside[cells].all(axis=1)]
    disp = np.empty_like(X)  # P1 dofs and the P1 geometry's nodes, cell by cell
    disp[cells.reshape(-1)] = u.x.array.reshape(-1, 2)[V.dofmap.list.reshape(-1)]
    x = X + disp
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.tripcolor(
        Triangulation(x[:, 0], x[:, 1], keep), np.ones(len(keep)), cmap="Greys", vmin=0, vmax=1.6
    )
    used = x[np.unique(keep)]
    ax.set_xlim(used[:, 0].min(), used[:, 0].max())
    ax.set_ylim(used[:, 1].min(), used[:, 1].max())
    ax.set_aspect("equal")
    ax.set_xlabel("x (r), deformed")
    ax.set_ylabel("y (r), deformed")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case")
    parser.add_argument("--box", nargs=4, type=float, action="append", required=True)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", required=True, help="the run's results folder")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--figure", type=Path, help="PNG of the deformed solid in --window")
    parser.add_argument("--window", nargs=4, type=float, default=None)
    args = parser.parse_args(argv)
    from softfoam_app import runner  # (the package imports dolfinx_solver first, where present)
    from softfoam_app.cli import main as softfoam
    from softfoam_app.geometry.lattice_layout import band_height
    from softfoam_app.solve import integrator

    captured: dict = {}
    make_model = runner.make_model

    def keep_law(domain, case, law):
        captured["law"], captured["case"] = law, case
        return make_model(domain, case, law)

    advance = integrator.TimeIntegrator.advance

    def advance_and_measure(self, t, stretch, t_stop):
        out = advance(self, t, stretch, t_stop)
        case = captured["case"]
        if "rows" not in captured and out[0] >= case.loading.ramp_time * (1 - 1e-12):
            geo = case.geometry
            edge = (
                band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
                if captured["law"] is not None
                else None
            )
            captured["rows"] = _measure(self.model, captured["law"], args.box, edge)
            if args.figure:
                _draw(self.model, args.window or args.box[0], args.figure)
            captured["stretch"] = stretch
        return out

    runner.make_model = keep_law
    integrator.TimeIntegrator.advance = advance_and_measure
    overrides = [item for pair in (("--set", s) for s in args.set) for item in pair]
    ramp_end = ["--set", "loading.max_time=1.02", "--set", "loading.ramp_time=1.0"]
    softfoam(["run", args.case, *overrides, *ramp_end, "--out", args.out])
    summary = json.loads((Path(args.out) / "summary.json").read_text())
    effective = summary["effective_energy"]
    hold, W, P = (effective[k][0] for k in ("stretch", "W_eff", "nominal_stress"))
    for row in captured.get("rows", []):
        row["W_eff_at_s"] = W + P * (row["s"] - hold)
        row["against_W_eff"] = row["density"] / row["W_eff_at_s"] - 1
        print(
            "box x {:.4g}-{:.4g}, y {:.4g}-{:.4g} ({}): W {:.6g} at s = {:.4f}, t = {:.4f}, "
            "F12 = {:+.4f}, F21 = {:+.4f}; mirror cell {:.6g} ({:+.2%})".format(
                *row["box"],
                row["in"],
                row["density"],
                row["s"],
                row["t"],
                row["F12"],
                row["F21"],
                row["W_eff_at_s"],
                row["against_W_eff"],
            )
        )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        result = {
            "case": args.case,
            "set": args.set,
            "dofs": summary["mesh"]["dofs"],
            "hold_stretch": hold,
            "mirror_cell": {"W_eff": W, "nominal_stress": P, "mesh": effective.get("mesh")},
            "lateral_stretch_free": effective.get("lateral_stretch", [None])[0],
            "boxes": captured.get("rows", []),
        }
        args.json.write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
