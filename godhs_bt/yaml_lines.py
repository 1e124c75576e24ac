"""Safe YAML loading that remembers the line of every mapping, sequence and key.

Spec and scene errors must name the line they come from, which plain
``yaml.safe_load`` forgets. :func:`load` uses PyYAML's safe loader (nothing is
ever constructed from a tag, so nothing in a file is evaluated as code) and
returns ``dict``/``list`` subclasses that carry their line numbers. Duplicate
keys, which YAML silently collapses, are rejected.
"""

from __future__ import annotations

from collections.abc import Iterator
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


class YamlError(Exception):
    """A file is not valid YAML, or has a duplicate key; ``line`` is 1-based (0 if unknown)."""

    def __init__(self, problem: str, line: int = 0) -> None:
        self.problem = problem
        self.line = line
        super().__init__(problem)


class _Loader(yaml.SafeLoader):
    pass


def _construct_map(loader: _Loader, node: yaml.MappingNode) -> Iterator[LineDict]:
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
    data = LineList()
    data.line = node.start_mark.line + 1
    yield data
    data.extend(loader.construct_object(child, deep=True) for child in node.value)
    data.item_lines = [child.start_mark.line + 1 for child in node.value]


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)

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
