"""geometry kind mesh_file: an external mesh (read by meshio) behaves as the generated one.

The project's own bulk-strip generator writes a .msh; meshio converts it to .vtu (which
keeps line cells and their cell data). A mesh_file case on either file must give the
same distributed mesh, facet tags, dofs and, run for one level, the same crack history as
the bulk_strip case itself. Bad files and markers are rejected with the key to fix.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import softfoam_app  # noqa: F401  (sets up the FEniCSx environment before dolfinx)
from softfoam_app.case.loading import case_from_dict, load_case
from softfoam_app.errors import CaseError, MeshError
from softfoam_app.geometry.cache import build_domain

TINY = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
STRIP = {"height": 8.0, "length": 20.0, "precrack_length": 4.0}
MESH = {"size_band": 0.5, "size_far": 2.0, "band_half_height": 2.0, "transition": 3.0}
MARKERS = {"top": 3, "right": 2, "precrack": 6, "symmetry": 5, "left": 4}


def case_data(geometry: dict, cache: Path) -> dict:
    return {
        "geometry": geometry,
        "mesh": {**MESH, "cache_dir": str(cache)},
        "material": {},
        "loading": {},
        "solver": {},
        "output": {},
    }


def external(path, cache: Path, **geometry) -> dict:
    return case_data(
        {"kind": "mesh_file", "path": str(path), **STRIP, "markers": MARKERS, **geometry}, cache
    )


def write_generated(path: Path, case) -> None:
    """The bulk strip of case, meshed by the project's generator, as a .msh file."""
    import gmsh

    from softfoam_app.geometry import bulk_strip

    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("strip")
        bulk_strip.generate(gmsh, case.geometry, case.mesh)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """strip.msh from the bulk-strip generator, strip.vtu converted from it by meshio."""
    import meshio

    folder = tmp_path_factory.mktemp("external")
    bulk = case_from_dict(case_data({"kind": "bulk_strip", **STRIP}, folder / "meshes"))
    write_generated(folder / "strip.msh", bulk)
    meshio.write(folder / "strip.vtu", meshio.read(folder / "strip.msh"))
    return folder, bulk


def _signature(domain):
    msh, tags = domain.mesh, domain.facet_tags
    cells = msh.topology.index_map(msh.topology.dim).size_global
    values, counts = np.unique(tags.values, return_counts=True)
    coords = msh.geometry.x[:, :2]
    return cells, dict(zip(values.tolist(), counts.tolist())), coords[np.lexsort(coords.T)]


@pytest.mark.parametrize("suffix", ["msh", "vtu"])
def test_external_mesh_is_the_generated_mesh(files, suffix):
    from softfoam_app.models.foam import FoamModel

    folder, bulk = files
    reference = build_domain(bulk)
    case = case_from_dict(external(folder / f"strip.{suffix}", folder / "meshes"))
    domain = build_domain(case)
    assert domain.generated and domain.mesh_file.name.startswith("mesh_file-")
    cells, tags, coords = _signature(domain)
    ref_cells, ref_tags, ref_coords = _signature(reference)
    assert cells == ref_cells == 530
    assert tags == ref_tags and set(tags) == {2, 3, 4, 5, 6}
    np.testing.assert_array_equal(coords, ref_coords)
    assert domain.markers == reference.markers
    assert FoamModel(domain, case).num_dofs() == FoamModel(reference, bulk).num_dofs()


def test_full_model_with_its_embedded_crack_line(tmp_path):
    full = {**STRIP, "half_model": False}
    bulk = case_from_dict(case_data({"kind": "bulk_strip", **full}, tmp_path / "meshes"))
    write_generated(tmp_path / "full.msh", bulk)
    markers = {"bottom": 1, "right": 2, "top": 3, "left": 4, "precrack": 6}
    case = case_from_dict(
        external(tmp_path / "full.msh", tmp_path / "meshes", half_model=False, markers=markers)
    )
    cells, tags, coords = _signature(build_domain(case))
    ref_cells, ref_tags, ref_coords = _signature(build_domain(bulk))
    assert cells == ref_cells and tags == ref_tags and set(tags) == {1, 2, 3, 4, 6}
    np.testing.assert_array_equal(coords, ref_coords)


def test_cache_is_keyed_by_the_file_bytes(files, tmp_path):
    folder, _ = files
    copy = tmp_path / "copy.vtu"
    copy.write_bytes((folder / "strip.vtu").read_bytes())
    first = build_domain(case_from_dict(external(copy, tmp_path / "meshes")))
    again = build_domain(case_from_dict(external(copy, tmp_path / "meshes")))
    assert first.generated and not again.generated and again.mesh_file == first.mesh_file
    # Another file (here: the .msh) or another geometry section: another cached mesh.
    other = build_domain(case_from_dict(external(folder / "strip.msh", tmp_path / "meshes")))
    assert other.mesh_file != first.mesh_file


def test_relative_path_is_relative_to_the_case_file(files, tmp_path):
    folder, _ = files
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "strip.vtu").write_bytes((folder / "strip.vtu").read_bytes())
    data = external("in/strip.vtu", tmp_path / "meshes")
    (tmp_path / "case.yaml").write_text(yaml.safe_dump(data))
    case = load_case(tmp_path / "case.yaml")
    resolved = case.model_dump(mode="json")["geometry"]["path"]
    assert resolved == str(tmp_path / "in" / "strip.vtu") and Path(resolved).is_absolute()
    assert case_from_dict(case.model_dump(mode="json")) == case  # the resolved case reloads


@pytest.mark.parametrize(
    "change, message",
    [
        ({"path": "nowhere/strip.msh"}, "geometry.path: no such mesh file"),
        ({"path": "SELF.yaml"}, "geometry.path: meshio reads no format with the extension"),
        (
            {"markers": {"top": 3, "right": 2, "precrack": 6}},
            "geometry.markers: missing symmetry in markers",
        ),
        ({"half_model": False}, "geometry.markers: missing bottom in markers (a full model"),
        (
            {"markers": {**MARKERS, "crack_line": 7}},
            "geometry.markers: unknown marker name(s) 'crack_line'",
        ),
        ({"markers": {**MARKERS, "left": 3}}, "geometry.markers: tag 3 is given to top and left"),
        ({"solid": False}, "geometry.solid: only solid strips for now"),
        ({"precrack_length": 25.0}, "geometry.precrack_length"),
    ],
)
def test_bad_case_is_rejected_before_meshing(files, tmp_path, change, message):
    folder, _ = files
    path = folder / "strip.vtu"
    if change.get("path") == "SELF.yaml":
        path = tmp_path / "strip.yaml"
        path.write_text("not a mesh")
    elif "path" in change:
        path = tmp_path / change["path"]
    change = {k: v for k, v in change.items() if k != "path"}
    with pytest.raises(CaseError) as err:
        case_from_dict(external(path, tmp_path / "meshes", **change), "c.yaml")
    assert f"c.yaml: {message}" in str(err.value)
    assert not (tmp_path / "meshes").exists()


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"markers": {**MARKERS, "precrack": 7}},
            "geometry.markers.precrack: no line cell of {file} has tag 7 in 'gmsh:physical' "
            "(tags present on lines: [2, 3, 4, 5, 6])",
        ),
        ({"cell_data": "tags"}, "geometry.cell_data: {file} has no cell data 'tags'"),
        ({"height": 10.0}, "geometry.length, geometry.height and geometry.half_model say"),
        (
            {"half_model": False, "markers": {**MARKERS, "bottom": 9}},
            "geometry.markers.bottom: no line cell",
        ),
        ({"precrack_length": 5.0}, "geometry.markers.precrack: the pre-crack lines of {file}"),
    ],
)
def test_file_that_does_not_match_its_case_is_rejected(files, tmp_path, change, message):
    folder, _ = files
    path = folder / "strip.vtu"
    case = case_from_dict(external(path, tmp_path / "meshes", **change))
    with pytest.raises(MeshError) as err:
        build_domain(case)
    assert message.format(file=path) in str(err.value)


def test_quadrilaterals_are_rejected_naming_the_file_and_the_types(tmp_path):
    import meshio

    x, y = np.meshgrid(np.linspace(0, 20, 5), np.linspace(0, 4, 3))
    points = np.column_stack([x.ravel(), y.ravel()])
    index = np.arange(15).reshape(3, 5)
    quads = np.column_stack(
        [
            index[:-1, :-1].ravel(),
            index[:-1, 1:].ravel(),
            index[1:, 1:].ravel(),
            index[1:, :-1].ravel(),
        ]
    )
    lines = np.column_stack([index[-1, :-1], index[-1, 1:]])
    path = tmp_path / "quads.msh"
    meshio.write(
        path,
        meshio.Mesh(
            points,
            [("quad", quads), ("line", lines)],
            cell_data={
                "gmsh:physical": [np.ones(len(quads), int), np.full(len(lines), 3)],
                "gmsh:geometrical": [np.ones(len(quads), int), np.full(len(lines), 3)],
            },
        ),
        file_format="gmsh22",
        binary=False,
    )
    case = case_from_dict(external(path, tmp_path / "meshes"))
    with pytest.raises(MeshError) as err:
        build_domain(case)
    assert f"{path}: only 2D linear triangles" in str(err.value)
    assert "cell types line, quad" in str(err.value)


@pytest.mark.slow
def test_run_on_the_external_mesh_is_the_bulk_strip_run(files, tmp_path):
    """One level of tests/cases/tiny_strip.yaml: identical tip histories (a few seconds)."""
    from softfoam_app.runner import run_case

    folder, _ = files
    overrides = [
        "loading.hold_stretches=[2.6]",
        "loading.max_time=20",
        "output.fields=false",
        f"mesh.cache_dir={tmp_path / 'meshes'}",
    ]
    geometry = {"kind": "mesh_file", "path": str(folder / "strip.vtu"), **STRIP, "markers": MARKERS}
    bulk = run_case(load_case(TINY, overrides), str(tmp_path / "bulk"))
    ext = run_case(load_case(TINY, [*overrides, f"geometry={geometry}"]), str(tmp_path / "ext"))
    histories = [
        np.loadtxt(tmp_path / run / "level_00" / "history.csv", delimiter=",", skiprows=1)
        for run in ("bulk", "ext")
    ]
    np.testing.assert_array_equal(*histories)
    assert ext["effective_energy"]["method"] == "closed form"
    assert ext["effective_energy"]["W_eff"] == bulk["effective_energy"]["W_eff"]
    assert "lattice" not in ext  # no rupture tracker: the tip is read on y = 0
    assert ext["levels"][0]["status"] == bulk["levels"][0]["status"] == "steady"
    assert ext["levels"][0]["v"] == bulk["levels"][0]["v"]
    resolved = yaml.safe_load((tmp_path / "ext" / "case.resolved.yaml").read_text())
    assert resolved["geometry"]["path"] == str(folder / "strip.vtu")
