"""A DN-gel strip in plane-strain tension nucleates and propagates a neck (docs/theory/dn_gel.md).

The homogeneous loading curve of the DN law has a descending branch after its peak (the
1st network breaking), so a perfect strip has no unique answer beyond the peak: a real one
localises. Here a strip of width W and length L (y along the load, plane strain, intact
2nd network: no phase field) is stretched at a constant rate by its ends, which slide
freely sideways (u_y = 0 at y = 0, u_y = (lambda - 1) L at y = L, u_x = 0 at one corner).
Only the scatter of the moduli (material.scatter, seeded) makes one cross-section weaker
than the others; the neck starts there.

Discretisation: (u, p) Taylor-Hood P2-P1, exactly incompressible (the pressure term of
(5.10) at phi = 0, -p (J - 1)); the 1st network's stress g dmg(max(xi_n, I1 - 3)) dW1st/dF
with the history xi_n per cell (DG0, raised after each accepted step only), the viscous
stress (eta/2) Grad(du/dt), backward Euler in time, Newton (SNES, MUMPS) with adaptive
steps. The nominal stress is the top edge's reaction force over W.

What it reports against the law alone (materials.dn_gel.strip_loading, the same plane-strain
uniaxial path): the homogeneous curve up to the peak (the strip follows it until it
localises), the peak, and the stress at which a neck front propagates steadily. For a
front that every material point crosses once on the loading path, the work balance per
unit advance gives the equal-area rule on the loading curve s(l):
    s_p (l_b - l_a) = int_{l_a}^{l_b} s dl,   s(l_a) = s(l_b) = s_p,
l_a on the intact rising branch, l_b on the re-stiffening one (the damaged 2nd network);
the strip's plateau is compared with s_p, and the transformed part of the strip (the
cells whose 1st network has lost more than half) grows along the plateau as the front
moves: that is the propagation.

The mesh lives on rank 0 alone (a few thousand dofs): scenes run there.
"""

from __future__ import annotations

import csv
import time
from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app import log
from softfoam_app.case.material import DNGel
from softfoam_app.case.scenes.neck import CASE
from softfoam_app.io import figures
from softfoam_app.materials import dn_gel as law
from softfoam_app.materials.dn_gel import strip_loading
from softfoam_app.materials.scatter import scatter_factor

# A cell counts as transformed once dmg(xi) is below this (its 1st network mostly gone).
TRANSFORMED = 0.5


# ------------------------------------------------------------------ the law alone (numpy)
def _branches(stretch: np.ndarray, stress: np.ndarray) -> tuple[int, int, int] | None:
    """Indices of a loading curve's first peak, of its trough after it, and of where it
    climbs back over the peak; None without a descending branch or without the climb."""
    falling = np.flatnonzero(np.diff(stress) < 0)
    if falling.size == 0:
        return None
    peak = int(falling[0])
    back = np.flatnonzero(stress[peak + 1 :] > stress[peak])
    if back.size == 0:
        return None
    end = peak + 1 + int(back[0])
    return peak, peak + int(np.argmin(stress[peak:end])), end


def branch_stretches(stretch, stress, s: float, branches=None) -> tuple[float, float]:
    """l_a and l_b at which the rising and the re-stiffening branch carry the stress s
    (branches: _branches(stretch, stress), where the caller has it already)."""
    peak, trough, end = branches or _branches(stretch, stress)
    return (
        float(np.interp(s, stress[: peak + 1], stretch[: peak + 1])),
        float(np.interp(s, stress[trough : end + 1], stretch[trough : end + 1])),
    )


def equal_area_stress(stretch: np.ndarray, stress: np.ndarray) -> dict | None:
    """The propagation stress s_p of the equal-area rule on a loading curve that rises,
    falls and rises again past its peak: s_p (l_b - l_a) = int_{l_a}^{l_b} s dl. None
    when the curve has no descending branch or never climbs back over its peak."""
    from scipy.optimize import brentq

    found = _branches(stretch, stress)
    if found is None:
        return None
    peak, trough, _ = found

    def excess(s):  # int (s(l) - s) dl over [l_a, l_b]: falls with s
        a, b = branch_stretches(stretch, stress, s, found)
        inside = (stretch > a) & (stretch < b)
        x = np.concatenate([[a], stretch[inside], [b]])
        y = np.concatenate([[s], stress[inside], [s]])
        return float(np.trapezoid(y - s, x))

    s_p = brentq(excess, stress[trough], stress[peak], xtol=1e-12)
    a, b = branch_stretches(stretch, stress, s_p, found)
    return {
        "stress": float(s_p),
        "stretch_intact": a,
        "stretch_transformed": b,
        "peak_stress": float(stress[peak]),
        "peak_stretch": float(stretch[peak]),
        "trough_stress": float(stress[trough]),
        "trough_stretch": float(stretch[trough]),
    }


# ------------------------------------------------------------------ the strip (dolfinx)
class NeckStrip:
    def __init__(self, case: CASE):
        import basix.ufl
        import ufl
        from dolfinx import fem, mesh

        from softfoam_app.models.dn_gel import first_network_stress, reference_correction

        self.case = case
        geo, mat = case.geometry, case.material
        nx = max(2, round(geo.width / geo.cell_size))
        ny = max(2, round(geo.length / geo.cell_size))
        msh = mesh.create_rectangle(
            MPI.COMM_SELF,
            [[0.0, 0.0], [geo.width, geo.length]],
            [nx, ny],
            mesh.CellType.triangle,
            diagonal=mesh.DiagonalType.crossed,
        )
        self.mesh = msh
        cell = msh.basix_cell()
        self.W = fem.functionspace(
            msh,
            basix.ufl.mixed_element(
                [
                    basix.ufl.element("Lagrange", cell, 2, shape=(2,)),
                    basix.ufl.element("Lagrange", cell, 1),
                ]
            ),
        )
        self.w = fem.Function(self.W)
        self.w_old = fem.Function(self.W)
        self.dt = fem.Constant(msh, 1.0)
        self.top = fem.Constant(msh, 0.0)

        sc = mat.scatter
        V1 = fem.functionspace(msh, ("Lagrange", 1))
        factor = fem.Function(V1)
        factor.interpolate(
            scatter_factor(sc.seed, sc.correlation_length, sc.modes, sc.relative_std, 0)
        )
        mu1 = mat.first_network_modulus * factor
        mu2 = mat.second_network_modulus * factor

        V0 = fem.functionspace(msh, ("DG", 0))
        self.xi = fem.Function(V0)
        self._xi_trial = fem.Function(V0)
        self.cells = V0.tabulate_dof_coordinates()[:, :2]

        u, p = ufl.split(self.w)
        u_old, _ = ufl.split(self.w_old)
        v, _ = ufl.TestFunctions(self.W)
        F2 = ufl.Identity(2) + ufl.grad(u)
        I1 = ufl.inner(F2, F2) + 1
        J = ufl.det(F2)
        zero = fem.Constant(msh, 0.0)
        energy = (
            law.second_network_energy(I1, mu2, mat.yeoh_c2, mat.yeoh_c3)
            + reference_correction(J, mu2)
            + mat.pressure(J, p, zero)
        )
        dx = ufl.dx(msh, metadata={"quadrature_degree": 4})
        stress1 = first_network_stress(F2, mat.history_damage(I1, self.xi), mu1)
        eta = fem.Constant(msh, mat.viscosity)
        residual = ufl.derivative(energy * dx, self.w, ufl.TestFunction(self.W))
        residual += ufl.inner(stress1, ufl.grad(v)) * dx
        residual += eta / 2 * ufl.inner(ufl.grad(u - u_old) / self.dt, ufl.grad(v)) * dx
        self._invariant_excess = fem.Expression(I1 - 3, V0.element.interpolation_points)

        fdim = msh.topology.dim - 1
        Vu = self.W.sub(0)
        bottom = mesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[1], 0.0))
        top = mesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[1], geo.length))
        corner = fem.locate_dofs_geometrical(
            (Vu.sub(0), Vu.sub(0).collapse()[0]),
            lambda x: np.isclose(x[0], 0.0) & np.isclose(x[1], 0.0),
        )
        self.bcs = [
            fem.dirichletbc(zero, fem.locate_dofs_topological(Vu.sub(1), fdim, bottom), Vu.sub(1)),
            fem.dirichletbc(self.top, fem.locate_dofs_topological(Vu.sub(1), fdim, top), Vu.sub(1)),
            fem.dirichletbc(fem.Function(Vu.sub(0).collapse()[0]), corner, Vu.sub(0)),
        ]
        from dolfinx.fem.petsc import NonlinearProblem

        self.problem = NonlinearProblem(
            residual,
            self.w,
            bcs=self.bcs,
            petsc_options_prefix="neck_",
            petsc_options={
                "snes_type": "newtonls",
                "snes_linesearch_type": "basic",
                "snes_rtol": 1e-9,
                "snes_atol": 1e-10,
                "snes_max_it": 12,
                "ksp_type": "preonly",
                "pc_type": "lu",
                "pc_factor_mat_solver_type": "mumps",
            },
        )
        # Reaction of the top edge: the residual tested with the lift v = (0, y / L), which
        # is 1 on the top edge and 0 on the bottom; at equilibrium only the top's traction
        # does work on it.
        self._residual_form = fem.form(residual)
        lift = fem.Function(self.W)
        Vy, ydofs = self.W.sub(0).sub(1).collapse()
        yfun = fem.Function(Vy)
        yfun.interpolate(lambda x: x[1] / geo.length)
        lift.x.array[ydofs] = yfun.x.array
        self._lift = lift
        self.num_dofs = self.W.dofmap.index_map.size_local * self.W.dofmap.index_map_bs

    def solve(self, stretch: float, dt: float) -> tuple[bool, int]:
        """One backward-Euler step to the overall stretch; (converged, Newton iterations)."""
        self.dt.value = dt
        self.top.value = (stretch - 1.0) * self.case.geometry.length
        self.w.x.array[:] = self.w_old.x.array
        self.problem.solve()
        snes = self.problem.solver
        ok = snes.getConvergedReason() > 0 and np.all(np.isfinite(self.w.x.array))
        return bool(ok), int(snes.getIterationNumber())

    def accept(self) -> None:
        self._xi_trial.interpolate(self._invariant_excess)
        np.maximum(self.xi.x.array, self._xi_trial.x.array, out=self.xi.x.array)
        self.w_old.x.array[:] = self.w.x.array

    def reject(self) -> None:
        self.w.x.array[:] = self.w_old.x.array

    def nominal_stress(self) -> float:
        from dolfinx.fem.petsc import assemble_vector

        b = assemble_vector(self._residual_form)
        force = float(np.dot(b.array, self._lift.x.array[: b.getLocalSize()]))
        b.destroy()
        return force / self.case.geometry.width

    def damage(self) -> np.ndarray:
        return np.asarray(self.case.material.damage(self.xi.x.array))

    def transformed_length(self) -> float:
        """Area of the transformed cells over W: the neck's length in the reference."""
        geo = self.case.geometry
        return float(np.mean(self.damage() < TRANSFORMED)) * geo.length


# ------------------------------------------------------------------ the scene
def _curve_of_law(material: DNGel, max_stretch: float) -> tuple[np.ndarray, np.ndarray]:

    grid = np.linspace(1.0, max_stretch, 4001)[1:]
    path = strip_loading(material, grid, points=8001)
    return np.concatenate([[1.0], grid]), np.concatenate([[0.0], path["nominal_stress"]])


def _maps(strip: NeckStrip, snapshots: list[tuple[float, np.ndarray]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not snapshots:
        return
    geo = strip.case.geometry
    fig, axes = plt.subplots(
        1, len(snapshots), figsize=(1.6 + 1.5 * len(snapshots), 4.8), squeeze=False
    )
    x, y = strip.mesh.geometry.x[:, 0], strip.mesh.geometry.x[:, 1]
    triangles = strip.mesh.geometry.dofmaps[0]  # cell i, in the order of the DG0 values
    for ax, (stretch, dmg) in zip(axes[0], snapshots):
        image = ax.tripcolor(x, y, triangles, facecolors=dmg, vmin=0, vmax=1, cmap="viridis")
        ax.set_aspect("equal")
        ax.set_xlim(0, geo.width)
        ax.set_ylim(0, geo.length)
        ax.set_title(f"stretch {stretch:.2f}", fontsize="small")
        ax.set_xticks([])
    axes[0][0].set_ylabel("y (reference)")
    fig.colorbar(image, ax=axes[0].tolist(), label="dmg of the 1st network", shrink=0.8)
    tmp = path.with_name(f"{path.stem}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)


def run(case: CASE, folder: Path) -> dict:

    load, mat = case.loading, case.material
    start = time.perf_counter()
    strip = NeckStrip(case)
    upper = load.max_stretch  # the law's curve far enough to climb back over its peak
    law_stretch, law_stress = _curve_of_law(mat, upper)
    rule = equal_area_stress(law_stretch, law_stress)
    while rule is None and upper < 20:
        upper *= 1.5
        law_stretch, law_stress = _curve_of_law(mat, upper)
        rule = equal_area_stress(law_stretch, law_stress)
    log.info(f"neck: {strip.num_dofs} dofs; stretching to {load.max_stretch}")

    rows = [(1.0, 0.0, 0.0, 0, 0.0)]
    snapshots: list[tuple[float, np.ndarray]] = []
    pending = sorted(load.snapshots)
    stretch, step = 1.0, load.step / 10
    accepted = rejected = newton = 0
    status, message = "done", None
    while stretch < load.max_stretch - 1e-12:
        target = min(stretch + step, load.max_stretch)
        if pending and target > pending[0]:
            target = pending[0]
        ok, its = strip.solve(target, (target - stretch) / load.stretch_rate)
        newton += its
        if not ok:
            strip.reject()
            rejected += 1
            step = (target - stretch) / 4
            if step < load.min_step:
                status = "solver_failed"
                message = (
                    f"Newton did not converge at stretch {target:.6f} even with a "
                    f"stretch step below min_step {load.min_step:g}"
                )
                break
            continue
        strip.accept()
        accepted += 1
        stretch = target
        rows.append(
            (
                stretch,
                strip.nominal_stress(),
                strip.transformed_length(),
                its,
                time.perf_counter() - start,
            )
        )
        if pending and np.isclose(stretch, pending[0]):
            snapshots.append((pending.pop(0), strip.damage()))
        step = min(
            load.step, (target - rows[-2][0]) * (1.5 if its <= 4 else 1.0 if its <= 7 else 0.5)
        )
    data = np.array([r[:3] for r in rows])
    with (folder / "curve.csv").open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(
            ["stretch", "nominal_stress", "transformed_length", "newton", "wall_seconds"]
        )
        writer.writerows(rows)
    summary = _measure(case, data, rule, law_stretch, law_stress)
    summary.update(
        status=status,
        message=message,
        dofs=strip.num_dofs,
        cells=int(strip.cells.shape[0]),
        accepted_steps=accepted,
        rejected_steps=rejected,
        newton_iterations=newton,
        equal_area=rule,
    )
    summary["figures"] = [
        _stress_figure(data, rule, law_stretch, law_stress),
        _length_figure(data, case),
    ]
    for figure in summary["figures"]:
        figures.draw(figure, folder)
    _maps(strip, snapshots, folder / "neck.png")
    return summary


def _measure(case: CASE, data: np.ndarray, rule: dict | None, law_stretch, law_stress) -> dict:
    """Peak, plateau and front speed of the strip against the law's numbers."""
    stretch, stress, length = data.T
    geo = case.geometry
    falling = np.flatnonzero(np.diff(stress) < 0)  # the strip's first peak
    peak = int(falling[0]) if falling.size else len(stress) - 1
    before = (stretch > 1) & (stretch <= stretch[peak])
    law_at = np.interp(stretch[before], law_stretch, law_stress)
    homogeneous_error = float(np.max(np.abs(stress[before] - law_at)) / law_stress.max())
    fraction = length / geo.length
    # The plateau: while the transformed part is between a fifth and four fifths of the
    # strip (the front away from both ends).
    plateau = (fraction > 0.2) & (fraction < 0.8)
    result = {
        "peak_stress": float(stress[peak]),
        "peak_stretch": float(stretch[peak]),
        "homogeneous_deviation_before_peak": homogeneous_error,
        "transformed_fraction_final": float(fraction[-1]),
        "plateau_stress": None,
        "plateau_stress_spread": None,
        "plateau_stretch_range": None,
        "front_length_per_stretch": None,
        "plateau_over_equal_area": None,
        "localised": bool(np.any((fraction > 0) & (fraction < 0.5))),
    }
    if plateau.sum() >= 3:
        s = stress[plateau]
        slope = np.polyfit(stretch[plateau], length[plateau], 1)[0]
        result.update(
            plateau_stress=float(np.mean(s)),
            plateau_stress_spread=float(s.max() - s.min()),
            plateau_stretch_range=[float(stretch[plateau][0]), float(stretch[plateau][-1])],
            front_length_per_stretch=float(slope),
        )
        if rule:
            result["plateau_over_equal_area"] = float(np.mean(s) / rule["stress"])
            # At the plateau stress s the intact part sits at l_a(s) on the law's rising
            # branch and the neck at l_b(s) on its re-stiffening one, so each unit of
            # overall stretch transforms L / (l_b - l_a) of the strip.
            a, b = branch_stretches(law_stretch, law_stress, float(np.mean(s)))
            result.update(
                plateau_branch_stretches=[a, b],
                front_length_per_stretch_expected=float(geo.length / (b - a)),
            )
    return result


def _stress_figure(data, rule, law_stretch, law_stress) -> dict:
    shown = law_stretch <= data[-1, 0]
    series = [
        {
            "label": "strip (2D, plane strain)",
            "x": data[:, 0].tolist(),
            "y": data[:, 1].tolist(),
            "style": "-",
        },
        {
            "label": "law, homogeneous plane-strain tension",
            "x": law_stretch[shown].tolist(),
            "y": law_stress[shown].tolist(),
            "style": "k--",
        },
    ]
    if rule:
        series.append(
            {
                "label": f"equal-area stress {rule['stress']:.3f}",
                "x": [rule["stretch_intact"], rule["stretch_transformed"]],
                "y": [rule["stress"], rule["stress"]],
                "style": "r:",
            }
        )
    return {
        "file": "stress_stretch.png",
        "title": "DN gel strip: necking",
        "x_label": "overall stretch",
        "y_label": "nominal stress / mu1",
        "series": series,
    }


def _length_figure(data, case: CASE) -> dict:
    return {
        "file": "transformed.png",
        "title": "Neck propagation",
        "x_label": "overall stretch",
        "y_label": f"transformed length (dmg < {TRANSFORMED}) / L",
        "series": [
            {
                "x": data[:, 0].tolist(),
                "y": (data[:, 2] / case.geometry.length).tolist(),
                "style": "-",
            }
        ],
    }
