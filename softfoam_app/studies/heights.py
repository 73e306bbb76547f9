"""The strip-height study: `softfoam converge CASE --heights H1 H2 ...`.

A fracture energy is a material property once the strip is tall enough that it stops
changing. The study reruns a case at each height (geometry.height of a continuum strip,
geometry.cells_y rows of a lattice or serpentine), one results folder per height, and
reports Gamma_0 against H:

- the pre-crack and the path ahead of it grow in proportion to the height (the crack's
  start transient and its steady window scale with H), and so do loading.max_time and
  loading.stop_before_end; --keep-path keeps the base case's path ahead (cheaper: the
  unsteady check then says whether it was long enough);
- the hold levels are G (loading.hold_G): the case's levels at the first height, and at
  each later one the same levels shifted by the change of G predicted for it at a common
  crack speed (log-linear in H through the two tallest heights finished so far; Gamma_0
  where their speeds do not overlap), so that the cracks run at about the same speeds;
  --same-G holds the case's levels at every height;
- G(v) is convex, so a Gamma_0 fitted over faster cracks lands lower: besides each
  height's Gamma_0, G at one common speed (the middle of the speeds every height reached,
  interpolated between each height's levels) is compared across heights, the same way;
- each level's steadiness (far/near speed within 10 %, the run's own check) is listed;
- the change of Gamma_0 per doubling of H between neighbouring heights, the last one
  named; where the last three heights (a constant ratio) converge, Gamma_0(H) =
  Gamma_inf - c H^-q extrapolated to H -> infinity (Richardson in 1/H) with the distance of
  the tallest from it as the error estimate and the height where Gamma_0 is within 1 % of
  the limit; and always the power law Gamma_0 = A H^b and the logarithm a + b ln H fitted
  over every height, with their residuals;
- each height's far-field strain e = lambda - 1, where the uncracked strip's G = W_eff H
  equals its Gamma_0 (the far field its slowest crack runs in), and Gamma_0 as a line and
  a quadratic in e over the tallest heights, taken at e -> 0 (the linear far field of a
  very tall strip), each with what the same fit without the tallest height predicts for
  it: on a structure whose stiffness changes with its stretch the far field of every
  height is a differently stretched material, and a strip is large only once e lies in
  the structure's linear range (docs/strip_size.md, "How tall a linear far field is").

Finished heights are reused and a height stopped part-way goes on from its finished levels
and its checkpoint, so an interrupted study resumes where it stopped.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app.case.geometry import is_lattice
from softfoam_app.case.loading import load_case
from softfoam_app.case.schema import Case
from softfoam_app.errors import CaseError
from softfoam_app.io import results
from softfoam_app.io.results import results_dir
from softfoam_app.measure import crack
from softfoam_app.measure.effective import stretches_for_G
from softfoam_app.studies.convergence import num, run_or_resume

CONVERGED_WITHIN = 0.01  # the height reported is where Gamma_0 is this close to the limit
# Differences falling slower than 1/H^MIN_ORDER a height do not extrapolate: the limit
# would lie many times the last difference away (and the height within 1 % of it beyond
# any strip).
MIN_ORDER = 0.25


def is_rows(case: Case) -> bool:
    """Heights counted in cell rows (lattices, serpentine), else lengths (r)."""
    return is_lattice(case.geometry.kind)


def check_heights(case_file: str, base: Case, heights: list[float]) -> None:
    """Refuse a study that cannot run, before any run: the geometry, the levels, the
    heights (each must also make a valid case: load_case says which key fails)."""
    where = f"{case_file}: converge --heights"
    if base.geometry.kind == "mesh_file":
        raise CaseError(
            f"{where}: a mesh_file geometry has its height in its mesh; the height study "
            "needs a generated strip (bulk_strip, a lattice or serpentine)"
        )
    if base.steady is not None:
        raise CaseError(
            f"{where}: a steady case has no time-stepped levels; drop its steady section"
        )
    if not base.loading.hold_G:
        raise CaseError(
            f"{where}: the levels are held at G across heights; give loading.hold_G "
            "(and loading.hold_stretches: null) instead of hold stretches"
        )
    if len(heights) < 2 or len(set(heights)) != len(heights):
        raise CaseError(f"{where}: give at least two different heights (got {heights})")
    if is_rows(base) and any(h != int(h) or h < 1 for h in heights):
        raise CaseError(
            f"{where}: a {base.geometry.kind} strip's heights are cell rows "
            f"(geometry.cells_y): whole numbers from 1 (got {heights})"
        )
    if any(h <= 0 for h in heights):
        raise CaseError(f"{where}: heights must be positive (got {heights})")


def height_overrides(base: Case, height: float, keep_path: bool) -> list[str]:
    """The --set overrides that put base at this height (pre-crack, path, times scaled;
    a reduced strip's band start behind the tip and a treadmill's path too)."""
    geo, load = base.geometry, base.loading
    if is_rows(base):
        rows = int(height)
        ratio = rows / geo.cells_y
        pre = max(1, round(geo.precrack_cells * ratio))
        ahead = geo.cells_x - geo.precrack_cells
        if not keep_path:
            ahead = max(1, round(ahead * ratio))
        sets = [f"geometry.cells_y={rows}", f"geometry.precrack_cells={pre}"]
        sets.append(f"geometry.cells_x={pre + ahead}")
        path_ratio = ahead / (geo.cells_x - geo.precrack_cells)
        if getattr(geo, "resolved_behind", None) is not None:
            # the band's start stays as many heights behind the tip (a treadmill's needs
            # 0.3 H: docs/theory/reduced_strip.md, "A treadmill"), within the pre-crack as
            # the key requires where rounding would reach its tip; resolved_ahead, the
            # tip's own zone, stays as given
            behind = min(round(geo.resolved_behind * ratio), pre - 1)
            sets.append(f"geometry.resolved_behind={max(1, behind)}")
        if load.treadmill_path is not None:
            # the treadmill's path is the strip's length ahead of a strip without shifts
            sets.append(f"loading.treadmill_path={load.treadmill_path * path_ratio:.10g}")
    else:
        ratio = height / geo.height
        pre = geo.precrack_length * ratio
        ahead = geo.length - geo.precrack_length
        if not keep_path:
            ahead *= ratio
        sets = [f"geometry.height={height:.10g}", f"geometry.precrack_length={pre:.10g}"]
        sets.append(f"geometry.length={pre + ahead:.10g}")
        path_ratio = ahead / (geo.length - geo.precrack_length)
    if path_ratio != 1.0:
        sets.append(f"loading.max_time={load.max_time * path_ratio:.10g}")
        sets.append(f"loading.stop_before_end={load.stop_before_end * path_ratio:.10g}")
    return sets


def predicted_shift(finished: list[tuple[float, float]], height: float) -> float:
    """Gamma_0 predicted at height minus Gamma_0 at the first height, from the finished
    (height, Gamma_0) pairs in order: log-linear through the two tallest; 0 before two."""
    if len(finished) < 2:
        return 0.0
    (h1, g1), (h2, g2) = sorted(finished)[-2:]
    predicted = g2 + (g2 - g1) * math.log(height / h2) / math.log(h2 / h1)
    return round(predicted - finished[0][1], 4)


def common_speed(curves: list[list[tuple[float, float]] | None]) -> tuple[float | None, list]:
    """The middle v* of the speeds every curve (a height's steady (v, G) levels, None or
    fewer than two: left out) reached, and each curve's G at v* (linear between levels)."""
    usable = [sorted(c) for c in curves if c and len(c) >= 2]
    if len(usable) < 2:
        return None, [None] * len(curves)
    lo = max(c[0][0] for c in usable)
    hi = min(c[-1][0] for c in usable)
    if lo > hi:
        return None, [None] * len(curves)
    v = 0.5 * (lo + hi)
    values = []
    for c in curves:
        if c and len(c) >= 2:
            pts = sorted(c)
            values.append(float(np.interp(v, [p[0] for p in pts], [p[1] for p in pts])))
        else:
            values.append(None)
    return v, values


def level_shift(finished: list[tuple[float, float | None, list | None]], height: float) -> float:
    """The shift of the first height's levels for height, from the finished heights'
    (H, Gamma_0, steady (v, G) levels): G at their common speed where they overlap, else
    Gamma_0 (predicted_shift)."""
    v, at_v = common_speed([f[2] for f in finished])
    if v is not None and all(g is not None for g in at_v):
        return predicted_shift([(f[0], g) for f, g in zip(finished, at_v)], height)
    return predicted_shift([(f[0], f[1]) for f in finished if f[1] is not None], height)


def per_doubling(h1: float, g1: float, h2: float, g2: float) -> float:
    """The relative change of Gamma_0 per doubling of H between two heights."""
    return (g2 / g1) ** (math.log(2.0) / math.log(h2 / h1)) - 1.0


def neighbours_at_common_speed(heights: list[float], curves: list) -> list[dict]:
    """For each two neighbouring heights (by H) that both have two steady levels and whose
    speeds overlap: G of each at the middle of their own overlap and the change a
    doubling. One speed common to all heights is often missing (a tall strip's levels
    all run faster than a short one's); a pair's own overlap is not."""
    usable = sorted((h, c) for h, c in zip(heights, curves) if c and len(c) >= 2)
    out = []
    for (h1, c1), (h2, c2) in zip(usable, usable[1:]):
        v, (g1, g2) = common_speed([c1, c2])
        if v is not None:
            out.append(
                {
                    "from": h1,
                    "to": h2,
                    "v": v,
                    "G": [g1, g2],
                    "change_per_doubling": per_doubling(h1, g1, h2, g2),
                }
            )
        else:
            out.append({"from": h1, "to": h2, "v": None, "status": "their speeds do not overlap"})
    return out


def far_field_strain(case: Case, gamma: float | None, comm: MPI.Comm) -> float | None:
    """e = lambda - 1 of the uncracked strip's far field where G = W_eff H equals gamma
    (a height's Gamma_0); None without a Gamma_0 or where the structure's curve does not
    reach it."""
    if gamma is None or gamma <= 0:
        return None
    try:
        (stretch,), _ = stretches_for_G(case, [gamma], comm)
    except CaseError:  # G = W_eff H does not rise monotonically: no stretch for it
        return None
    return None if stretch is None else stretch - 1.0


def strain_laws(heights: list[float], strains: list, gammas: list) -> dict:
    """Gamma_0 as a polynomial in the far-field strain e (degree 1 over the tallest 3 or
    more heights, degree 2 over the tallest 4 or more) at e = 0, each fit with its rms and
    what it predicts for the tallest height when fitted without it."""
    pts = sorted((h, e, g) for h, e, g in zip(heights, strains, gammas) if None not in (e, g))
    if len(pts) < 3:
        return {"status": "fewer than three heights with a far-field strain"}
    e = np.array([p[1] for p in pts])
    g = np.array([p[2] for p in pts])
    if np.any(np.diff(e) >= 0):
        return {"status": "the far-field strain does not fall with H", "strains": e.tolist()}
    fits = []
    for degree in (1, 2):
        for points in range(degree + 2, len(pts) + 1):
            fit = np.polyfit(e[-points:], g[-points:], degree)
            held_out = np.polyfit(e[-points:-1], g[-points:-1], degree)
            rms = np.sqrt(np.mean((np.polyval(fit, e[-points:]) - g[-points:]) ** 2))
            fits.append(
                {
                    "degree": degree,
                    "points": points,
                    "at_zero": float(np.polyval(fit, 0.0)),
                    "rms": float(rms),
                    "predicts_tallest": float(np.polyval(held_out, e[-1])),
                    "tallest": float(g[-1]),
                }
            )
    return {"status": "ok", "strains": e.tolist(), "fits": fits}


def analyse(
    heights: list[float],
    gammas: list[float | None],
    curves: list | None = None,
    strains: list | None = None,
) -> dict:
    """The height study's answer from Gamma_0 at each height (None: no Gamma_0 there);
    with curves (each height's steady (v, G) levels), the same for G at their common
    speed under "at_common_speed"; with strains (each height's far-field strain at its
    Gamma_0), Gamma_0 against it under laws.far_field_strain."""
    pairs = sorted((h, g) for h, g in zip(heights, gammas) if g is not None)
    result: dict = {"doublings": [], "extrapolated": None, "laws": {}}
    if curves is not None:
        v, at_v = common_speed(curves)
        result["at_common_speed"] = (
            {"v": v, "G": at_v, **analyse(heights, at_v)}
            if v is not None
            else {
                "v": None,
                "status": "fewer than two heights with two steady levels, or their crack "
                "speeds do not overlap",
            }
        )
        result["neighbours_at_common_speed"] = neighbours_at_common_speed(heights, curves)
    for (h1, g1), (h2, g2) in zip(pairs, pairs[1:]):
        result["doublings"].append(
            {"from": h1, "to": h2, "change_per_doubling": per_doubling(h1, g1, h2, g2)}
        )
    if result["doublings"]:
        result["last_doubling_change"] = result["doublings"][-1]["change_per_doubling"]
    if len(pairs) >= 3:
        (h1, _), (h2, _), (h3, _) = pairs[-3:]
        if math.isclose(h2 / h1, h3 / h2, rel_tol=1e-6):
            ext = crack.richardson([1.0 / h for h, _ in pairs[-3:]], [g for _, g in pairs[-3:]])
            if ext["status"] == "ok" and ext["order"] > MIN_ORDER:
                limit, order, tallest = ext["value"], ext["order"], pairs[-1]
                c = (limit - tallest[1]) * tallest[0] ** order
                ext["height_within_1_percent"] = (
                    (abs(c) / (CONVERGED_WITHIN * abs(limit))) ** (1.0 / order) if limit else None
                )
                ext["relative_error_estimate"] = ext["error_estimate"] / abs(limit)
                result["extrapolated"] = ext
            else:
                why = ext["status"]
                if why == "ok":
                    why = (
                        "its differences grow"
                        if ext["order"] <= 0
                        else f"they barely fall: order {ext['order']:.3g} in 1/H"
                    )
                result["not_extrapolated"] = (
                    f"the values do not level off over the last three heights ({why})"
                )
        else:
            result["not_extrapolated"] = "the last three heights need a constant ratio"
    if len(pairs) >= 2:
        h = np.array([p[0] for p in pairs])
        g = np.array([p[1] for p in pairs])
        b, ln_a = np.polyfit(np.log(h), np.log(g), 1)
        power = np.exp(ln_a) * h**b
        slope, a = np.polyfit(np.log(h), g, 1)
        logarithm = a + slope * np.log(h)
        result["laws"] = {
            "power": {
                "A": float(np.exp(ln_a)),
                "exponent": float(b),
                "rms_relative": float(np.sqrt(np.mean((power / g - 1) ** 2))),
            },
            "logarithm": {
                "a": float(a),
                "b": float(slope),
                "rms_relative": float(np.sqrt(np.mean((logarithm / g - 1) ** 2))),
            },
        }
    if strains is not None:
        result["laws"]["far_field_strain"] = strain_laws(heights, strains, gammas)
    return result


def energy_split(level: dict) -> dict:
    """A level's speed, steadiness and where its G goes, per unit crack advance over the
    steady window: the phase-field band left behind (band_energy), the strain energy left
    in the wake (G - G_released: what the far field released less than G), and the rest
    of the released energy, dissipated by the phase kinetics and the viscous stress
    together (G_released - band_energy, by the energy balance of a steady crack), and,
    where the run measured them, each of the two (kinetic_dissipation,
    viscous_dissipation) and the balance's rest (G_released less the three parts)."""
    G, released, band = level.get("G"), level.get("G_released"), level.get("band_energy")
    balance = crack.energy_balance(level)
    return {
        "G": G,
        "v": level.get("v"),
        "status": level.get("status"),
        "speed_change": level.get("velocity_fit", {}).get("speed_change"),
        "steady": level.get("status") == "steady" and "unsteady" not in level,
        "band_energy": band,
        "G_released": released,
        "left_in_wake": G - released if None not in (G, released) else None,
        "dissipated": released - band if None not in (released, band) else None,
        "kinetic_dissipation": level.get("kinetic_dissipation"),
        "viscous_dissipation": level.get("viscous_dissipation"),
        # the DN gel's 1st network; a foam has none
        "first_network_dissipation": level.get("first_network_dissipation") or 0.0,
        "balance_rest": balance and balance["rest"],
    }


# The parts of a level's G per unit advance (energy_split), which add up to G.
SPLIT_PARTS = (
    "band_energy",
    "kinetic_dissipation",
    "viscous_dissipation",
    "first_network_dissipation",
    "balance_rest",
    "left_in_wake",
)


SPLIT_LABELS = (
    "band left behind",
    "phase kinetics",
    "viscous",
    "1st network",
    "unaccounted",
    "left in wake",
)


def gamma_0_split(levels: list[dict]) -> dict | None:
    """Gamma_0 split as G is: each part of the steady levels' energy split (SPLIT_PARTS)
    fitted linearly in v over the same levels as G = Gamma_0 + c v, and taken at v = 0.
    The lines are linear in the data, so the parts add up to the intercept of G (sum),
    which is Gamma_0 where every steady level has every part. None where fewer than two
    steady levels (at two speeds) have them all."""
    used = [
        lv
        for lv in levels
        if lv.get("status") == "steady"
        and lv.get("v") is not None
        and all(lv.get(part) is not None for part in SPLIT_PARTS)
    ]
    if len({lv["v"] for lv in used}) < 2:
        return None
    v = np.array([lv["v"] for lv in used], float)
    split = {part: float(np.polyfit(v, [lv[part] for lv in used], 1)[1]) for part in SPLIT_PARTS}
    return {**split, "sum": sum(split.values()), "levels": len(used)}


def height_study(
    case_file: str,
    heights: list[float],
    out: str | None,
    overrides: list[str],
    keep_path: bool = False,
    same_G: bool = False,
    comm: MPI.Comm = MPI.COMM_WORLD,
) -> dict:
    base = load_case(case_file, overrides)
    check_heights(case_file, base, heights)
    # every height must make a valid case before any run: its overrides and H in r
    height_sets = {h: [*overrides, *height_overrides(base, h, keep_path)] for h in heights}
    heights_r = {h: load_case(case_file, sets).geometry.height for h, sets in height_sets.items()}
    folder = Path(out) if out else results_dir(base, None).with_name(base.name + "_heights")
    unit = "rows" if is_rows(base) else "r"
    rows, finished = [], []
    for height in heights:
        sets = height_sets[height]
        # the finished heights are in r (a lattice's rows too): predict at this one's r
        shift = 0.0 if same_G else level_shift(finished, heights_r[height])
        levels = [round(G + shift, 6) for G in base.loading.hold_G]
        case = load_case(case_file, [*sets, f"loading.hold_G={levels}"])
        sub = folder / f"H_{height:g}"
        label = f"height {height:g} {unit}, G = {levels} (shift {shift:+.4f})"
        summary = run_or_resume(case, sub, comm, label)
        levels_out = [energy_split(lv) for lv in summary["levels"]]
        row = {
            "height": height,
            "height_r": case.geometry.height,
            "case_overrides": sets[len(overrides) :],
            "level_shift": shift,
            "dofs": summary["mesh"]["dofs"],
            "gamma_0": summary.get("gamma_0"),
            "gamma_0_stderr": summary.get("gamma_0_stderr"),
            "levels": levels_out,
            "gamma_0_split": gamma_0_split(levels_out),
            "unsteady_levels": sum(
                1 for lv in levels_out if lv["status"] == "steady" and not lv["steady"]
            ),
            "wall_seconds": sum(lv.get("wall_seconds", 0.0) for lv in summary["levels"]),
            "folder": str(sub),
        }
        row["far_field_strain"] = far_field_strain(case, row["gamma_0"], comm)
        rows.append(row)
        row["curve"] = [[lv["v"], lv["G"]] for lv in levels_out if lv["status"] == "steady"]
        # the next heights' levels are predicted from the levels that were steady (far/near
        # within the bound) only: a flagged one's v still carries its start
        steady = [[lv["v"], lv["G"]] for lv in levels_out if lv["steady"]]
        finished.append((row["height_r"], row["gamma_0"], steady))
    result = {
        "case": str(case_file),
        "overrides": overrides,
        "height_unit": unit,
        "keep_path": keep_path,
        "same_G": same_G,
        "rows": rows,
        **analyse(
            [r["height_r"] for r in rows],
            [r["gamma_0"] for r in rows],
            [r["curve"] for r in rows],
            [r["far_field_strain"] for r in rows],
        ),
    }
    if comm.rank == 0:
        folder.mkdir(parents=True, exist_ok=True)
    results.write_json_atomic(folder / "heights.json", result, comm)
    if comm.rank == 0:
        figure(result, folder / "heights.png")
        print(format_table(result))
    return result


def format_table(result: dict) -> str:
    lines = [
        f"{'H':>6} {'H (r)':>8} {'dofs':>8} {'Gamma_0':>9} {'stderr':>7} "
        f"{'unsteady':>8} {'wall_s':>7}"
    ]
    for r in result["rows"]:
        lines.append(
            f"{r['height']:6.4g} {r['height_r']:8.4g} {r['dofs']:8d} {num(r['gamma_0'], '9.4f')} "
            f"{num(r['gamma_0_stderr'], '7.4f')} {r['unsteady_levels']:8d} "
            f"{r['wall_seconds']:7.0f}"
        )
    split = [
        (r["height"], lv)
        for r in result["rows"]
        for lv in r["levels"]
        if lv.get("dissipated") is not None
    ]
    if split:
        lines.append("where G goes, per unit advance: band left behind / dissipated / left in wake")
        for height, lv in split:
            parts = ""
            if lv.get("balance_rest") is not None:  # the run measured each dissipation
                parts = (
                    f" (kinetics {lv['kinetic_dissipation']:.4f}, viscous "
                    f"{lv['viscous_dissipation']:.4f}, unaccounted {lv['balance_rest']:+.4f})"
                )
            lines.append(
                f"  H {height:g}, G {lv['G']:.4g} (v {num(lv['v'], '.4g')}): "
                f"{lv['band_energy']:.4f} / {lv['dissipated']:.4f}{parts} / "
                f"{lv['left_in_wake']:.4f}"
            )
    splits = [(r["height"], r["gamma_0_split"]) for r in result["rows"] if r.get("gamma_0_split")]
    if splits:
        lines.append(
            "Gamma_0 split at v -> 0 (each part's line in v over the steady levels): "
            "band / phase kinetics / viscous / 1st network / unaccounted / left in wake = sum"
        )
        for height, sp in splits:
            lines.append(
                f"  H {height:g}: {sp['band_energy']:.4f} / {sp['kinetic_dissipation']:.4f} / "
                f"{sp['viscous_dissipation']:.4f} / {sp['first_network_dissipation']:.4f} / "
                f"{sp['balance_rest']:+.4f} / "
                f"{sp['left_in_wake']:.4f} = {sp['sum']:.4f} ({sp['levels']} levels)"
            )
    for d in result["doublings"]:
        lines.append(
            f"H {d['from']:.4g} -> {d['to']:.4g} r: {d['change_per_doubling']:+.2%} a doubling"
        )
    ext = result.get("extrapolated")
    if ext:
        lines.append(
            f"levels off: Gamma_0(H -> inf) = {ext['value']:.4f} +- {ext['error_estimate']:.4f} "
            f"(order {ext['order']:.2f} in 1/H; within 1 % from H = "
            f"{num(ext['height_within_1_percent'], '.3g')} r)"
        )
    elif result.get("not_extrapolated"):
        lines.append(f"not extrapolated: {result['not_extrapolated']}")
    common = result.get("at_common_speed")
    if common and common.get("v") is not None:
        values = ", ".join(num(g, ".4f") for g in common["G"])
        changes = ", ".join(f"{d['change_per_doubling']:+.2%}" for d in common["doublings"])
        lines.append(
            f"G at the common speed v = {common['v']:.3g}: {values}"
            + (f" ({changes} a doubling)" if changes else "")
        )
        ext = common.get("extrapolated")
        if ext:
            lines.append(
                f"  levels off: G(v, H -> inf) = {ext['value']:.4f} +- "
                f"{ext['error_estimate']:.4f} (order {ext['order']:.2f} in 1/H)"
            )
        elif common.get("not_extrapolated"):
            lines.append(f"  not extrapolated: {common['not_extrapolated']}")
    elif common:
        lines.append(f"G at a common speed: {common['status']}")
    for pair in result.get("neighbours_at_common_speed", []):
        if pair["v"] is None:
            lines.append(f"H {pair['from']:.4g} -> {pair['to']:.4g} r: {pair['status']}")
        else:
            lines.append(
                f"H {pair['from']:.4g} -> {pair['to']:.4g} r at their common v = "
                f"{pair['v']:.3g}: G {pair['G'][0]:.4f} -> {pair['G'][1]:.4f} "
                f"({pair['change_per_doubling']:+.2%} a doubling)"
            )
    laws = result.get("laws")
    if laws:
        p, q = laws["power"], laws["logarithm"]
        lines.append(
            f"power law: Gamma_0 = {p['A']:.4g} H^{p['exponent']:.4f} "
            f"(rms {p['rms_relative']:.2%}); logarithm: {q['a']:.4g} + {q['b']:.4g} ln H "
            f"(rms {q['rms_relative']:.2%})"
        )
        lines.extend(format_strain_laws(laws.get("far_field_strain")))
    return "\n".join(lines)


def format_strain_laws(law: dict | None) -> list[str]:
    if not law:
        return []
    if law["status"] != "ok":
        return [f"Gamma_0 against the far-field strain: {law['status']}"]
    strains = ", ".join(f"{e:.3f}" for e in law["strains"])
    lines = [f"far-field strain e = lambda - 1 at each Gamma_0: {strains}; Gamma_0 at e -> 0:"]
    for fit in law["fits"]:
        lines.append(
            f"  {('line', 'quadratic')[fit['degree'] - 1]} over the tallest {fit['points']}: "
            f"{fit['at_zero']:.4f} (rms {fit['rms']:.2g}; fitted without the tallest, it "
            f"misses it by {fit['predicts_tallest'] / fit['tallest'] - 1:+.2%})"
        )
    return lines


def figure(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in result["rows"] if r["gamma_0"] is not None]
    splits = [r for r in result["rows"] if r.get("gamma_0_split")]
    if splits:  # a second panel: where Gamma_0 goes, against H
        fig, (ax, parts) = plt.subplots(1, 2, figsize=(11, 4))
        h = [r["height_r"] for r in splits]
        for part, label in zip(SPLIT_PARTS, SPLIT_LABELS):
            values = [r["gamma_0_split"][part] for r in splits]
            if any(values):  # a foam has no 1st network
                parts.plot(h, values, "o-", label=label)
        parts.plot(h, [r["gamma_0_split"]["sum"] for r in splits], "k--", label="sum")
        parts.set_xscale("log")
        parts.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        parts.set_xlabel("strip height H / r")
        parts.set_ylabel("part of Gamma_0 / (r Wc), at v -> 0")
        parts.legend(fontsize=8, loc="center left")
    else:
        fig, ax = plt.subplots(figsize=(6, 4))
    if rows:
        h = np.array([r["height_r"] for r in rows])
        g = np.array([r["gamma_0"] for r in rows])
        # the larger of the fit's error and the one from the levels' speeds (batch means)
        err = np.array(
            [max(r.get("gamma_0_stderr") or 0.0, r.get("gamma_0_speed_error") or 0.0) for r in rows]
        )
        ax.errorbar(h, g, yerr=err, fmt="o-", capsize=3, label="Gamma_0 (fit or speed error)")
        laws = result.get("laws")
        if laws:
            hh = np.geomspace(h.min(), h.max(), 50)
            p = laws["power"]
            ax.plot(
                hh, p["A"] * hh ** p["exponent"], "--", lw=0.8, label=f"A H^{p['exponent']:.3f}"
            )
        common = result.get("at_common_speed") or {}
        if common.get("v") is not None:
            pts = [(r["height_r"], g) for r, g in zip(result["rows"], common["G"]) if g]
            ax.plot(*zip(*pts), "s-", label=f"G at v = {common['v']:.3g} r m Wc")
        ext = result.get("extrapolated")
        if ext:
            ax.axhspan(
                ext["value"] - ext["error_estimate"],
                ext["value"] + ext["error_estimate"],
                color="gray",
                alpha=0.3,
                label="H -> inf (Richardson)",
            )
    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # labels overlap
    if splits:
        parts.set_xlim(ax.get_xlim())
    ax.set_xlabel("strip height H / r")
    ax.set_ylabel("Gamma_0, G / (r Wc)")
    ax.set_title(f"height study: {Path(result['case']).name}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
