"""Every command of the README and of the docs' getting-started page is exercised.

The commands are read from the pages' ```bash blocks. Each must match one of the forms
below, and each form says how it is held: run here in a quick variant (validate the case
with the same --set options, a sweep's --dry-run), or by the test or CI step named. A new
command of another form fails `test_every_command_is_covered` until it gets a rule, so no
documented command can rot unnoticed.
"""

from __future__ import annotations

import re
import shlex
from importlib.metadata import entry_points
from pathlib import Path

import pytest

# The `softfoam` console script's main(argv), wherever the package layout puts it.
(main,) = [e.load() for e in entry_points(group="console_scripts") if e.name == "softfoam"]

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", ROOT / "docs" / "getting_started.md"]

# form -> what holds it (a file that must exist, and a text it must contain)
HELD_BY = {
    "setup": (".ci/run", "make test"),  # make test runs ./setup.sh first
    "make test": (".ci/run", "make test"),
    "make docs": (".ci/run", "make docs"),
    "make run": ("Makefile", "softfoam run cases/honeycomb_zigzag.yaml"),
    "run": ("tests/cli/test_end_to_end.py", '"run"'),
    "mpiexec run": (
        "tests/mpi/test_serial_vs_parallel.py",
        "def test_lattice_ruptures_match_serial",
    ),
    "report": ("tests/cli/test_end_to_end.py", "def test_report_prints_the_level_table"),
    "plot": ("tests/cli/test_plot.py", "plot"),
    "validate": ("tests/cli/test_shipped_files.py", "load_case"),
    "sweep": ("tests/cli/test_sweep.py", "dry"),
    "docker": (".ci/run", "make image-test"),  # builds the image and runs a case in it
}


def commands(page: Path) -> list[str]:
    """The shell commands of a page's ```bash blocks (comments dropped, continuations joined)."""
    text = page.read_text()
    found = []
    for block in re.findall(r"^```bash\n(.*?)^```", text, flags=re.MULTILINE | re.DOTALL):
        block = block.replace("\\\n", " ")
        for line in block.splitlines():
            line = line.split(" #")[0].strip() if not line.lstrip().startswith("#") else ""
            if line:
                found.append(line)
    return found


def form(command: str) -> tuple[str, list[str]]:
    """(form, softfoam arguments) of a documented command; form '' when unknown."""
    words = shlex.split(command)
    if words in (["./setup.sh"], ["make", "setup"]):
        return "setup", []
    if words[0] == "make" and len(words) == 2:
        return f"make {words[1]}", []
    if words[0] == "docker":
        return "docker", []
    prefix = ""
    if words[0].endswith("mpiexec"):
        assert words[1] == "-n", command
        words, prefix = words[3:], "mpiexec "
    if words and words[0] == ".venv/bin/softfoam" and len(words) > 1:
        sub = words[1]
        if sub == "run" and prefix:
            return "mpiexec run", words[1:]
        if sub in ("run", "report", "plot", "validate", "sweep") and not prefix:
            return sub, words[1:]
    return "", words


ALL = [(page.name, c) for page in PAGES for c in commands(page)]


def test_the_pages_have_commands():
    names = {name for name, _ in ALL}
    assert names == {"README.md", "getting_started.md"}, names
    assert len(ALL) >= 10


@pytest.mark.parametrize("page,command", ALL, ids=[f"{p}: {c[:60]}" for p, c in ALL])
def test_every_command_is_covered(page, command):
    kind, _ = form(command)
    assert kind in HELD_BY, (
        f"{page}: no test holds `{command}`: add a rule to "
        "tests/docs/test_readme_commands.py (or a test that runs it)"
    )
    path, text = HELD_BY[kind]
    assert text in (ROOT / path).read_text(), f"{path} no longer holds `{command}` ({text!r})"


def _quick(args: list[str], tmp_path: Path) -> list[str]:
    """The quick variant of a softfoam command: what can run in a second here."""
    sub, rest = args[0], args[1:]
    if sub in ("run", "validate"):
        keep, skip = [], False
        for word in rest:  # --out and --resume do not apply to validate
            if skip:
                skip = False
                continue
            if word in ("--out", "--resume", "--log-file"):
                skip = True
                continue
            if word != "--quiet":
                keep.append(word)
        return ["validate", *keep]
    if sub == "sweep":
        return [
            "sweep",
            *[w for w in rest if w != "--dry-run"],
            "--dry-run",
            "--out",
            str(tmp_path / "sweep"),
        ]
    return []


QUICK = [(p, c) for p, c in ALL if form(c)[0] in ("run", "mpiexec run", "validate", "sweep")]


@pytest.mark.parametrize("page,command", QUICK, ids=[f"{p}: {c[:60]}" for p, c in QUICK])
def test_quick_variant_runs(page, command, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    argv = _quick(form(command)[1], tmp_path)
    assert main(argv) == 0, f"{page}: `softfoam {' '.join(argv)}` (from `{command}`) failed"


def test_make_run_case_is_valid(monkeypatch):
    recipe = re.search(r"^run:.*\n\t(.*)$", (ROOT / "Makefile").read_text(), re.MULTILINE).group(1)
    args = shlex.split(recipe)
    assert args[0].endswith("softfoam") and args[1] == "run", recipe
    monkeypatch.chdir(ROOT)
    assert main(["validate", *args[2:]]) == 0


def test_paraview_file_named_in_the_readme_is_what_a_run_writes():
    # The README tells a newcomer to open results/NAME/level_NN/fields.xdmf; the end-to-end
    # test checks a run writes exactly that (test_fields_are_written_for_paraview).
    readme = (ROOT / "README.md").read_text()
    assert "level_00/fields.xdmf" in readme and "level_01/fields.xdmf" in readme
    e2e = (ROOT / "tests" / "cli" / "test_end_to_end.py").read_text()
    assert "fields.xdmf" in e2e and "level_" in e2e
