"""Text and DOT renderings of a tree, static or with live status.

The text views are py_trees' own (unicode, or ASCII for terminals and logs
that cannot show it): ``[-]``-style status markers and feedback messages, so a
ranked expansion's feedback shows its current order and the last reorder.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import py_trees


def tree_text(root: py_trees.behaviour.Behaviour, status: bool = False, ascii_only: bool = False) -> str:
    """The tree as text; with ``status``, every node's status and feedback message."""
    if ascii_only:
        return py_trees.display.ascii_tree(root, show_status=status)
    return py_trees.display.unicode_tree(root, show_status=status)


def graphviz_available() -> bool:
    """Whether graphviz's ``dot`` program is on the PATH (needed for PNG and SVG)."""
    return shutil.which("dot") is not None


def write_dot(root: py_trees.behaviour.Behaviour, path: str | Path) -> list[Path]:
    """Write the tree as DOT to ``path`` and, when graphviz is installed, as PNG and SVG beside it.

    Returns:
        The files written, DOT first.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    graph = py_trees.display.dot_tree(root, collapse_decorators=False)
    path.write_text(graph.to_string(), encoding="utf-8")
    written = [path]
    if graphviz_available():
        for fmt in ("png", "svg"):
            image = path.with_suffix(f".{fmt}")
            graph.write(str(image), format=fmt)
            written.append(image)
    return written
