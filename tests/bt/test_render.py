"""Text and DOT renderings."""

from __future__ import annotations

from pathlib import Path

from godhs_bt.bt.render import tree_text, write_dot
from godhs_bt.bt.runner import Episode
from godhs_bt.bt.spec import loads_spec

from ..conftest import needs_graphviz

SPEC = """
trees:
  main:
    root:
      sequence:
        name: Top
        memory: true
        children:
          - TickCounter: {name: Count, duration: 2}
          - Success
"""


def test_static_and_status_text() -> None:
    root = loads_spec(SPEC).build()
    static = tree_text(root)
    assert "Top" in static and "Count" in static and "[" not in static.split("Top")[1].split("\n")[0]
    episode = Episode(root)
    episode.step()
    live = tree_text(root, status=True, ascii_only=True)
    assert "Top [*]" in live and "Count [*]" in live and "Success [-]" in live


@needs_graphviz
def test_write_dot_writes_dot_and_images(tmp_path: Path) -> None:
    written = write_dot(loads_spec(SPEC).build(), tmp_path / "sub" / "t.dot")
    assert written[0] == tmp_path / "sub" / "t.dot"
    text = written[0].read_text()
    assert "Top" in text and "Count" in text
    assert {p.suffix for p in written} == {".dot", ".png", ".svg"}
    assert (tmp_path / "sub" / "t.png").read_bytes()[:4] == b"\x89PNG"
