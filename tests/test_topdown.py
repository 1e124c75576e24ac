"""The top-down plan: a PNG for generated and bundled scenes."""

from __future__ import annotations

from pathlib import Path

from godhs_bt.sim.generator import generate
from godhs_bt.sim.scene import load_scene, loads_scene, resolve_scene_path
from godhs_bt.sim.topdown import draw

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_draw_writes_a_png_of_a_generated_scene(tmp_path: Path) -> None:
    path = draw(loads_scene(generate(3, 7)), tmp_path / "plan" / "s3.png")
    data = path.read_bytes()
    assert data.startswith(PNG_SIGNATURE)
    assert len(data) > 20_000


def test_draw_handles_a_bundled_scene_with_closed_doors(tmp_path: Path) -> None:
    path = draw(load_scene(resolve_scene_path("studio")), tmp_path / "studio.png")
    assert path.read_bytes().startswith(PNG_SIGNATURE)


def test_every_bundled_scene_renders(tmp_path: Path) -> None:
    from godhs_bt.sim.scene import bundled_scenes

    for name, path in bundled_scenes().items():
        out = tmp_path / f"{name}.png"
        draw(load_scene(path), out)
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000, name
