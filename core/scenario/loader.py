"""Loading scenario files: YAML in, a validated :class:`Scenario` out, or a precise error.

Every problem is reported as a :class:`core.errors.UserError` naming the file, the line and
the field, and saying what was expected. PyYAML's composed node tree keeps the line of every
key and value; pydantic's error locations (``missions[0].predicates.pi1.goal``) are walked
down that tree to find the line. Duplicate keys, which plain YAML loading silently drops,
are errors too.
"""

from __future__ import annotations

import types
import typing
import warnings
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

import scenarios
from core.errors import UserError
from core.scenario.model import FieldPath, Scenario, ScenarioReferenceError


class OperatorJudgedWarning(UserWarning):
    """Some predicates have no machine-checkable goal; only an operator can judge them."""


def load(source: str | Path) -> Scenario:
    """Load a scenario from a file path, or by the name of a shipped one (``kitchen``)."""
    path = Path(source)
    if path.is_file():
        return loads(path.read_text(encoding="utf-8"), filename=str(path))
    if str(source) in scenarios.names():
        return loads(scenarios.text(str(source)), filename=f"{source}.yaml (shipped)")
    raise UserError(
        f"There is no scenario file {str(source)!r}; give the path of a YAML file or the name "
        f"of a shipped scenario ({', '.join(scenarios.names())})."
    )


def loads(text: str, *, filename: str = "<scenario>") -> Scenario:
    """Validate scenario YAML ``text``; ``filename`` is only used in messages."""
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


def _parse_yaml(text: str, filename: str) -> tuple[Node, Any]:
    loader = yaml.SafeLoader(text)
    try:
        root = loader.get_single_node()
        if root is None:
            raise UserError(f"{filename} is empty; a scenario file is a YAML mapping.")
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
