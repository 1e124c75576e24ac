"""The top-down plan: a PNG for generated and bundled scenes, readable (labels apart, items on their carriers)."""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from godhs_bt.catalogue import MODELS
from godhs_bt.sim.generator import generate
from godhs_bt.sim.scene import (
    Carrier,
    Item,
    Scene,
    bundled_scenes,
    load_scene,
    loads_scene,
    resolve_scene_path,
)
from godhs_bt.sim.topdown import draw, item_positions, plan_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SCENES = [*sorted(bundled_scenes()), "generated_12_rooms"]


def _scene(name: str) -> Scene:
    if name == "generated_12_rooms":
        return loads_scene(generate(3, 12))
    return load_scene(resolve_scene_path(name))


@pytest.fixture(scope="module")
def plans() -> dict[str, tuple[Scene, Figure]]:
    scenes = {name: _scene(name) for name in SCENES}
    return {name: (scene, plan_figure(scene)) for name, scene in scenes.items()}


def _inside(point: tuple[float, float], corners: list[tuple[float, float]]) -> bool:
    """Whether a point lies strictly inside a counter-clockwise convex polygon."""
    return all(
        (bx - ax) * (point[1] - ay) - (by - ay) * (point[0] - ax) > 1e-9
        for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1], strict=True)
    )


def test_draw_writes_a_png_of_a_generated_scene(tmp_path: Path) -> None:
    path = draw(loads_scene(generate(3, 7)), tmp_path / "plan" / "s3.png")
    data = path.read_bytes()
    assert data.startswith(PNG_SIGNATURE)
    assert len(data) > 20_000


def test_every_bundled_scene_renders_to_a_png_under_a_megabyte(tmp_path: Path) -> None:
    assert set(bundled_scenes()) >= {"flat", "studio", "family_house", "corridor_apartment", "many_carriers"}
    for name, path in bundled_scenes().items():
        out = draw(load_scene(path), tmp_path / f"{name}.png")
        data = out.read_bytes()
        assert data.startswith(PNG_SIGNATURE) and 20_000 < len(data) < 1_000_000, name


def test_the_png_is_the_same_on_every_run(tmp_path: Path) -> None:
    scene = load_scene(resolve_scene_path("studio"))
    first, second = draw(scene, tmp_path / "a.png"), draw(scene, tmp_path / "b.png")
    assert first.read_bytes() == second.read_bytes()


@pytest.mark.parametrize("name", SCENES)
def test_no_label_overlaps_another(plans: dict[str, tuple[Scene, Figure]], name: str) -> None:
    scene, fig = plans[name]
    (ax,) = fig.axes
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    # The robot's start arrow is an annotation without text; the rest are the labels.
    labels = [(text.get_text(), text.get_window_extent(renderer)) for text in ax.texts if text.get_text()]
    assert len(labels) == len(scene.rooms) + len(scene.carriers) + len(scene.items)
    for (a, box_a), (b, box_b) in itertools.combinations(labels, 2):
        assert not box_a.overlaps(box_b), f"{name}: {a!r} overlaps {b!r}"


@pytest.mark.parametrize("name", SCENES)
def test_every_label_is_inside_the_plan(plans: dict[str, tuple[Scene, Figure]], name: str) -> None:
    _, fig = plans[name]
    (ax,) = fig.axes
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    frame = ax.get_window_extent(renderer)
    for text in ax.texts:
        if not text.get_text():
            continue
        box = text.get_window_extent(renderer)
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1, text.get_text()
        assert frame.y0 <= box.y0 and box.y1 <= frame.y1, text.get_text()


@pytest.mark.parametrize("name", SCENES)
def test_every_item_marker_is_inside_its_carrier(plans: dict[str, tuple[Scene, Figure]], name: str) -> None:
    scene, fig = plans[name]
    (ax,) = fig.axes
    markers = {
        line.get_gid(): line.get_xydata() for line in ax.lines if (line.get_gid() or "").startswith("item:")
    }
    assert len(markers) == len(scene.items)
    for index, item in enumerate(scene.items):
        (point,) = markers[f"item:{index}"]
        carrier = scene.carrier(item.carrier)
        assert _inside((float(point[0]), float(point[1])), carrier.footprint()), f"{name}: {item} at {point}"


def test_item_positions_stay_in_the_footprint_for_every_model_size_and_yaw() -> None:
    for model, scale, yaw, count in itertools.product(
        MODELS.values(), (0.3, 1.0, 2.5), (0.0, 0.7, math.pi / 2, -2.0), (1, 2, 5, 9)
    ):
        size = (model.size_m[0] * scale, model.size_m[1], model.size_m[2])
        carrier = Carrier("c", model, "r", (3.0, -1.0, yaw), size)
        items = tuple(Item("orange", "c", model.features[i % len(model.features)]) for i in range(count))
        scene = Scene("s", "", (), (), (carrier,), items, None, "<test>")
        positions = item_positions(scene)
        assert len(set(positions)) == count, (model.name, scale, count)
        for point in positions:
            assert _inside(point, carrier.footprint()), (model.name, scale, yaw, count, point)


def test_the_legend_names_doorways_and_closed_doors(plans: dict[str, tuple[Scene, Figure]]) -> None:
    _, fig = plans["studio"]
    (ax,) = fig.axes
    legend = ax.get_legend()
    assert legend is not None
    entries = [text.get_text() for text in legend.get_texts()]
    assert any(entry.startswith("doorway") for entry in entries)
    assert any(entry.startswith("closed door") for entry in entries)
