"""The case schema: every key, its type, its range and its default, in one place.

A case file is YAML with the sections geometry, mesh, material, loading, solver and
output. Units are those of the model's scales: lengths in units of the intrinsic length
r, energies and stresses in units of Wc, time in units of 1/(m Wc), as long as the
material keeps its defaults ``fracture_energy_density = intrinsic_length = mobility = 1``.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (BaseModel, Discriminator, Field, Tag, ValidationError, field_validator,
                      model_validator)

from . import safe_yaml
from .errors import CaseError
from .materials.dn_gel import DNGel
from .materials.scatter import Scatter
from .schema import (CaseName, Folder, Fraction, NonNegative, Positive, ResultsFolder,
                     Section)


# ---------------------------------------------------------------------------- geometry
class BulkStrip(Section):
    """A strip of solid without pores, pre-cracked from its left edge along the mid-line."""

    kind: Literal["bulk_strip"] = "bulk_strip"
    height: Positive = 20.0
    """Undeformed height H of the whole strip (G = W_eff H uses it, also in a half model)."""
    length: Positive = 60.0
    """Undeformed length L; the crack runs from the pre-crack tip towards x = L."""
    precrack_length: Positive = 10.0
    """Length of the pre-broken line (phi = 0) from the left edge along y = 0."""
    half_model: bool = True
    """Model the upper half with u_y = 0 on the crack line ahead of the pre-crack."""

    @model_validator(mode="after")
    def _precrack_inside(self) -> BulkStrip:
        if self.precrack_length >= self.length:
            raise ValueError(
                f"precrack_length ({self.precrack_length}) must be shorter than "
                f"length ({self.length})"
            )
        return self


LATTICE_KINDS = ("honeycomb_zigzag", "honeycomb_armchair", "triangle", "square", "square45")
# Lattices whose crack line is a mirror line of the structure (a half model is exact).
SYMMETRIC_CRACK_LINE = ("honeycomb_zigzag", "square")


class Lattice(Section):
    """A strip of a periodic foam of straight ligaments, pre-cracked from its left edge.

    The pores are the regular polygons of the tiling (hexagons, triangles or squares)
    inset by half the wall thickness, every corner rounded with the fillet radius. The
    crack line y = 0 crosses ligaments at their middle; the strip's edges lie on mirror
    lines of the lattice. Length, height and pre-crack are whole numbers of cells; the
    cell widths and heights of each kind are listed in the README.
    """

    kind: Literal["honeycomb_zigzag", "honeycomb_armchair", "triangle", "square", "square45"]
    ligament_length: Positive = 4.2
    """l, node-to-node length of a ligament."""
    volume_fraction: Fraction = 0.09
    """Target solid area fraction of the lattice, fillets included; sets the wall thickness."""
    fillet_radius: NonNegative = 1.0
    """Radius at every corner of every pore (reduced, with a warning, where a pore is too
    small for it)."""
    cells_x: Annotated[int, Field(ge=2, le=400)] = 12
    """Strip length in cells along the crack line."""
    cells_y: Annotated[int, Field(ge=1, le=200)] = 3
    """Strip half-height in cell rows above the crack line."""
    precrack_cells: Annotated[int, Field(ge=1)] = 2
    """Pre-broken length from the left edge, in cells along the crack line."""
    half_model: bool = True
    """Model the upper half with u_y = 0 on the crack line; only where the crack line is a
    mirror line (honeycomb_zigzag, square)."""

    @model_validator(mode="after")
    def _consistent(self) -> Lattice:
        if self.precrack_cells >= self.cells_x:
            raise ValueError(f"precrack_cells ({self.precrack_cells}) must be smaller than "
                             f"cells_x ({self.cells_x})")
        if self.half_model and self.kind not in SYMMETRIC_CRACK_LINE:
            raise ValueError(
                f"half_model: the crack line of {self.kind} is not a mirror line of the "
                f"lattice; set half_model: false (a half model is exact only for "
                f"{', '.join(SYMMETRIC_CRACK_LINE)})")
        return self

    @property
    def _cell(self) -> tuple[float, float]:
        from .geometry.lattice import cell_size

        return cell_size(self.kind, self.ligament_length)

    @property
    def length(self) -> float:
        return self.cells_x * self._cell[0]

    @property
    def height(self) -> float:
        """Undeformed height H of the whole strip (both halves)."""
        from .geometry.lattice import strip_height

        return strip_height(self.kind, self.ligament_length, self.cells_y)

    @property
    def precrack_length(self) -> float:
        return self.precrack_cells * self._cell[0]


class Serpentine(Section):
    """A strip of serpentine foam, pre-cracked from its left edge along a mirror line.

    A square lattice of node blocks (w x w squares, w the serpentine width) whose
    ligaments are meanders of constant wall thickness with rounded folds: each band
    segment between two blocks is cut by `folds` slits from alternating sides. The
    serpentine width is solved from the volume fraction. Length, height and pre-crack are
    whole numbers of cells; drawings and the choices made are in
    softfoam_app/geometry/serpentine.py and the README.
    """

    kind: Literal["serpentine"]
    cell_size: Positive = 18.8
    """a, node-to-node spacing of the square lattice (the source's unit cell)."""
    ligament_thickness: Positive = 1.0
    """t, wall thickness of the serpentine, runs and folds alike."""
    volume_fraction: Fraction = 0.5
    """Target solid area fraction, fillets included; sets the serpentine width w."""
    folds: Annotated[int, Field(ge=3, le=15)] = 3
    """Folds (slits) per ligament; odd, so that the middle fold lies on the mirror line."""
    fillet_radius: NonNegative = 1.0
    """Radius of the node blocks' convex corners (their re-entrant ones are rounded into
    the folds with half the slit width)."""
    cells_x: Annotated[int, Field(ge=2, le=200)] = 6
    """Strip length in cells along the crack line."""
    cells_y: Annotated[int, Field(ge=1, le=100)] = 1
    """Strip half-height in cells above the crack line."""
    precrack_cells: Annotated[int, Field(ge=1)] = 2
    """Pre-broken length from the left edge, in cells along the crack line."""
    half_model: bool = True
    """Model the upper half with u_y = 0 on the crack line (exact: it is a mirror line)."""

    @model_validator(mode="after")
    def _consistent(self) -> Serpentine:
        from .geometry.serpentine import check_fillet, solve_width

        if self.folds % 2 == 0:
            raise ValueError(f"folds ({self.folds}) must be odd: the middle fold of each "
                             f"ligament lies on its mirror line, the crack line")
        if self.precrack_cells >= self.cells_x:
            raise ValueError(f"precrack_cells ({self.precrack_cells}) must be smaller than "
                             f"cells_x ({self.cells_x})")
        width = solve_width(self.cell_size, self.ligament_thickness, self.folds,
                            self.volume_fraction, self.fillet_radius)
        check_fillet(self.cell_size, self.ligament_thickness, self.folds, width,
                     self.fillet_radius)
        return self

    @property
    def length(self) -> float:
        return self.cells_x * self.cell_size

    @property
    def height(self) -> float:
        """Undeformed height H of the whole strip (both halves)."""
        return 2 * self.cells_y * self.cell_size

    @property
    def precrack_length(self) -> float:
        return self.precrack_cells * self.cell_size


MARKER_NAMES = ("bottom", "right", "top", "left", "symmetry", "precrack")


class MeshFile(Section):
    """A strip of bulk solid read from a mesh file that meshio reads (gmsh .msh, .vtu, ...).

    The same frame as bulk_strip: crack line y = 0, pre-crack from x = 0 to
    precrack_length, 0 <= x <= length, y up to height/2 (from 0 in a half model, from
    -height/2 otherwise). 2D triangles only; the boundary lines carry integer tags in the
    cell data array cell_data, named in markers. The file is converted once into the mesh
    cache (softfoam_app/geometry/external.py).
    """

    kind: Literal["mesh_file"]
    path: str
    """The mesh file; a relative path is relative to the case file's folder (the resolved
    case holds the absolute path)."""
    markers: dict[str, int]
    """Tag in the file of each boundary: top, right, precrack, and symmetry (half model) or
    bottom (full model); left is optional."""
    cell_data: str = "gmsh:physical"
    """Name of the meshio cell-data array that holds the tags."""
    height: Positive
    """Undeformed height H of the whole strip (G = W_eff H uses it, also in a half model)."""
    length: Positive
    """Undeformed length L; the crack runs from the pre-crack tip towards x = L."""
    precrack_length: Positive
    """Length of the pre-broken line (phi = 0) from the left edge along y = 0."""
    half_model: bool = True
    """The mesh is the upper half, with u_y = 0 on the crack line ahead of the pre-crack."""
    solid: bool = True
    """The strip is bulk solid, so W_eff has its closed form (porous meshes: not yet)."""

    @field_validator("path")
    @classmethod
    def _readable(cls, value: str) -> str:
        import meshio

        path = Path(value).expanduser()
        if path.is_dir():
            raise ValueError("is a folder, not a mesh file")
        if path.exists() and not path.is_file():
            raise ValueError("is not a regular file (a device, pipe or socket)")
        if not path.is_file():
            raise ValueError("no such mesh file"
                             + ("" if path.is_absolute() else
                                " (in a case file, a relative path is relative to its folder)"))
        suffixes = [s.lower() for s in path.suffixes]
        known = any("".join(suffixes[i:]) in meshio.extension_to_filetypes
                    for i in range(len(suffixes)))
        if not known:
            raise ValueError(f"meshio reads no format with the extension of {path.name!r} "
                             f"(known: {', '.join(sorted(meshio.extension_to_filetypes))})")
        _sniff_mesh_file(path, suffixes[-1])
        return os.path.abspath(path)

    @field_validator("markers")
    @classmethod
    def _known_names(cls, value: dict[str, int]) -> dict[str, int]:
        unknown = sorted(set(value) - set(MARKER_NAMES))
        if unknown:
            raise ValueError(f"unknown marker name(s) {', '.join(map(repr, unknown))} "
                             f"(allowed: {', '.join(MARKER_NAMES)})")
        for tag in sorted(set(value.values())):
            names = [name for name, t in value.items() if t == tag]
            if len(names) > 1:
                raise ValueError(f"tag {tag} is given to {' and '.join(names)}; each "
                                 f"boundary needs its own tag")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> MeshFile:
        if not self.solid:
            raise ValueError("only solid strips for now: W_eff of an arbitrary porous mesh "
                             "is not available (no closed form, no mirror cell); use a "
                             "lattice kind (got false)")
        required = ["top", "right", "precrack", "symmetry" if self.half_model else "bottom"]
        missing = [name for name in required if name not in self.markers]
        if missing:
            model = "a half model" if self.half_model else "a full model (half_model: false)"
            raise ValueError(f"missing {', '.join(missing)} in markers ({model} needs "
                             f"{', '.join(required)})")
        if self.precrack_length >= self.length:
            raise ValueError(f"precrack_length ({self.precrack_length}) must be shorter than "
                             f"length ({self.length})")
        return self


# How the files of common formats begin; a file that does not is refused before meshing.
_MESH_SIGNATURES = {".msh": (b"$MeshFormat",), ".vtk": (b"# vtk DataFile",),
                    ".vtu": (b"<",), ".xdmf": (b"<",), ".xml": (b"<",),
                    ".med": (b"\x89HDF\r\n\x1a\n",), ".h5": (b"\x89HDF\r\n\x1a\n",)}


def _sniff_mesh_file(path: Path, suffix: str) -> None:
    """Refuse an unreadable or empty mesh file, or one whose first bytes are not its format's."""
    try:
        with open(path, "rb") as stream:
            head = stream.read(64)
    except OSError as exc:
        raise ValueError(f"cannot read the mesh file ({exc.strerror})") from None
    if not head:
        raise ValueError("the mesh file is empty")
    signatures = _MESH_SIGNATURES.get(suffix)
    start = head.removeprefix(b"\xef\xbb\xbf").lstrip()
    if signatures and not any(start.startswith(sig) for sig in signatures):
        raise ValueError(f"{path.name} does not look like a {suffix} file (it starts with "
                         f"{head[:16]!r}, not {signatures[0]!r})")


Geometry = Annotated[BulkStrip | Lattice | Serpentine | MeshFile, Field(discriminator="kind")]
GEOMETRY_KINDS = ("bulk_strip", *LATTICE_KINDS, "serpentine", "mesh_file")


def is_lattice(kind: str) -> bool:
    """A foam of ligaments: W_eff on its mirror cell, the crack followed by ruptures."""
    return kind in LATTICE_KINDS or kind == "serpentine"


# ---------------------------------------------------------------------------- mesh
class MeshSpec(Section):
    size_band: Positive = 0.5
    """Element size in the band along the crack path (an upper bound for lattices)."""
    elements_across: Annotated[float, Field(ge=0.5, le=20)] = 3.0
    """Lattices: at least this many elements across a wall inside the band."""
    elements_across_far: Annotated[float, Field(ge=0.5, le=20)] = 1.5
    """Lattices: at least this many elements across a wall outside the band."""
    band_half_height: Positive = 3.0
    """The refined band spans this far on each side of the crack line."""
    size_far: Positive = 4.0
    """Element size far from the band."""
    transition: Positive = 10.0
    """Distance over which the size grows from size_band to size_far."""
    cache_dir: Folder = "meshes"
    """Generated meshes are cached here, keyed by a hash of the geometry and mesh sections
    (relative to the working directory)."""
    max_cells: Annotated[int, Field(ge=1)] = 2_000_000
    """Refuse, before meshing, a case whose mesh would have more cells than this, estimated
    from the geometry and the sizes (raise it for a machine with the memory)."""

    @model_validator(mode="after")
    def _sizes_ordered(self) -> MeshSpec:
        if self.size_far < self.size_band:
            raise ValueError(
                f"size_far ({self.size_far}) must not be smaller than size_band ({self.size_band})"
            )
        return self


ESTIMATE_CAP = 10**18


def _triangles(length: float, extent: float, band: float, transition: float,
               h_band: float, h_far: float) -> float:
    """Triangles of a strip side of this extent from the crack line: band, ramp, far field.

    A triangle of size h covers about sqrt(3)/4 h^2 (equilateral); in the ramp h grows
    linearly from h_band to h_far over transition, as gmsh's Box field does.
    """
    area = 3**0.5 / 4
    band = min(band, extent)
    ramp = min(transition, extent - band)
    far = extent - band - ramp
    slope = (h_far - h_band) / transition
    if slope > 0:
        ramp_cells = (1 / h_band - 1 / (h_band + slope * ramp)) / slope
    else:
        ramp_cells = ramp / h_band**2
    return length / area * (band / h_band**2 + ramp_cells + far / h_far**2)


def estimate_cells(geometry, mesh: MeshSpec) -> int | None:
    """About the number of cells of the strip's mesh; None for a mesh file.

    Lattices: the band and far sizes are those of geometry.lattice.element_sizes (finer for
    thin walls), over the solid fraction of the strip's area. For the seven cases in
    cases/ it is 5 to 11 % below gmsh's count. Absurd sizes give at most ESTIMATE_CAP.
    """
    if geometry.kind == "mesh_file":
        return None
    h_band, h_far, solid = mesh.size_band, mesh.size_far, 1.0
    if geometry.kind == "serpentine":
        thickness, solid = geometry.ligament_thickness, geometry.volume_fraction
    elif is_lattice(geometry.kind):
        from .geometry.lattice import solve_thickness

        thickness, _, solid = solve_thickness(geometry.kind, geometry.ligament_length,
                                              geometry.volume_fraction, geometry.fillet_radius)
    if is_lattice(geometry.kind):
        h_band = min(h_band, thickness / mesh.elements_across)
        h_far = max(h_band, min(h_far, thickness / mesh.elements_across_far))
    sides = 1 if geometry.half_model else 2
    try:
        total = solid * sides * _triangles(geometry.length, geometry.height / 2,
                                           mesh.band_half_height, mesh.transition, h_band, h_far)
    except (ZeroDivisionError, OverflowError):  # sizes too small for floating point
        return ESTIMATE_CAP
    return round(total) if total < ESTIMATE_CAP else ESTIMATE_CAP


# ---------------------------------------------------------------------------- material
class Foam(Section):
    """Chapter-2 model: neo-Hookean solid, g = 4 phi^3 - 3 phi^4, phi = 1 intact."""

    kind: Literal["foam"] = "foam"
    """foam (chapter 2, the default) or dn_gel (chapter 5)."""
    shear_modulus: Positive = 0.2
    """mu, initial shear modulus of the intact solid."""
    bulk_modulus: Positive = 200.0
    """K of the pressure term -p g (J - 1) - p^2/(2K); K >> mu makes it nearly incompressible."""
    fracture_energy_density: Positive = 1.0
    """Wc, the energy density that breaking costs."""
    intrinsic_length: Positive = 1.0
    """r = sqrt(kappa / Wc)."""
    mobility: Positive = 1.0
    """m in dphi/dt = -m <dW/dphi - kappa Lap phi>_+."""
    viscosity: NonNegative = 1.0e-4
    """eta in s = dW/dF + (eta/2) Grad(dx/dt)."""
    initial_phase: Annotated[float, Field(gt=0, le=1)] = 0.999
    """phi everywhere at t = 0; exactly 1 can never nucleate damage (g'(1) = 0)."""
    scatter: Scatter = Scatter()

    @property
    def kappa(self) -> float:
        return self.fracture_energy_density * self.intrinsic_length**2


def _material_kind(value: Any) -> str:
    """The material's kind; a material section without one is the chapter-2 foam."""
    if isinstance(value, dict):
        return value.get("kind", "foam")
    return getattr(value, "kind", "foam")


Material = Annotated[Annotated[Foam, Tag("foam")] | Annotated[DNGel, Tag("dn_gel")],
                     Discriminator(_material_kind)]
MATERIAL_KINDS = ("foam", "dn_gel")


# ---------------------------------------------------------------------------- loading
class Loading(Section):
    """Top edge ramped to each hold stretch, then held; one simulation per level."""

    hold_stretches: Annotated[list[Annotated[float, Field(gt=1)]], Field(min_length=1)] | None = [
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

    @model_validator(mode="after")
    def _consistent(self) -> Loading:
        lo, hi = self.steady_window
        if not 0 <= lo < hi <= 1:
            raise ValueError(f"steady_window {list(self.steady_window)} must satisfy 0 <= a < b <= 1")
        if self.ramp_time >= self.max_time:
            raise ValueError(f"ramp_time ({self.ramp_time}) must be shorter than max_time")
        if self.hold_stretches is None and self.hold_G is None:
            raise ValueError("give the hold levels as hold_stretches or hold_G")
        if self.hold_stretches and len(set(self.hold_stretches)) != len(self.hold_stretches):
            raise ValueError(f"hold_stretches {self.hold_stretches} repeats a value")
        if self.hold_G is not None:
            if "hold_stretches" in self.model_fields_set and self.hold_stretches is not None:
                raise ValueError("give either hold_G or hold_stretches, not both "
                                 "(--set loading.hold_stretches=null removes a file's stretches)")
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
    only). See docs/bench, "Time discretisation and step control"."""
    time_scheme: Literal["euler", "bdf2"] = "euler"
    """Time discretisation of the rates (the phase kinetics and the viscous stress): euler,
    backward Euler (first order); bdf2, the variable-step two-step backward differentiation
    formula through the last two accepted states (second order; backward Euler for a
    level's first step). See docs/bench, "Time discretisation and step control"."""
    predictor: Literal["constant", "linear"] = "linear"
    """Newton's starting guess for a step: the last accepted state (constant), or that state
    carried on at the last accepted step's rate, w_n + dt (w_n - w_n-1)/dt_n (linear; the
    bounds then project it). See docs/bench for what each costs."""
    target_iterations: Annotated[int, Field(ge=1, le=50)] = 5
    """Steps grow while Newton needs fewer iterations than this and shrink above it."""
    max_iterations: Annotated[int, Field(ge=2, le=200)] = 12
    """Newton iterations before a step counts as failed (and is retried smaller)."""
    rtol: Positive = 1.0e-9
    """SNES relative tolerance on the residual norm."""
    atol: Positive = 1.0e-9
    """SNES absolute tolerance on the residual norm."""
    active_set: Literal["reduced", "fixed_pattern"] = "reduced"
    """How the bound-constrained Newton solves its linear systems. reduced: PETSc's
    vinewtonrsls, which extracts the matrix of the free dofs, a different size whenever the
    active set changes, so the direct solver analyses it afresh every iteration.
    fixed_pattern: the same active-set Newton with the bound dofs eliminated in place (rows
    and columns zeroed, 1 on the diagonal), so the matrix keeps one sparsity pattern and
    its symbolic factorisation is reused. See docs/bench for what each costs."""
    linear_solver: Literal["lu", "lagged_lu"] = "lu"
    """How each Newton iteration's linear system is solved. lu: a fresh LU factorisation
    (MUMPS) of the Jacobian every iteration. lagged_lu (needs active_set fixed_pattern):
    GMRES on the current Jacobian, right-preconditioned by the last LU factorisation, which
    is kept across Newton iterations and time steps and redone only when GMRES needed more
    than lagged_lu_iterations iterations or failed. The Newton iterates agree with lu's to
    lagged_lu_rtol. See docs/bench for what each costs."""
    lagged_lu_iterations: Annotated[int, Field(ge=1, le=200)] = 8
    """lagged_lu: refactorise for the next solve when GMRES needed more iterations than
    this; a solve that fails within 5 times as many is redone on a fresh factorisation."""
    lagged_lu_rtol: Annotated[float, Field(gt=0.0, lt=1.0)] = 1.0e-10
    """lagged_lu: GMRES relative tolerance on the true (unpreconditioned) residual."""
    petsc_options: dict[str, str | int | float | bool] = {}
    """Extra PETSc options merged over the defaults (prefix-free keys)."""

    @model_validator(mode="after")
    def _consistent(self) -> Solver:
        if not self.dt_min <= self.dt_initial <= self.dt_max:
            raise ValueError(
                f"need dt_min <= dt_initial <= dt_max, got {self.dt_min}, "
                f"{self.dt_initial}, {self.dt_max}"
            )
        if self.target_iterations >= self.max_iterations:
            raise ValueError("target_iterations must be smaller than max_iterations")
        if self.linear_solver == "lagged_lu" and self.active_set != "fixed_pattern":
            raise ValueError("linear_solver lagged_lu needs active_set fixed_pattern (a kept "
                             "factorisation must match the matrix size, which the reduced "
                             "active set changes)")
        if self.pressure_stabilisation > 0 and self.elements != "P1P1":
            raise ValueError(f"pressure_stabilisation is for elements P1P1 only, not "
                             f"{self.elements}")
        return self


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

    @model_validator(mode="after")
    def _cross_checks(self) -> Case:
        if self.material.kind == "dn_gel":
            self._dn_gel_checks()
        # An external mesh is not refined by the mesh section: its band does not apply.
        if (self.geometry.kind != "mesh_file"
                and self.mesh.band_half_height >= self.geometry.height / 2):
            raise ValueError(
                f"mesh.band_half_height ({self.mesh.band_half_height}) must be smaller than "
                f"half the geometry height ({self.geometry.height / 2})"
            )
        cells = estimate_cells(self.geometry, self.mesh)
        if cells is not None and cells > self.mesh.max_cells:
            raise ValueError(
                f"mesh.size_band and mesh.size_far give about {cells:.3g} cells (estimated "
                f"from the strip's size before meshing), more than mesh.max_cells = "
                f"{self.mesh.max_cells}; make the sizes larger or the strip smaller, or raise "
                f"mesh.max_cells if this machine has the memory")
        return self

    def _dn_gel_checks(self) -> None:
        """What the DN-gel fracture model (dn_model.py) supports of the solver section."""
        solver = self.solver
        if solver.elements not in ("P1P1", "P2P1", "MINI"):
            raise ValueError(f"solver.elements: the dn_gel model needs a pressure field "
                             f"(P1P1, P2P1 or MINI), not {solver.elements}")
        if solver.strategy != "monolithic":
            raise ValueError("solver.strategy: dn_gel runs monolithic only (its history "
                             "variable follows accepted monolithic steps)")

    def mesh_key(self) -> str:
        """A stable hash of what determines the mesh (geometry and mesh sections)."""
        payload = {
            "geometry": self.geometry.model_dump(mode="json"),
            "mesh": self.mesh.model_dump(mode="json", exclude={"cache_dir", "max_cells"}),
            "degree": 1,
            # Bump when a generator draws or meshes differently, to retire cached meshes.
            "generator_version": 2,
        }
        text = json.dumps(payload, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


SECTIONS = ("geometry", "mesh", "material", "loading", "solver", "output")


def describe_defaults(model: type[BaseModel] = Case, indent: int = 0) -> str:
    """Every key with its default and its description, as commented YAML."""
    lines = []
    pad = "  " * indent
    for name, info in model.model_fields.items():
        sub = {"geometry": BulkStrip, "material": Foam}.get(name) if model is Case else None
        sub = sub or info.annotation
        comment = f"  # {info.description}" if info.description else ""
        if isinstance(sub, type) and issubclass(sub, BaseModel):
            lines.append(f"{pad}{name}:{comment}")
            lines.append(describe_defaults(sub, indent + 1))
            continue
        value = yaml.safe_dump(info.get_default(), default_flow_style=True)
        value = value.strip().removesuffix("...").strip()
        lines.append(f"{pad}{name}: {value}{comment}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------- loading files
def _parse_override(item: str) -> tuple[list[str], Any]:
    if "=" not in item:
        raise CaseError(f"--set {item!r}: expected KEY=VALUE, e.g. loading.ramp_time=2")
    key, raw = item.split("=", 1)
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        raise CaseError(f"--set {key}: value {raw!r} is not valid YAML ({exc})") from None
    return key.strip().split("."), value


def apply_overrides(data: dict, overrides: list[str], source: str) -> dict:
    for item in overrides:
        path, value = _parse_override(item)
        node = data
        for depth, part in enumerate(path[:-1]):
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                where = ".".join(path[: depth + 1])
                raise CaseError(f"{source}: --set {'.'.join(path)}: {where} is not a section")
            node = child
        node[path[-1]] = value
    return data


def _models_in(annotation) -> list[type[BaseModel]]:
    """The section classes inside an annotation (through Annotated and unions)."""
    import typing

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models_in(arg)]


def _format_error(source: str, err: dict, root: type[BaseModel] | None = None) -> str:
    """One line per pydantic error: "FILE: dotted.key: what was expected (got X)".

    root is the schema of the whole file (Case, or a scene's CASE).
    """
    import difflib
    import re
    import typing

    root = root or Case
    loc = [str(p) for p in err["loc"] if not str(p).startswith("function-after")]
    # Drop the discriminator tag pydantic inserts into the path of tagged unions.
    tag = None
    if len(loc) >= 2 and ((loc[0] == "geometry" and loc[1] in GEOMETRY_KINDS)
                          or (loc[0] == "material" and loc[1] in MATERIAL_KINDS)):
        tag, loc = loc[1], [loc[0]] + loc[2:]

    def model_at(path: list[str]) -> type[BaseModel] | None:
        """The section class that the dotted path points into (None: not a section)."""
        cls: type[BaseModel] = root
        for part in path:
            field = cls.model_fields.get(part)
            if field is None:
                return None
            ann = field.annotation
            subs = _models_in(ann)
            if len(subs) > 1 and tag is not None:  # a tagged union: pick the kind written
                subs = [t for t in subs if t.model_fields.get("kind")
                        and tag in typing.get_args(t.model_fields["kind"].annotation)] or subs
            if not subs:
                return None
            cls = subs[0]
        return cls

    msg = err["msg"].removeprefix("Value error, ")
    kind = err["type"]
    if kind == "missing" and loc and loc[-1].isdigit():
        msg = "missing: too few items"
    elif kind == "missing":
        msg = "required key is missing"
    elif kind == "extra_forbidden":
        parent = model_at(loc[:-1])
        allowed = list(parent.model_fields) if parent else []
        close = difflib.get_close_matches(loc[-1], allowed, n=1)
        msg = "unknown key"
        if close:
            msg += f"; did you mean {close[0]!r}?"
        if allowed:
            msg += f" (allowed: {', '.join(allowed)})"
    elif kind == "union_tag_invalid" and loc == ["geometry"]:
        loc.append("kind")
        msg = (f"unknown geometry kind, expected one of {', '.join(GEOMETRY_KINDS)} "
               f"(got {err['ctx']['tag']!r})")
    elif kind == "union_tag_invalid" and loc == ["material"]:
        loc.append("kind")
        msg = (f"unknown material kind, expected one of {', '.join(MATERIAL_KINDS)} "
               f"(got {err['ctx']['tag']!r})")
    elif kind == "value_error" and isinstance(err.get("input"), dict):
        # A cross-field check of a whole section: name the key it is about, preferring
        # one the file sets itself, e.g. solver.dt_min for "need dt_min <= dt_initial".
        section = model_at(loc)
        given = err["input"]
        candidates = []
        for word in re.findall(r"[A-Za-z_][A-Za-z0-9_.]*[A-Za-z0-9_]", msg):
            parts = word.split(".")
            if section and len(parts) == 1 and parts[0] in section.model_fields:
                candidates.append((parts[0] in given, loc + parts))
            elif len(parts) > 1:  # a dotted key, e.g. mesh.band_half_height at the top
                parent = model_at(loc + parts[:-1])
                if parent is None or parts[-1] not in parent.model_fields:
                    continue
                node = given
                for part in parts:
                    node = node.get(part) if isinstance(node, dict) else None
                candidates.append((node is not None, loc + parts))
        if candidates:
            loc = next((c for written, c in candidates if written), candidates[0][1])
    elif "input" in err and not isinstance(err["input"], dict):
        got = repr(err["input"])
        msg += f" (got {got if len(got) <= 300 else got[:200] + ' ...'})"
    key = ".".join(loc) or "(top level)"
    return f"{source}: {key}: {msg}"


_SCALAR_MEMBERS = ("str", "int", "float", "bool")


def _collapse_unions(errors: list[dict]) -> list[dict]:
    """One error per key whose value fits no member of a scalar union (petsc_options).

    pydantic reports each member (KEY.str, KEY.int, ...) on its own; one line says it all.
    """
    out, seen = [], set()
    for err in errors:
        loc = tuple(err["loc"])
        if loc and loc[-1] in _SCALAR_MEMBERS:
            if loc[:-1] not in seen:
                seen.add(loc[:-1])
                out.append({**err, "loc": loc[:-1], "type": "union",
                            "msg": "Input should be a string, an integer, a finite number or "
                                   "a boolean"})
            continue
        out.append(err)
    return out


def _arithmetic(source: str, exc: Exception) -> str:
    """A check that computes (lattice walls, a material's calibration) failed on the values.

    Seen with values far outside the model's units, e.g. ligament_length 1e300 (overflow)
    or a dn_gel yeoh_c2 of 1e300 (its calibration's root finder does not converge).
    """
    return (f"{source}: (top level): the case's numbers are too large or too small to compute "
            f"with ({type(exc).__name__}: {exc}); check the lengths, sizes and moduli for "
            f"values far outside the model's units")


def case_from_dict(data: Any, source: str = "<case>", overrides: list[str] | None = None):
    """Validate a case's data: a fracture Case, or the CASE of the scene it names."""
    if isinstance(data, dict) and data.get("scene", "fracture") != "fracture":
        return _scene_from_dict(data, source, overrides)
    if not isinstance(data, dict):
        raise CaseError(f"{source}: expected a mapping of sections {', '.join(SECTIONS)}"
                        f" (got {type(data).__name__})")
    for item in overrides or []:  # report a bad --set as FILE: KEY: ..., on one line
        key, eq, raw = item.partition("=")
        if not eq or not key.strip():
            raise CaseError(f"{source}: {key.strip() or '(no key)'}: --set expects KEY=VALUE, "
                            f"e.g. --set loading.ramp_time=2 (got {item!r})")
        try:
            yaml.safe_load(raw)
        except yaml.YAMLError as exc:
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise CaseError(f"{source}: {key.strip()}: --set value is not valid YAML, {problem} "
                            f"(got {raw!r})") from None
    try:
        data = apply_overrides(data, list(overrides or []), source)
    except CaseError as exc:
        text = str(exc)
        raise CaseError(text if text.startswith(f"{source}: ") else f"{source}: {text}") from None
    missing = [s for s in SECTIONS if s not in data]
    if missing:
        raise CaseError("\n".join(
            f"{source}: {s}: required section is missing (write `{s}: {{}}` to take every "
            f"default)" for s in missing))
    for section in SECTIONS:
        if data[section] is None:
            data[section] = {}
    if isinstance(data["geometry"], dict) and "kind" not in data["geometry"]:
        kinds = ", ".join(GEOMETRY_KINDS)
        raise CaseError(f"{source}: geometry.kind: required key is missing (one of {kinds})")
    try:
        return Case.model_validate(data)
    except ValidationError as exc:
        lines = [_format_error(source, e) for e in _collapse_unions(exc.errors())]
        raise CaseError("\n".join(lines)) from None
    except (ArithmeticError, RuntimeError) as exc:  # a check computing with absurd values
        raise CaseError(_arithmetic(source, exc)) from None


def _scene_from_dict(data: dict, source: str, overrides: list[str] | None):
    from .scenes import SCENES, case_model

    scene = data["scene"]
    if not isinstance(scene, str) or scene not in SCENES:
        raise CaseError(f"{source}: scene: unknown scene, expected one of fracture, "
                        f"{', '.join(SCENES)} (got {scene!r})")
    try:
        data = apply_overrides(data, list(overrides or []), source)
    except CaseError as exc:
        text = str(exc)
        raise CaseError(text if text.startswith(f"{source}: ") else f"{source}: {text}") from None
    try:
        model = case_model(scene)
    except ImportError as exc:
        raise CaseError(f"{source}: scene: {scene} is not available in this installation "
                        f"(cannot import {SCENES[scene]}: {exc})") from None
    for section, info in model.model_fields.items():  # `section:` alone takes its defaults
        if data.get(section, 0) is None and isinstance(info.annotation, type) \
                and issubclass(info.annotation, BaseModel):
            data[section] = {}
    try:
        return model.model_validate(data)
    except (ArithmeticError, RuntimeError) as exc:
        raise CaseError(_arithmetic(source, exc)) from None
    except ValidationError as exc:
        raise CaseError("\n".join(_format_error(source, e, model)
                                   for e in _collapse_unions(exc.errors()))) from None


def load_case(path: str | Path, overrides: list[str] | None = None):
    """Read, override and validate a case file. Raises CaseError with file and key path.

    The file is read within the limits of safe_yaml (size, aliases, nesting, duplicate
    keys) and its paths must follow check_paths; --set values are not restricted.
    """
    path = Path(path)
    data = safe_yaml.load(path)
    if data is None:
        raise CaseError(f"{path}: the case file is empty (expected the sections "
                        f"{', '.join(SECTIONS)}, or a scene)")
    if isinstance(data, dict):
        data.setdefault("name", path.stem)
        check_paths(data, path)
        resolve_relative_paths(data, path.parent)
    return case_from_dict(data, str(path), overrides)


def _inside(target: str, folder: Path) -> bool:
    """target lies in folder, judged on the normalised paths (symbolic links not followed)."""
    folder_text = os.path.abspath(folder)
    target_text = os.path.normpath(os.path.join(folder_text, target))
    return os.path.commonpath([folder_text, target_text]) == folder_text


def check_paths(data: dict, case_file: Path, cwd: Path | None = None) -> None:
    """The path policy of a case file's own data (before --set): relative paths stay home.

    output.directory and mesh.cache_dir are relative to the working directory and must
    not lead outside it (the results folder after {name} is filled in); a mesh_file's
    geometry.path is relative to the case file's folder and must stay inside that folder
    or the working directory. Absolute paths are taken as written: whoever writes one
    chooses where it points. Folders outside are reached with --out or --set.
    """
    cwd = Path.cwd() if cwd is None else cwd
    source = str(case_file)
    fix = "give the folder on the command line (--out, or --set KEY=PATH) or as an absolute path"
    output, mesh, geometry = (data.get(k) for k in ("output", "mesh", "geometry"))
    name = data.get("name")
    if isinstance(output, dict) and isinstance(output.get("directory"), str):
        pattern = output["directory"]
        try:
            folder = pattern.format(name=name) if isinstance(name, str) else pattern
        except (KeyError, IndexError, ValueError):
            folder = pattern  # the schema says what is wrong with the pattern
        if not Path(folder).is_absolute() and not _inside(folder, cwd):
            where = "" if folder == pattern else f" (with name {name!r}: {folder!r})"
            raise CaseError(f"{source}: output.directory: {pattern!r}{where} leads outside "
                            f"the working directory {cwd}; {fix}")
    if isinstance(mesh, dict) and isinstance(mesh.get("cache_dir"), str):
        cache = mesh["cache_dir"]
        if not Path(cache).is_absolute() and not _inside(cache, cwd):
            raise CaseError(f"{source}: mesh.cache_dir: {cache!r} leads outside the working "
                            f"directory {cwd}; {fix}")
    if (isinstance(geometry, dict) and geometry.get("kind") == "mesh_file"
            and isinstance(geometry.get("path"), str)):
        mesh_path = geometry["path"]
        if (not Path(mesh_path).expanduser().is_absolute()
                and not _inside(mesh_path, case_file.parent)
                and not _inside(os.path.join(case_file.parent, mesh_path), cwd)):
            raise CaseError(f"{source}: geometry.path: {mesh_path!r} leads outside the case "
                            f"file's folder and the working directory; move the mesh file "
                            f"there, or write its absolute path")


def resolve_relative_paths(data: dict, folder: Path) -> dict:
    """Make a mesh_file's relative geometry.path relative to folder (the case file's).

    Called on the file's own data, before --set overrides: a path given with --set is
    relative to the working directory, as on any command line.
    """
    geometry = data.get("geometry")
    if (isinstance(geometry, dict) and geometry.get("kind") == "mesh_file"
            and isinstance(geometry.get("path"), str)
            and not Path(geometry["path"]).expanduser().is_absolute()):
        geometry["path"] = str(folder / geometry["path"])
    return data
