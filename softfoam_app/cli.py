"""The `softfoam` command: run, validate, converge, sweep, --version. main(argv) -> exit code."""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

from softfoam_app import __version__, log
from softfoam_app.case.defaults import describe_defaults
from softfoam_app.case.fields import path_problem
from softfoam_app.case.loading import load_case
from softfoam_app.errors import (
    EXIT_BAD_INPUT,
    EXIT_ENVIRONMENT,
    CaseError,
    MeshError,
    PathError,
    SoftfoamError,
    from_os_error,
)
from softfoam_app.geometry import external
from softfoam_app.io.plots import plot_results
from softfoam_app.io.restart import Interrupted
from softfoam_app.io.results import results_dir
from softfoam_app.measure.report import report
from softfoam_app.scenes import run_scene
from softfoam_app.studies.convergence import convergence
from softfoam_app.studies.heights import height_study
from softfoam_app.studies.steady_convergence import steady_study, summary_line, write
from softfoam_app.studies.sweep import sweep


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="softfoam", description="Finite-strain phase-field fracture of soft foams."
    )
    parser.add_argument("--version", action="version", version=f"softfoam {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a case file")
    run.add_argument("case", help="case file (YAML)")
    run.add_argument("--out", help="results folder (default: output.directory of the case)")
    run.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a case key, e.g. --set loading.hold_stretches=[1.9,2.0]",
    )
    run.add_argument(
        "--resume",
        metavar="DIR",
        help="go on with the stopped run in results folder DIR (same case and "
        "--set options, or hold levels appended to its list): finished "
        "levels are kept, the level it stopped in continues from its "
        "checkpoint, the rest run",
    )
    run.add_argument(
        "--quiet", action="store_true", help="print warnings and errors only (no progress line)"
    )
    run.add_argument(
        "--log-file",
        metavar="FILE",
        help="also append every message and a progress line every 30 s to FILE",
    )
    converge = sub.add_parser(
        "converge",
        help="rerun a case at several crack-band sizes (or strip heights) and extrapolate Gamma_0",
    )
    converge.add_argument("case")
    converge.add_argument(
        "--sizes",
        type=float,
        nargs="+",
        default=None,
        help="mesh.size_band values (three, constant ratio, to extrapolate; default "
        "0.5 0.25 0.125)",
    )
    converge.add_argument(
        "--nested",
        type=float,
        metavar="H0",
        help="steady cases: instead of --sizes, one mesh at band size H0 refined once and "
        "twice (H0, H0/2, H0/4), so the sizes differ by h alone",
    )
    converge.add_argument(
        "--heights",
        type=float,
        nargs="+",
        help="the strip-height study instead: geometry.height values (r) of a continuum "
        "strip, geometry.cells_y rows of a lattice or serpentine",
    )
    converge.add_argument(
        "--keep-path",
        action="store_true",
        help="heights: keep the base case's path ahead of the pre-crack (default: scaled "
        "with the height)",
    )
    converge.add_argument(
        "--same-G",
        action="store_true",
        help="heights: hold the case's hold_G at every height (default: shifted by the "
        "change of G at a common crack speed predicted from the heights finished)",
    )
    converge.add_argument(
        "--out",
        help="study folder (default: results/NAME_convergence, results/NAME_heights)",
    )
    converge.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE"
    )
    converge.add_argument("--quiet", action="store_true")
    sweep = sub.add_parser("sweep", help="run a base case at every point of a sweep file")
    sweep.add_argument("sweep", help="sweep file (YAML: base, set, vary or points, x, group, out)")
    sweep.add_argument("--out", help="sweep folder (default: out of the sweep file)")
    sweep.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a case key at every point",
    )
    sweep.add_argument(
        "--dry-run",
        action="store_true",
        help="check every point and print the table of points, run nothing",
    )
    sweep.add_argument(
        "--points",
        type=int,
        nargs="+",
        metavar="N",
        help="run only these points (numbers as --dry-run lists them); "
        "finished ones are reused, the rest left pending",
    )
    sweep.add_argument("--quiet", action="store_true")
    eff = sub.add_parser(
        "effective", help="W_eff and G = W_eff H of a case's uncracked structure against stretch"
    )
    eff.add_argument("case")
    eff.add_argument(
        "--stretches",
        type=float,
        nargs="+",
        help="stretches to tabulate (default: the case's hold stretches)",
    )
    eff.add_argument(
        "--G",
        dest="targets",
        type=float,
        nargs="+",
        metavar="G",
        help="also print the stretch at which G = W_eff H takes each value",
    )
    eff.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    curve = sub.add_parser(
        "curve", help="nominal stress against stretch of a case's uncracked structure"
    )
    curve.add_argument("case")
    curve.add_argument(
        "--stretches", type=float, nargs="+", help="stretches (default: 1.05 to 4 in steps of 0.05)"
    )
    curve.add_argument(
        "--out", help="folder for curve.json and curve.png (default: results/NAME_curve)"
    )
    curve.add_argument(
        "--no-reference",
        action="store_true",
        help="skip the converged cell (P2P1 walls) the curve is compared with",
    )
    curve.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    sub.add_parser("defaults", help="print every case key with its default and meaning")
    plot = sub.add_parser("plot", help="PNG figures of a results folder (from its files alone)")
    plot.add_argument("folder", help="results folder of softfoam run")
    plot.add_argument("--out", help="folder for the PNGs (default: FOLDER/figures)")
    plot.add_argument(
        "--times",
        type=float,
        nargs="+",
        help="simulated times of the field snapshots (default: three, spread)",
    )
    rep = sub.add_parser("report", help="print the level table and fit of a results folder")
    rep.add_argument("folder")
    validate = sub.add_parser("validate", help="check case files without running them")
    validate.add_argument("cases", nargs="+")
    validate.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE"
    )
    return parser


def _steady_convergence(args, case) -> int:
    """converge of a steady case: three band sizes (--sizes, or --nested H0), h -> 0 at
    each speed, then v -> 0, against the strip's own v -> 0 value."""
    where = f"{args.case}: converge"
    if case.steady is None:
        raise CaseError(f"{where}: --nested belongs to a steady case (a steady: section)")
    if case.steady.speeds is None:
        raise CaseError(f"{where}: the mesh study runs at given speeds; give steady.speeds")
    if args.nested and args.sizes:
        raise CaseError(f"{where}: give --sizes or --nested, not both")
    sizes = None if args.nested else (args.sizes or [0.5, 0.25, 0.125])
    if sizes is not None and len(sizes) != 3:
        raise CaseError(f"{where}: --sizes: three sizes are extrapolated, {len(sizes)} given")
    for size in sizes or [args.nested]:  # every size must make a valid case before any run
        load_case(args.case, [*args.overrides, f"mesh.size_band={size}"])
    out = (
        Path(args.out)
        if args.out
        else results_dir(case, None).with_name(f"{case.name}_convergence")
    )
    result = steady_study(args.case, args.overrides, sizes, args.nested)
    write(result, out / "steady_convergence.json")
    log.info(summary_line(result))
    log.info(f"results in {out / 'steady_convergence.json'} (and .png)")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the command; every failure is one line on stderr and an exit code (see
    docs/errors.md): 2 bad input, 3 incomplete run, 4 the environment failed, 128 + N a
    signal."""
    args = _parser().parse_args(argv)
    try:
        log.set_quiet(getattr(args, "quiet", False))
        _check_paths(args)
        log.set_file(getattr(args, "log_file", None))
        return _command(args)
    except SoftfoamError as exc:
        log.error(str(exc))
        return exc.exit_code
    except OSError as exc:  # a file operation without its own message: name the file
        where = f"{exc.filename}" if exc.filename else "a file operation"
        error = from_os_error(exc, f"cannot use {where}")
        log.error(str(error))
        return error.exit_code
    except MemoryError:
        log.error(
            "out of memory; run a smaller case (mesh.size_band, mesh.max_cells) or on a "
            "machine with more memory"
        )
        return EXIT_ENVIRONMENT
    except AssertionError:
        raise  # a test's trap, or a check of softfoam's own: its traceback is wanted
    except Exception as exc:
        if _by_interrupt(exc):  # a second Ctrl-C or SIGTERM inside a PETSc callback
            log.error(
                "stopped at once by a second signal, without a checkpoint; "
                "summary.json says how to go on"
            )
            return 130
        if os.environ.get("SOFTFOAM_TRACEBACK"):
            raise
        first = str(exc).splitlines()[0] if str(exc) else ""
        log.error(
            f"cannot go on ({type(exc).__name__}: {first}); if the input looks right "
            f"this is a bug: rerun with SOFTFOAM_TRACEBACK=1 and report the traceback"
        )
        return 1
    finally:
        log.set_file(None)


def _by_interrupt(exc: BaseException | None) -> bool:
    """Whether exc was caused by a KeyboardInterrupt (PETSc wraps one raised in a callback)."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def _check_paths(args) -> None:
    """The command line's paths, before anything is read or written: no NUL byte, no
    component longer than the file system allows, a log file that is neither a folder nor
    one of the input files."""
    for option in ("out", "resume", "log_file"):
        value = getattr(args, option, None)
        if value is None:
            continue
        problem = path_problem(value)
        if problem:
            raise PathError(f"--{option.replace('_', '-')} {value!r}: {problem}")
    log_file = getattr(args, "log_file", None)
    if log_file is None:
        return
    path = Path(log_file)
    if path.is_dir():
        raise PathError(f"--log-file {log_file}: is a folder; give a file name")
    inputs = [getattr(args, name, None) for name in ("case", "sweep")]
    inputs += list(getattr(args, "cases", None) or [])
    for item in filter(None, inputs):
        if path.exists() and Path(item).exists() and path.resolve() == Path(item).resolve():
            raise PathError(
                f"--log-file {log_file}: is the input file {item}; log lines "
                f"would be appended to it; give another file"
            )


def _command(args) -> int:
    if args.command == "defaults":
        print(describe_defaults())
        return 0
    if args.command == "report":
        print(report(args.folder))
        return 0
    if args.command == "plot":
        for path in plot_results(args.folder, out=args.out, times=args.times):
            log.info(str(path))
        return 0
    if args.command == "validate":
        failed = 0
        for path in args.cases:
            try:
                case = load_case(path, args.overrides)
                if getattr(getattr(case, "geometry", None), "kind", None) == "mesh_file":
                    try:  # its triangles and markers, as the run reads them
                        external.check(case.geometry)
                    except MeshError as exc:
                        raise CaseError(f"{path}: {exc}") from None
                log.info(f"{path}: ok")
            except SoftfoamError as exc:
                log.error(str(exc))
                failed += 1
        return EXIT_BAD_INPUT if failed else 0
    if args.command == "sweep":
        try:
            result = sweep(
                args.sweep, args.out, args.overrides, dry_run=args.dry_run, only=args.points
            )
        except (KeyboardInterrupt, Interrupted) as exc:
            log.error(
                "sweep interrupted; sweep.json keeps every finished point, and the "
                "same command goes on from there (the stopped point from its "
                "checkpoint)"
            )
            return exc.exit_code if isinstance(exc, Interrupted) else 130
        return 0 if args.dry_run or result["status"] == "done" else 3
    case = load_case(args.case, args.overrides)
    if case.scene != "fracture" and args.command != "run":
        raise CaseError(
            f"{args.case}: scene: `softfoam {args.command}` works on fracture "
            f"cases only (this case is scene {case.scene}); use softfoam run"
        )
    if args.command == "converge" and args.heights:
        if args.nested:
            raise CaseError("converge: --nested belongs to the mesh study, not to --heights")
        if args.sizes:
            raise CaseError(
                "converge: give --sizes (the crack-band study) or --heights (the "
                "strip-height study), not both"
            )
        height_study(args.case, args.heights, args.out, args.overrides, args.keep_path, args.same_G)
        return 0
    if args.command == "converge" and (case.steady is not None or args.nested):
        return _steady_convergence(args, case)
    if args.command == "converge":
        if args.keep_path or args.same_G:
            raise CaseError("converge: --keep-path and --same-G belong to --heights")
        args.sizes = args.sizes or [0.5, 0.25, 0.125]
        for size in args.sizes:  # every size must make a valid case before any run
            load_case(args.case, [*args.overrides, f"mesh.size_band={size}"])
        convergence(args.case, args.sizes, args.out, args.overrides)
        return 0
    if args.command == "curve":
        from softfoam_app.studies.curves import write_curve

        print(write_curve(case, args.stretches, args.out, reference=not args.no_reference))
        return 0
    if args.command == "effective":
        from softfoam_app.measure.effective import effective_table

        print(effective_table(case, args.stretches, args.targets))
        return 0
    if case.scene != "fracture":
        summary = run_scene(case, args.out)
        return 0 if summary["status"] == "done" else 3
    from softfoam_app.runner import run_case

    if args.resume and args.out and Path(args.out).resolve() != Path(args.resume).resolve():
        raise CaseError(
            f"--out {args.out} and --resume {args.resume}: a resumed run "
            f"writes into the folder it resumes; give one of them"
        )
    command = " ".join(
        [
            "softfoam run",
            shlex.quote(args.case),
            *(f"--set {shlex.quote(o)}" for o in args.overrides),
        ]
    )
    try:
        summary = run_case(case, args.out, resume=args.resume, command=command)
    except Interrupted as stop:
        return stop.exit_code
    except KeyboardInterrupt:  # a second Ctrl-C: summary.json is written all the same
        return 130
    return 0 if summary["status"] == "done" else 3


if __name__ == "__main__":
    sys.exit(main())
