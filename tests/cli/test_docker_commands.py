"""The Dockerfile, checked without Docker (no engine runs here).

Every RUN command that does not need the image's package manager runs here as written, in
a copy of the build context and a virtual environment that already has dolfinx (as the
image's /dolfinx-env does), followed by the image's entry point with its default and the
README's arguments. apt-get lines are only checked to be there.
"""

import fnmatch
import os
import re
import shlex
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]


def instructions() -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) of the Dockerfile, continuation lines joined."""
    text = re.sub(r"\\\n", " ", (ROOT / "Dockerfile").read_text())
    out = []
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            op, _, args = line.partition(" ")
            out.append((op.upper(), args.strip()))
    return out


def test_base_image_is_the_fenicsx_version_of_the_wheel():
    pyproject = (ROOT / "pyproject.toml").read_text()
    wheel = re.search(r"dolfinx-solver-real==(\d+\.\d+\.\d+)", pyproject).group(1)
    (base,) = [args for op, args in instructions() if op == "FROM"]
    assert base == f"ghcr.io/fenics/dolfinx/dolfinx:v{wheel}"
    import dolfinx
    import dolfinx_solver  # noqa: F401

    assert dolfinx.__version__.startswith(wheel)


def test_the_image_installs_the_package_without_the_wheel_extra():
    runs = " ".join(args for op, args in instructions() if op == "RUN")
    assert re.search(r"pip install [^&]*\s\.(\s|$)", runs)
    assert "[fenicsx]" not in runs and "dolfinx-solver-real" not in runs


def _context(dest: Path) -> Path:
    """The build context: the tracked files minus .dockerignore's patterns."""
    ignore = [p.strip() for p in (ROOT / ".dockerignore").read_text().splitlines()
              if p.strip() and not p.startswith("#")]
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    for name in files:
        if any(fnmatch.fnmatch(name, p) or name.startswith(p.rstrip("/") + "/")
               for p in ignore) or not (ROOT / name).is_file():
            continue
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes((ROOT / name).read_bytes())
        target.chmod((ROOT / name).stat().st_mode)
    return dest


@pytest.mark.slow
def test_every_run_command_and_the_entry_point_work_outside_docker(tmp_path):
    context = _context(tmp_path / "opt" / "softfoam")
    env_dir = tmp_path / "dolfinx-env"
    base = getattr(sys, "_base_executable", sys.executable)
    subprocess.run([base, "-m", "venv", str(env_dir)], check=True)
    # The image's venv has dolfinx and the scientific stack already: here, this one's.
    site = Path(subprocess.run([env_dir / "bin" / "python", "-c",
                                "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())
    # (Every package of this venv but softfoam itself, which the RUN command installs.)
    image = tmp_path / "image-site-packages"
    image.mkdir()
    for entry in Path(sysconfig.get_paths()["purelib"]).iterdir():
        if "softfoam" not in entry.name:
            (image / entry.name).symlink_to(entry)
    (site / "image_packages.pth").write_text(f"{image}\n")
    bin_dir = env_dir / "bin"
    # ... and its MPI: the launcher and library that sit in this venv's prefix here.
    for pattern in ("mpi*", "hydra*"):
        for path in (Path(sys.prefix) / "bin").glob(pattern):
            (bin_dir / path.name).symlink_to(path)
    libmpi = sorted((Path(sys.prefix) / "lib").glob("libmpi.so.*"))
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}",
           "VIRTUAL_ENV": str(env_dir), "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    env.pop("PYTHONPATH", None)
    if libmpi:
        env["MPI4PY_LIBMPI"] = str(libmpi[0].resolve())
    ran = []
    for op, args in instructions():
        if op != "RUN" or args.startswith("apt-get"):
            continue
        # Paths of the image's file system land in the venv here.
        command = args.replace("/usr/local/bin/", f"{bin_dir}/")
        proc = subprocess.run(["bash", "-c", command], cwd=context, env=env,
                              capture_output=True, text=True, timeout=900)
        assert proc.returncode == 0, f"RUN {args}\n{proc.stdout}\n{proc.stderr}"
        ran.append(args)
    assert ran, "no RUN command was checked"
    installed = subprocess.run([bin_dir / "python", "-c",
                                "import softfoam_app; print(softfoam_app.__file__)"],
                               cwd=tmp_path, env=env, capture_output=True, text=True,
                               check=True).stdout
    assert str(env_dir) in installed  # the package itself comes from the image's install

    (entry,) = [args for op, args in instructions() if op == "ENTRYPOINT"]
    (cmd,) = [args for op, args in instructions() if op == "CMD"]
    entry = [bin_dir / Path(p).name if i == 0 else p for i, p in enumerate(eval(entry))]
    calls = [eval(cmd), ["--version"], ["softfoam", "--version"],
             ["softfoam", "validate", "cases/honeycomb_zigzag.yaml"],
             ["validate", "cases/honeycomb_zigzag.yaml"], ["mpiexec", "-n", "1", "softfoam",
                                                           "--version"]]
    for call in calls:
        proc = subprocess.run([*map(str, entry), *call], cwd=context, env=env,
                              capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, f"{shlex.join(call)}\n{proc.stdout}\n{proc.stderr}"
