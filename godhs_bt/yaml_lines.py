"""Safe YAML loading that remembers the line of every mapping, sequence and key.

Spec and scene errors must name the line they come from, which plain
``yaml.safe_load`` forgets. :func:`load` uses PyYAML's safe loader (nothing is
ever constructed from a tag, so nothing in a file is evaluated as code) and
returns ``dict``/``list`` subclasses that carry their line numbers. Duplicate
keys, which YAML silently collapses, are rejected, and so are values their tag
cannot take (``!!int abc``, the date ``2020-13-45``) and integers of more than
:data:`MAX_INT_DIGITS` digits.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import yaml


class LineDict(dict[Any, Any]):
    """A mapping from a YAML file, with ``line`` and the line of each key in ``key_lines``."""

    line: int = 0
    key_lines: dict[Any, int]

    def line_of(self, key: Any) -> int:
        """The line where ``key`` is written, or the mapping's own line."""
        return getattr(self, "key_lines", {}).get(key, self.line)


class LineList(list[Any]):
    """A sequence from a YAML file, with ``line`` and the line of each item in ``item_lines``."""

    line: int = 0
    item_lines: list[int]

    def line_of(self, index: int) -> int:
        lines = getattr(self, "item_lines", [])
        return lines[index] if 0 <= index < len(lines) else self.line


def plain(value: Any) -> Any:
    """``value`` with every LineDict and LineList turned into a plain dict and list.

    What a spec hands to behaviours and the blackboard carries no loader types, so
    users see ``dict`` and ``list`` in values, messages and logs.
    """
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


class YamlError(Exception):
    """A file is not valid YAML, or has a duplicate key; ``line`` is 1-based (0 if unknown)."""

    def __init__(self, problem: str, line: int = 0) -> None:
        self.problem = problem
        self.line = line
        super().__init__(problem)


class _Loader(yaml.SafeLoader):
    pass


_NODE_KINDS = {
    yaml.ScalarNode: "a plain value",
    yaml.SequenceNode: "a sequence",
    yaml.MappingNode: "a mapping",
}


def _expect(node: yaml.Node, kind: type[yaml.Node]) -> None:
    # An explicit tag (`!!map`, `!!seq`, `!!int`) can sit on a node of another kind.
    if not isinstance(node, kind):
        raise yaml.constructor.ConstructorError(
            None,
            None,
            f"the tag {node.tag.replace('tag:yaml.org,2002:', '!!')} needs {_NODE_KINDS[kind]}, "
            f"found {_NODE_KINDS.get(type(node), 'a node')}",
            node.start_mark,
        )


def _construct_map(loader: _Loader, node: yaml.MappingNode) -> Iterator[LineDict]:
    _expect(node, yaml.MappingNode)
    data = LineDict()
    data.line = node.start_mark.line + 1
    yield data
    loader.flatten_mapping(node)
    key_lines: dict[Any, int] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise YamlError(
                f"a mapping key must be a plain value, not {type(key).__name__}", key_node.start_mark.line + 1
            ) from None
        if key in key_lines:
            raise YamlError(
                f"duplicate key {key!r} (first on line {key_lines[key]})", key_node.start_mark.line + 1
            )
        key_lines[key] = key_node.start_mark.line + 1
        data[key] = loader.construct_object(value_node, deep=True)
    data.key_lines = key_lines


def _construct_seq(loader: _Loader, node: yaml.SequenceNode) -> Iterator[LineList]:
    _expect(node, yaml.SequenceNode)
    data = LineList()
    data.line = node.start_mark.line + 1
    yield data
    data.extend(loader.construct_object(child, deep=True) for child in node.value)
    data.item_lines = [child.start_mark.line + 1 for child in node.value]


# Integers are capped so that every value of a document can be shown in a message (Python
# refuses to turn integers of more than 4300 digits into text).
MAX_INT_DIGITS = 1000
_INT_LIMIT = 10**MAX_INT_DIGITS

# PyYAML's scalar constructors assume the text matches the tag's pattern, which an explicit tag
# (`!!int abc`) or an out-of-range value matching the implicit pattern (`2020-13-45`) breaks;
# they then fail with these exceptions instead of a YAML error.
_SCALAR_FAILURES = (ValueError, KeyError, IndexError, AttributeError)


def _scalar_constructor(tag: str, what: str) -> Callable[[_Loader, yaml.Node], Any]:
    base = yaml.SafeLoader.yaml_constructors[tag]

    def construct(loader: _Loader, node: yaml.Node) -> Any:
        _expect(node, yaml.ScalarNode)
        text = str(node.value)
        if what == "an integer" and len(text) > MAX_INT_DIGITS:
            raise _too_large(node)
        try:
            value = base(loader, node)
        except _SCALAR_FAILURES:
            raise yaml.constructor.ConstructorError(
                None, None, f"{_shorten(text)!r} is not {what}", node.start_mark
            ) from None
        if what == "an integer" and abs(value) >= _INT_LIMIT:
            raise _too_large(node)
        return value

    return construct


def _too_large(node: yaml.Node) -> yaml.constructor.ConstructorError:
    return yaml.constructor.ConstructorError(
        None,
        None,
        f"the integer {_shorten(str(node.value))} is too large (more than {MAX_INT_DIGITS} digits)",
        node.start_mark,
    )


def _shorten(text: str, limit: int = 40) -> str:
    return text if len(text) <= limit else text[:limit] + "..."


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)
for _tag, _what in (
    ("tag:yaml.org,2002:int", "an integer"),
    ("tag:yaml.org,2002:float", "a number"),
    ("tag:yaml.org,2002:bool", "true or false"),
    ("tag:yaml.org,2002:timestamp", "a valid date or time"),
):
    _Loader.add_constructor(_tag, _scalar_constructor(_tag, _what))

# Anchors and aliases can make a small file expand enormously; count what the loader builds.
MAX_NODES = 200_000


def load(text: str) -> Any:
    """Parse one YAML document safely, keeping line numbers.

    Raises:
        YamlError: on a syntax error, a duplicate key, an unhashable key or an over-large document.
    """
    try:
        loader = _Loader(text)
        try:
            node = loader.get_single_node()
            if node is None:
                return None
            count = _count_nodes(node)
            if count > MAX_NODES:
                raise YamlError(f"the document expands to more than {MAX_NODES} nodes (aliases?)")
            return loader.construct_document(node)
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 0
        raise YamlError(f"invalid YAML: {exc.problem or exc.context}", line) from None
    except yaml.YAMLError as exc:
        raise YamlError(f"invalid YAML: {exc}") from None
    except RecursionError:
        raise YamlError("the document is nested too deeply") from None


def _count_nodes(root: yaml.Node) -> int:
    # Counts nodes as they expand (an alias counts each time it is used), iteratively.
    count = 0
    stack: list[tuple[yaml.Node, int]] = [(root, 0)]
    while stack:
        node, depth = stack.pop()
        count += 1
        if count > MAX_NODES:
            return count
        if depth > 200:
            raise YamlError("the document is nested more than 200 levels deep", node.start_mark.line + 1)
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                stack.append((key, depth + 1))
                stack.append((value, depth + 1))
        elif isinstance(node, yaml.SequenceNode):
            stack.extend((child, depth + 1) for child in node.value)
    return count
