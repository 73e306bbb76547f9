"""A hostile-input corpus generated from every shipped case (cases/ and cases/paper/).

Each case file is mutated one key at a time, in ways the schema itself says cannot work:

- types: a mapping where a value is expected; a word where a number or a switch is; true
  where a number is;
- signs: a negative value for a key bounded below by 0;
- magnitudes: .inf for any number; the value times 1e6 (units off, Pa for MPa) for a key
  bounded above, where that crosses the bound;
- missing keys: every required key (sections, geometry.kind, ...) removed;
- extra keys: an unknown key added to every section.

Every mutant goes through `softfoam validate` in process (softfoam_app.cli.main) and must
be refused with exit 2, one line per error and no traceback, naming the key mutated, and
without writing anything. A seeded sample of MAX_PER_CASE mutants per case file runs by
default (each kind of mutation is in it); SOFTFOAM_CORPUS_ALL=1 runs them all.
"""

from __future__ import annotations

import copy
import os
import random
import typing
from pathlib import Path

import annotated_types
import pytest
import yaml
from pydantic import BaseModel

from softfoam_app.case import safe_yaml
from softfoam_app.case.loading import load_case
from softfoam_app.cli import main

ROOT = Path(__file__).parents[2]
CASES = sorted((ROOT / "cases").glob("*.yaml")) + sorted((ROOT / "cases" / "paper").glob("*.yaml"))
MAX_PER_CASE = 40
SEED = 25
FREE_FORM = ("petsc_options",)  # mappings of arbitrary PETSc keys and values


def _constraints(field) -> list:
    """The annotated-types bounds of a field, its own and those inside its annotation (the
    items of a list included)."""
    found = list(field.metadata)

    def walk(annotation):
        if typing.get_origin(annotation) is typing.Annotated:
            args = typing.get_args(annotation)
            found.extend(a for a in args[1:] if not isinstance(a, str))
            for meta in args[1:]:
                found.extend(getattr(meta, "metadata", []))
            walk(args[0])
        else:
            for arg in typing.get_args(annotation):
                walk(arg)

    walk(field.annotation)
    return found


def _lower(field) -> float | None:
    bounds = [
        c.gt if isinstance(c, annotated_types.Gt) else c.ge
        for c in _constraints(field)
        if isinstance(c, (annotated_types.Gt, annotated_types.Ge))
    ]
    return max(bounds) if bounds else None


def _upper(field) -> float | None:
    bounds = [
        c.lt if isinstance(c, annotated_types.Lt) else c.le
        for c in _constraints(field)
        if isinstance(c, (annotated_types.Lt, annotated_types.Le))
    ]
    return min(bounds) if bounds else None


def _sections(case, data: dict, prefix=()):
    """(path, section instance, its data) for the case and every section inside it."""
    yield prefix, case, data
    for name in type(case).model_fields:
        value = getattr(case, name)
        if isinstance(value, BaseModel) and isinstance(data.get(name), dict):
            yield from _sections(value, data[name], (*prefix, name))


def _set(data: dict, path: tuple, value) -> dict:
    data = copy.deepcopy(data)
    node = data
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    return data


def _drop(data: dict, path: tuple) -> dict:
    data = copy.deepcopy(data)
    node = data
    for part in path[:-1]:
        node = node[part]
    del node[path[-1]]
    return data


def mutations(path: Path) -> list[tuple[str, str, dict]]:
    """(label, key the error must name, mutated data) of one case file."""
    data = safe_yaml.load(path)
    case = load_case(path)
    out = []
    for where, section, given in _sections(case, data):
        fields = type(section).model_fields
        out.append(
            (
                f"extra {'.'.join(where) or 'top'}",
                ".".join((*where, "bogus_key")),
                _set(data, (*where, "bogus_key"), 1) if where else {**data, "bogus_key": 1},
            )
        )
        for name, value in given.items():
            field = fields.get(name)
            if field is None or name in FREE_FORM:
                continue
            key = ".".join((*where, name))
            at = (*where, name)
            if (
                field.is_required()
                or (where == ("geometry",) and name == "kind")
                or (
                    not where
                    and name in ("geometry", "mesh", "material", "loading", "solver", "output")
                    and "scene" not in data
                )
            ):
                out.append((f"missing {key}", key, _drop(data, at)))
            if isinstance(value, dict):
                continue  # a section: its own keys are mutated
            out.append((f"mapping for {key}", key, _set(data, at, {"oops": 1})))
            items = value if isinstance(value, list) else [value]
            numbers = [v for v in items if isinstance(v, (int, float)) and not isinstance(v, bool)]
            if isinstance(value, bool):
                out.append((f"word for {key}", key, _set(data, at, "maybe")))
                continue
            if not numbers or len(numbers) != len(items):
                continue
            first = (*at, 0) if isinstance(value, list) else at
            shown = key if not isinstance(value, list) else f"{key}"
            out.append((f"word for {key}", shown, _set(data, first, "ten")))
            out.append((f"true for {key}", shown, _set(data, first, True)))
            out.append((f"inf for {key}", shown, _set(data, first, float("inf"))))
            low, high = _lower(field), _upper(field)
            number = numbers[0]
            if low is not None and low >= 0:
                out.append((f"negative {key}", shown, _set(data, first, -abs(number) - 1)))
            if high is not None and abs(number) * 1e6 > high:
                out.append((f"1e6 x {key}", shown, _set(data, first, number * 1e6)))
    return out


def _sample(items: list, seed: int) -> list:
    if os.environ.get("SOFTFOAM_CORPUS_ALL") or len(items) <= MAX_PER_CASE:
        return items
    rng = random.Random(seed)
    by_kind: dict[str, list] = {}
    for item in items:
        by_kind.setdefault(item[0].split(" ")[0], []).append(item)
    chosen = [rng.choice(group) for group in by_kind.values()]  # every kind once
    rest = [item for item in items if item not in chosen]
    return chosen + rng.sample(rest, MAX_PER_CASE - len(chosen))


def test_every_kind_of_mutation_is_generated():
    kinds = {label.split(" ")[0] for path in CASES for label, _, _ in mutations(path)}
    assert kinds >= {"extra", "missing", "mapping", "word", "true", "inf", "negative", "1e6"}
    assert len(CASES) >= 12


@pytest.mark.parametrize("path", CASES, ids=lambda p: str(p.relative_to(ROOT / "cases")))
def test_mutants_of_a_shipped_case_are_refused(path, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "mutants"
    folder.mkdir()
    failures = []
    for number, (label, key, data) in enumerate(_sample(mutations(path), SEED)):
        mutant = folder / f"{path.stem}_{number}.yaml"
        mutant.write_text(yaml.safe_dump(data, sort_keys=False))
        before = sorted(tmp_path.rglob("*"))
        code = main(["validate", str(mutant)])
        err = capsys.readouterr().err
        lines = err.strip().splitlines()
        problems = []
        if code != 2:
            problems.append(f"exit {code}")
        if (
            "Traceback" in err
            or not lines
            or not all(line.startswith(f"softfoam: error: {mutant}: ") for line in lines)
        ):
            problems.append("not one error line per problem")
        if key not in err:
            problems.append(f"the key {key} is not named")
        if sorted(tmp_path.rglob("*")) != before:
            problems.append("files written")
        if problems:
            failures.append(f"{label}: {', '.join(problems)}: {err.strip()[:300]}")
        mutant.unlink()
    assert not failures, "\n".join(failures)
