"""Parameter sweeps: one base case, many points, one table and one plot.

`softfoam sweep SWEEP.yaml` reads a sweep file

    base: ../cases/bulk_strip.yaml       # relative to the sweep file
    set: {output.fields: false}          # applied to every point (as --set)
    vary:                                # cartesian product, first key slowest
      material.viscosity: [5.0e-5, 1.0e-4]
      mesh.size_band: [0.5, 0.25]
    x: mesh.size_band                    # default: the first varied key
    group: material.viscosity            # optional: one curve per value
    out: results/sweeps/{name}           # {name}: the sweep file's stem (the default)

(or `points:`, a list of mappings of dotted key -> value, instead of `vary:`), checks
every point's case before anything runs, runs each point as its own case into
OUT/points/NAME and rewrites OUT/sweep.json and OUT/sweep.csv after every point, then
plots Gamma_0 against x in OUT/sweep.png. Points already finished with the same case are
reused, so a rerun of an interrupted sweep goes on where it stopped; a point whose hold
levels were appended to goes on from its earlier folder and runs only the added levels.
"""

from __future__ import annotations

import copy
import csv
import difflib
import hashlib
import io
import itertools
import json
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

from mpi4py import MPI
from pydantic import BaseModel, ConfigDict, Field, StringConstraints, ValidationError

from softfoam_app import log
from softfoam_app.case.loading import case_from_dict
from softfoam_app.case.paths import check_paths, resolve_relative_paths
from softfoam_app.case.safe_yaml import load
from softfoam_app.case.schema import Case
from softfoam_app.errors import CaseError, EnvironmentFailure, SoftfoamError
from softfoam_app.io import results
from softfoam_app.io.restart import Interrupted, only_levels_added

DottedKey = Annotated[
    str, StringConstraints(pattern=r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")
]
MAX_SLUG = 120  # longer names are cut and made unique by a hash (file names stop at 255)
FAILED = "failed.json"  # in a point's folder: why its last run stopped before a summary


class SweepFile(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)

    base: str
    """The case file every point starts from, relative to the sweep file."""
    fixed: dict[DottedKey, Any] = Field(default_factory=dict, alias="set")
    """Dotted key -> value applied to every point, as --set KEY=VALUE would."""
    vary: (
        Annotated[dict[DottedKey, Annotated[list[Any], Field(min_length=1)]], Field(min_length=1)]
        | None
    ) = None
    """Dotted key -> list of values; the points are their cartesian product."""
    points: Annotated[list[dict[DottedKey, Any]], Field(min_length=1)] | None = None
    """A list of points, each a mapping of dotted key -> value (instead of vary)."""
    x: DottedKey | None = None
    """The varied key on the plot's x axis (default: the first varied key)."""
    group: DottedKey | None = None
    """A varied key whose values make separate curves."""
    out: str = "results/sweeps/{name}"
    """Results folder (relative to the working directory); {name} is the sweep file's stem."""


@dataclass
class Point:
    number: int  # from 1, as in every message
    name: str
    values: dict[str, Any]  # as written in the sweep file
    case: Case
    folder: Path


@dataclass
class Sweep:
    file: Path
    base: Path
    spec: SweepFile
    overrides: list[str]
    out: Path
    varied: list[str]
    x: str
    group: str | None
    points: list[Point] = field(default_factory=list)


# ---------------------------------------------------------------------------- reading
def _read_yaml(path: Path, what: str) -> Any:
    """A YAML file under the case files' limits (size, aliases, duplicate keys)."""

    return load(path, what)


def _format_error(source: Path, err: dict) -> str:
    loc = [p for p in err["loc"] if p != "[key]"]  # "[key]": the error is about a dict key
    prefix = f"{source}: "
    if len(loc) >= 2 and loc[0] == "points" and isinstance(loc[1], int):
        prefix += f"point {loc[1] + 1}: "
        loc = loc[2:]
    msg = err["msg"]
    if err["type"] == "extra_forbidden":
        allowed = [info.alias or name for name, info in SweepFile.model_fields.items()]
        close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
        msg = "unknown key" + (f"; did you mean {close[0]!r}?" if close else "")
        msg += f" (allowed: {', '.join(allowed)})"
    elif err["type"] == "missing":
        msg = "required key is missing"
    elif err["type"] == "string_pattern_mismatch":
        msg = "not a dotted key such as material.viscosity"
    elif "input" in err and not isinstance(err["input"], dict):
        msg += f" (got {err['input']!r})"
    return prefix + (".".join(str(p) for p in loc) or "(top level)") + f": {msg}"


def _overlap(a: str, b: str) -> bool:
    """Whether setting one dotted key also sets (part of) the other."""
    return a == b or a.startswith(b + ".") or b.startswith(a + ".")


def _assign(data: dict, key: str, value: Any, source: str) -> None:
    parts = key.split(".")
    node = data
    for depth, part in enumerate(parts[:-1]):
        if node.get(part) is None:
            node[part] = {}
        node = node[part]
        if not isinstance(node, dict):
            raise CaseError(f"{source}: {key}: {'.'.join(parts[: depth + 1])} is not a section")
    node[parts[-1]] = copy.deepcopy(value)


def _lookup(data: Any, key: str) -> Any:
    for part in key.split("."):
        if not isinstance(data, dict):
            return None
        data = data.get(part)
    return data


def _same(values: Any) -> str:
    return json.dumps(values, sort_keys=True, default=str)


def _format_value(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return json.dumps(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "_".join(_format_value(v) for v in value)
    if isinstance(value, dict):
        return "_".join(f"{k}-{_format_value(v)}" for k, v in value.items())
    return str(value)


def slug(values: dict[str, Any]) -> str:
    """A stable, readable, filesystem-safe folder name for a point's values."""
    text = ",".join(f"{key}={_format_value(value)}" for key, value in values.items())
    text = re.sub(r"[^A-Za-z0-9._,=+-]+", "_", text) or "base"
    if len(text) > MAX_SLUG:
        digest = hashlib.sha256(_same(values).encode()).hexdigest()[:10]
        text = f"{text[: MAX_SLUG - 11]}-{digest}"
    return text


def _point_values(path: Path, spec: SweepFile) -> tuple[list[str], list[dict[str, Any]]]:
    """The varied keys (in the order written) and each point's values."""
    if (spec.vary is None) == (spec.points is None):
        raise CaseError(
            f"{path}: vary, points: give exactly one of them "
            f"(vary: a product of value lists; points: a list of points)"
        )
    if spec.vary is not None:
        for key, values in spec.vary.items():
            if len({_same(v) for v in values}) != len(values):
                raise CaseError(f"{path}: vary.{key}: repeats a value (got {values!r})")
        keys = list(spec.vary)
        _no_overlap(path, "vary", keys)
        return keys, [dict(zip(keys, combo)) for combo in itertools.product(*spec.vary.values())]
    seen: dict[str, int] = {}
    for number, point in enumerate(spec.points, 1):
        earlier = seen.setdefault(_same(point), number)
        if earlier != number:
            raise CaseError(f"{path}: point {number}: repeats point {earlier}")
    keys = list(dict.fromkeys(key for point in spec.points for key in point))
    if not keys:
        raise CaseError(f"{path}: points: no point sets a key")
    for number, point in enumerate(spec.points, 1):
        _no_overlap(path, f"point {number}", list(point))
    return keys, [dict(point) for point in spec.points]


def _no_overlap(path: Path, label: str, keys: list[str]) -> None:
    """Two keys of one point must not set the same case key (mesh.size_band and mesh:
    {size_band: ...}): one value would run and the table would show the other."""
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            if _overlap(a, b):
                raise CaseError(
                    f"{path}: {label}: {a} and {b} both set "
                    f"{a if len(a) > len(b) else b}; give it once"
                )


def _check_keys(path: Path, spec: SweepFile, keys: list[str], overrides: list[str]) -> str:
    """x, group and the keys set for every point against the varied keys; returns x."""
    x = spec.x or keys[0]
    for label, key in (("x", x), ("group", spec.group)):
        if key is not None and key not in keys:
            raise CaseError(
                f"{path}: {label}: {key} is not a varied key (varied: {', '.join(keys)})"
            )
    if spec.group == x:
        raise CaseError(f"{path}: group: {spec.group} is already x")
    set_keys = [(f"set.{key}", key) for key in spec.fixed]
    set_keys += [
        (f"--set {key}", key)
        for key in (item.partition("=")[0].strip() for item in overrides)
        if key
    ]
    for label, key in set_keys:
        for varied in keys:
            if _overlap(key, varied):
                raise CaseError(
                    f"{path}: {label}: {varied} is varied by the sweep; a key is "
                    f"either set for every point or varied"
                )
    return x


def load_sweep(
    path: str | Path, overrides: list[str] | None = None, out: str | None = None
) -> Sweep:
    """Read and check a sweep file and the case of every point; nothing is written."""
    path = Path(path)
    overrides = list(overrides or [])
    data = _read_yaml(path, "sweep file")
    if not isinstance(data, dict):
        raise CaseError(
            f"{path}: expected a mapping with the keys base and vary or points "
            f"(got {type(data).__name__})"
        )
    try:
        spec = SweepFile.model_validate(data)
    except ValidationError as exc:
        raise CaseError("\n".join(_format_error(path, e) for e in exc.errors())) from None
    keys, point_values = _point_values(path, spec)
    x = _check_keys(path, spec, keys, overrides)
    base = path.parent / spec.base
    if not base.is_file():
        raise CaseError(
            f"{path}: base: cannot read the base case file {base} (no such file; "
            f"base is relative to the sweep file)"
        )
    base_data = _read_yaml(base, "base case file")
    if not isinstance(base_data, dict):
        raise CaseError(f"{base}: expected a mapping of sections (got {type(base_data).__name__})")
    base_data.setdefault("name", base.stem)
    check_paths(base_data, base)
    resolve_relative_paths(base_data, base.parent)
    folder = Path(out) if out else Path(spec.out.replace("{name}", path.stem))
    sweep = Sweep(path, base, spec, overrides, folder, keys, x, spec.group)
    errors, names = [], set()
    for number, values in enumerate(point_values, 1):
        name = slug(values)
        if name in names:  # different values that sanitise alike: keep both, stably
            name = f"{name}-{number}"
        names.add(name)
        source = f"{path}: point {number} ({name})"
        case_data = copy.deepcopy(base_data)
        try:
            for key, value in [*spec.fixed.items(), *values.items()]:
                _assign(case_data, key, value, source)
            case = case_from_dict(case_data, source, overrides)
        except CaseError as exc:  # go on: report every bad point at once
            errors.append(str(exc))
            continue
        sweep.points.append(Point(number, name, values, case, folder / "points" / name))
    if errors:
        raise CaseError("\n".join(errors))
    return sweep


# ---------------------------------------------------------------------------- running
def _first_difference(a: Any, b: Any, prefix: str = "") -> str:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in [*a, *(k for k in b if k not in a)]:
            if a.get(key) != b.get(key):
                return _first_difference(a.get(key), b.get(key), f"{prefix}{key}.")
    return f"{prefix.rstrip('.') or 'case'} is {a!r} there, {b!r} here"


def _previous(point: Point) -> tuple[str, Any]:
    """What the point's folder holds: ("run"|"rerun"|"resume", None), ("reuse", summary)
    or ("conflict", message)."""
    path = point.folder / "summary.json"
    if not path.exists():
        failed = point.folder / FAILED
        try:  # a point that failed before its run wrote a summary: run it again, say why
            record = json.loads(failed.read_text()) if failed.exists() else None
        except (OSError, json.JSONDecodeError):
            record = None
        if record and record.get("case") == point.case.model_dump(mode="json"):
            return "failed", record.get("message")
        earlier = _extended_from(point)
        return ("extend", earlier) if earlier else ("run", None)
    try:
        summary = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return "rerun", None
    case = point.case.model_dump(mode="json")
    if summary.get("case") != case:
        return "conflict", (
            f"{point.folder} holds a run of another case "
            f"({_first_difference(summary.get('case'), case)}); choose another "
            f"out (--out DIR) or remove that folder"
        )
    if summary.get("status") == "done":
        return "reuse", summary
    # A point stopped part-way goes on from its finished levels and its checkpoint.
    return ("resume" if summary.get("status") == "interrupted" else "rerun"), None


def _extended_from(point: Point) -> Path | None:
    """A sibling folder holding this point's run with fewer hold levels, all of them its
    first (the sweep file's list was extended): the point goes on from there, running
    only the levels added. The one with the most levels, if several."""

    if not point.folder.parent.is_dir():
        return None
    found = []
    for folder in point.folder.parent.iterdir():
        if folder.is_dir() and folder != point.folder:
            earlier = only_levels_added(folder, point.case)
            if earlier:
                found.append((len(earlier["levels"]), folder.name, folder))
    return max(found)[2] if found else None


def _row(sweep: Sweep, point: Point) -> dict:
    dump = point.case.model_dump(mode="json")
    values = {
        key: point.values[key] if key in point.values else _lookup(dump, key)
        for key in sweep.varied
    }
    return {
        "point": point.number,
        "name": point.name,
        "values": values,
        "gamma_0": None,
        "gamma_0_stderr": None,
        "gamma_0_speed_error": None,
        "status": "pending",
        "steady_levels": None,
        "wall_seconds": None,
        "folder": str(point.folder.relative_to(sweep.out)),
        "reused": False,
        "message": None,
        "gamma_bulk_analytic": None,
    }


def _fill(row: dict, summary: dict, wall: float) -> None:
    levels = summary.get("levels", [])
    steady_scene = summary.get("scene") == "steady"  # every point a steady state, no levels
    fit = summary.get("fit") or {}
    row.update(
        gamma_0=fit.get("gamma_0") if steady_scene else summary.get("gamma_0"),
        gamma_0_stderr=summary.get("gamma_0_stderr"),
        # Gamma_0's error from the levels' batch-mean speeds (fit.gamma_0_speed_error): the
        # one error a two-level point has, where the fit leaves no residual
        gamma_0_speed_error=None if steady_scene else fit.get("gamma_0_speed_error"),
        status=summary.get("status"),
        wall_seconds=wall,
        steady_levels=len(summary.get("points", []))
        if steady_scene
        else sum(1 for lv in levels if lv.get("status") == "steady"),
        message=summary.get("message"),
        gamma_bulk_analytic=(
            summary.get("gamma_bulk_analytic") if summary.get("gamma_0_error") is not None else None
        ),
    )


CSV_TAIL = (
    "gamma_0",
    "gamma_0_stderr",
    "gamma_0_speed_error",
    "status",
    "steady_levels",
    "wall_seconds",
    "folder",
    "message",
)


def _csv_value(value: Any) -> Any:
    if value is None:
        return ""
    return json.dumps(value) if isinstance(value, (list, dict, bool)) else value


def write_tables(result: dict, out: Path, comm: MPI.Comm = MPI.COMM_WORLD) -> None:
    """sweep.json (atomic) and sweep.csv, one row per point, on rank 0."""
    results.write_json_atomic(out / "sweep.json", result, comm)
    if comm.rank == 0:
        handle = io.StringIO(newline="")
        writer = csv.writer(handle)
        writer.writerow(["point", *result["varied"], *CSV_TAIL])
        for row in result["points"]:
            writer.writerow(
                [
                    row["point"],
                    *(_csv_value(row["values"][k]) for k in result["varied"]),
                    *(_csv_value(row[k]) for k in CSV_TAIL),
                ]
            )
        results.write_text_atomic(out / "sweep.csv", handle.getvalue())


def _caused_by_interrupt(exc: BaseException | None) -> bool:
    """Ctrl-C inside a PETSc callback reaches us as a PETSc.Error caused by it."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, (KeyboardInterrupt, Interrupted)):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def sweep(
    path: str | Path,
    out: str | None = None,
    overrides: list[str] | None = None,
    dry_run: bool = False,
    comm: MPI.Comm = MPI.COMM_WORLD,
    only: list[int] | None = None,
) -> dict:
    """Run (or, with dry_run, only check and list) every point of a sweep file; with only,
    just those point numbers (1-based; the others are reused if finished, else left
    pending)."""
    plan = load_sweep(path, overrides, out)
    if only is not None:
        bad = sorted(n for n in set(only) if not 1 <= n <= len(plan.points))
        if bad:
            raise SoftfoamError(
                f"--points {' '.join(map(str, bad))}: {plan.file} has points "
                f"1 to {len(plan.points)}"
            )
    previous = [_previous(p) for p in plan.points] if comm.rank == 0 else None
    previous = comm.bcast(previous, root=0)
    conflicts = [detail for state, detail in previous if state == "conflict"]
    if conflicts:
        raise SoftfoamError("\n".join(conflicts))
    result = {
        "softfoam_sweep_version": 1,
        "sweep": str(plan.file),
        "base": str(plan.base),
        "set": plan.spec.fixed,
        "overrides": plan.overrides,
        "varied": plan.varied,
        "x": plan.x,
        "group": plan.group,
        "status": "running",
        "points": [_row(plan, p) for p in plan.points],
    }
    if dry_run:
        for row, (state, _) in zip(result["points"], previous):
            row["status"] = {
                "reuse": "reuse",
                "rerun": "rerun",
                "run": "to run",
                "resume": "resume",
                "failed": "rerun (failed)",
                "extend": "add levels",
            }[state]
        if comm.rank == 0:
            print(format_table(result, dry_run=True))
        return result
    with results.locked_folder(plan.out, comm, what="sweep folder"):
        return _run_points(plan, result, previous, only, comm)


def _run_points(plan: Sweep, result: dict, previous: list, only, comm: MPI.Comm) -> dict:
    """Run the points of a checked sweep into its (locked) folder."""
    if comm.rank == 0:
        results.make_folder(plan.out / "points", "sweep folder")
    comm.Barrier()
    write_tables(result, plan.out, comm)
    from softfoam_app.runner import run_case

    row = None
    try:
        for point, row, (state, summary) in zip(plan.points, result["points"], previous):
            label = f"point {point.number}/{len(plan.points)} {point.name}"
            if state == "reuse":
                log.info(f"{label}: reusing {point.folder}")
                _fill(row, summary, summary.get("wall_seconds", {}).get("total"))
                row["reused"] = True
            elif only is not None and point.number not in only:
                if state == "failed":
                    row.update(status="failed", message=summary)
                log.info(f"{label}: not among --points, left {row['status']}")
            else:
                if state == "extend":  # the levels run before are kept; the new ones run
                    earlier = summary  # for "extend", _previous gives the earlier folder
                    log.info(f"{label}: adding hold levels to the run in {earlier}")
                    if comm.rank == 0:
                        earlier.rename(point.folder)
                    comm.Barrier()
                    state = "resume"
                log.info(f"{label}: running")
                row["status"] = "running"
                start = time.perf_counter()
                try:
                    summary = run_case(
                        point.case,
                        str(point.folder),
                        comm,
                        resume=str(point.folder) if state == "resume" else None,
                        command=f"softfoam sweep {plan.file}",
                    )
                except EnvironmentFailure:
                    raise  # a full disk fails every point after this one too: stop here
                except SoftfoamError as exc:
                    log.error(f"{label}: failed: {exc}")
                    row.update(
                        status="failed", message=str(exc), wall_seconds=time.perf_counter() - start
                    )
                    if comm.rank == 0 and not (point.folder / "summary.json").exists():
                        point.folder.mkdir(parents=True, exist_ok=True)
                        results.write_json_atomic(
                            point.folder / FAILED,
                            {"message": str(exc), "case": point.case.model_dump(mode="json")},
                            MPI.COMM_SELF,
                        )
                else:
                    _fill(row, summary, time.perf_counter() - start)
                    if comm.rank == 0:
                        (point.folder / FAILED).unlink(missing_ok=True)
            write_tables(result, plan.out, comm)
    except BaseException as exc:  # Ctrl-C or a bug: keep the table true, then stop
        ctrl_c = _caused_by_interrupt(exc)
        if row is not None and row["status"] == "running":
            row.update(
                status="interrupted",
                message="KeyboardInterrupt" if ctrl_c else f"{type(exc).__name__}: {exc}",
            )
        result["status"] = "interrupted"
        write_tables(result, plan.out, comm)
        if ctrl_c and not isinstance(exc, (KeyboardInterrupt, Interrupted)):
            raise KeyboardInterrupt from exc
        raise
    result["status"] = (
        "done" if all(r["status"] == "done" for r in result["points"]) else "incomplete"
    )
    write_tables(result, plan.out, comm)
    if comm.rank == 0:
        plot(result, plan.out / "sweep.png")
        print(format_table(result))
    log.info(f"sweep {result['status']}; table in {plan.out / 'sweep.csv'}")
    return result


# ---------------------------------------------------------------------------- output
def _curve_key(result: dict, row: dict) -> str:
    """The curve a point belongs to: its group's value; one curve when there is no group."""
    key = result["group"]
    return f"{key}={_format_value(row['values'][key])}" if key else ""


def plot(result: dict, path: Path) -> None:
    """Gamma_0 with its stderr against x, one curve per group (rank 0 only)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    x_key = result["x"]
    rows = [
        r for r in result["points"] if r["gamma_0"] is not None and r["values"][x_key] is not None
    ]
    numeric = all(
        isinstance(r["values"][x_key], (int, float)) and not isinstance(r["values"][x_key], bool)
        for r in rows
    )
    curves: dict[str, list[dict]] = {}
    for row in rows:
        curves.setdefault(_curve_key(result, row), []).append(row)
    fig = Figure(figsize=(6.4, 4.4), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for label, members in curves.items():
        if numeric:
            members = sorted(members, key=lambda r: r["values"][x_key])
        xs = [r["values"][x_key] if numeric else _format_value(r["values"][x_key]) for r in members]
        errors = [r["gamma_0_stderr"] or 0.0 for r in members]
        ax.errorbar(
            xs,
            [r["gamma_0"] for r in members],
            yerr=errors,
            marker="o",
            capsize=3,
            label=label or None,
        )
    exact = {r["gamma_bulk_analytic"] for r in rows}
    if len(exact) == 1 and None not in exact:
        ax.axhline(exact.pop(), color="0.5", linestyle="--", linewidth=1, label="bulk analytic")
    ax.set_xlabel(x_key)
    ax.set_ylabel("Gamma_0 (r Wc)")
    ax.set_title(Path(result["sweep"]).stem)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small")
    if not rows:
        ax.text(0.5, 0.5, "no point has a Gamma_0", ha="center", transform=ax.transAxes)
    fig.savefig(path, dpi=120)


def format_table(result: dict, dry_run: bool = False) -> str:
    def num(value, fmt):
        return format(value, fmt) if value is not None else "-"

    header = ["#", *result["varied"]]
    header += (
        ["status", "folder"]
        if dry_run
        else ["Gamma_0", "+-", "+-v", "status", "steady", "wall_s", "folder"]
    )
    table = [header]
    for r in result["points"]:
        line = [str(r["point"]), *(_format_value(r["values"][k]) for k in result["varied"])]
        if dry_run:
            line += [r["status"], r["folder"]]
        else:
            line += [
                num(r["gamma_0"], ".4f"),
                num(r["gamma_0_stderr"], ".4f"),
                num(r.get("gamma_0_speed_error"), ".4f"),
                r["status"],
                num(r["steady_levels"], "d"),
                num(r["wall_seconds"], ".0f"),
                r["folder"],
            ]
        table.append(line)
    widths = [max(len(line[i]) for line in table) for i in range(len(header))]
    return "\n".join(
        " ".join(
            cell.rjust(w) if i < len(line) - 1 else cell
            for i, (cell, w) in enumerate(zip(line, widths))
        )
        for line in table
    )
