"""Reading a case file's YAML defensively: size, aliases, nesting and duplicate keys bounded.

yaml.safe_load already refuses arbitrary Python objects; what it allows that a case file
never needs, and that can hurt:

- a huge file (MAX_BYTES; a case file is a few kilobytes);
- alias bombs ("billion laughs"): a few lines whose aliases expand to billions of nodes
  when pydantic, json or yaml.dump walks them (MAX_ALIASES aliases, MAX_NODES nodes once
  every alias is expanded);
- nesting so deep that the recursive composer overflows the stack (MAX_DEPTH);
- duplicate keys, of which YAML silently keeps the last (refused, naming key and lines).

Every refusal is a CaseError "FILE: ...", with the line where the YAML parser knows it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from softfoam_app.errors import CaseError

MAX_BYTES = 1 << 20
"""Largest case (or sweep) file read, in bytes: 1 MiB."""
MAX_ALIASES = 100
"""Most aliases (*name) a file may use."""
MAX_NODES = 100_000
"""Most YAML nodes (scalars, lists, mappings) once every alias is expanded."""
MAX_DEPTH = 32
"""Deepest nesting of lists and mappings."""

_MERGE_TAG = "tag:yaml.org,2002:merge"


class _Refused(Exception):
    """A limit of this module; carries the line of the node where it was hit."""

    def __init__(self, message: str, node: Node | None = None):
        super().__init__(message)
        self.line = node.start_mark.line + 1 if node is not None and node.start_mark else None


class _CaseLoader(yaml.SafeLoader):
    """SafeLoader with a nesting limit, an alias count and duplicate keys refused."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                event = self.peek_event()
                raise _Refused(
                    f"more than {MAX_ALIASES} aliases (*name); a case file needs "
                    f"few, and many can expand to an enormous document",
                    _at(event),
                )
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(
                    f"lists and mappings nested deeper than {MAX_DEPTH} levels",
                    _at(self.peek_event()),
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        if isinstance(node, MappingNode):
            seen: dict[Any, int] = {}
            for key_node, _ in node.value:
                if key_node.tag == _MERGE_TAG or not isinstance(key_node, ScalarNode):
                    continue  # merged keys may be overridden; complex keys: yaml decides
                key = self.construct_object(key_node, deep=True)
                line = key_node.start_mark.line + 1
                try:
                    first = seen.get(key)
                except TypeError:  # unhashable: construct_mapping says so
                    continue
                if first is None:
                    seen[key] = line
                else:
                    raise _Refused(
                        f"duplicate key {key!r} (first at line {first}, again at "
                        f"line {line}); YAML would keep only the last",
                        key_node,
                    )
        return super().construct_mapping(node, deep=deep)


def _at(event) -> Node | None:
    """A stand-in node that carries an event's position, for _Refused."""
    if event is None or event.start_mark is None:
        return None
    node = ScalarNode("", "")
    node.start_mark = event.start_mark
    return node


def _expanded_size(root: Node) -> int:
    """Nodes of the document with every alias expanded (shared nodes counted each time)."""
    sizes: dict[int, int] = {}

    def size(node: Node) -> int:
        known = sizes.get(id(node))
        if known is not None:
            return known
        if isinstance(node, SequenceNode):
            total = 1 + sum(size(item) for item in node.value)
        elif isinstance(node, MappingNode):
            total = 1 + sum(size(k) + size(v) for k, v in node.value)
        else:
            total = 1
        sizes[id(node)] = total
        if total > MAX_NODES:
            raise _Refused(
                f"the document expands to more than {MAX_NODES} nodes once its "
                f"aliases are expanded (an alias bomb?)",
                node,
            )
        return total

    return size(root)


def read_text(path: Path, what: str = "case file") -> str:
    """The file's text, refused when it is larger than MAX_BYTES or not UTF-8."""
    try:
        with open(path, "rb") as stream:
            data = stream.read(MAX_BYTES + 1)
    except IsADirectoryError:
        raise CaseError(f"{path}: cannot read the {what} (it is a folder)") from None
    except OSError as exc:
        raise CaseError(f"{path}: cannot read the {what} ({exc.strerror})") from None
    if len(data) > MAX_BYTES:
        raise CaseError(
            f"{path}: the {what} is larger than {MAX_BYTES // 1024} KiB; a case "
            f"file is a few kilobytes of YAML (is this the right file?)"
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise CaseError(
            f"{path}: the {what} is not UTF-8 text (byte {exc.start + 1}, line "
            f"{line}); is this the right file?"
        ) from None


def loads(text: str, source: str) -> Any:
    """Parse one YAML document within the limits; CaseError "SOURCE: ..." otherwise."""
    loader = None
    try:
        loader = _CaseLoader(text)  # the reader refuses a NUL byte here, already
        node = loader.get_single_node()
        if node is None:
            return None
        _expanded_size(node)
        return loader.construct_document(node)
    except _Refused as exc:
        where = f" at line {exc.line}" if exc.line else ""
        raise CaseError(f"{source}: refused{where}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        context = getattr(exc, "context", None)
        if context and isinstance(exc, yaml.composer.ComposerError):
            problem = f"{context} {problem}"
        kind = "YAML syntax error"
        if isinstance(exc, yaml.constructor.ConstructorError):
            kind = "YAML tag not allowed in a case file" if "tag" in problem else "YAML error"
        raise CaseError(f"{source}: {kind}{where}: {problem}") from None
    except RecursionError:
        raise CaseError(f"{source}: refused: nested too deeply to read") from None
    except ValueError as exc:  # an integer of thousands of digits (Python's own limit)
        raise CaseError(f"{source}: refused: {number_problem(exc)}") from None
    finally:
        if loader is not None:
            loader.dispose()


def number_problem(exc: ValueError) -> str:
    """What a ValueError of the YAML constructor means, in the case file's terms."""
    text = str(exc)
    if "digits" in text:
        return (
            "a number with thousands of digits; no key of a case needs one (write "
            "large values as 1e6)"
        )
    return f"a value cannot be read ({text.splitlines()[0] if text else 'ValueError'})"


def load(path: str | Path, what: str = "case file") -> Any:
    """Read and parse a YAML file within the limits of this module."""
    path = Path(path)
    return loads(read_text(path, what), str(path))
