"""The README stays true: its spec examples load, its behaviour example and test pass, and CI runs
its test command."""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

import pytest
import yaml

from godhs_bt.bt.spec import loads_spec
from godhs_bt.testing import fake_registry

from .conftest import REPO

README = (REPO / "README.md").read_text(encoding="utf-8")


def blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)


def test_the_spec_skeleton_loads() -> None:
    skeleton = next(b for b in blocks("yaml") if b.startswith("version: 1"))
    spec = loads_spec(skeleton.replace("<node>", "Success"), label="README")
    assert spec.main == "main" and spec.trees["search_room"].required_params == ["room"]


def test_the_sweep_example_loads(tmp_path: Path) -> None:
    from godhs_bt.episodes.sweep import load_sweep

    example = next(b for b in blocks("yaml") if b.startswith("# compare.yaml"))
    (tmp_path / "compare.yaml").write_text(example, encoding="utf-8")
    sweep = load_sweep(tmp_path / "compare.yaml", tmp_path / "out")
    assert {c.tree for c in sweep.configs} == {"godhs", "nearest"}
    assert {c.llm for c in sweep.configs} == {"prior", "faulty:0.2:prior"}
    assert len({c.target.scene for c in sweep.configs}) == 21


def test_every_node_example_builds() -> None:
    examples = next(b for b in blocks("yaml") if "# Composites" in b)
    nodes = yaml.safe_load(examples)
    kinds = {next(iter(node)) for node in nodes}
    assert {
        "sequence",
        "selector",
        "parallel",
        "retry",
        "timeout",
        "repeat",
        "inverter",
        "one_shot",
        "eternal_guard",
        "condition",
        "status_to_blackboard",
        "failure_is_success",
        "subtree",
        "ranked",
    } <= kinds
    for node in nodes:
        document = {
            "trees": {
                "main": {"root": node},
                "search_room": {"params": ["room", {"duration_s": 2.0}], "root": "Success"},
            }
        }
        loads_spec(
            yaml.safe_dump(document), label=f"README {next(iter(node))}", registry=fake_registry()
        ).build()


def test_the_behaviour_example_and_its_test_pass(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    python = blocks("python")
    module = next(b for b in python if b.startswith("# my_robot/behaviours.py"))
    test = next(b for b in python if b.startswith("# tests/test_count_down.py"))
    package = tmp_path / "my_robot"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "behaviours.py").write_text(module)
    (tmp_path / "test_count_down.py").write_text(test)
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        test_module = importlib.import_module("test_count_down")
        test_module.test_count_down_runs_then_succeeds()
    finally:
        for name in ("my_robot", "my_robot.behaviours", "test_count_down"):
            sys.modules.pop(name, None)


def test_the_two_commands_are_there_and_ci_runs_both() -> None:
    main_job = "godhs-bt run godhs --scene flat --target orange"
    assert f"\n{main_job}\n" in README
    assert "\npython -m pytest -q\n" in README
    ci = (REPO / ".ci" / "run").read_text()
    assert "python -m pytest -q" in ci and main_job in ci


def test_the_scene_examples_load() -> None:
    from godhs_bt.catalogue import ITEMS
    from godhs_bt.sim.scene import loads_scene

    home = next(b for b in blocks("yaml") if b.startswith("# my_home.yaml"))
    assert loads_scene(home, "my_home.yaml").items[0].type == "orange"
    workshop = next(b for b in blocks("yaml") if b.startswith("# my_workshop.yaml"))
    scene = loads_scene(workshop, "my_workshop.yaml")
    assert scene.carrier("bench").model.name == "workbench" and scene.item_type("stapler").shape == "box"
    assert f"Item types (`godhs_bt.catalogue.ITEMS`): {len(ITEMS)} common" in README.replace("\n", " ")


def test_the_tree_variant_builds_on_the_bundled_godhs_tree_from_any_folder(tmp_path: Path) -> None:
    from godhs_bt.bt.spec import bundled_trees, load_spec

    variant = next(b for b in blocks("yaml") if b.startswith("# my_search.yaml"))
    (tmp_path / "my_search.yaml").write_text(variant, encoding="utf-8")
    spec = load_spec(tmp_path / "my_search.yaml")
    root = spec.build()
    assert [child.name for child in root.children] == ["ExploreHome", "SortRooms", "Rooms"]
    # It runs with every entry godhs.yaml's rooms read (its flags, its empty lists), which it
    # does not copy: without them, each room's search failed at its first tick.
    godhs = load_spec(bundled_trees()["godhs.yaml"]).blackboard
    initial = spec.initial_blackboard()
    for key in ("/second_pass", "/tried_carriers", "/rerank_after_carrier", "/searched_carriers"):
        assert initial[key] == godhs[key], key


def test_the_output_tour_s_picture_is_in_the_repository_and_small() -> None:
    # The summary line shown is checked against a real run's in tests/e2e/test_godhs.py.
    picture = REPO / "docs" / "search_flat_orange.png"
    assert "](docs/search_flat_orange.png)" in README
    assert picture.read_bytes().startswith(b"\x89PNG") and picture.stat().st_size < 200_000
