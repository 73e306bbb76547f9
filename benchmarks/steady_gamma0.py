"""Gamma_0 of the bulk strip from steady states: G(v) at the same speeds on three band
sizes, extrapolated to h -> 0 at each speed, then to v -> 0.

    mpiexec -n 2 .venv/bin/python benchmarks/steady_gamma0.py cases/bulk_steady.yaml \
        --sizes 0.25 0.1767767 0.125 --speeds 1.0 0.3 0.1 0.03 0.01 \
        --out docs/results/steady_state/2026-12-22_a47b7f2/gamma0_default.json

At every speed G(v, h) is extrapolated by Richardson (measure.richardson: the observed
order, and the distance of the finest size from the limit as its error estimate). The
limit curve's v -> 0 value comes from the straight line through its two slowest points.
A second estimate redoes the h -> 0 step with the order fixed at 2 (the order of the P1
profile energy, MODEL.md); the spread between the two is reported beside the
distance-based estimate. Both are set against the model's own v -> 0 answer on the
strip (`strip_limit`, closed_form.slow_crack_limit: the wake column of the strip's
height), which lies below the 1D profile's 2.0268 by what the finite opening leaves
unbroken on the crack line (-1.4 % at H = 20 r). The figure (next to the JSON) shows
G(v) at each size and the limit.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from mpi4py import MPI

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app import log
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.grading import grade_towards_line
from softfoam_app.geometry.refine import refine_band
from softfoam_app.measure.crack import richardson
from softfoam_app.steady import solve_points, strip_limit

GAMMA_BULK = 2.0268


def fixed_order(sizes, values, order=2.0) -> float:
    h = sorted(sizes, reverse=True)
    f = [values[sizes.index(s)] for s in h]
    ratio = h[1] / h[2]
    return f[2] - (f[1] - f[2]) / (ratio**order - 1)


def orders_1_and_2(sizes, values) -> float:
    """G0 of G0 + a h + b h^2 through the three sizes: a term in h beside the profile's h^2
    (the measured orders of G's parts, docs/steady_state.md, lie between the two)."""
    h = np.asarray(sizes, float)
    coefficients = np.linalg.solve(np.stack([np.ones(3), h, h**2], axis=1), values)
    return float(coefficients[0])


def to_zero_speed(speeds, values) -> float:
    """The straight line through the two slowest points, at v = 0."""
    (v0, g0), (v1, g1) = sorted(zip(speeds, values))[:2]
    return g0 - v0 * (g1 - g0) / (v1 - v0)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("--sizes", type=float, nargs=3, default=[0.25, 0.1767767, 0.125])
    p.add_argument(
        "--nested",
        type=float,
        metavar="H0",
        help="instead of --sizes: one mesh at band size H0, its band refined once and twice "
        "(H0, H0/2, H0/4; geometry.refine.refine_band), so the sizes differ by h alone",
    )
    p.add_argument("--speeds", type=float, nargs="+", default=[1.0, 0.3, 0.1, 0.03, 0.01])
    p.add_argument(
        "--out", default="docs/results/steady_state/2026-12-22_a47b7f2/gamma0_default.json"
    )
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a case key (as softfoam run --set)",
    )
    args = p.parse_args()
    comm = MPI.COMM_WORLD
    t0 = time.perf_counter()
    # the strip's own v -> 0 value first (a second), so a failure shows before the runs
    column = strip_limit(load_case(args.case, args.overrides))
    strip = column.get("gamma_0")
    if strip is None:
        log.warning(f"steady_gamma0: no wake column for this strip: {column['error']}")
    runs = []
    domain = None  # a --nested study's mesh, refined from size to size
    if args.nested:
        args.sizes = [args.nested / 2**k for k in range(3)]
    for k, h in enumerate(args.sizes):
        case = load_case(
            args.case,
            [*args.overrides, f"mesh.size_band={h}", f"steady.speeds={json.dumps(args.speeds)}"],
        )
        t = time.perf_counter()
        if args.nested:  # the first size's mesh, then the previous size's split once more
            band = case.mesh.band_half_height
            if k == 0:  # the ungraded mesh: each size is refined from it, then graded
                plain = case.mesh.model_copy(update={"line_grading": 1})
                domain = build_domain(case.model_copy(update={"mesh": plain}), comm)
            else:
                domain = refine_band(domain, band, 1)
            # graded as a run at this size would be; restored before the next split
            ungraded = domain.mesh.geometry.x.copy()
            grade_towards_line(domain.mesh, band, case.mesh.line_grading)
        result = solve_points(case, comm, domain=domain)
        if args.nested:
            domain.mesh.geometry.x[:] = ungraded
        pts = sorted(result["points"], key=lambda q: q["v"])
        runs.append(
            {
                "size_band": h,
                "dofs": result["model"].base.num_dofs(),
                "seconds": time.perf_counter() - t,
                "v": [q["v"] for q in pts],
                "G": [q["G"] for q in pts],
                "G_balance": [q["G_balance"] for q in pts],
                "wake_crack_energy": [q["wake_crack_energy"] for q in pts],
                "wake_strain_energy": [q["wake_strain_energy"] for q in pts],
                "wake_line_phi": [q["wake_line_phi"] for q in pts],
                "newton_iterations": [q["newton_iterations"] for q in pts],
            }
        )
    speeds = runs[0]["v"]
    limit, orders, limit2, limit12 = [], [], [], []
    for k, _ in enumerate(speeds):
        values = [r["G"][k] for r in runs]
        ex = richardson(args.sizes, values)
        limit.append(ex["value"])
        orders.append(ex["order"])
        limit2.append(fixed_order(args.sizes, values))
        limit12.append(orders_1_and_2(args.sizes, values))
    finest = runs[-1]["G"]
    gamma = to_zero_speed(speeds, limit)
    gamma2 = to_zero_speed(speeds, limit2)
    gamma12 = to_zero_speed(speeds, limit12)
    distance = abs(to_zero_speed(speeds, finest) - gamma)
    result = {
        "case": args.case,
        "overrides": args.overrides,
        "ranks": comm.size,
        "sizes": args.sizes,
        "nested": bool(args.nested),
        "speeds": speeds,
        "runs": runs,
        "limit_G": limit,
        "observed_orders": orders,
        "limit_G_order_2": limit2,
        "gamma_0": gamma,
        "gamma_0_error": gamma / GAMMA_BULK - 1,
        "gamma_0_order_2": gamma2,
        "limit_G_orders_1_2": limit12,
        "gamma_0_orders_1_2": gamma12,
        "error_estimate_order_spread": abs(gamma - gamma2),
        "error_estimate_distance": distance,
        "analytic": GAMMA_BULK,
        # the larger of the two estimates; whether it brackets the strip's own value
        "error_estimate": max(abs(gamma - gamma2), distance),
        "strip_limit": column,
        "gamma_0_error_strip": gamma / strip - 1 if strip else None,
        "bracketed": abs(gamma - strip) <= max(abs(gamma - gamma2), distance) if strip else None,
        "seconds": time.perf_counter() - t0,
    }
    log.info(
        f"Gamma_0 = {gamma:.4f} +- {result['error_estimate']:.4f} ("
        + (f"{gamma / strip - 1:+.2%} against the strip's limit {strip:.4f}, " if strip else "")
        + f"{result['gamma_0_error']:+.2%} against {GAMMA_BULK}); "
        f"order-2 limit {gamma2:.4f}; orders 1+2 {gamma12:.4f}; "
        f"finest-size distance {distance:.4f}; "
        f"orders {', '.join(f'{q:.2f}' for q in orders if q)}; "
        f"{result['seconds']:.0f} s on {comm.size} rank(s)"
    )
    if comm.rank == 0:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(result, indent=2) + "\n")
        figure(result, out.with_suffix(".png"))


def figure(result, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for run in result["runs"]:
        for a in (ax, bx):
            a.plot(run["v"], run["G"], "o-", label=f"h = {run['size_band']:.3g} r")
    for a in (ax, bx):
        a.plot(result["speeds"], result["limit_G"], "k^--", label="h -> 0 (Richardson)")
        a.axhline(result["analytic"], color="gray", lw=0.8, label="2.0268 (1D profile)")
        if result.get("strip_limit", {}).get("gamma_0"):
            a.axhline(
                result["strip_limit"]["gamma_0"],
                color="gray",
                ls=":",
                lw=0.8,
                label=f"{result['strip_limit']['gamma_0']:.4f} (the strip's wake column)",
            )
        a.set_xlabel("v / (r m Wc)")
        a.set_ylabel("G / (r Wc)")
    bx.set_xscale("log")
    ax.set_title("steady G(v), bulk strip")
    bx.set_title("the same, log v")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
