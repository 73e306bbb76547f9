"""The `softfoam` command: run, validate, --version. main(argv) -> exit code."""

from __future__ import annotations

import argparse
import sys

from . import __version__
from .errors import SoftfoamError


def _import_dolfinx_stack() -> None:
    # The PyPI wheel orders its MPI libraries on import; the Docker image has no such module.
    try:
        import dolfinx_solver  # noqa: F401
    except ImportError:
        pass


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="softfoam", description="Finite-strain phase-field fracture of soft foams.")
    parser.add_argument("--version", action="version", version=f"softfoam {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a case file")
    run.add_argument("case", help="case file (YAML)")
    run.add_argument("--out", help="results folder (default: output.directory of the case)")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                     help="override a case key, e.g. --set loading.hold_stretches=[1.9,2.0]")
    run.add_argument("--quiet", action="store_true", help="print errors only")
    validate = sub.add_parser("validate", help="check case files without running them")
    validate.add_argument("cases", nargs="+")
    validate.add_argument("--set", dest="overrides", action="append", default=[],
                          metavar="KEY=VALUE")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from . import log
    from .config import load_case

    try:
        if args.command == "validate":
            failed = 0
            for path in args.cases:
                try:
                    load_case(path, args.overrides)
                    log.info(f"{path}: ok")
                except SoftfoamError as exc:
                    log.error(str(exc))
                    failed += 1
            return 1 if failed else 0
        case = load_case(args.case, args.overrides)
        log.set_quiet(args.quiet)
        _import_dolfinx_stack()
        from .runner import run_case

        summary = run_case(case, args.out)
        return 0 if summary["status"] == "done" else 1
    except SoftfoamError as exc:
        log.error(str(exc))
        return 2


if __name__ == "__main__":
    sys.exit(main())
