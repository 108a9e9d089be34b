"""Loading scenario files: YAML in, a validated :class:`Scenario` out, or a precise error.

Every problem is reported as a :class:`core.errors.UserError` naming the file, the line and
the field, and saying what was expected. PyYAML's composed node tree keeps the line of every
key and value; pydantic's error locations (``missions[0].predicates.pi1.goal``) are walked
down that tree to find the line. Duplicate keys, which plain YAML loading silently drops,
are errors too.

A file is read as hostile input: at most ``MAX_FILE_BYTES``, UTF-8, nested at most
``MAX_DEPTH`` deep, and at most ``MAX_NODES`` values once aliases are expanded, so that a few
hundred bytes of nested anchors and aliases (a "billion laughs" file), an alias that
contains itself or a binary file end in an error rather than a hang or a crash.
"""

from __future__ import annotations

import os
import types
import typing
import warnings
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError
from yaml.nodes import CollectionNode, MappingNode, Node, ScalarNode, SequenceNode

import scenarios
from core.bounded_read import read_bytes
from core.errors import UserError
from core.scenario.model import FieldPath, Scenario, ScenarioReferenceError
from core.terminal_text import clip, describe

MAX_FILE_BYTES = 1_000_000
"""The largest scenario file read; the shipped ones are about 5 kB."""

MAX_NODES = 100_000
"""The most YAML values (scalars, lists, mappings) a file may hold with aliases expanded."""

MAX_DEPTH = 50
"""How deeply lists and mappings may nest, aliases expanded; the shipped files nest 8 deep."""


class OperatorJudgedWarning(UserWarning):
    """Some predicates have no machine-checkable goal; only an operator can judge them."""


def load(source: str | Path) -> Scenario:
    """Load a scenario from a file path, or by the name of a shipped one (``kitchen``)."""
    path = Path(source)
    try:
        found = path.is_file()
    except OSError:  # a folder on the way that may not be read: _read says so
        return loads(_read(path), filename=str(path))
    if found:
        return loads(_read(path), filename=str(path))
    if str(source) in scenarios.names():
        return loads(scenarios.text(str(source)), filename=f"{source}.yaml (shipped)")
    if path.is_dir():
        raise UserError(
            f"{clip(str(path))} is a directory, not a scenario file; give the path of a YAML "
            "file (or the name of a shipped scenario: " + ", ".join(scenarios.names()) + ")."
        )
    if path.exists():
        return loads(_read(path), filename=str(path))  # refused: a FIFO, a device, a socket
    if path.is_symlink():
        raise UserError(
            f"{clip(str(path))} is a symbolic link to {clip(os.readlink(path))}, which does "
            "not exist (or is a loop of links); give the path of a YAML file or the name of a "
            f"shipped scenario ({', '.join(scenarios.names())})."
        )
    raise UserError(
        f"There is no scenario file {str(source)!r}; give the path of a YAML file or the name "
        f"of a shipped scenario ({', '.join(scenarios.names())})."
    )


def _read(path: Path) -> str:
    """The text of the file at ``path``: a regular file of at most ``MAX_FILE_BYTES`` of
    UTF-8."""
    data = read_bytes(
        path,
        "scenario file",
        MAX_FILE_BYTES,
        "Give the path of a YAML file, or the name of a shipped scenario "
        f"({', '.join(scenarios.names())}).",
    )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise UserError(
            f"{clip(str(path))}, line {line}: this is not UTF-8 text (byte {error.start + 1} is "
            f"0x{data[error.start]:02x}); a scenario file is YAML text. Check that this is the "
            "file you meant, or save it as UTF-8."
        ) from None


def loads(text: str, *, filename: str = "<scenario>") -> Scenario:
    """Validate scenario YAML ``text``; ``filename`` is only used in messages."""
    if len(text) > MAX_FILE_BYTES:
        raise UserError(
            f"{filename} is longer than {MAX_FILE_BYTES:,} characters; a scenario file is a "
            "few kilobytes of YAML."
        )
    root, data = _parse_yaml(text, filename)
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as error:
        raise UserError(_report(filename, root, error)) from None
    if scenario.operator_judged:
        judged = ", ".join(f"{mission}.{name}" for mission, name in scenario.operator_judged)
        warnings.warn(
            f"{filename}: these predicates have no goal, so an operator must judge them: {judged}.",
            OperatorJudgedWarning,
            stacklevel=2,
        )
    return scenario


class _BoundedLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing lists and mappings nested more than ``MAX_DEPTH`` deep
    as it composes them (its composer recurses once per level), and reporting a value it
    cannot construct (``2024-13-01`` read as a date, ``!!int x``) at the value's line."""

    def __init__(self, text: str, filename: str) -> None:
        super().__init__(text)
        self._filename = filename
        self._depth = 0

    def compose_node(self, parent: Node | None, index: int) -> Node | None:
        """Compose one node, counting how deep it is."""
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                mark = self.peek_event().start_mark  # type: ignore[no-untyped-call]
                raise UserError(_too_deep(self._filename, mark.line))
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_object(self, node: Node, deep: bool = False) -> Any:
        """Construct one value; PyYAML lets a bad date or number (``!!timestamp x``, an empty
        ``!!int``) escape as whichever Python error its converter happens to raise."""
        try:
            return super().construct_object(node, deep)
        except (
            ValueError,
            TypeError,
            OverflowError,
            AttributeError,
            IndexError,
            KeyError,
        ) as error:
            raise yaml.constructor.ConstructorError(
                problem=f"a value that cannot be read: {error}", problem_mark=node.start_mark
            ) from None


def _parse_yaml(text: str, filename: str) -> tuple[Node, Any]:
    try:
        loader = _BoundedLoader(text, filename)
    except yaml.reader.ReaderError as error:  # raised on a str before anything is parsed
        line = text.count("\n", 0, error.position) + 1
        column = error.position - text.rfind("\n", 0, error.position)
        raise UserError(
            f"{filename}, line {line}, column {column}: the character "
            f"{describe(text[error.position])} is not allowed in a YAML file; remove it."
        ) from None
    try:
        root = loader.get_single_node()
        if root is None:
            raise UserError(f"{filename} is empty; a scenario file is a YAML mapping.")
        _check_expansion(root, filename)
        _reject_duplicate_keys(root, filename)
        return root, loader.construct_document(root)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = f", line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise UserError(
            f"{filename}{where}: this is not valid YAML ({error.problem or error.context}); "
            "check the indentation, colons and quotes there."
        ) from None
    finally:
        loader.dispose()


def _check_expansion(root: Node, filename: str) -> None:
    """Refuse a node graph that refers to itself, or that expanded (every alias written out
    in full) would hold more than ``MAX_NODES`` values or nest more than ``MAX_DEPTH`` deep.

    Aliases make the composed tree a graph whose expansion can be exponentially larger than
    the file, so sizes and depths are computed once per distinct node, without recursion.
    """
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    stack: list[tuple[Node, bool]] = [(root, False)]
    open_nodes: set[int] = set()
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        children = _children(node)
        if children_done:
            open_nodes.discard(key)
            size[key] = 1 + sum(size[id(child)] for child in children)
            depth[key] = 1 + max((depth[id(child)] for child in children), default=0)
            if size[key] > MAX_NODES:
                raise UserError(
                    f"{filename}, line {node.start_mark.line + 1}: with its aliases (`*name`) "
                    f"written out, this holds more than {MAX_NODES:,} values; a scenario file "
                    "needs far fewer. Use fewer aliases, or aliases of smaller parts."
                )
            if depth[key] > MAX_DEPTH:
                raise UserError(_too_deep(filename, node.start_mark.line))
            continue
        if key in size:
            continue
        open_nodes.add(key)
        stack.append((node, True))
        for child in children:
            if id(child) in open_nodes:
                raise UserError(
                    f"{filename}, line {child.start_mark.line + 1}: an alias (`*name`) here "
                    "refers to a list or mapping that contains it, which has no end; refer "
                    "only to values defined before and outside of it."
                )
            if id(child) not in size:
                stack.append((child, False))


def _children(node: Node) -> list[Node]:
    if isinstance(node, MappingNode):
        return [part for pair in node.value for part in pair]
    if isinstance(node, CollectionNode):
        return list(node.value)
    return []


def _too_deep(filename: str, line: int) -> str:
    return (
        f"{filename}, line {line + 1}: lists and mappings nest more than {MAX_DEPTH} deep here "
        "(aliases written out); a scenario file nests far less. Check the brackets and the "
        "indentation."
    )


def _reject_duplicate_keys(node: Node, filename: str) -> None:
    if isinstance(node, MappingNode):
        seen: set[str] = set()
        for key, value in node.value:
            if isinstance(key, ScalarNode):
                if key.value in seen:
                    raise UserError(
                        f"{filename}, line {key.start_mark.line + 1}: the key {key.value!r} "
                        "appears twice in the same mapping; keep one."
                    )
                seen.add(key.value)
            _reject_duplicate_keys(value, filename)
    elif isinstance(node, SequenceNode):
        for item in node.value:
            _reject_duplicate_keys(item, filename)


def _report(filename: str, root: Node, error: ValidationError) -> str:
    found: list[tuple[int, str, str]] = []
    for detail in error.errors():
        loc = tuple(detail["loc"])
        cause = detail.get("ctx", {}).get("error")
        if isinstance(cause, ScenarioReferenceError):
            found.extend(
                (_line(root, (*loc, *path)), _field((*loc, *path)), message)
                for path, message in cause.problems
            )
        else:
            found.append((_line(root, loc), _field(loc), _explain(detail)))
    lines = [
        f"{filename}, line {line}, field {field}: {_sentence(message)}"
        for line, field, message in sorted(found)
    ]
    if len(lines) == 1:
        return lines[0]
    return f"{filename} has {len(lines)} problems:\n" + "\n".join(f"  {x}" for x in lines)


def _sentence(message: str) -> str:
    """End a one-line message with a full stop; multi-line ones (a formula with a pointer
    under the faulty column) already end as they should."""
    return message if "\n" in message or message.endswith(".") else f"{message}."


def _explain(detail: Any) -> str:
    kind, loc, given = detail["type"], tuple(detail["loc"]), detail.get("input")
    if kind == "missing":
        return f"the required field {loc[-1]!r} is missing"
    if kind == "extra_forbidden":
        expected = _expected_keys(loc[:-1])
        return f"unknown key {loc[-1]!r}; expected one of: {', '.join(expected)}"
    if kind == "string_pattern_mismatch":
        return (
            "expected an id: a letter or underscore, then letters, digits or underscores "
            f"(got {given!r})"
        )
    message = str(detail["msg"]).removeprefix("Value error, ")
    shown = repr(given)
    shown = shown if len(shown) <= 60 else shown[:57] + "..."
    return f"{message[0].lower()}{message[1:]} (got {shown})"


def _line(root: Node, loc: FieldPath) -> int:
    """The 1-based line of the deepest node of ``loc`` present in the YAML tree."""
    node, line = root, root.start_mark.line
    for part in loc:
        if isinstance(node, MappingNode) and isinstance(part, str):
            pair = next((kv for kv in node.value if getattr(kv[0], "value", None) == part), None)
            if pair is None:
                break
            line, node = pair[0].start_mark.line, pair[1]
        elif isinstance(node, SequenceNode) and isinstance(part, int) and part < len(node.value):
            node = node.value[part]
            line = node.start_mark.line
        elif part != "[key]":
            break
    return line + 1


def _field(loc: FieldPath) -> str:
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        elif part != "[key]":
            text += f".{part}" if text else part
    return text or "(top level)"


def _expected_keys(loc: FieldPath) -> list[str]:
    """The field names allowed at ``loc``, read off the model classes."""
    current: Any = Scenario
    for part in loc:
        current = _unwrap(current)
        if isinstance(part, str) and _is_model(current) and part in current.model_fields:
            current = current.model_fields[part].annotation
        elif typing.get_origin(current) in (tuple, dict):
            current = typing.get_args(current)[-1 if isinstance(part, str) else 0]
        else:
            return []
    current = _unwrap(current)
    return list(current.model_fields) if _is_model(current) else []


def _unwrap(annotation: Any) -> Any:
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        members = [a for a in typing.get_args(annotation) if a is not type(None)]
        return members[0] if len(members) == 1 else annotation
    return annotation


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)
