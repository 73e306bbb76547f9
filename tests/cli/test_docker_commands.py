"""The Dockerfile and the image's entry point, checked without a container engine.

The image itself is built and run for real by `make image-test` (docker/image_test.sh,
run by .ci/run after the tests): its quick tests, and a 2-rank run compared with one
outside it. What is checked here, quickly and without podman or docker: the two bases of
the Dockerfile (the FEniCSx image's version against the wheel's; which one installs the
wheel), the version label against the package's, the build context (.dockerignore keeps
what the image and its tests need), and docker/entrypoint.sh itself, run here as the image
runs it: with the real softfoam for its forms, with a stand-in softfoam and mpiexec that
print their arguments for the resume rewrite.
"""

import fnmatch
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
ENTRYPOINT = ROOT / "docker" / "entrypoint.sh"


def stages() -> dict[str, list[tuple[str, str]]]:
    """The Dockerfile's stages by name (the unnamed last one as ""): their (INSTRUCTION,
    arguments), continuation lines joined; the ARGs before the first FROM under "global"."""
    text = re.sub(r"\\\n", " ", (ROOT / "Dockerfile").read_text())
    out: dict[str, list[tuple[str, str]]] = {"global": []}
    current = "global"
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        op, _, args = line.partition(" ")
        op, args = op.upper(), args.strip()
        if op == "FROM":
            m = re.fullmatch(r"(\S+)(?:\s+AS\s+(\S+))?", args, re.IGNORECASE)
            current = m.group(2) or ""
            out[current] = []
        out[current].append((op, args))
    return out


def arg_default(name: str, stage: str = "global") -> str:
    for op, args in stages()[stage]:
        if op == "ARG" and args.startswith(f"{name}="):
            return args.split("=", 1)[1]
    raise AssertionError(f"no ARG {name}=... in the Dockerfile's {stage} part")


def test_the_fenicsx_base_is_the_fenicsx_version_of_the_wheel():
    pyproject = (ROOT / "pyproject.toml").read_text()
    wheel = re.search(r"dolfinx-solver-real==(\d+\.\d+\.\d+)", pyproject).group(1)
    assert arg_default("FENICSX_IMAGE") == f"ghcr.io/fenics/dolfinx/dolfinx:v{wheel}"
    assert stages()["base-fenicsx"][0] == ("FROM", "${FENICSX_IMAGE} AS base-fenicsx")
    import dolfinx
    import dolfinx_solver  # noqa: F401

    assert dolfinx.__version__.startswith(wheel)


def test_only_the_plain_base_installs_the_wheel():
    s = stages()
    env = {name: " ".join(a for op, a in s[name] if op == "ENV") for name in s}
    assert 'SOFTFOAM_PIP_TARGET="."' in env["base-fenicsx"]
    assert 'SOFTFOAM_PIP_TARGET=".[fenicsx]"' in env["base-pypi"]
    for name in ("base-fenicsx", "runtime", "test", ""):
        runs = " ".join(a for op, a in s[name] if op == "RUN")
        assert "[fenicsx]" not in runs and "dolfinx-solver-real" not in runs, name
    runtime_runs = " ".join(a for op, a in s["runtime"] if op == "RUN")
    assert 'pip install "${SOFTFOAM_PIP_TARGET}"' in runtime_runs
    assert stages()["runtime"][0] == ("FROM", "base-${BASE} AS runtime")
    assert arg_default("BASE") == "fenicsx"
    # the default target is the image itself, not its test stage
    assert s[""] == [("FROM", "runtime")]


def test_the_version_label_default_is_the_packages_version():
    from softfoam_app import __version__

    assert arg_default("VERSION", "runtime") == __version__
    labels = " ".join(a for op, a in stages()["runtime"] if op == "LABEL")
    for key in ("version", "source", "revision", "licenses"):
        assert f"org.opencontainers.image.{key}=" in labels


def test_the_image_runs_as_a_user_with_a_results_volume():
    runtime = stages()["runtime"]
    assert ("USER", "softfoam") in runtime
    assert ("VOLUME", "/opt/softfoam/results") in runtime
    assert ("ENTRYPOINT", '["softfoam-entrypoint"]') in runtime


def _ignored(name: str) -> bool:
    ignore = [
        p.strip()
        for p in (ROOT / ".dockerignore").read_text().splitlines()
        if p.strip() and not p.startswith("#")
    ]
    return any(fnmatch.fnmatch(name, p) or name.startswith(p.rstrip("/") + "/") for p in ignore)


def test_the_build_context_has_what_the_image_and_its_tests_need():
    script = (ROOT / "docker" / "image_test.sh").read_text()
    tests = re.search(r"SOFTFOAM_IMAGE_TESTS:-([^}]*)\}", script).group(1).split()
    case = re.search(r"^CASE=(\S+)", script, re.MULTILINE).group(1)
    needed = [
        "pyproject.toml",
        "README.md",
        "softfoam_app/__init__.py",
        "docker/entrypoint.sh",
        "cases/bulk_strip.yaml",
        case,
        *tests,
    ]
    for name in needed:
        assert (ROOT / name).is_file(), name
        assert not _ignored(name), f"{name} is left out of the image by .dockerignore"
    assert _ignored(".venv/bin/python") and _ignored("results/x/summary.json")


def _entry(args, env=None, cwd=ROOT):
    return subprocess.run(
        ["bash", str(ENTRYPOINT), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def _venv_env():
    bin_dir = Path(sys.executable).parent
    return {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"}


@pytest.mark.parametrize(
    "args",
    [
        [],
        ["--version"],
        ["softfoam", "--version"],
        ["validate", "cases/bulk_strip.yaml"],
        ["softfoam", "validate", "cases/bulk_strip.yaml"],
        ["mpiexec", "-n", "1", "softfoam", "--version"],
    ],
)
def test_the_entry_point_forms_work_with_the_installed_softfoam(args):
    proc = _entry(args, env=_venv_env())
    assert proc.returncode == 0, f"{shlex.join(args)}\n{proc.stdout}\n{proc.stderr}"


@pytest.fixture
def stand_ins(tmp_path):
    """softfoam and mpiexec that print their arguments; a results folder of a started run."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for name in ("softfoam", "mpiexec"):
        (bin_dir / name).write_text(f'#!/bin/sh\necho "{name} $*"\n')
        (bin_dir / name).chmod(0o755)
    (tmp_path / "results" / "started").mkdir(parents=True)
    (tmp_path / "results" / "started" / "case.resolved.yaml").write_text("name: x\n")
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"}
    env.pop("SOFTFOAM_AUTO_RESUME", None)
    return tmp_path, env


@pytest.mark.parametrize(
    "args, expected",
    [
        ("run c.yaml --out results/started", "softfoam run c.yaml --resume results/started"),
        (
            "softfoam run c.yaml --out=results/started --set a=1",
            "softfoam run c.yaml --resume=results/started --set a=1",
        ),
        (
            "mpiexec -n 2 softfoam run c.yaml --out results/started --quiet",
            "mpiexec -n 2 softfoam run c.yaml --resume results/started --quiet",
        ),
        ("run c.yaml --out results/new", "softfoam run c.yaml --out results/new"),
        ("run c.yaml --resume results/started", "softfoam run c.yaml --resume results/started"),
        ("validate c.yaml --out results/started", "softfoam validate c.yaml --out results/started"),
        ("sweep s.yaml --out results/started", "softfoam sweep s.yaml --out results/started"),
    ],
)
def test_a_run_into_a_started_folder_resumes_it(stand_ins, args, expected):
    cwd, env = stand_ins
    proc = _entry(args.split(), env=env, cwd=cwd)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == expected
    assert ("resuming it" in proc.stderr) == ("--resume" in expected and "--resume" not in args)


def test_auto_resume_can_be_turned_off(stand_ins):
    cwd, env = stand_ins
    proc = _entry(
        "run c.yaml --out results/started".split(),
        env={**env, "SOFTFOAM_AUTO_RESUME": "0"},
        cwd=cwd,
    )
    assert proc.stdout.strip() == "softfoam run c.yaml --out results/started"
