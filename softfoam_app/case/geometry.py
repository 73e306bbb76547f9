"""The geometry and mesh sections of a fracture case: strips, lattices, meshes from files."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from softfoam_app.case.fields import Folder, Fraction, NonNegative, Positive, Section
from softfoam_app.geometry.lattice_layout import cell_size, resolved_rows_problem, strip_height
from softfoam_app.geometry.serpentine_layout import check_fillet, solve_width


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
# Lattices with a six-fold axis: their small-strain elasticity is isotropic, which the
# reduced strip's continuum takes for its shear modulus (measure/homogenise.py).
SIX_FOLD = ("honeycomb_zigzag", "honeycomb_armchair", "triangle")


class Continuum(Section):
    """The homogenised continuum of a reduced strip (geometry.resolved_rows): how it is
    fitted to the structure's mirror cell (docs/theory/reduced_strip.md)."""

    tolerance: Annotated[float, Field(gt=0, le=0.1)] = 0.005
    """Largest relative error of the fitted W_eff, nominal stress and lateral stretch on
    the free uniaxial path, and of g(s), at the measured stretches the fit leaves out; a fit
    that misses it is refused before meshing. The energy off the path (the cell held at
    other lateral stretches) is fitted by least squares and its error recorded, not held."""
    stretch_step: Annotated[float, Field(gt=0, le=0.2)] = 0.025
    """Stretch step of the mirror-cell curve the continuum is fitted to (from stretch 1)."""
    max_stretch: Annotated[float, Field(gt=1)] | None = None
    """Largest stretch of that curve; null: 1.2 times the largest hold stretch. Beyond it
    the law continues smoothly (its Taylor expansion), untested against the cell."""
    shear_modulus: Positive | None = None
    """A constant shear modulus g for the continuum (W gains g/2 q/(1 - q),
    q = C12^2/(C11 C22)), times shear_factor. null: g(s) measured on the mirror cell (its
    tangent response to a small shear at every stretch of the curve)."""
    shear_factor: Annotated[float, Field(ge=1, le=100)] = 1.0
    """Multiplies the continuum's g (a sensitivity study; 1: as measured or given)."""
    offset_degree: Annotated[int, Field(ge=2, le=8)] = 2
    """Degree of the polynomial in r = ln(lateral stretch / free lateral stretch) fitted to
    the cell held off its free lateral stretch; 2: the lateral stiffness only (convex)."""
    offset_limit: Positive | None = None
    """Fit that polynomial to the cell's states within |r| <= offset_limit only; null: every
    offset measured (-0.8 to 1.5, as far as the cell converges). A small limit (0.1-0.3)
    gives the cell's lateral stiffness on its free path (summary.json: the ratio, law over
    cell, errors.lateral.stiffness_ratio), the full range a stiffness that fits the states
    far off it."""
    viscosity_factor: Annotated[float, Field(gt=0, le=100)] = 1.0
    """Multiplies the continuum's viscosity fraction f(s) (a sensitivity study; 1: as
    measured on the cell's free path)."""


MIN_AHEAD = 4
"""The fewest cells a band may end ahead of the pre-crack's tip (geometry.resolved_ahead)."""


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
    resolved_rows: int | None = None
    """Reduced strip: resolve the lattice in this many cell rows on each side of the crack
    line and stand a homogenised continuum of the same structure (fitted to its mirror
    cell, section continuum) beyond them, up to cells_y rows; null resolves every row.
    Honeycombs and the triangle lattice only. Measured on the 9 % zigzag (2026-12-22,
    docs/theory/reduced_strip.md): G_released within 1 % of the resolved strip's; the
    crack speed 8.5 % slow with 2 rows, 0-4.5 % with 3, 1.8 % with 4 (16 x 8 cells); on
    the 24-cell strips Gamma_0 within 0.9 % and v within 2.1 % of the resolved strips'
    with 3 of 4 and 4 of 8 rows resolved. The armchair's and the triangle's band holds
    half a row more (it ends on the slanted walls' midpoints); the 9 % armchair runs with
    6 or 9 resolved rows, its crack 6-7 % fast at 0.5 elements across, where its mirror
    cell (and so the continuum) is 4-5 % stiffer than the strip's walls; 3.2 % fast with
    mesh.cell_block 2 (2026-12-23)."""
    resolved_behind: Annotated[int, Field(ge=1)] | None = None
    """Reduced strip: resolve the band only from this many cells behind the pre-crack's tip
    (from a vertical line that cuts walls between their ends, left free) and leave the
    pre-cracked band before it out. A crack needs a pre-crack about as long as the strip
    is tall to start, and that part of the band only hangs, unloaded, from the continuum
    above it, which moves there as a rigid body. Half models only; null: the band runs the
    whole length."""
    resolved_ahead: Annotated[int, Field(ge=1)] | None = None
    """Reduced strip: end the band at least this many cells ahead of the pre-crack's tip
    (4 or more; at the first column cut beyond, a whole number of cells after the band's
    start, which crosses the slanted walls between their ends) and stand the continuum for
    the strip beyond it, crack line included. Only with a treadmill
    (loading.treadmill_path), which holds the tip within two cells of the pre-crack's tip,
    so the crack never reaches the continuum; after each shift the walls that enter the
    band are relaxed at once (docs/theory/reduced_strip.md, "A band that ends ahead of the
    tip"). Half models only; null: the band runs to the strip's end."""
    continuum: Continuum = Continuum()
    """The reduced strip's continuum fit (used only with resolved_rows)."""

    @model_validator(mode="after")
    def _consistent(self) -> Lattice:
        if self.precrack_cells >= self.cells_x:
            raise ValueError(
                f"precrack_cells ({self.precrack_cells}) must be smaller than "
                f"cells_x ({self.cells_x})"
            )
        if self.resolved_rows is not None:
            problem = resolved_rows_problem(self.resolved_rows, self.cells_y)
            if problem:
                raise ValueError(problem.removeprefix("geometry."))
            if self.kind not in SIX_FOLD:
                raise ValueError(
                    f"resolved_rows: the reduced strip's continuum takes its shear modulus "
                    f"from the small-strain isotropy of lattices with a six-fold axis "
                    f"({', '.join(SIX_FOLD)}); {self.kind} has none: leave resolved_rows "
                    f"out (resolve the whole strip)"
                )
        if self.resolved_behind is not None:
            if not self.reduced:
                raise ValueError(
                    "resolved_behind: only a reduced strip (resolved_rows below cells_y) has "
                    "a continuum to hold the strip above a shortened band; give "
                    "resolved_rows or leave resolved_behind out"
                )
            if self.resolved_behind >= self.precrack_cells:
                raise ValueError(
                    f"resolved_behind ({self.resolved_behind}) must be smaller than "
                    f"precrack_cells ({self.precrack_cells}): give at most "
                    f"{self.precrack_cells - 1}, or leave it out to resolve the whole band"
                )
            if not self.half_model:
                raise ValueError(
                    "resolved_behind: a band that starts behind the pre-crack's tip is "
                    "built for a half model only (the pre-crack on its free bottom edge); "
                    "set half_model: true or leave resolved_behind out"
                )
        if self.resolved_ahead is not None:
            if not self.reduced:
                raise ValueError(
                    "resolved_ahead: only a reduced strip (resolved_rows below cells_y) has "
                    "a continuum to stand for the strip beyond a shortened band; give "
                    "resolved_rows or leave resolved_ahead out"
                )
            if not self.half_model:
                raise ValueError(
                    "resolved_ahead: a band that ends ahead of the pre-crack's tip is built "
                    "for a half model only; set half_model: true or leave resolved_ahead out"
                )
            if self.resolved_ahead < MIN_AHEAD:
                # Measured (docs/theory/reduced_strip.md, "A band that ends ahead"): with 2
                # the 8-row strip stops at its first shift, the tip's broken walls a cell
                # from the band's end; 4 runs.
                raise ValueError(
                    f"resolved_ahead ({self.resolved_ahead}): the band must end at least "
                    f"{MIN_AHEAD} cells ahead of the pre-crack's tip (the treadmill holds the "
                    f"tip up to two cells beyond it, and the walls it breaks must stay clear "
                    f"of the band's end); give {MIN_AHEAD} or more"
                )
            room = self.cells_x - self.precrack_cells
            if self.resolved_ahead >= room:
                raise ValueError(
                    f"resolved_ahead ({self.resolved_ahead}) must be smaller than the cells "
                    f"ahead of the pre-crack, cells_x - precrack_cells ({room}): give at "
                    f"most {room - 1}, or leave it out to resolve the band to the end"
                )
        # (the defaults themselves are accepted: case.resolved.yaml writes them out)
        if self.resolved_rows is None and self.continuum != Continuum():
            raise ValueError(
                "continuum: fit settings without geometry.resolved_rows (a reduced strip) "
                "are never used; give resolved_rows or leave continuum out"
            )
        if self.half_model and self.kind not in SYMMETRIC_CRACK_LINE:
            raise ValueError(
                f"half_model: the crack line of {self.kind} is not a mirror line of the "
                f"lattice; set half_model: false (a half model is exact only for "
                f"{', '.join(SYMMETRIC_CRACK_LINE)})"
            )
        return self

    @property
    def reduced(self) -> bool:
        """A reduced strip: the lattice resolved in fewer rows than the strip has."""
        return self.resolved_rows is not None and self.resolved_rows < self.cells_y

    @property
    def _cell(self) -> tuple[float, float]:

        return cell_size(self.kind, self.ligament_length)

    @property
    def length(self) -> float:
        return self.cells_x * self._cell[0]

    @property
    def height(self) -> float:
        """Undeformed height H of the whole strip (both halves)."""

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

        if self.folds % 2 == 0:
            raise ValueError(
                f"folds ({self.folds}) must be odd: the middle fold of each "
                f"ligament lies on its mirror line, the crack line"
            )
        if self.precrack_cells >= self.cells_x:
            raise ValueError(
                f"precrack_cells ({self.precrack_cells}) must be smaller than "
                f"cells_x ({self.cells_x})"
            )
        width = solve_width(
            self.cell_size,
            self.ligament_thickness,
            self.folds,
            self.volume_fraction,
            self.fillet_radius,
        )
        check_fillet(self.cell_size, self.ligament_thickness, self.folds, width, self.fillet_radius)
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
            raise ValueError(
                "no such mesh file"
                + (
                    ""
                    if path.is_absolute()
                    else " (in a case file, a relative path is relative to its folder)"
                )
            )
        suffixes = [s.lower() for s in path.suffixes]
        known = any(
            "".join(suffixes[i:]) in meshio.extension_to_filetypes for i in range(len(suffixes))
        )
        if not known:
            raise ValueError(
                f"meshio reads no format with the extension of {path.name!r} "
                f"(known: {', '.join(sorted(meshio.extension_to_filetypes))})"
            )
        _sniff_mesh_file(path, suffixes[-1])
        return os.path.abspath(path)

    @field_validator("markers")
    @classmethod
    def _known_names(cls, value: dict[str, int]) -> dict[str, int]:
        unknown = sorted(set(value) - set(MARKER_NAMES))
        if unknown:
            raise ValueError(
                f"unknown marker name(s) {', '.join(map(repr, unknown))} "
                f"(allowed: {', '.join(MARKER_NAMES)})"
            )
        for tag in sorted(set(value.values())):
            names = [name for name, t in value.items() if t == tag]
            if len(names) > 1:
                raise ValueError(
                    f"tag {tag} is given to {' and '.join(names)}; each boundary needs its own tag"
                )
        return value

    @model_validator(mode="after")
    def _consistent(self) -> MeshFile:
        if not self.solid:
            raise ValueError(
                "only solid strips for now: W_eff of an arbitrary porous mesh "
                "is not available (no closed form, no mirror cell); use a "
                "lattice kind (got false)"
            )
        required = ["top", "right", "precrack", "symmetry" if self.half_model else "bottom"]
        missing = [name for name in required if name not in self.markers]
        if missing:
            model = "a half model" if self.half_model else "a full model (half_model: false)"
            raise ValueError(
                f"missing {', '.join(missing)} in markers ({model} needs {', '.join(required)})"
            )
        if self.precrack_length >= self.length:
            raise ValueError(
                f"precrack_length ({self.precrack_length}) must be shorter than "
                f"length ({self.length})"
            )
        return self


# How the files of common formats begin; a file that does not is refused before meshing.
_MESH_SIGNATURES = {
    ".msh": (b"$MeshFormat",),
    ".vtk": (b"# vtk DataFile",),
    ".vtu": (b"<",),
    ".xdmf": (b"<",),
    ".xml": (b"<",),
    ".med": (b"\x89HDF\r\n\x1a\n",),
    ".h5": (b"\x89HDF\r\n\x1a\n",),
}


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
        raise ValueError(
            f"{path.name} does not look like a {suffix} file (it starts with "
            f"{head[:16]!r}, not {signatures[0]!r})"
        )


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
    line_grading: Annotated[float, Field(gt=0, le=1)] = 1.0
    """Bulk strips: the height of the band's first row of cells at the crack line, as a
    fraction of size_band (1 = not graded). The band's nodes move towards the line,
    y -> Y s(y/Y) with s(t) = t - (1 - a) t (1 - t)^2 (Y = band_half_height), no nodes
    added; the rows grow back to size_band at the band's edge. 0.25 removes most of the
    error of slow cracks that the first row's height makes (docs/steady_state.md)."""
    band_pattern: Literal["unstructured", "structured"] = "unstructured"
    """Bulk strips: how the band (|y| <= band_half_height, the strip's whole length) is
    triangulated. unstructured: gmsh's frontal-Delaunay triangles of about size_band.
    structured: a grid of size_band squares, each cut into two right triangles with
    alternating diagonals, so that every stretch of the crack line meets the same cells
    (length, precrack_length and band_half_height must then be whole multiples of
    size_band)."""
    periodic: bool = False
    """Lattices: mesh the strip as translates of one cell column (the lattice cut a
    quarter cell from the mirror lines, across slanted or horizontal walls; a reduced
    strip's continuum from the corner of a wall's end on the band's edge), so that a
    shift by a cell width maps every node of a full column onto a node; loading.
    treadmill_path then shifts the fields exactly instead of interpolating them. false:
    gmsh meshes the strip as a whole."""
    cell_block: Annotated[int, Field(ge=1, le=8)] = 1
    """Lattices: W_eff (and a reduced strip's continuum) are measured on a block of
    cell_block x cell_block mirror cells, meshed as one. 1: the smallest mirror cell,
    whose walls on its edges are cut in half along their length or across it. Where
    elements are as wide as the walls or wider (elements_across_far near 1 or below),
    those half walls mesh differently from the strip's whole ones, and the cell can be
    stiffer or softer than the strip: the 9 % armchair at 0.5 across stores 4.2 % more
    than its strip at stretch 2.08 with 1, 1.8 % with 2, 0.4 % with 4 (3 puts its reduced
    strip's crack within 1 % of the resolved one's where they take one path), the 9 % zigzag's
    cell 1.2 % less than its blocks (docs/theory/reduced_strip.md, "The armchair's far
    field"); on the shipped mesh 1 and 2 agree within 0.05 %. Each doubling costs four
    times the cell's solves."""
    continuum_growth: Annotated[float, Field(ge=0, le=1)] = 0.0
    """Reduced strips (geometry.resolved_rows): how fast the continuum's elements grow
    away from the band, per unit distance from its edge: size = cell width + growth x
    distance. 0: a cell's width throughout. The far field's uniform stretch is the same on
    any mesh of P1 triangles, so G = W_eff H holds at any growth; what growth changes is
    how finely the continuum resolves the field about the tip. Not validated: on the
    32-row zigzag strip at the source's mesh 0.1 and 0.2 cut the dofs by 11-13 % and the
    time to t = 13 1.8-2.2x, but ran the crack 9-10 % slower, and 0.01 (3 % fewer dofs)
    6.3 % slower, Gamma_0 4.9 % higher (2026-12-24, docs/theory/reduced_strip.md, "A
    graded continuum"); a run with it warns."""
    continuum_growth_from: Annotated[float, Field(ge=0)] = 0.0
    """Reduced strips with continuum_growth: the distance (in r) from the band's edge over
    which the continuum's elements stay a cell wide before they grow (size = cell width +
    continuum_growth x max(0, distance - continuum_growth_from)). 0: they grow from the
    edge. On the 32-row zigzag strip at the source's mesh, at growth 0.2, 25.2 r (four
    rows) halved the graded crack's slowdown at G = 0.9104, to 4.6 %, and 50.4 r made it
    15 % (2026-12-24, docs/theory/reduced_strip.md, "A graded continuum")."""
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
