"""config.py: defaults, --set overrides, the mesh cache key and the resolved-case dump."""

from __future__ import annotations

import copy

import pytest
import yaml
from mpi4py import MPI
from pydantic import BaseModel, TypeAdapter

from softfoam_app.case.geometry import BulkStrip, Lattice
from softfoam_app.case.loading import case_from_dict, load_case
from softfoam_app.case.material import DNGel, Foam
from softfoam_app.case.schema import SECTIONS, Case
from softfoam_app.cli import main
from softfoam_app.errors import CaseError
from softfoam_app.io import results

MINIMAL = {
    "geometry": {"kind": "bulk_strip"},
    "mesh": {},
    "material": {},
    "loading": {},
    "solver": {},
    "output": {},
}


def _reverse(data):
    """The same mapping with every level's keys in reverse order."""
    if isinstance(data, dict):
        return {k: _reverse(data[k]) for k in reversed(list(data))}
    return data


def _assert_every_default(model: type[BaseModel], dumped: dict, where: str = "") -> int:
    """Every field of model (recursively) is in dumped, equal to its default; returns count."""
    count = 0
    for name, field in model.model_fields.items():
        key = f"{where}{name}"
        assert name in dumped, f"{key} is missing from the dump"
        ann = field.annotation
        if model is Case and name == "geometry":  # a tagged union: the kind written
            ann = {"bulk_strip": BulkStrip}.get(dumped[name]["kind"], Lattice)
        if model is Case and name == "material":
            ann = {"foam": Foam, "dn_gel": DNGel}[dumped[name]["kind"]]
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            count += _assert_every_default(ann, dumped[name], f"{key}.")
        else:
            default = TypeAdapter(ann).dump_python(
                field.get_default(call_default_factory=True), mode="json"
            )
            assert dumped[name] == default, f"{key}: {dumped[name]!r} != default {default!r}"
            count += 1
    return count


def _write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


def test_empty_sections_take_every_default(tmp_path, capsys):
    path = _write(tmp_path / "minimal.yaml", MINIMAL)
    assert main(["validate", str(path)]) == 0
    assert f"{path}: ok" in capsys.readouterr().err
    case = load_case(path)
    assert case.name == "minimal"  # the file's stem
    for section in SECTIONS:
        default = type(getattr(case, section))()
        assert getattr(case, section) == default, section


def test_null_sections_are_empty_sections(tmp_path):
    path = tmp_path / "nulls.yaml"
    path.write_text("geometry: {kind: bulk_strip}\nmesh:\nmaterial:\nloading:\nsolver:\noutput:\n")
    expected = case_from_dict(copy.deepcopy(MINIMAL), "<case>")
    assert load_case(path) == expected.model_copy(update={"name": "nulls"})


def test_set_hold_stretches(tmp_path, capsys):
    path = _write(tmp_path / "c.yaml", MINIMAL)
    case = load_case(path, ["loading.hold_stretches=[1.9,2.0]"])
    assert case.loading.hold_stretches == [1.9, 2.0]
    assert load_case(path).loading.hold_stretches == [1.8, 1.9, 2.0]  # file untouched
    assert main(["validate", str(path), "--set", "loading.hold_stretches=[1.9,2.0]"]) == 0
    # Several --set, nested, and one that creates a section the file leaves out.
    data = {k: v for k, v in MINIMAL.items() if k != "solver"}
    case = case_from_dict(
        copy.deepcopy(data),
        "c.yaml",
        ["solver.rtol=1e-8", "material.scatter.seed=7", "mesh.size_band=0.25"],
    )
    assert case.solver.rtol == 1e-8 and case.material.scatter.seed == 7
    assert case.mesh.size_band == 0.25


def test_mesh_key_stable_across_key_order():
    data = copy.deepcopy(MINIMAL)
    data["geometry"].update(height=20.0, length=60.0, precrack_length=10.0)
    data["mesh"].update(size_band=0.5, size_far=4.0, band_half_height=3.0)
    a = case_from_dict(copy.deepcopy(data))
    b = case_from_dict(_reverse(copy.deepcopy(data)))
    assert list(_reverse(data)["geometry"]) != list(data["geometry"])
    assert a.mesh_key() == b.mesh_key()
    assert len(a.mesh_key()) == 16
    # Written-out defaults and left-out defaults make the same mesh.
    assert a.mesh_key() == case_from_dict(copy.deepcopy(MINIMAL)).mesh_key()


@pytest.mark.parametrize(
    "override, changes",
    [
        ("mesh.size_band=0.25", True),
        ("mesh.size_far=8", True),
        ("mesh.transition=5", True),
        ("geometry.length=80", True),
        ("geometry.half_model=false", True),
        ("mesh.cache_dir=elsewhere", False),
        ("material.shear_modulus=0.5", False),
        ("loading.hold_stretches=[1.9]", False),
        ("solver.elements=P2P1", False),
        ("output.directory=x", False),
    ],
)
def test_mesh_key_changes_only_with_the_mesh(override, changes):
    base = case_from_dict(copy.deepcopy(MINIMAL)).mesh_key()
    other = case_from_dict(copy.deepcopy(MINIMAL), "<case>", [override]).mesh_key()
    assert (other != base) is changes


def test_resolved_dump_has_every_default_and_round_trips(tmp_path):
    case = case_from_dict(copy.deepcopy(MINIMAL))
    dumped = case.model_dump(mode="json")
    assert _assert_every_default(Case, dumped) > 40
    # What the runner writes (results.prepare_folder) reads back as the same case.
    results.prepare_folder(tmp_path / "run", dumped, MPI.COMM_SELF)
    text = (tmp_path / "run" / "case.resolved.yaml").read_text()
    again = yaml.safe_load(text)
    assert again == dumped
    back = case_from_dict(again)
    assert back == case and back.mesh_key() == case.mesh_key()


def test_every_missing_section_is_its_own_line():
    data = {k: v for k, v in MINIMAL.items() if k not in ("solver", "output")}
    with pytest.raises(CaseError) as info:
        case_from_dict(data, "c.yaml")
    assert str(info.value).splitlines() == [
        "c.yaml: solver: required section is missing (write `solver: {}` to take every default)",
        "c.yaml: output: required section is missing (write `output: {}` to take every default)",
    ]


def test_not_a_mapping():
    with pytest.raises(CaseError, match=r"^c.yaml: expected a mapping of sections .*\(got list\)$"):
        case_from_dict([1, 2], "c.yaml")


def test_cross_check_names_the_key_the_file_sets():
    # dt_initial below the default dt_min: the message is about the key the file wrote.
    data = copy.deepcopy(MINIMAL)
    data["solver"] = {"dt_initial": 1e-9}
    with pytest.raises(CaseError, match=r"^c.yaml: solver.dt_initial: need dt_min"):
        case_from_dict(data, "c.yaml")
