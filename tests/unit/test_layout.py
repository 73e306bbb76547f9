"""The package's house plan, held by its own source: the layers of the data path, no import
circles, and function-local imports only of heavy optional dependencies.

The layers, lowest first (docs: developer guide). A module may import from its own layer and
the ones below, never from one above. Within a layer the import graph has no circles.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "softfoam_app"

LAYERS = [
    # pure maths and the basics: no schema, no mesh, no solver
    (
        "base",
        [
            "softfoam_app",
            "softfoam_app.errors",
            "softfoam_app.log",
            "softfoam_app.materials",
            "softfoam_app.geometry.lattice_layout",
            "softfoam_app.geometry.serpentine_layout",
        ],
    ),
    ("case", ["softfoam_app.case"]),
    ("geometry", ["softfoam_app.geometry"]),
    ("models", ["softfoam_app.models"]),
    ("solve", ["softfoam_app.solve"]),
    ("measure", ["softfoam_app.measure"]),
    ("io", ["softfoam_app.io"]),
    ("scenes", ["softfoam_app.scenes"]),
    ("runner", ["softfoam_app.runner", "softfoam_app.steady"]),
    ("studies", ["softfoam_app.studies"]),
    ("cli", ["softfoam_app.cli", "softfoam_app.__main__"]),
]

# May be imported inside a function: slow to import and not needed by every command
# (`softfoam validate` checks a case in well under a second without them). mpi4py is not
# among them: the package's log imports it on every path.
HEAVY = {"dolfinx", "ufl", "basix", "petsc4py", "gmsh", "meshio", "h5py", "matplotlib", "scipy"}


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    name = ".".join(parts)
    return name.removesuffix(".__init__")


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def layer_of(module: str) -> int:
    """The index of the most specific layer prefix that names module."""
    best, length = None, -1
    for index, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > length:
                best, length = index, len(prefix)
    assert best is not None, f"{module} is in no layer: add it to LAYERS"
    return best


def imports(path: Path):
    """(target module, is_local, lineno) of every import in a file, absolute."""
    tree = ast.parse(path.read_text())
    found = []

    def visit(node, local: bool):
        for child in ast.iter_child_nodes(node):
            inner = local or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                found.extend((a.name, local, child.lineno) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                assert child.level == 0, f"{path}:{child.lineno}: relative import"
                base = child.module
                for a in child.names:
                    full = f"{base}.{a.name}"
                    found.append((full if full in MODULES else base, local, child.lineno))
            visit(child, inner)

    visit(tree, False)
    return found


def internal(target: str) -> str | None:
    while target and target not in MODULES:
        target = target.rpartition(".")[0]
    return target or None


def top_level_graph() -> dict[str, set[str]]:
    graph = {}
    for name, path in MODULES.items():
        graph[name] = {
            t
            for t in (
                internal(m)
                for m, local, _ in imports(path)
                if m.startswith("softfoam_app") and not local
            )
            if t
        }
        # importing a submodule imports its package first
        parent = name.rpartition(".")[0]
        if parent in MODULES:
            graph[name].add(parent)
        graph[name] -= {name, "softfoam_app"}  # the root only guards the wheel's MPI order
    return graph


def heavy_closure(graph) -> set[str]:
    """The package modules that import a heavy dependency at their top level, directly or
    through other package modules."""
    heavy = {
        name
        for name, path in MODULES.items()
        if any(m.split(".")[0] in HEAVY for m, local, _ in imports(path) if not local)
    }
    changed = True
    while changed:
        changed = False
        for name, targets in graph.items():
            if name not in heavy and targets & heavy:
                heavy.add(name)
                changed = True
    return heavy


def test_every_module_sits_in_a_layer():
    for name in MODULES:
        layer_of(name)


def test_no_module_imports_a_higher_layer():
    upward = []
    for name, path in MODULES.items():
        for target, _, line in imports(path):
            target = internal(target) if target.startswith("softfoam_app") else None
            if target and target != "softfoam_app" and layer_of(target) > layer_of(name):
                upward.append(
                    f"{path.relative_to(PACKAGE.parent)}:{line}: {name} "
                    f"({LAYERS[layer_of(name)][0]}) imports {target} "
                    f"({LAYERS[layer_of(target)][0]})"
                )
    assert not upward, "\n".join(upward)


def test_no_import_circles():
    """Top-level and function-local imports together: a local import that closes a circle is
    a circle all the same."""
    graph = {}
    for name, path in MODULES.items():
        graph[name] = {
            t
            for t in (internal(m) for m, _, _ in imports(path) if m.startswith("softfoam_app"))
            if t
        } - {name, "softfoam_app"}
    state, stack, circles = {}, [], []

    def walk(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                circles.append(" -> ".join(stack[stack.index(nxt) :] + [nxt]))
            elif nxt not in state:
                walk(nxt)
        stack.pop()
        state[node] = "done"

    sys.setrecursionlimit(10_000)
    for name in sorted(graph):
        if name not in state:
            walk(name)
    assert not circles, "\n".join(circles)


def test_function_local_imports_are_of_heavy_dependencies_only():
    graph = top_level_graph()
    heavy = heavy_closure(graph)
    light = []
    for name, path in MODULES.items():
        for target, local, line in imports(path):
            if not local:
                continue
            package_module = internal(target) if target.startswith("softfoam_app") else None
            if target.split(".")[0] in HEAVY or (package_module and package_module in heavy):
                continue
            light.append(
                f"{path.relative_to(PACKAGE.parent)}:{line}: import of {target} inside "
                f"a function (move it to the top of the module)"
            )
    assert not light, "\n".join(light)


@pytest.mark.parametrize(
    "folder",
    ["case", "geometry", "models", "solve", "measure", "io", "studies", "scenes", "materials"],
)
def test_folders_of_the_data_path_exist(folder):
    """The developer guide's folder list is the package's."""
    assert (PACKAGE / folder / "__init__.py").is_file()


def test_the_developer_guide_draws_this_plan():
    """docs/developer.md lists every layer in this order and every module of the package."""
    guide = (PACKAGE.parent / "docs" / "developer.md").read_text()
    positions = [guide.find(f"`{name}`") for name, _ in LAYERS]
    assert all(p >= 0 for p in positions), [n for (n, _), p in zip(LAYERS, positions) if p < 0]
    assert positions == sorted(positions), "the guide lists the layers out of order"
    missing = [
        m
        for m in MODULES
        if m != "softfoam_app"
        and f"`{m.removeprefix('softfoam_app.')}`" not in guide
        and not m.endswith("__main__")
    ]
    assert not missing, f"docs/developer.md does not name: {missing}"
