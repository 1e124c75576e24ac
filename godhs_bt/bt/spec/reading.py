"""Small readers shared by the spec's document parser and node builder."""

from __future__ import annotations

import re
from typing import Any

IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# A required subtree parameter or setting: one that has no default.
REQUIRED: Any = object()


def line_of(container: Any, key: Any) -> int:
    """The line of ``key`` in a mapping or list read with lines (0 if unknown)."""
    lookup = getattr(container, "line_of", None)
    return lookup(key) if lookup is not None else 0


def kind_of(value: Any) -> str:
    """A short description of a value for messages ("a mapping", "int 3")."""
    if value is None:
        return "nothing"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return f"{type(value).__name__} {value!r}"[:80]
