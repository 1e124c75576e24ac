"""Target files: each entry checked against its scene, with the file, the line and what is valid."""

from __future__ import annotations

from pathlib import Path

import pytest

from godhs_bt.episodes.targets import (
    TargetFileError,
    default_targets_path,
    load_targets,
    place_target,
)
from godhs_bt.sim.scene import bundled_scenes, load_scene

STUDIO = """\
version: 1
name: tiny
start: [1.0, 1.0, 0.0]
rooms:
  - {id: main, type: kitchen, x: [0, 5], y: [0, 4]}
carriers:
  - {id: table_1, model: table, room: main, pose: [3.0, 2.0, 0.0]}
  - {id: fridge_1, model: fridge, room: main, pose: [4.6, 0.5, 3.1416]}
items:
  - {type: orange, carrier: fridge_1, feature: inside}
  - {type: orange, carrier: table_1, feature: top}
"""


def _write(tmp_path: Path, text: str) -> Path:
    (tmp_path / "homes").mkdir(exist_ok=True)
    (tmp_path / "homes" / "tiny.yaml").write_text(STUDIO, encoding="utf-8")
    path = tmp_path / "targets.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_relative_scene_path_is_relative_to_the_target_file(tmp_path: Path) -> None:
    path = _write(tmp_path, "- {scene: homes/tiny.yaml, target: orange}\n- {scene: studio, target: orange}\n")
    first, second = load_targets(path)
    assert first.scene_path == (tmp_path / "homes" / "tiny.yaml").resolve()
    assert first.carrier is None and first.source == f"{path}:1"
    assert second.scene_path == bundled_scenes()["studio"].resolve()


def test_a_placed_target_replaces_every_item_of_its_type(tmp_path: Path) -> None:
    path = _write(tmp_path, "- {scene: homes/tiny.yaml, target: orange, carrier: table_1, misplaced: true}\n")
    (target,) = load_targets(path)
    assert target.feature == "top" and target.misplaced  # the carrier's first feature by default
    scene = target.scene_with_target()
    assert [(i.carrier, i.feature) for i in scene.items if i.type == "orange"] == [("table_1", "top")]
    unplaced = load_scene(tmp_path / "homes" / "tiny.yaml")
    assert place_target(unplaced, "orange", None, None) is unplaced


@pytest.mark.parametrize(
    ("entry", "message", "choice"),
    [
        ("- {scene: nowhere, target: orange}", "no scene 'nowhere'", "studio"),
        (
            "- {scene: homes/tiny.yaml, target: oranje}",
            "no class 'oranje' is known to the robot's perception; closest: ",
            "orange",
        ),
        ("- {scene: homes/tiny.yaml, target: milk}", "holds no milk", "orange"),
        ("- {scene: homes/tiny.yaml, target: milk, carrier: sofa_1}", "no carrier 'sofa_1'", "table_1"),
        (
            "- {scene: homes/tiny.yaml, target: milk, carrier: table_1, feature: inside}",
            "no feature 'inside'",
            "top",
        ),
        ("- {scene: homes/tiny.yaml, target: milk, feature: top}", "needs the 'carrier'", None),
        ("- {scene: homes/tiny.yaml, target: orange, room: main}", "unknown key(s) room", "misplaced"),
        (
            "- {scene: homes/tiny.yaml, target: orange, misplaced: maybe}",
            "'misplaced' is true or false",
            None,
        ),
        ("- {scene: homes/tiny.yaml}", "'target' is required", None),
        ("- just a line", "an entry is a mapping", None),
    ],
)
def test_a_bad_entry_names_its_line_and_what_is_valid(
    tmp_path: Path, entry: str, message: str, choice: str | None
) -> None:
    path = _write(tmp_path, "- {scene: studio, target: orange}\n" + entry + "\n")
    with pytest.raises(TargetFileError) as caught:
        load_targets(path)
    text = str(caught.value)
    assert message in text
    assert f"{path}:2" in text
    if choice is not None:
        assert choice in (caught.value.choices or [])


def test_a_file_that_is_not_yaml_or_not_there_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(TargetFileError, match="cannot read the target file"):
        load_targets(tmp_path / "none.yaml")
    path = _write(tmp_path, "- {scene: studio, target: [orange\n")
    with pytest.raises(TargetFileError, match=str(path)):
        load_targets(path)
    path.write_text("scene: flat\n", encoding="utf-8")
    with pytest.raises(TargetFileError, match="non-empty YAML list"):
        load_targets(path)


def test_the_bundled_target_file_has_81_searches_over_every_bundled_scene() -> None:
    targets = load_targets(default_targets_path())
    assert len(targets) == 81  # as many as the paper's Table I counts
    assert {t.scene for t in targets} == set(bundled_scenes())
    misplaced = [t for t in targets if t.misplaced]
    assert 10 <= len(misplaced) <= 25 and all(t.carrier is not None for t in misplaced)
    assert all(t.carrier is None for t in targets if not t.misplaced)


def test_the_bundled_target_file_is_what_its_script_makes() -> None:
    import importlib.util

    script = Path(__file__).parent.parent / "scripts" / "make_targets.py"
    spec = importlib.util.spec_from_file_location("make_targets", script)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.text() == default_targets_path().read_text(encoding="utf-8")


def test_misplaced_targets_lie_where_the_placement_table_never_puts_them_on_tops_the_camera_sees() -> None:
    from godhs_bt.sim.generator import default_placements

    table = default_placements()
    for target in load_targets(default_targets_path()):
        if not target.misplaced:
            continue
        scene = load_scene(target.scene_path)
        carrier = scene.carrier(str(target.carrier))
        room_type = scene.room(carrier.room).type
        assert not table.allows(target.target, room_type, carrier.model.name, "top")
        assert target.feature == "top" and carrier.size_m[2] <= 1.1


def test_the_generated_set_has_200_searches_over_50_homes_of_3_to_9_rooms() -> None:
    from godhs_bt.episodes.targets import generated_targets_path

    targets = load_targets(generated_targets_path())
    homes = {t.scene: load_scene(t.scene_path) for t in targets}
    assert len(targets) == 200 and len(homes) == 50
    assert {len(scene.rooms) for scene in homes.values()} == set(range(3, 10))
    misplaced = [t for t in targets if t.misplaced]
    assert len(misplaced) == 50 and all(t.carrier is not None for t in misplaced)
    # None of the homes is a bundled one.
    assert not set(homes) & set(bundled_scenes())


def test_the_generated_set_is_what_its_script_makes() -> None:
    import importlib.util

    from godhs_bt.episodes.targets import generated_targets_path

    script = Path(__file__).parent.parent / "scripts" / "make_generated_set.py"
    spec = importlib.util.spec_from_file_location("make_generated_set", script)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    folder = generated_targets_path().parent
    for name, text in {**module.homes(), **module.everyday_homes()}.items():
        assert (folder / name).read_text(encoding="utf-8") == text, name
    assert module.targets(folder) == generated_targets_path().read_text(encoding="utf-8")
    assert module.everyday_targets() == (folder / "everyday.yaml").read_text(encoding="utf-8")


def test_the_everyday_set_searches_declared_and_catalogue_names_in_the_same_homes() -> None:
    from godhs_bt.catalogue import ITEMS
    from godhs_bt.episodes.targets import everyday_targets_path
    from godhs_bt.sim.scene import load_scene

    targets = load_targets(everyday_targets_path())
    assert len(targets) == 80 and len({t.scene for t in targets}) == 20
    declared = [t for t in targets if t.target not in ITEMS]
    assert len(declared) == 40
    for target in declared:
        # Each is a name the home declares, under which its perception knows it.
        assert target.target in load_scene(target.scene_path).item_types


def test_a_target_file_takes_phrases_as_people_write_them(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "- {scene: homes/tiny.yaml, target: the Oranges}\n- {scene: homes/tiny.yaml, target: orange}\n",
    )
    spoken, plain = load_targets(path)
    assert (spoken.target, spoken.phrase) == ("orange", "the Oranges")
    assert (plain.target, plain.phrase) == ("orange", None)
    assert spoken.key() == plain.key()
