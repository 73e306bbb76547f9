"""Serpentine layout maths: widths, slits, folds, solid fraction. No meshing, no schema."""

from __future__ import annotations

import math
from dataclasses import dataclass

from softfoam_app.geometry.lattice_layout import Segment, element_sizes

# Narrowest slit (in wall thicknesses) and shortest overlap of slits from the two sides
# (the fold centres' distance from the ligament axis, in wall thicknesses) allowed.
MIN_GAP = 0.25


MIN_FOLD_OFFSET = 1.0


_CORNER = 1 - math.pi / 4  # area of a square minus its inscribed quarter disk, per r^2


@dataclass(frozen=True)
class SerpentineLayout:
    """Everything about a serpentine strip (or window) that does not need the CAD kernel."""

    cell_size: float  # a, node spacing
    thickness: float  # t, wall thickness (element_sizes reads this name)
    folds: int  # N per ligament
    width: float  # w, serpentine width = node block side
    span: float  # D = a - w, ligament length between blocks
    gap: float  # g, slit width
    pitch: float  # p = g + t
    fold_offset: float  # distance of the fold centres from the ligament axis
    fillet_radius: float  # the blocks' convex corners
    corner_radius: float  # the blocks' re-entrant corners, g/2
    volume_fraction: float  # closed form, of the infinite lattice
    length: float
    bottom: float
    top: float
    precrack_length: float


def _dimensions(a: float, t: float, folds: int, w: float) -> tuple[float, float, float]:
    """(span D, gap g, fold offset) of serpentine width w."""
    span = a - w
    gap = (span - (folds - 1) * t) / folds
    return span, gap, w / 2 - t - gap / 2


def width_range(a: float, t: float, folds: int) -> tuple[float, float]:
    """Widths whose slits are at least MIN_GAP t wide and overlap by 2 MIN_FOLD_OFFSET t."""
    # gap >= MIN_GAP t  <=>  w <= a - (N - 1) t - N MIN_GAP t
    w_max = a - (folds - 1) * t - folds * MIN_GAP * t
    # fold offset w/2 - t - gap/2 >= MIN_FOLD_OFFSET t, gap linear in w:
    # w/2 + w/(2N) >= (1 + MIN_FOLD_OFFSET) t + (a - (N - 1) t)/(2N)
    w_min = ((1 + MIN_FOLD_OFFSET) * t + (a - (folds - 1) * t) / (2 * folds)) / (0.5 + 0.5 / folds)
    return w_min, w_max


def volume_fraction(a: float, t: float, folds: int, w: float, fillet: float) -> float:
    """Solid area fraction of the infinite lattice (exact for this CAD, fillets included)."""
    span, gap, offset = _dimensions(a, t, folds, w)
    rho = gap / 2 + t  # outer radius of a fold
    slit = gap * (w / 2 + offset) + math.pi * gap**2 / 8  # inside the band
    # Per ligament: N slits and the outside of its folds (2N - 2 half folds: the end folds
    # keep their block side); per node: the pore, one re-entrant fillet (solid added),
    # one rounded convex corner (solid removed). A mirror cell holds one node, two ligaments.
    ligament = folds * slit + (2 * folds - 2) * rho**2 * _CORNER
    removed = span**2 + 2 * ligament - (gap / 2) ** 2 * _CORNER + fillet**2 * _CORNER
    return 1 - removed / a**2


def solve_width(a: float, t: float, folds: int, target: float, fillet: float) -> float:
    """The serpentine width w for a target volume fraction (bisection; ValueError if none)."""
    w_min, w_max = width_range(a, t, folds)
    if w_min >= w_max:
        raise ValueError(
            f"volume_fraction: no serpentine with folds = {folds} fits cell_size {a} with "
            f"ligament_thickness {t} (slits narrower than {MIN_GAP} t); use fewer folds or a "
            f"larger cell_size"
        )
    lo, hi = (volume_fraction(a, t, folds, w, fillet) for w in (w_min, w_max))
    if not lo <= target <= hi:
        raise ValueError(
            f"volume_fraction {target} is out of reach for folds = {folds}: the serpentine "
            f"width w would leave [{w_min:.4g}, {w_max:.4g}] r (slits at least {MIN_GAP} t "
            f"wide, slit ends at least {MIN_FOLD_OFFSET} t past the axis), which gives "
            f"volume fractions {lo:.4f} to {hi:.4f}; change volume_fraction or folds"
        )
    a_lo, a_hi = w_min, w_max
    for _ in range(100):
        mid = (a_lo + a_hi) / 2
        a_lo, a_hi = (
            (mid, a_hi) if volume_fraction(a, t, folds, mid, fillet) < target else (a_lo, mid)
        )
    return (a_lo + a_hi) / 2


def check_fillet(a: float, t: float, folds: int, w: float, fillet: float) -> None:
    """The convex corner's fillet must fit on the block faces beside the slits."""
    limit = min(w / 4, a - w)
    if fillet > limit:
        raise ValueError(
            f"fillet_radius {fillet} does not fit the node blocks of side "
            f"{w:.4g} r (at most {limit:.4g} r)"
        )


def layout(geometry, window=None) -> SerpentineLayout:
    """Dimensions of the serpentine and of the strip (or of window = (x0, y0, x1, y1))."""
    a, t, n = geometry.cell_size, geometry.ligament_thickness, geometry.folds
    w = solve_width(a, t, n, geometry.volume_fraction, geometry.fillet_radius)
    span, gap, offset = _dimensions(a, t, n, w)
    top = geometry.height / 2
    bottom = 0.0 if geometry.half_model else -top
    if window is None:
        window = (0.0, bottom, geometry.length, top)
    x0, y0, x1, y1 = window
    return SerpentineLayout(
        cell_size=a,
        thickness=t,
        folds=n,
        width=w,
        span=span,
        gap=gap,
        pitch=gap + t,
        fold_offset=offset,
        fillet_radius=geometry.fillet_radius,
        corner_radius=gap / 2,
        volume_fraction=volume_fraction(a, t, n, w, geometry.fillet_radius),
        length=x1 - x0,
        bottom=y0,
        top=y1,
        precrack_length=geometry.precrack_length,
    )


def mirror_cell(geometry) -> tuple[float, float, float, float]:
    """(x0, y0, width, height): one node block and four half ligaments."""
    return 0.0, 0.0, geometry.cell_size, geometry.cell_size


def report(geometry, mesh, meshed_area: float) -> dict:
    """Serpentine width, slits and solid fraction: the target, the exact and the meshed one."""
    lay = layout(geometry)
    h_in, h_out = element_sizes(lay, mesh)
    strip = geometry.length * (lay.top - lay.bottom)
    return {
        "serpentine_width": lay.width,
        "gap": lay.gap,
        "pitch": lay.pitch,
        "folds": lay.folds,
        "fold_offset": lay.fold_offset,
        "wall_thickness": lay.thickness,
        "fillet_radius": lay.fillet_radius,
        "corner_radius": lay.corner_radius,
        "volume_fraction_target": geometry.volume_fraction,
        "volume_fraction_lattice": lay.volume_fraction,
        "volume_fraction_meshed": meshed_area / strip,
        "meshed_area": meshed_area,
        "length": geometry.length,
        "height": geometry.height,
        "precrack_length": geometry.precrack_length,
        "element_size_band": h_in,
        "element_size_far": h_out,
    }


# ---------------------------------------------------------------------------- orientation
def _middle_side(index: int) -> int:
    """Side (+1/-1 along the lateral axis) of the middle fold of ligaments in this column/row."""
    return 1 if index % 2 == 0 else -1


def _folds(lay: SerpentineLayout, middle: int):
    """(axial centre, side) of every fold of a ligament, from s = -D/2 to s = +D/2."""
    n, p = lay.folds, lay.pitch
    mid = (n - 1) // 2
    return [((k - mid) * p, middle * (1 if (k - mid) % 2 == 0 else -1)) for k in range(n)]


def _end_side(lay: SerpentineLayout, middle: int) -> int:
    return _folds(lay, middle)[0][1]


def _reentrant(lay: SerpentineLayout, i: int, j: int) -> tuple[int, int]:
    """Direction (sx, sy) of the corner of block (i, j) that both end folds touch."""
    return _end_side(lay, _middle_side(i)), _end_side(lay, _middle_side(j))


# ---------------------------------------------------------------------------- ruptures
CHORDS_PER_QUARTER = 3


def rupture_segments(geometry, mesh):
    """Each vertical ligament on the crack line as straight pieces sharing its position.

    Its runs are straight; each fold's centre-line semicircle is drawn as chords of 30
    degrees, their watched thickness widened by the sagitta so that a section spans the
    whole wall. The block side of the two end folds is left out: the wall there merges
    into the node block and is thicker than t. Reported position: (axis x, 0).
    """

    lay = layout(geometry)
    h_in, _ = element_sizes(lay, mesh)
    a, t, off, p = lay.cell_size, lay.thickness, lay.fold_offset, lay.pitch
    radius = p / 2  # the folds' centre-line
    step = math.pi / 2 / CHORDS_PER_QUARTER
    sagitta = radius * (1 - math.cos(step / 2))
    segments = []
    for i in range(round(geometry.length / a)):
        X = (i + 0.5) * a
        position = (X, 0.0)
        folds = _folds(lay, _middle_side(i))
        for k in range(len(folds) - 1):  # runs, between fold k and fold k + 1
            s = (folds[k][0] + folds[k + 1][0]) / 2
            segments.append(Segment((X - off, s), (X + off, s), t, 0.0, position))
        for k, (s, side) in enumerate(folds):
            first = -CHORDS_PER_QUARTER if k > 0 else 0
            last = CHORDS_PER_QUARTER if k < len(folds) - 1 else 0
            for m in range(first, last):
                ends = [
                    (X + side * (off + radius * math.cos(th)), s + radius * math.sin(th))
                    for th in (m * step, (m + 1) * step)
                ]
                segments.append(Segment(ends[0], ends[1], t + 2 * sagitta, 0.0, position))
    return segments, h_in
