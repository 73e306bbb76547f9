"""The uncracked structure's nominal stress against stretch (the source's Fig. 2.10).

Plane-strain uniaxial tension of the intact structure, free to shrink sideways, measured
on its mirror cell (``effective.effective_energy_curve``): the nominal stress
s = dW_eff/dstretch is the top reaction over the cell width, per unit undeformed area of
the whole structure, pores included. The bulk strip uses the closed form.

The solid's own curve (``materials.closed_form.uniaxial_state``) comes along at the same
stretches, and both initial moduli are taken the same way, by a second-order one-sided
difference at stretch 1 (the source's form of Ws0 leaves a small prestress of order
mu^2/K at stretch 1, which a difference removes). For this incompressible neo-Hookean
solid in plane strain that modulus is 4 mu (E/(1 - nu^2) with E = 3 mu, nu = 1/2); with
K/mu = 1000 the closed form gives 3.99 mu.

``peak_driving_energy`` follows the same mirror cell and reports the largest damage
driving energy Ws0 - p (det F - 1) in it (the bracket of dW/dphi, docs/theory/foam.md): where it
passes Wc the intact structure starts to break everywhere, not only at a crack tip, which
bounds the useful hold levels of a fracture case.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app.case.schema import Case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.io import results
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.measure.effective import MAX_STEP, effective_energies_at, mirror_rectangle

# Stretch steps of the one-sided difference for the initial modulus.
MODULUS_STEP = 1e-3
# The converged cell a structure's curve is compared with: Taylor-Hood (P2P1) walls at
# this many elements across a wall, or twice the case's if that is more. Against P2P1 at 6
# across it is within 0.5 % in the initial modulus and 0.2 % in W_eff on the honeycombs
# of docs/theory/reduced_strip.md ("The walls' discretisation").
REFERENCE_ELEMENTS = "P2P1"
REFERENCE_ACROSS = 3.0


def reference_case(case: Case) -> Case:
    """The case with its mirror cell meshed and solved as the converged reference."""
    across = max(REFERENCE_ACROSS, 2 * case.mesh.elements_across_far)
    mesh = case.mesh.model_copy(update={"elements_across": across, "elements_across_far": across})
    solver = case.solver.model_copy(
        update={"elements": REFERENCE_ELEMENTS, "pressure_stabilisation": 0.0}
    )
    return case.model_copy(update={"mesh": mesh, "solver": solver})


def _relative(values, reference) -> list[float | None]:
    """(values - reference) / |reference|, None where the reference is 0 (stretch 1)."""
    values, reference = np.asarray(values, float), np.asarray(reference, float)
    nonzero = np.abs(reference) > 1e-12 * np.abs(reference).max()
    return [float((v - r) / abs(r)) if ok else None for v, r, ok in zip(values, reference, nonzero)]


def one_sided_slope(values, step: float) -> float:
    """d/dstretch at the first of three equally spaced values (second order)."""
    v0, v1, v2 = values
    return (-3 * v0 + 4 * v1 - v2) / (2 * step)


def stress_stretch(
    case: Case,
    stretches,
    comm: MPI.Comm = MPI.COMM_WORLD,
    reference: bool = False,
    partial: bool = False,
) -> dict:
    """Nominal stress, W_eff and lateral stretch of the uncracked structure at the stretches.

    Returns lists sorted by stretch (with 1, 1 + h, 1 + 2h added for the initial modulus,
    h = MODULUS_STEP), the tangent modulus ds/dstretch (finite differences on the points
    given), the solid's nominal stress at the same stretches, both initial moduli and
    their ratio, and the mesh and solver statistics of the mirror cell. With reference
    (a mirror cell only), also "convergence": the same curve on the converged cell of
    reference_case and the relative distance of the case's from it at every stretch.
    """
    mat = case.material
    mu, K = mat.shear_modulus, mat.bulk_modulus
    h = MODULUS_STEP
    start = [1.0, 1.0 + h, 1.0 + 2 * h]
    targets = sorted({float(s) for s in stretches} | set(start))
    curve = effective_energies_at(case, targets, comm, partial)
    method = curve["method"]
    mesh_info = None
    if method == "mirror cell":
        mesh_info = {key: curve[key] for key in ("cells", "cell_size")}
        mesh_info = {"file": curve["mesh"], **mesh_info}
    stretch = np.asarray(curve["stretch"])
    stress = np.asarray(curve["nominal_stress"])
    solid = np.array([uniaxial_state(s, mu, K)["nominal_stress"] for s in stretch])
    index = {s: k for k, s in enumerate(curve["stretch"])}
    first = [index[s] for s in start]
    modulus = one_sided_slope(stress[first], h)
    solid_modulus = one_sided_slope(solid[first], h)
    out = {
        "method": method,
        "kind": case.geometry.kind,
        "stretch": stretch.tolist(),
        "nominal_stress": stress.tolist(),
        "W_eff": list(curve["W_eff"]),
        "lateral_stretch": list(curve["lateral_stretch"]),
        "tangent_modulus": np.gradient(stress, stretch).tolist(),
        "solid_nominal_stress": solid.tolist(),
        "initial_modulus": float(modulus),
        "solid_initial_modulus": float(solid_modulus),
        "modulus_ratio": float(modulus / solid_modulus),
        "shear_modulus": mu,
        "bulk_modulus": K,
    }
    if mesh_info:
        out["mesh"] = mesh_info
    if "statistics" in curve:
        out["statistics"] = curve["statistics"]
    if "failure" in curve:
        out["failure"] = curve["failure"]
    if method != "mirror cell":
        out["convergence"] = {"method": method, "exact": method == "closed form"}
    elif reference:
        ref_case = reference_case(case)
        # the finer cell may not reach every stretch: compared as far as it goes
        ref = stress_stretch(ref_case, stretches, comm, partial=True)
        n = len(ref["stretch"])
        stress = stress[:n]
        out["convergence"] = {
            "reference": {
                "elements": ref_case.solver.elements,
                "elements_across": ref_case.mesh.elements_across_far,
                "cells": ref["mesh"]["cells"],
            },
            "reference_nominal_stress": ref["nominal_stress"],
            "reference_W_eff": ref["W_eff"],
            "reference_initial_modulus": ref["initial_modulus"],
            # at stretch 1 (None) the stress is the prestress of the source's energy
            "nominal_stress_error": _relative(stress[1:], ref["nominal_stress"][1:]),
            # W_eff(1) is that prestress's energy, not 0: W_eff is measured from it
            "W_eff_error": _relative(
                np.asarray(out["W_eff"][:n]) - out["W_eff"][0],
                np.asarray(ref["W_eff"]) - ref["W_eff"][0],
            ),
            "initial_modulus_error": float(modulus / ref["initial_modulus"] - 1),
            "reference_reached": ref["stretch"][-1],
        }
        if "failure" in ref:
            out["convergence"]["reference_failure"] = ref["failure"]
        out["convergence"]["nominal_stress_error"].insert(0, None)
    return out


def peak_driving_energy(case: Case, stretches, comm: MPI.Comm = MPI.COMM_WORLD) -> dict:
    """Largest Ws0 - p (det F - 1) over the intact mirror cell at each stretch.

    Same mirror cell, boundary conditions and load continuation as
    effective.effective_energy_curve (its MirrorCell and balancer); the value is taken
    per element (DG0 interpolation). Returns stretch, peak (in units of Wc's value) and
    W_eff, sorted by stretch.
    """
    import ufl
    from dolfinx import fem

    from softfoam_app.materials import foam
    from softfoam_app.measure.effective import Balancer, MirrorCell

    mat = case.material
    cell_domain = build_domain(case, comm, part="cell")
    _, _, width, height = mirror_rectangle(case.geometry, case.mesh.cell_block)
    cell = MirrorCell(
        cell_domain.mesh,
        cell_domain.facet_tags,
        cell_domain.markers,
        mat.shear_modulus,
        mat.bulk_modulus,
        (width, height),
        case.solver.elements,
    )
    u, p = ufl.split(cell.w)
    F2 = ufl.Identity(2) + ufl.grad(u)
    drive = foam.neo_hookean(F2, mat.shear_modulus) - p * (ufl.det(F2) - 1)
    V0 = fem.functionspace(cell_domain.mesh, ("DG", 0))
    expression = fem.Expression(drive, V0.element.interpolation_points)
    values = fem.Function(V0)
    balancer = Balancer(cell, max_step=MAX_STEP)
    balancer.start()
    out = {"stretch": [], "peak": [], "W_eff": []}
    for target in sorted({float(s) for s in stretches}):
        balancer.advance_to(target)
        values.interpolate(expression)
        local = float(values.x.array.max()) if values.x.array.size else -np.inf
        out["stretch"].append(target)
        out["peak"].append(comm.allreduce(local, op=MPI.MAX) / mat.fracture_energy_density)
        out["W_eff"].append(cell.energy_density())
    return out


def onset_stretch(curve: dict) -> float | None:
    """Stretch at which the peak driving energy reaches Wc (linear interpolation)."""
    stretch, peak = np.asarray(curve["stretch"]), np.asarray(curve["peak"])
    above = np.nonzero(peak >= 1.0)[0]
    if above.size == 0:
        return None
    k = int(above[0])
    if k == 0:
        return float(stretch[0])
    return float(np.interp(1.0, peak[k - 1 : k + 1], stretch[k - 1 : k + 1]))


def write_curve(
    case: Case,
    stretches=None,
    out: str | None = None,
    comm: MPI.Comm = MPI.COMM_WORLD,
    reference: bool = True,
) -> str:
    """`softfoam curve`: the stress-stretch scene; writes curve.json and curve.png. A
    structure's curve is compared with the converged cell's (reference_case) unless
    reference is False."""

    if stretches is None:
        stretches = [round(1.0 + 0.05 * k, 4) for k in range(1, 61)]
    curve = stress_stretch(case, stretches, comm, reference=reference)
    folder = Path(out or f"results/{case.name}_curve")
    if comm.rank == 0:
        folder.mkdir(parents=True, exist_ok=True)
    results.write_json_atomic(
        folder / "curve.json",
        {"versions": results.versions(), "case": case.model_dump(mode="json"), **curve},
        comm,
    )
    if comm.rank == 0:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.6))
        ax.plot(curve["stretch"], curve["nominal_stress"], "o-", ms=3, label=case.name)
        ax.set_xlabel("stretch")
        ax.set_ylabel("nominal stress / Wc")
        ax.set_title("uncracked, plane-strain uniaxial tension")
        bx.semilogy(curve["stretch"], np.abs(curve["tangent_modulus"]), "o-", ms=3)
        bx.axhline(curve["solid_initial_modulus"], ls="--", c="k", label="solid, initial")
        bx.set_xlabel("stretch")
        bx.set_ylabel("tangent modulus / Wc")
        bx.legend()
        fig.tight_layout()
        fig.savefig(folder / "curve.png", dpi=120)
        plt.close(fig)
    lines = [
        f"{case.name}: {curve['method']}; initial modulus {curve['initial_modulus']:.4g} Wc"
        f" = {curve['modulus_ratio']:.3g} x the solid's ({curve['solid_initial_modulus']:.4g})",
    ]
    conv = curve.get("convergence", {})
    errors = conv.get("W_eff_error")
    if errors is not None:
        ref = conv["reference"]
        worst = int(np.nanargmax([abs(e) if e is not None else np.nan for e in errors]))
        lines.append(
            f"distance from a converged cell ({ref['elements']}, "
            f"{ref['elements_across']:g} elements across a wall): initial modulus "
            f"{100 * conv['initial_modulus_error']:+.1f} %, W_eff up to "
            f"{100 * errors[worst]:+.2f} % (at stretch {curve['stretch'][worst]:g})"
        )
        if "reference_failure" in conv:
            lines.append(
                f"the converged cell stops at stretch {conv['reference_reached']:g} "
                f"({conv['reference_failure']}): no comparison beyond it"
            )
    elif conv.get("exact"):
        lines.append("closed form: exact")
    header = f"{'stretch':>8} {'s/Wc':>11} {'ds/dstretch':>12}"
    lines.append(header + (f" {'W_eff vs conv.':>15}" if errors is not None else ""))
    for k, (x, y, m) in enumerate(
        zip(curve["stretch"], curve["nominal_stress"], curve["tangent_modulus"])
    ):
        row = f"{x:8.3f} {y:11.4g} {m:12.4g}"
        if errors is not None:
            error = errors[k] if k < len(errors) else None
            row += f" {100 * error:+14.2f}%" if error is not None else f" {'-':>15}"
        lines.append(row)
    lines.append(f"written: {folder / 'curve.json'}, {folder / 'curve.png'}")
    return "\n".join(lines)
