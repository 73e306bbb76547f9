"""The mesh study of a steady-state case (`softfoam converge CASE` with a steady section):
G(v) at the same speeds on three band sizes, extrapolated to h -> 0 at each speed, then
to v -> 0, set against the strip's own v -> 0 value.

At every speed G(v, h) is extrapolated by Richardson (measure.crack.richardson: the
observed order, and the distance of the finest size from the limit). The limit curve's
v -> 0 value comes from the straight line through its two slowest points. A second
estimate redoes the h -> 0 step with the order fixed at 2 (the order of the P1 profile
energy); the error estimate is the larger of that spread and the finest size's distance.
Both are set against the model's own v -> 0 answer on the strip (`strip_limit`,
closed_form.slow_crack_limit: the wake column of the strip's height), which lies below
the 1D profile's 2.0268 by what the finite opening leaves unbroken on the crack line.

`nested=H0` meshes once at band size H0 and splits every band cell into four, once and
twice (geometry.refine.refine_band), so the three sizes differ by h alone; with
`mesh.line_grading` each refined mesh is graded as a run at that size would be.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app import log
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.grading import grade_towards_line
from softfoam_app.geometry.refine import refine_band
from softfoam_app.io import results
from softfoam_app.materials.closed_form import bulk_fracture_energy
from softfoam_app.measure.crack import richardson
from softfoam_app.steady import solve_points, strip_limit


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


def steady_study(
    case_file: str,
    overrides: list[str],
    sizes: list[float] | None = None,
    nested: float | None = None,
    speeds: list[float] | None = None,
    comm: MPI.Comm = MPI.COMM_WORLD,
) -> dict:
    """Run the three sizes (`sizes`, each meshed afresh, or `nested` from one mesh) at the
    case's steady speeds (or `speeds`) and extrapolate; returns the study's result."""
    t0 = time.perf_counter()
    base = load_case(case_file, overrides)
    speeds = speeds or list(base.steady.speeds or [])
    # the strip's own v -> 0 value first (a second), so a failure shows before the runs
    column = strip_limit(base)
    strip = column.get("gamma_0")
    if strip is None:
        log.warn(f"steady study: no wake column for this strip: {column['error']}")
    if nested:
        sizes = [nested / 2**k for k in range(3)]
    runs, domain = [], None  # a nested study's mesh, refined from size to size
    for k, h in enumerate(sizes):
        case = load_case(
            case_file, [*overrides, f"mesh.size_band={h}", f"steady.speeds={json.dumps(speeds)}"]
        )
        t = time.perf_counter()
        if nested:  # the first size's mesh, then the previous size's split once more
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
        if nested:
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
        ex = richardson(sizes, values)
        limit.append(ex["value"])
        orders.append(ex["order"])
        limit2.append(fixed_order(sizes, values))
        limit12.append(orders_1_and_2(sizes, values))
    finest = runs[-1]["G"]
    gamma = to_zero_speed(speeds, limit)
    gamma2 = to_zero_speed(speeds, limit2)
    gamma12 = to_zero_speed(speeds, limit12)
    distance = abs(to_zero_speed(speeds, finest) - gamma)
    estimate = max(abs(gamma - gamma2), distance)
    analytic = results_analytic(base)
    return {
        "case": str(case_file),
        "overrides": overrides,
        "ranks": comm.size,
        "sizes": sizes,
        "nested": bool(nested),
        "speeds": speeds,
        "runs": runs,
        "limit_G": limit,
        "observed_orders": orders,
        "limit_G_order_2": limit2,
        "gamma_0": gamma,
        "gamma_0_error": gamma / analytic - 1,
        "gamma_0_order_2": gamma2,
        "limit_G_orders_1_2": limit12,
        "gamma_0_orders_1_2": gamma12,
        "error_estimate_order_spread": abs(gamma - gamma2),
        "error_estimate_distance": distance,
        "analytic": analytic,
        # the larger of the two estimates; whether it brackets the strip's own value
        "error_estimate": estimate,
        "strip_limit": column,
        "gamma_0_error_strip": gamma / strip - 1 if strip else None,
        "bracketed": abs(gamma - strip) <= estimate if strip else None,
        "seconds": time.perf_counter() - t0,
    }


def results_analytic(case) -> float:
    """The 1D profile's Gamma, 2 sqrt(2 kappa Wc) int sqrt(1 - g) dphi (2.0268 r Wc)."""
    mat = case.material
    return bulk_fracture_energy(mat.fracture_energy_density, mat.kappa)


def summary_line(result: dict) -> str:
    strip = (result.get("strip_limit") or {}).get("gamma_0")
    against = f"{result['gamma_0'] / strip - 1:+.2%} against the strip's limit {strip:.4f}, "
    return (
        f"Gamma_0 = {result['gamma_0']:.4f} +- {result['error_estimate']:.4f} ("
        + (against if strip else "")
        + f"{result['gamma_0_error']:+.2%} against {result['analytic']:.4f}); "
        f"order-2 limit {result['gamma_0_order_2']:.4f}; "
        f"orders 1+2 {result['gamma_0_orders_1_2']:.4f}; "
        f"finest-size distance {result['error_estimate_distance']:.4f}; "
        f"orders {', '.join(f'{q:.2f}' for q in result['observed_orders'] if q)}; "
        f"{result['seconds']:.0f} s on {result['ranks']} rank(s)"
    )


def write(result: dict, out: Path, comm: MPI.Comm = MPI.COMM_WORLD) -> None:
    """The result as JSON and its figure (PNG, the same name) from rank 0."""
    if comm.rank == 0:
        out.parent.mkdir(parents=True, exist_ok=True)
    results.write_json_atomic(out, result, comm)
    if comm.rank == 0:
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
        a.axhline(
            result["analytic"], color="gray", lw=0.8, label=f"{result['analytic']:.4f} (1D profile)"
        )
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
    plt.close(fig)
