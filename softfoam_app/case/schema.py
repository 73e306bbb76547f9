"""The case schema: every key, its type, its range and its default, in one place.

A case file is YAML with the sections geometry, mesh, material, loading, solver and
output. Units are those of the model's scales: lengths in units of the intrinsic length
r, energies and stresses in units of Wc, time in units of 1/(m Wc), as long as the
material keeps its defaults ``fracture_energy_density = intrinsic_length = mobility = 1``.
"""

from __future__ import annotations

import hashlib
import json
from typing import Annotated, Literal

from pydantic import Field, model_validator

from softfoam_app.case.estimate import estimate_cells
from softfoam_app.case.fields import (
    CaseName,
    Fraction,
    NonNegative,
    Positive,
    ResultsFolder,
    Section,
)
from softfoam_app.case.geometry import LATTICE_KINDS, Geometry, MeshSpec
from softfoam_app.case.material import Material
from softfoam_app.case.steady import Steady
from softfoam_app.case.steady import check_case as check_steady_case
from softfoam_app.geometry.lattice_layout import band_height, cell_size

MAX_STRETCH = 20.0
"""Largest hold stretch: far beyond any foam or gel (they break below about 10)."""
MAX_FIELD_WRITES = 10_000
"""Most field writes a level may ask for (max_time / field_interval): each is a file write."""
VI_SNES_TYPES = ("vinewtonrsls", "vinewtonssls")
"""The SNES types that honour the bounds 0 <= phi <= phi_n (irreversibility)."""


# ---------------------------------------------------------------------------- loading
class Loading(Section):
    """Top edge ramped to each hold stretch, then held; one simulation per level."""

    hold_stretches: (
        Annotated[list[Annotated[float, Field(gt=1, le=MAX_STRETCH)]], Field(min_length=1)] | None
    ) = [
        1.8,
        1.9,
        2.0,
    ]
    """Stretches of the top edge (whole-strip height), each held in its own simulation."""
    hold_G: Annotated[list[Annotated[float, Field(gt=0)]], Field(min_length=1)] | None = None
    """Instead of hold_stretches: hold levels as G = W_eff H in r Wc; each level's stretch
    is solved from W_eff of the uncracked structure (summary.json records both)."""
    ramp_time: Positive = 1.0
    """The top edge reaches the hold stretch linearly over this time."""
    max_time: Positive = 400.0
    """Hold each level at most this long (from t = 0)."""
    stop_before_end: NonNegative = 5.0
    """Stop a level once the crack tip is this close to the far end."""
    arrest_time: Positive = 40.0
    """A crack whose tip advanced less than arrest_distance in this long has arrested."""
    arrest_distance: Positive = 1.0
    """See arrest_time."""
    steady_window: tuple[float, float] = (0.3, 0.85)
    """Fractions of the path from pre-crack tip to the far end between which v is fitted."""
    tip_threshold: Fraction = 0.5
    """The tip is the farthest point of the crack line where phi is below this value."""
    treadmill_path: Positive | None = None
    """A lattice strip only: run the crack this far beyond the pre-crack tip (lengths in
    r) on a treadmill, whose every field is shifted back one cell width each time the tip
    has advanced one, so the tip stays near the pre-crack tip and a short strip holds any
    path; steady_window is then a fraction of this path, and stop_before_end does not
    apply. Needs mesh.periodic and P1 elements. null: no shifts, the crack runs
    to the far end."""

    @model_validator(mode="after")
    def _consistent(self) -> Loading:
        lo, hi = self.steady_window
        if not 0 <= lo < hi <= 1:
            raise ValueError(
                f"steady_window {list(self.steady_window)} must satisfy 0 <= a < b <= 1"
            )
        if self.ramp_time >= self.max_time:
            raise ValueError(f"ramp_time ({self.ramp_time}) must be shorter than max_time")
        if self.hold_stretches is None and self.hold_G is None:
            raise ValueError("give the hold levels as hold_stretches or hold_G")
        if self.hold_stretches and len(set(self.hold_stretches)) != len(self.hold_stretches):
            raise ValueError(f"hold_stretches {self.hold_stretches} repeats a value")
        if self.hold_G is not None:
            if "hold_stretches" in self.model_fields_set and self.hold_stretches is not None:
                raise ValueError(
                    "give either hold_G or hold_stretches, not both "
                    "(--set loading.hold_stretches=null removes a file's stretches)"
                )
            if len(set(self.hold_G)) != len(self.hold_G):
                raise ValueError(f"hold_G {self.hold_G} repeats a value")
        return self


# ---------------------------------------------------------------------------- solver
class Solver(Section):
    elements: Literal["P1P1", "P2P1", "MINI", "P1_compressible"] = "P1P1"
    """Discretisation of (u, p); phi is always P1. P1P1: linear u and p (not inf-sup
    stable; see pressure_stabilisation). P2P1: Taylor-Hood. MINI: linear u enriched with
    a cubic bubble, linear p (stable). P1_compressible: displacement only, p eliminated
    (W = g Ws0 + g^2 K/2 (det F - 1)^2, the same continuum model), for scenes where
    incompressibility does not matter (it locks as K/mu grows)."""
    pressure_stabilisation: Annotated[float, Field(ge=0.0, le=10.0)] = 0.0
    """Brezzi-Pitkaranta coefficient alpha for P1P1: adds -alpha h^2/(2 mu) |Grad p|^2 to
    the energy (h the cell diameter; mu the intact shear modulus, mu1 + mu2 for dn_gel);
    0 = off. Only with elements P1P1."""
    quadrature_degree: Annotated[int, Field(ge=1, le=30)] | None = None
    """Quadrature degree of the energy, viscous and measured-energy integrals; null = the
    degree UFL estimates (exact for the polynomial integrands: 5 for P1P1's Jacobian, 12
    for P2P1, 19 for MINI, whose cubic bubble makes it slow). The phase kinetics keeps its
    vertex rule."""
    strategy: Literal["monolithic", "staggered"] = "monolithic"
    """monolithic: one bound-constrained Newton solve of (u, p, phi) a step. staggered:
    alternate minimisation, (u, p) with phi fixed, then phi with (u, p) fixed under the
    bounds, repeated until phi changes by less than staggered_tolerance."""
    staggered_tolerance: Positive = 1.0e-6
    """Staggered: the alternation stops when the largest nodal change of phi is below this."""
    staggered_max_iterations: Annotated[int, Field(ge=1, le=10000)] = 200
    """Staggered: alternations allowed a step; a step that needs more is accepted but
    counted (staggered_unconverged) and reported as a failure."""
    irreversibility: bool = True
    """Debug only: false drops the bound phi <= phi_n, so phi may heal; the run then
    reports every rise of phi as a failure."""
    checkerboard_bound: Positive = 1.0
    """Failure detection: largest allowed pressure-oscillation indicator, a number in
    [0, 4] (0 smooth, 4 a gradient that flips from element to element; see
    docs/stability.md). Measured on tests/cases/tiny_strip.yaml: about 0.35 with P2P1 and
    MINI, 1.4 with P1P1 at the default K/mu = 1000, 0.46 with P1P1 stabilised (0.1)."""
    on_failure: Literal["stop", "warn", "strict"] = "stop"
    """What a detected failure does; every one is logged and listed under the level's
    solver.failures. stop: phi rising or staggered alternations exhausted end the level
    (run_status solver_failed, with the reason), a pressure checkerboard only warns.
    warn: nothing ends the level. strict: a checkerboard ends it too."""
    dt_initial: Positive = 0.01
    """First step of each level."""
    dt_min: Positive = 1.0e-7
    """A level stops (status solver_failed, results kept) when steps must shrink below this."""
    dt_max: Positive = 2.0
    """Largest step."""
    damage_increment: Fraction = 0.1
    """Step control: the largest drop of phi at a node allowed in one step."""
    error_tolerance: Positive | None = None
    """Step control: the largest local error estimate of phi allowed in a step, the
    largest nodal difference between the converged phi and phi_n + dt (phi_n - phi_n-1)/dt_n,
    which grows like dt^2 phi''. The next step is sized to meet it (it may shrink to a tenth
    a step), so steps shorten while a ligament's damage accelerates towards its rupture,
    before Newton fails. null: off (the steps follow target_iterations and damage_increment
    only). See docs/performance.md, "Time stepping: the honeycomb"."""
    time_scheme: Literal["euler", "bdf2"] = "euler"
    """Time discretisation of the rates (the phase kinetics and the viscous stress): euler,
    backward Euler (first order); bdf2, the variable-step two-step backward differentiation
    formula through the last two accepted states (second order; backward Euler for a
    level's first step). See docs/performance.md, "Time stepping: the honeycomb"."""
    predictor: Literal["constant", "linear"] = "linear"
    """Newton's starting guess for a step: the last accepted state (constant), or that state
    carried on at the last accepted step's rate, w_n + dt (w_n - w_n-1)/dt_n (linear; the
    bounds then project it). See docs/performance.md for what each costs."""
    target_iterations: Annotated[int, Field(ge=1, le=50)] = 5
    """Steps grow while Newton needs fewer iterations than this and shrink above it."""
    max_iterations: Annotated[int, Field(ge=2, le=200)] = 12
    """Newton iterations before a step counts as failed (and is retried smaller)."""
    rtol: Positive = 1.0e-9
    """SNES relative tolerance on the residual norm."""
    atol: Positive = 1.0e-9
    """SNES absolute tolerance on the residual norm."""
    active_set: Literal["reduced", "fixed_pattern", "reduced_kept"] = "reduced"
    """How the bound-constrained Newton solves its linear systems. reduced: PETSc's
    vinewtonrsls, which extracts the matrix of the free dofs, a different size whenever the
    active set changes, so the direct solver analyses it afresh every iteration.
    fixed_pattern: the same active-set Newton with the bound dofs eliminated in place (rows
    and columns zeroed, 1 on the diagonal), so the matrix keeps one sparsity pattern and
    its symbolic factorisation is reused. reduced_kept: vinewtonrsls's reduced matrix,
    kept while the active set does not change, so that the direct solver analyses it only
    when it does: the same iterates as reduced, 1.2-1.4x faster on tall reduced strips.
    See docs/performance.md for what each costs."""
    linear_solver: Literal["lu", "lagged_lu"] = "lu"
    """How each Newton iteration's linear system is solved. lu: a fresh LU factorisation
    (MUMPS) of the Jacobian every iteration. lagged_lu (needs active_set fixed_pattern):
    GMRES on the current Jacobian, right-preconditioned by the last LU factorisation, which
    is kept across Newton iterations and time steps and redone only when GMRES needed more
    than lagged_lu_iterations iterations or failed. The Newton iterates agree with lu's to
    lagged_lu_rtol. See docs/performance.md for what each costs."""
    lagged_lu_iterations: Annotated[int, Field(ge=1, le=200)] = 8
    """lagged_lu: refactorise for the next solve when GMRES needed more iterations than
    this; a solve that fails within 5 times as many is redone on a fresh factorisation."""
    lagged_lu_rtol: Annotated[float, Field(gt=0.0, lt=1.0)] = 1.0e-10
    """lagged_lu: GMRES relative tolerance on the true (unpreconditioned) residual."""
    petsc_options: dict[str, str | int | float | bool] = {}
    """Extra PETSc options merged over the defaults (prefix-free keys)."""

    @model_validator(mode="after")
    def _consistent(self) -> Solver:
        self._petsc_options_checks()
        if not self.dt_min <= self.dt_initial <= self.dt_max:
            raise ValueError(
                f"need dt_min <= dt_initial <= dt_max, got {self.dt_min}, "
                f"{self.dt_initial}, {self.dt_max}"
            )
        if self.target_iterations >= self.max_iterations:
            raise ValueError("target_iterations must be smaller than max_iterations")
        if self.linear_solver == "lagged_lu" and self.active_set != "fixed_pattern":
            raise ValueError(
                "linear_solver lagged_lu needs active_set fixed_pattern (a kept "
                "factorisation must match the matrix size, which the reduced "
                "active set changes)"
            )
        if self.pressure_stabilisation > 0 and self.elements != "P1P1":
            raise ValueError(
                f"pressure_stabilisation is for elements P1P1 only, not {self.elements}"
            )
        return self

    def _petsc_options_checks(self) -> None:
        for key in self.petsc_options:
            if not key or key.startswith("-") or not key.replace("_", "").isalnum():
                raise ValueError(
                    f"{key!r} in petsc_options is not a PETSc option name "
                    f"(letters, digits and _, no leading -, e.g. "
                    f"snes_linesearch_type)"
                )
        snes = self.petsc_options.get("snes_type")
        if snes is not None and snes not in VI_SNES_TYPES:
            raise ValueError(
                f"snes_type {snes!r} in petsc_options does not support the bounds "
                f"of phi (irreversibility); use one of {', '.join(VI_SNES_TYPES)}"
            )


# ---------------------------------------------------------------------------- output
class Output(Section):
    directory: ResultsFolder = "results/{name}"
    """Results folder; {name} is replaced by the case name (the file's stem). Relative to
    the working directory; in a case file it must not lead outside it (use --out)."""
    field_interval: Positive = 10.0
    """Write fields every this much simulated time (and at the end of each level)."""
    fields: bool = True
    """Write fields.xdmf/.h5 for each level (history.csv and summary.json always)."""
    checkpoint_interval: Positive = 300.0
    """Write a restart checkpoint of the running level every this many wall-clock seconds
    (and at every field write); `softfoam run CASE --resume DIR` continues from it."""


class Case(Section):
    scene: Literal["fracture"] = "fracture"
    """fracture (this schema: a pre-cracked strip), or one of the scenes without a
    fracture mesh (uniaxial, magnet_chain, dn_composite), each with its own sections."""
    name: CaseName = "case"
    """Names the results folder; defaults to the case file's stem."""
    geometry: Geometry
    mesh: MeshSpec
    material: Material
    loading: Loading
    solver: Solver
    output: Output
    steady: Steady | None = None
    """A steady-state scene (softfoam_app/steady.py): the crack solved in its own frame at
    given speeds or G; the loading levels are then not run. null: time stepping."""

    @model_validator(mode="after")
    def _cross_checks(self) -> Case:
        if self.material.kind == "dn_gel":
            self._dn_gel_checks()
        if self.steady is not None:
            check_steady_case(self)
        reduced = getattr(self.geometry, "reduced", False)
        if reduced:
            self._reduced_strip_checks()
        if self.mesh.line_grading != 1 and self.geometry.kind != "bulk_strip":
            raise ValueError(
                f"mesh.line_grading ({self.mesh.line_grading:g}) grades a bulk strip's band "
                f"towards its straight crack line; geometry.kind {self.geometry.kind!r} has "
                f"none (leave mesh.line_grading out)"
            )
        if self.mesh.band_pattern == "structured":
            self._structured_band_checks()
        if self.mesh.continuum_growth != 0 and not reduced:
            raise ValueError(
                f"mesh.continuum_growth ({self.mesh.continuum_growth:g}) grades a reduced "
                f"strip's continuum; this strip has none (give geometry.resolved_rows below "
                f"cells_y, or leave mesh.continuum_growth out)"
            )
        if self.mesh.continuum_growth_from != 0 and self.mesh.continuum_growth == 0:
            raise ValueError(
                f"mesh.continuum_growth_from ({self.mesh.continuum_growth_from:g}) is where "
                f"a graded continuum starts to grow; mesh.continuum_growth is 0, so nothing "
                f"grows (give mesh.continuum_growth, or leave mesh.continuum_growth_from out)"
            )
        if self.mesh.periodic and self.geometry.kind not in LATTICE_KINDS:
            raise ValueError(
                f"mesh.periodic: meshes a lattice strip as translates of one cell column; "
                f"geometry.kind {self.geometry.kind!r} is not a lattice (leave mesh.periodic "
                f"out)"
            )
        if self.mesh.cell_block != 1 and self.geometry.kind not in LATTICE_KINDS:
            raise ValueError(
                f"mesh.cell_block: a block of {self.mesh.cell_block} x {self.mesh.cell_block} "
                f"mirror cells measures a lattice's W_eff; geometry.kind "
                f"{self.geometry.kind!r} is none (leave mesh.cell_block out)"
            )
        # An external mesh is not refined by the mesh section: its band does not apply.
        if (
            self.geometry.kind != "mesh_file"
            and self.mesh.band_half_height >= self.geometry.height / 2
        ):
            raise ValueError(
                f"mesh.band_half_height ({self.mesh.band_half_height}) must be smaller than "
                f"half the geometry height ({self.geometry.height / 2})"
            )
        if self.loading.treadmill_path is not None:
            self._treadmill_checks()
        elif getattr(self.geometry, "resolved_ahead", None) is not None:
            raise ValueError(
                "geometry.resolved_ahead: a band that ends ahead of the pre-crack's tip needs "
                "a treadmill (loading.treadmill_path) to hold the tip there, or the crack "
                "would run into the continuum, which cannot break; give treadmill_path or "
                "leave resolved_ahead out"
            )
        path = self.geometry.length - self.geometry.precrack_length
        if self.loading.treadmill_path is None and self.loading.stop_before_end >= path:
            raise ValueError(
                f"loading.stop_before_end ({self.loading.stop_before_end}) must be shorter than "
                f"the crack's path, geometry.length - precrack_length ({path:.6g}): every "
                f"level would stop at once"
            )
        if self.output.fields:
            self._field_interval_checks()
        cells = estimate_cells(self.geometry, self.mesh)
        if cells is not None and cells > self.mesh.max_cells:
            raise ValueError(
                f"mesh.size_band and mesh.size_far give about {cells:.3g} cells (estimated "
                f"from the strip's size before meshing), more than mesh.max_cells = "
                f"{self.mesh.max_cells}; make the sizes larger or the strip smaller, or raise "
                f"mesh.max_cells if this machine has the memory"
            )
        return self

    def _reduced_strip_checks(self) -> None:
        """What a reduced strip (geometry.resolved_rows) needs of the other sections."""
        geo = self.geometry
        if self.material.kind != "foam":
            raise ValueError(
                f"geometry.resolved_rows: the reduced strip's continuum stands for an intact "
                f"foam structure; material.kind {self.material.kind!r} is not one (leave "
                f"resolved_rows out)"
            )
        if self.solver.elements == "P2P1":
            # Measured (docs/theory/reduced_strip.md, "P2P1 walls in the fracture strip"):
            # the quadratic continuum cells at the band's edge fold under the walls' ends
            # on the loading ramp, and every step then fails.
            raise ValueError(
                "solver.elements: P2P1 does not run in a reduced strip (geometry."
                "resolved_rows): the continuum's quadratic cells at the band's edge fold "
                "under the walls' ends on the loading ramp; use P1P1, or leave resolved_rows "
                "out to resolve every row with P2P1"
            )
        edge = band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
        if self.mesh.band_half_height >= edge:
            raise ValueError(
                f"mesh.band_half_height ({self.mesh.band_half_height:g}) reaches the edge of "
                f"the resolved band (y = {edge:.4g} for geometry.resolved_rows = "
                f"{geo.resolved_rows}): resolve more rows or narrow the refined band"
            )

    def _treadmill_checks(self) -> None:
        """What a treadmill (solve/treadmill.py) needs: a periodic lattice, P1 fields."""
        geo = self.geometry
        if geo.kind not in LATTICE_KINDS:
            raise ValueError(
                f"loading.treadmill_path: a treadmill shifts the fields by the lattice's "
                f"cell width; geometry.kind {geo.kind!r} is not a lattice "
                f"({', '.join(LATTICE_KINDS)}): leave treadmill_path out"
            )
        if self.solver.elements not in ("P1P1", "P1_compressible"):
            raise ValueError(
                f"loading.treadmill_path: the shift interpolates P1 fields; "
                f"solver.elements {self.solver.elements} is not P1 (use P1P1 or "
                f"P1_compressible, or leave treadmill_path out)"
            )
        if not self.mesh.periodic:
            # Measured (docs/theory/reduced_strip.md, "A treadmill"): on gmsh's mesh of the
            # whole strip the interpolated state is out of balance where the shift ends.
            raise ValueError(
                "loading.treadmill_path: a treadmill needs mesh.periodic: true (a mesh whose "
                "columns are translates, which its shift maps node onto node)"
            )
        width = cell_size(geo.kind, geo.ligament_length)[0]
        ahead = geo.length - geo.precrack_length
        if ahead < 6 * width:
            # the tip moves within two periods of the pre-crack's tip, and the far end's
            # last two full columns are extrapolated from: they must lie clear of it
            raise ValueError(
                f"loading.treadmill_path: the strip ahead of the pre-crack "
                f"({ahead:.4g} r, geometry.length - precrack_length) must hold at least "
                f"6 cells of {width:.4g} r: the tip's two and the far field's"
            )

    def _field_interval_checks(self) -> None:
        interval, dt_min = self.output.field_interval, self.solver.dt_min
        if interval < dt_min:
            raise ValueError(
                f"output.field_interval ({interval:g}) is shorter than "
                f"solver.dt_min ({dt_min:g}): every step would be cut to it"
            )
        writes = self.loading.max_time / interval
        if writes > MAX_FIELD_WRITES:
            raise ValueError(
                f"output.field_interval ({interval:g}) asks for {writes:.3g} field "
                f"writes in loading.max_time ({self.loading.max_time:g}), more "
                f"than {MAX_FIELD_WRITES}; make it longer, or output.fields false"
            )

    def _dn_gel_checks(self) -> None:
        """What the DN-gel fracture model (models/dn_gel.py) supports of the solver section."""
        solver = self.solver
        if solver.elements not in ("P1P1", "P2P1", "MINI"):
            raise ValueError(
                f"solver.elements: the dn_gel model needs a pressure field "
                f"(P1P1, P2P1 or MINI), not {solver.elements}"
            )
        if solver.strategy != "monolithic":
            raise ValueError(
                "solver.strategy: dn_gel runs monolithic only (its history "
                "variable follows accepted monolithic steps)"
            )

    def _structured_band_checks(self) -> None:
        if self.geometry.kind != "bulk_strip":
            raise ValueError(
                f"mesh.band_pattern: structured grids a bulk strip's straight band; "
                f"geometry.kind {self.geometry.kind!r} has none (leave mesh.band_pattern out)"
            )
        h = self.mesh.size_band
        lengths = {
            "geometry.length": self.geometry.length,
            "geometry.precrack_length": self.geometry.precrack_length,
            "mesh.band_half_height": self.mesh.band_half_height,
        }
        for key, value in lengths.items():
            n = round(value / h)
            if n < 1 or abs(value - n * h) > 1e-9 * max(value, h):
                raise ValueError(
                    f"mesh.band_pattern: structured needs {key} ({value:g}) to be a whole "
                    f"multiple of mesh.size_band ({h:g}); use {max(n, 1) * h:g}, or "
                    f"band_pattern: unstructured"
                )

    def mesh_key(self) -> str:
        """A stable hash of what determines the mesh (geometry and mesh sections)."""
        payload = {
            # The continuum's fit settings do not change the mesh.
            # (a band to the strip's end keeps the keys of meshes cached before resolved_ahead)
            "geometry": self.geometry.model_dump(
                mode="json",
                exclude={"continuum"}
                | ({"resolved_ahead"} if _band_to_the_end(self.geometry) else set()),
            ),
            # line_grading moves the file's nodes after reading (geometry.grading).
            "mesh": self.mesh.model_dump(
                mode="json",
                exclude={"cache_dir", "max_cells", "line_grading"}
                # the default pattern keeps the keys of meshes cached before it was a key
                | ({"band_pattern"} if self.mesh.band_pattern == "unstructured" else set())
                | ({"cell_block"} if self.mesh.cell_block == 1 else set())
                | ({"periodic"} if not self.mesh.periodic else set())
                | ({"continuum_growth"} if self.mesh.continuum_growth == 0 else set())
                | ({"continuum_growth_from"} if self.mesh.continuum_growth_from == 0 else set()),
            ),
            "degree": 1,
            # Bump when a generator draws or meshes differently, to retire cached meshes.
            "generator_version": 3,
        }
        text = json.dumps(payload, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _band_to_the_end(geometry) -> bool:
    """A lattice strip whose band runs to the strip's end (no geometry.resolved_ahead)."""
    return getattr(geometry, "resolved_ahead", 0) is None


SECTIONS = ("geometry", "mesh", "material", "loading", "solver", "output")
