"""W_eff(stretch): strain energy per unit area of an uncracked periodic foam in tension.

G = W_eff H (docs/theory/foam.md, Eq. 2.10) needs the strain-energy density of the
uncracked structure in plane-strain uniaxial tension, averaged over the whole area,
pores included. By the mirror symmetry of the lattice the smallest model that gives it
is a rectangular mirror cell [0, a] x [0, b] (pores cut out) with

    u_x = 0 on left, u_y = 0 on bottom, u_y = (stretch - 1) b on top,
    u_x = c on right, c uniform and fixed by zero net horizontal force there.

The last condition is what "free to shrink sideways" means for a cell whose right edge
must stay straight (it is a mirror line). The energy is stationary in c exactly when the
force vanishes, so W_eff is second-order accurate in the error of c.

The material is intact (phi = 1, g = 1): W = mu/2 (F:F - 3) - p (det F - 1) - p^2/(2K),
the same foam.strain_energy the fracture model uses, on a mixed (u, p) space. With this
form the undeformed state carries the source's small prestress, so W_eff(1) and the
nominal stress at stretch 1 are of order mu^2/K, not zero (README, choices made).

Each requested stretch is reached by load continuation from stretch 1 (steps of at most
max_step, MAX_STEP by default, a failed step halved); at every stretch c is found by a
secant iteration on the horizontal reaction, each evaluation a Newton solve warm-started
from a linear extrapolation of the previous two solutions.
"""

from __future__ import annotations

import itertools
import math

import basix.ufl
import numpy as np
import ufl
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI

from softfoam_app.case.geometry import is_lattice
from softfoam_app.case.schema import MAX_STRETCH, Case
from softfoam_app.errors import CaseError, SolverError
from softfoam_app.geometry import lattice, lattice_layout, serpentine_layout
from softfoam_app.geometry.cache import build_domain
from softfoam_app.materials import closed_form, foam
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.models import model_class

DEGREES = {"P1P1": (1, 1), "P2P1": (2, 1)}
# The intact cell needs no stabilisation and keeps its pressure field: the fracture model's
# other discretisations get W_eff from the P1P1 cell (the same continuum energy).
CELL_ELEMENTS = {"MINI": "P1P1", "P1_compressible": "P1P1"}
EDGES = ("left", "right", "bottom", "top")

DEFAULT_PETSC = {
    "snes_type": "newtonls",
    "snes_linesearch_type": "bt",
    "snes_rtol": 1e-12,
    "snes_stol": 0.0,
    "snes_max_it": 25,
    "snes_error_if_not_converged": False,
    "ksp_type": "preonly",
    "pc_type": "lu",
    "pc_factor_mat_solver_type": "mumps",
}
# Newton's absolute tolerance and the allowed net horizontal force, relative to mu b
# (the force of a shear-modulus stress on the cell height).
NEWTON_ATOL = 1e-10
REACTION_TOL = 1e-9
MAX_SECANT_ITERATIONS = 30
MIN_STEP = 1e-4

_prefixes = itertools.count()


# The load-continuation step of the mirror cell. 0.25 gives the same W_eff at the shipped
# P1P1 cells but stops at stretch 1.73 on the 5 % zigzag with P2P1 walls at 3 elements
# across; 0.1 reaches stretch 3 there with W_eff equal to 0.025's (2026-12-22).
MAX_STEP = 0.1


class MirrorCell:
    """The intact mirror cell: mixed space, energy, residual, boundary conditions, solver."""

    def __init__(
        self,
        mesh,
        facet_tags,
        markers: dict[str, int],
        shear_modulus: float,
        bulk_modulus: float,
        cell_size: tuple[float, float],
        elements: str = "P1P1",
        petsc_options: dict | None = None,
    ):
        """body_force (self.body_force, 0 by default): a uniform load per unit area in -y on
        the solid, an imperfection that lets walls along the block's inner mirror lines
        bow (buckled_column_curve); it does no work in energy_form."""
        missing = [name for name in EDGES if name not in markers]
        if missing:
            raise ValueError(f"markers lack {', '.join(missing)} (need {', '.join(EDGES)})")
        elements = CELL_ELEMENTS.get(elements, elements)
        if elements not in DEGREES:
            raise ValueError(f"elements must be one of {', '.join(DEGREES)}, not {elements!r}")
        self.mesh = mesh
        self.comm = mesh.comm
        self.width, self.height = (float(v) for v in cell_size)
        self.shear_modulus = float(shear_modulus)
        self.bulk_modulus = float(bulk_modulus)
        self.force_scale = self.shear_modulus * self.height

        cell = mesh.basix_cell()
        deg_u, deg_p = DEGREES[elements]
        self.W = fem.functionspace(
            mesh,
            basix.ufl.mixed_element(
                [
                    basix.ufl.element("Lagrange", cell, deg_u, shape=(2,)),
                    basix.ufl.element("Lagrange", cell, deg_p),
                ]
            ),
        )
        self.w = fem.Function(self.W, name="state")
        u, p = ufl.split(self.w)
        F2 = ufl.Identity(2) + ufl.grad(u)
        intact = fem.Constant(mesh, 1.0)
        mu = fem.Constant(mesh, self.shear_modulus)
        K = fem.Constant(mesh, self.bulk_modulus)
        density = foam.strain_energy(F2, p, intact, mu, K)
        dx = ufl.dx(mesh)
        self.body_force = fem.Constant(mesh, 0.0)
        test = ufl.TestFunction(self.W)
        residual = ufl.derivative(density * dx, self.w, test)
        residual += self.body_force * ufl.split(test)[0][1] * dx
        jacobian = ufl.derivative(residual, self.w, ufl.TrialFunction(self.W))
        self.energy_form = fem.form(density * dx)
        self.jacobian_form = fem.form(jacobian)
        # |Grad du|^2 of a state increment (viscous_fraction).
        self.increment = fem.Function(self.W, name="increment")
        du, _ = ufl.split(self.increment)
        self.gradient_square_form = fem.form(ufl.inner(ufl.grad(du), ufl.grad(du)) * dx)
        self._dofs = {}

        fdim = mesh.topology.dim - 1
        ux, uy = self.W.sub(0).sub(0), self.W.sub(0).sub(1)

        def dofs(component, edge):
            return fem.locate_dofs_topological(component, fdim, facet_tags.find(markers[edge]))

        self.top_displacement = fem.Constant(mesh, 0.0)
        self.right_displacement = fem.Constant(mesh, 0.0)
        zero = fem.Constant(mesh, 0.0)
        right_x, top_y = dofs(ux, "right"), dofs(uy, "top")
        for component, name in ((ux, "x"), (uy, "y")):
            for edge in EDGES:
                self._dofs[name, edge] = dofs(component, edge)
        self._components = {"x": ux, "y": uy}
        bcs = [
            fem.dirichletbc(zero, dofs(ux, "left"), ux),
            fem.dirichletbc(zero, dofs(uy, "bottom"), uy),
            fem.dirichletbc(self.top_displacement, top_y, uy),
            fem.dirichletbc(self.right_displacement, right_x, ux),
        ]

        # The reaction on an edge is the residual's action on a function equal to 1 on
        # that edge's dofs of the loaded component and 0 elsewhere.
        self.reaction_forms = {}
        for name, edge_dofs in (("right", right_x), ("top", top_y)):
            lift = fem.Function(self.W)
            lift.x.array[edge_dofs] = 1.0
            self.reaction_forms[name] = fem.form(ufl.action(residual, lift))

        options = dict(DEFAULT_PETSC)
        options["snes_atol"] = NEWTON_ATOL * self.force_scale
        options.update(petsc_options or {})
        self.problem = fem_petsc.NonlinearProblem(
            residual,
            self.w,
            bcs=bcs,
            J=jacobian,
            petsc_options_prefix=f"softfoam_effective_{next(_prefixes)}_",
            petsc_options=options,
        )
        self.newton_iterations = 0
        self.solves = 0

    def total(self, form) -> float:
        return self.comm.allreduce(fem.assemble_scalar(form), op=MPI.SUM)

    def solve(self, stretch: float, c: float) -> bool:
        """Newton solve at the given top stretch and right-edge displacement, from self.w."""
        self.top_displacement.value = (stretch - 1.0) * self.height
        self.right_displacement.value = c
        self.problem.solve()
        snes = self.problem.solver
        self.solves += 1
        self.newton_iterations += snes.getIterationNumber()
        ok = snes.getConvergedReason() > 0 and bool(np.isfinite(self.w.x.array).all())
        return bool(self.comm.allreduce(ok, op=MPI.LAND))

    def energy_density(self) -> float:
        """Strain energy of the cell over the whole cell area a b, pores included."""
        return self.total(self.energy_form) / (self.width * self.height)

    def reaction(self, edge: str) -> float:
        """Net force on the right edge (x) or the top edge (y) of the current state."""
        return self.total(self.reaction_forms[edge])

    def nominal_stress(self) -> float:
        """s_yy = dW_eff/dstretch = top reaction / a (the right edge does no work)."""
        return self.reaction("top") / self.width


class Balancer:
    """Drive the cell through stretches, at each one finding c with zero net force."""

    def __init__(self, cell: MirrorCell, max_step: float):
        self.cell = cell
        self.max_step = max_step
        self.tolerance = REACTION_TOL * cell.force_scale
        self.history: list[tuple[float, float, np.ndarray]] = []  # (stretch, c, state)
        self.slope = None  # last secant estimate of d(reaction)/dc
        self.secant_iterations = 0
        self.halved_steps = 0

    def _predict(self, stretch: float) -> tuple[float, np.ndarray]:
        """c and the state at stretch, linearly extrapolated from the last two solutions."""
        s1, c1, w1 = self.history[-1]
        if len(self.history) >= 2:
            s0, c0, w0 = self.history[-2]
            t = (stretch - s1) / (s1 - s0)
            return c1 + t * (c1 - c0), w1 + t * (w1 - w0)
        # One solution only (stretch 1): take the lateral contraction of the bulk solid.
        a, mu, K = self.cell.width, self.cell.shear_modulus, self.cell.bulk_modulus
        lx = [closed_form.uniaxial_state(s, mu, K)["lateral_stretch"] for s in (s1, stretch)]
        return c1 + (lx[1] - lx[0]) * a, w1.copy()

    def _evaluate(self, stretch: float, c: float, guess: np.ndarray) -> float | None:
        """Horizontal reaction after a solve from guess; None when the solve fails."""
        w = self.cell.w.x.array
        w[:] = guess
        if self.cell.solve(stretch, c):
            return self.cell.reaction("right")
        return None

    def balance(self, stretch: float, c: float, guess: np.ndarray) -> bool:
        """Secant iteration on c at one stretch. True with self.cell.w balanced."""
        cell = self.cell
        if self.slope is None:
            # The bulk solid's lateral stiffness at fixed height, d s_xx / d lx = mu + K:
            # no foam is stiffer, so the first correction falls short, never overshoots.
            self.slope = (cell.shear_modulus + cell.bulk_modulus) * cell.height / cell.width
        reaction = self._evaluate(stretch, c, guess)
        if reaction is None:
            return False
        previous = None  # (c, reaction, state) of the last evaluation
        for _ in range(MAX_SECANT_ITERATIONS):
            if abs(reaction) <= self.tolerance:
                return True
            self.secant_iterations += 1
            state = cell.w.x.array.copy()
            if previous is not None and previous[0] != c and previous[1] != reaction:
                self.slope = (reaction - previous[1]) / (c - previous[0])
            step = -reaction / self.slope
            for _halving in range(8):
                c_new = c + step
                # First-order prediction of the state at c_new from the last two solves.
                guess = (
                    state
                    if previous is None
                    else state + (c_new - c) / (c - previous[0]) * (state - previous[2])
                )
                new_reaction = self._evaluate(stretch, c_new, guess)
                if new_reaction is not None:
                    break
                step /= 2
            else:
                return False
            previous = (c, reaction, state)
            c, reaction = c_new, new_reaction
        return False

    def advance_to(self, target: float) -> None:
        """Continue from the last solution to target, halving steps that fail."""
        cell = self.cell
        while self.history[-1][0] < target:
            start = self.history[-1]
            stretch = min(target, start[0] + self.max_step)
            while True:
                c, guess = self._predict(stretch)
                if self.balance(stretch, c, guess):
                    break
                cell.w.x.array[:] = start[2]
                if stretch - start[0] < MIN_STEP:
                    raise SolverError(
                        f"W_eff: no converged solution beyond stretch {start[0]:.6g} "
                        f"(step fell below {MIN_STEP})"
                    )
                stretch = start[0] + (stretch - start[0]) / 2
                self.halved_steps += 1
            c_balanced = cell.right_displacement.value.item()
            self.history = [*self.history[-1:], (stretch, c_balanced, cell.w.x.array.copy())]

    def start(self) -> None:
        """Balance the undeformed top (stretch 1) from u = p = 0."""
        self.cell.w.x.array[:] = 0.0
        if not self.balance(1.0, 0.0, self.cell.w.x.array.copy()):
            raise SolverError("W_eff: no converged solution at stretch 1")
        c = self.cell.right_displacement.value.item()
        self.history = [(1.0, c, self.cell.w.x.array.copy())]


def lateral_stiffness(cell: MirrorCell, stretch: float, c: float, delta: float) -> float:
    """d2W_eff/dlx2 of the balanced state (stretch, c) in cell.w, by central differences.

    The net horizontal force is R = dE/dc with E = a b W_eff and lx = (a + c)/a, so
    d2W_eff/dlx2 = (a/b) dR/dc. The cell's state and right-edge displacement are restored.
    """
    state = cell.w.x.array.copy()
    reactions = []
    for dc in (delta, -delta):
        cell.w.x.array[:] = state
        if not cell.solve(stretch, c + dc):
            raise SolverError(
                f"W_eff: lateral stiffness at stretch {stretch:.6g}: no "
                f"converged solution at c {'+-'[dc < 0]} {delta:.3g}"
            )
        reactions.append(cell.reaction("right"))
    cell.w.x.array[:] = state
    cell.right_displacement.value = c
    return (reactions[0] - reactions[1]) / (2 * delta) * cell.width / cell.height


def shear_response(cell: MirrorCell, stretch: float, c: float) -> dict[str, float]:
    """The balanced state's (cell.w at top stretch s, lateral stretch t = (a + c)/a)
    response to a small macroscopic shear, F = [[t, F12], [F21, s]].

    In the periodic lattice a shear increment is antisymmetric about every mirror line
    (normal displacement and tangential traction free, tangential displacement and normal
    traction zero), so on the mirror cell it is the linear problem of the tangent
    stiffness at the balanced state with u_y = 0 on the left, u_x = 0 at the bottom,
    u_y = F21 a on the right and u_x = F12 b at the top. Its energy is the second variation
    1/2 dw.K.dw (the balanced state's reactions do no work on it in the periodic lattice).

    A cell energy W(C) with the lattice's mirror symmetries (even in C12) changes by
    dW = S22/2 F12^2 + 1/2 W_,C12C12 (t F12 + s F21)^2 at second order (S11 = 0 on the free
    path, S22 = P22 / s), so both modes measure the one constant
    g = W_,C12C12 t^2 s^2, the law's shear modulus (W gains g/2 q, q = C12^2 / (C11 C22)):
    from F21 alone, g = t^2 d2W/dF21^2 ("shear_modulus"); from F12 alone,
    g = s^2 d2W/dF12^2 - s P22 ("shear_modulus_top", equal to it for a frame-indifferent
    cell, a check). Returns both, the cross term's g = t s d2W/dF12dF21
    ("shear_modulus_cross") and the moduli d2W/dF ("dF12", "dF21", "cross").
    """
    from petsc4py import PETSc

    cell.w.x.scatter_forward()
    prescribed = (("y", "left"), ("x", "bottom"), ("y", "right"), ("x", "top"))
    zero = fem.Constant(cell.mesh, 0.0)
    bcs = [fem.dirichletbc(zero, cell._dofs[key], cell._components[key[0]]) for key in prescribed]
    full = fem_petsc.assemble_matrix(cell.jacobian_form)
    full.assemble()
    reduced = fem_petsc.assemble_matrix(cell.jacobian_form, bcs=bcs)
    reduced.assemble()
    solver = PETSc.KSP().create(cell.comm)
    solver.setOperators(reduced)
    solver.setType("preonly")
    solver.getPC().setType("lu")
    solver.getPC().setFactorSolverType("mumps")
    owned = np.concatenate([bc.dof_indices()[0][: bc.dof_indices()[1]] for bc in bcs])
    increments = {}
    for mode, (F12, F21) in (("dF12", (1.0, 0.0)), ("dF21", (0.0, 1.0))):
        lift = fem.Function(cell.W)
        lift.x.array[cell._dofs["y", "right"]] = F21 * cell.width
        lift.x.array[cell._dofs["x", "top"]] = F12 * cell.height
        # dw = lift + v, v = 0 at the prescribed dofs and K v = -K lift at the free ones.
        rhs = full.createVecLeft()
        full.mult(lift.x.petsc_vec, rhs)
        rhs.scale(-1.0)
        rhs.array_w[owned] = 0.0
        v = full.createVecRight()
        solver.solve(rhs, v)
        v.axpy(1.0, lift.x.petsc_vec)
        increments[mode] = v
    area = cell.width * cell.height
    out = {}
    for name, (x, y) in (
        ("dF12", ("dF12", "dF12")),
        ("dF21", ("dF21", "dF21")),
        ("cross", ("dF12", "dF21")),
    ):
        product = full.createVecLeft()
        full.mult(increments[y], product)
        out[name] = float(increments[x].dot(product)) / area
    for obj in (solver, full, reduced, *increments.values()):
        obj.destroy()
    t, s = (cell.width + c) / cell.width, stretch
    out["shear_modulus"] = t**2 * out["dF21"]
    out["shear_modulus_top"] = s**2 * out["dF12"] - s * cell.nominal_stress()
    out["shear_modulus_cross"] = t * s * out["cross"]
    return out


def viscous_fraction(balancer: Balancer, delta: float = 1e-3) -> float:
    """The cell's viscous dissipation on its free path, as a fraction of a solid's.

    The model's viscous term (eta/2) Grad(du/dt) : Grad(v) dissipates eta |Grad(du/dt)|^2
    per unit area of solid. On the free uniaxial path the cell's walls move with
    du/dt = (du/ds) ds/dt, du/ds the derivative of the balanced state, so the cell
    dissipates eta D (ds/dt)^2 per unit cell area, D = int |Grad du/ds|^2 / (a b); a
    homogeneous continuum with viscosity eta f on the same path, Grad du/dt =
    diag(l'(s), 1) ds/dt, dissipates eta f (l'^2 + 1) (ds/dt)^2. Returns
    f = D / (l'^2 + 1), by a forward difference over delta of the balanced states from the
    last one in balancer.history (restored). The volume fraction would be f for walls that
    follow the macroscopic motion affinely."""
    cell = balancer.cell
    stretch, c, state = balancer.history[-1]
    ahead = stretch + delta
    guess_c, guess = balancer._predict(ahead)
    if not balancer.balance(ahead, guess_c, guess):
        raise SolverError(f"W_eff: viscous fraction at stretch {stretch:.6g}: no balanced state")
    c_ahead = cell.right_displacement.value.item()
    cell.increment.x.array[:] = (cell.w.x.array - state) / delta
    square = cell.total(cell.gradient_square_form) / (cell.width * cell.height)
    slope = (c_ahead - c) / (cell.width * delta)
    cell.w.x.array[:] = state
    cell.right_displacement.value = c
    return square / (slope**2 + 1)


def lateral_states(cell: MirrorCell, stretch: float, c: float, offsets) -> list[list[float]]:
    """W_eff of the cell at the top stretch with its lateral stretch moved off the balanced
    one lx to lx exp(r), for each offset r: [r, W_eff] pairs, sorted by r, the balanced
    state (r = 0) included. Each side is followed outwards from the balanced state in cell.w
    and stops at the first offset the cell does not converge at (the walls meet, or the
    cell buckles); the cell's state and right-edge displacement are restored."""
    state = cell.w.x.array.copy()
    lx = (cell.width + c) / cell.width
    rows = [[0.0, cell.energy_density()]]
    for side in (1.0, -1.0):
        cell.w.x.array[:] = state
        for r in sorted((float(o) for o in offsets if o * side > 0), key=abs):
            if not cell.solve(stretch, (lx * math.exp(r) - 1.0) * cell.width):
                break
            rows.append([r, cell.energy_density()])
    cell.w.x.array[:] = state
    cell.right_displacement.value = c
    return sorted(rows)


def effective_energy_curve(
    mesh,
    facet_tags,
    markers: dict[str, int],
    material,
    stretches,
    cell_size: tuple[float, float],
    elements: str = "P1P1",
    max_step: float = MAX_STEP,
    petsc_options: dict | None = None,
    with_lateral_stiffness: bool = False,
    lateral_offsets=(),
    with_shear: bool = False,
    with_viscosity: bool = False,
    partial: bool = False,
) -> dict:
    """W_eff, nominal stress and lateral stretch of a mirror cell at the given stretches.

    mesh, facet_tags: the cell [0, a] x [0, b] with its pores cut out, on any communicator;
    markers: the facet tags of the edges "left", "right", "bottom", "top" (pore walls
    untagged or tagged otherwise); material: a config.Foam (shear_modulus, bulk_modulus);
    stretches: top-edge stretches >= 1 in any order; cell_size: (a, b).

    Returns lists, sorted by stretch (duplicates dropped), the same on every rank:
    stretch, W_eff (strain energy / (a b)), nominal_stress (s_yy = dW_eff/dstretch,
    top reaction / a), lateral_stretch ((a + c)/a) and horizontal_reaction (the
    remaining net force on the right edge), and the solver statistics; with
    with_lateral_stiffness also lateral_stiffness (d2W_eff/dlx2 at the balanced state, by
    central differences in c of 1e-4 a: the data that tell a fitted continuum's lateral
    minima from its maxima, measure.homogenise); with lateral_offsets also lateral_states
    (per stretch, lateral_states' [r, W_eff] pairs: the cell off its free path); with
    with_shear also shear_modulus and shear_modulus_top (shear_response's g from the side
    and the top shear: equal for a frame-indifferent cell); with with_viscosity also
    viscous_fraction (viscous_fraction's f). With partial, a stretch the continuation
    cannot reach ends the curve there instead of raising: "failure" then holds the
    solver's message.
    """
    targets = sorted({float(s) for s in stretches})
    if not targets:
        raise ValueError("stretches is empty")
    if targets[0] < 1.0 or not all(math.isfinite(s) for s in targets):
        raise ValueError(f"stretches must be finite and >= 1, got {targets[0]:.6g}")
    if max_step <= 0:
        raise ValueError(f"max_step must be positive, got {max_step}")
    cell = MirrorCell(
        mesh,
        facet_tags,
        markers,
        material.shear_modulus,
        material.bulk_modulus,
        cell_size,
        elements,
        petsc_options,
    )
    balancer = Balancer(cell, max_step)
    balancer.start()
    keys = ("stretch", "W_eff", "nominal_stress", "lateral_stretch", "horizontal_reaction")
    out = {key: [] for key in keys}
    if with_lateral_stiffness:
        out["lateral_stiffness"] = []
    if len(lateral_offsets):
        out["lateral_states"] = []
    if with_shear:
        out["shear_modulus"], out["shear_modulus_top"] = [], []
    if with_viscosity:
        out["viscous_fraction"] = []
    for target in targets:
        try:
            balancer.advance_to(target)
        except SolverError as error:
            if not partial:
                raise
            out["failure"] = str(error)
            break
        stretch, c, _ = balancer.history[-1]
        for key, value in zip(
            keys,
            (
                stretch,
                cell.energy_density(),
                cell.nominal_stress(),
                (cell.width + c) / cell.width,
                cell.reaction("right"),
            ),
        ):
            out[key].append(float(value))
        if with_lateral_stiffness:
            out["lateral_stiffness"].append(
                float(lateral_stiffness(cell, stretch, c, 1e-4 * cell.width))
            )
        if len(lateral_offsets):
            out["lateral_states"].append(lateral_states(cell, stretch, c, lateral_offsets))
        if with_shear:
            shear = shear_response(cell, stretch, c)
            out["shear_modulus"].append(shear["shear_modulus"])
            out["shear_modulus_top"].append(shear["shear_modulus_top"])
        if with_viscosity:
            out["viscous_fraction"].append(float(viscous_fraction(balancer)))
    out["statistics"] = {
        "solves": cell.solves,
        "newton_iterations": cell.newton_iterations,
        "secant_iterations": balancer.secant_iterations,
        "halved_steps": balancer.halved_steps,
        "ranks": cell.comm.size,
        "elements": elements,
    }
    # Every value above comes from allreduce; broadcasting makes bitwise equality explicit.
    return cell.comm.bcast(out, root=0)


def effective_energies(case: Case, comm: MPI.Comm, partial: bool = False) -> dict:
    """W_eff at every hold stretch: plane-strain uniaxial tension of the uncracked structure.

    The loading work of the material law where the model has a loading path (a damaging
    material); else the closed form for a bulk solid (bulk_strip, mesh_file), and for a
    lattice the mirror cell's solution.
    """
    mat = case.material
    stretches = sorted(case.loading.hold_stretches)
    loading_path = model_class(case).loading_path
    if loading_path is not None:
        return loading_path(mat, stretches)
    if not is_lattice(case.geometry.kind):
        states = [uniaxial_state(s, mat.shear_modulus, mat.bulk_modulus) for s in stretches]
        return {
            "method": "closed form",
            "stretch": stretches,
            **{
                key: [st[name] for st in states]
                for key, name in (
                    ("W_eff", "energy_density"),
                    ("nominal_stress", "nominal_stress"),
                    ("lateral_stretch", "lateral_stretch"),
                )
            },
        }
    return mirror_cell_curve(case, stretches, comm, partial=partial)


def mesh_block(case: Case, rows: int, columns: int):
    """A block of rows x columns mirror cells of the case's lattice, meshed as one on
    this rank alone (gmsh's mesh data, with its facet tags lattice_layout.MARKERS), and
    its (width, height)."""
    import gmsh
    from dolfinx.io import gmsh as dolfinx_gmsh

    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("block")
        size = lattice.generate_cell(gmsh, case.geometry, case.mesh, rows, columns)
        return dolfinx_gmsh.model_to_mesh(gmsh.model, MPI.COMM_SELF, 0, gdim=2), size
    finally:
        gmsh.finalize()


def buckled_column_curve(
    case: Case, rows: int, imperfection: float, stretches, columns: int = 1
) -> list[dict]:
    """W_eff and lateral stretch of a block of rows x columns mirror cells (a column, by
    default) at each stretch (serial).

    Its inner walls along mirror lines are free to bow: a load imperfection mu / H per unit
    area in -y (H the column's height) drives it to each stretch, which is then balanced
    again without it (benchmarks/buckled_column.py). rows = 1, imperfection = 0: the
    mirror cell's path."""
    data, (width, height) = mesh_block(case, rows, columns)
    mat = case.material
    cell = MirrorCell(
        data.mesh,
        data.facet_tags,
        lattice_layout.MARKERS,
        mat.shear_modulus,
        mat.bulk_modulus,
        (width, height),
        case.solver.elements,
    )
    balancer = Balancer(cell, MAX_STEP)
    balancer.start()
    out = []
    for target in sorted(stretches):
        cell.body_force.value = imperfection * mat.shear_modulus / height
        balancer.advance_to(target)
        stretch, c, state = balancer.history[-1]
        cell.body_force.value = 0.0
        balanced = balancer.balance(stretch, c, state.copy())
        c = cell.right_displacement.value.item()
        out.append(
            {
                "stretch": stretch,
                "W_eff": cell.energy_density(),
                "lateral_stretch": (width + c) / width,
                "balanced": balanced,
            }
        )
        # go on from the released state
        balancer.history = [(stretch, c, cell.w.x.array.copy())]
    return out


# Kinds whose mirror cell holds straight, on its mirror lines, walls that a lateral
# contraction compresses and that the lattice itself buckles: the triangle's horizontal
# walls (docs/theory/reduced_strip.md, "The triangle's horizontal walls buckle").
BUCKLING_MIRROR_WALLS = ("triangle",)


def mirror_cell_caveat(kind: str) -> str | None:
    """The warning for a lattice whose W_eff (so G = W_eff H) the mirror cell overstates,
    else None."""
    if kind not in BUCKLING_MIRROR_WALLS:
        return None
    return (
        f"geometry.kind {kind}: its horizontal walls lie on the mirror cell's mirror lines, "
        f"which hold them straight, while in the strip they buckle as it contracts "
        f"sideways; so W_eff, and G = W_eff H, overstate what the strip stores (by 4-5 % at "
        f"20 %, l = 4.2 r, stretch 1.68; 8 % at 1.3): read Gamma_0 from the energy the strip "
        f"releases (gamma_0_released, softfoam report)"
    )


def mirror_cell_curve(case: Case, stretches, comm: MPI.Comm, **options) -> dict:
    """effective_energy_curve on the case's own mirror cell (its mesh, material and
    solver.elements), options passed on; with the cell's mesh file, cells and size."""
    cell = build_domain(case, comm, part="cell")
    _, _, width, height = mirror_rectangle(case.geometry, case.mesh.cell_block)
    curve = effective_energy_curve(
        cell.mesh,
        cell.facet_tags,
        cell.markers,
        case.material,
        stretches,
        (width, height),
        elements=case.solver.elements,
        **options,
    )
    cells = cell.mesh.topology.index_map(cell.mesh.topology.dim).size_global
    return {
        "method": "mirror cell",
        "mesh": str(cell.mesh_file),
        "cells": cells,
        "cell_size": [width, height],
        **curve,
    }


def mirror_rectangle(geometry, block: int = 1) -> tuple[float, float, float, float]:
    """(x0, y0, width, height) of the geometry's mirror cell, or of a block x block block
    of them (mesh.cell_block)."""
    if geometry.kind == "serpentine":
        return serpentine_layout.mirror_cell(geometry)
    x0, y0, a, b = lattice_layout.mirror_cell(geometry.kind, geometry.ligament_length)
    return x0, y0, block * a, block * b


def effective_energies_at(
    case: Case, stretches, comm: MPI.Comm = MPI.COMM_WORLD, partial: bool = False
) -> dict:
    """effective_energies at other stretches than the case's hold levels."""
    load = case.loading.model_copy(
        update={"hold_stretches": sorted(set(stretches)), "hold_G": None}
    )
    return effective_energies(case.model_copy(update={"loading": load}), comm, partial)


def stretches_for_G(
    case: Case, targets, comm: MPI.Comm = MPI.COMM_WORLD
) -> tuple[list[float | None], tuple[float, float]]:
    """The stretch at which G = W_eff H of the uncracked structure reaches each target.

    W_eff H is tabulated on 40 stretches from 1.01 (to 2, widened by 1.5x up to 50 until it
    passes the largest target), interpolated, and corrected by one Newton step with the
    exact slope dG/dstretch = H x nominal stress. None for a target it never reaches.
    Returns the stretches and the reach: the largest stretch tabulated and its G.
    """
    height = case.geometry.height
    top = 2.0
    while True:
        grid = list(np.linspace(1.01, top, 40))
        dense = effective_energies_at(case, grid, comm)
        G = np.asarray(dense["W_eff"]) * height
        if G[-1] >= max(targets) or top >= 50:
            break
        top *= 1.5
    if np.any(np.diff(G) <= 0):
        raise CaseError(
            f"loading.hold_G: G = W_eff H of this structure does not rise "
            f"monotonically with the stretch up to {top:g}, so a G level does "
            f"not fix a stretch; give loading.hold_stretches instead"
        )
    reachable = [g for g in targets if g <= G[-1]]
    guess = [float(np.interp(g, G, dense["stretch"])) for g in reachable]
    exact = {}
    if guess:
        at = effective_energies_at(case, guess, comm)
        exact = dict(zip(at["stretch"], zip(at["W_eff"], at["nominal_stress"])))
    stretches = iter(guess)
    out = []
    for g in targets:
        if g > G[-1]:
            out.append(None)
            continue
        s = next(stretches)
        w, sigma = exact[s]
        out.append(round(s - (w * height - g) / (sigma * height), 6))
    return out, (top, float(G[-1]))


def hold_levels(case: Case, comm: MPI.Comm = MPI.COMM_WORLD) -> tuple[list[float], dict | None]:
    """The hold stretches, solved from loading.hold_G where the case gives G levels."""
    targets = case.loading.hold_G
    if targets is None:
        return list(case.loading.hold_stretches), None
    stretches, (top, reach) = stretches_for_G(case, targets, comm)
    if None in stretches:
        raise CaseError(
            f"loading.hold_G: G = W_eff H of this structure reaches only "
            f"{reach:.4g} r Wc at stretch {top:g} (asked for {max(targets)})"
        )
    too_far = [g for g, s in zip(targets, stretches) if s > MAX_STRETCH]
    if too_far:
        raise CaseError(
            f"loading.hold_G: G = {too_far[0]:g} r Wc needs a stretch above "
            f"{MAX_STRETCH:g}, beyond any foam or gel (hold stretches are at most "
            f"that)"
        )
    return stretches, {"hold_G": list(targets), "stretches": stretches}


def effective_table(case: Case, stretches=None, targets=None) -> str:
    """Text table of W_eff, G = W_eff H and nominal stress; stretches for target G values."""
    height = case.geometry.height
    curve = effective_energies_at(case, stretches or hold_levels(case)[0])
    lines = [
        f"{case.name}: H = {height:.4g} r, W_eff by {curve['method']}",
        f"{'stretch':>8} {'W_eff/Wc':>11} {'G/(r Wc)':>10}",
    ]
    for s, w in zip(curve["stretch"], curve["W_eff"]):
        lines.append(f"{s:8.4f} {w:11.5g} {w * height:10.4f}")
    if targets:
        lines.append(f"{'G/(r Wc)':>10} {'stretch':>8}")
        for g, s in zip(targets, stretches_for_G(case, targets)[0]):
            lines.append(f"{g:10.4f} {'out of range' if s is None else f'{s:8.4f}':>8}")
    caveat = mirror_cell_caveat(case.geometry.kind)
    if caveat:
        lines.append(f"note: {caveat}")
    return "\n".join(lines)
