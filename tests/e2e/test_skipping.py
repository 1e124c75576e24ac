"""Skipped ticks leave a search's record as a ticked run's: the quickstart's search and a baseline's.

The flat is explored once; GODHS's search for the orange (the README's quickstart) and the nearest
baseline's search then run twice each from that map, ticking the tree at every tick and skipping
the ticks in which it only waits for the world. With the world paused while a planner works
(``llm_time: paused``), the world's time is the same in both: every tick of a motion is simulated
in both runs, whatever the planner's wall time.
"""

from __future__ import annotations

from typing import Any

import pytest

from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.episodes import explored
from godhs_bt.metrics import search_summary
from godhs_bt.params import absolute_key
from godhs_bt.session import Session
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld

RATES = ("R_r", "R_c", "R_i", "OSR")
PATH_M = 0.01


@pytest.fixture(scope="module")
def flat() -> tuple[Any, Any]:
    scene = load_scene(bundled_scenes()["flat"])
    home = explored.explore(
        load_spec(resolve_spec_path("godhs")),
        DarkoWorld(scene=scene, fidelity="kinematic"),
        {},
        "prior",
        0,
        max_ticks=20_000,
        max_wall_s=300,
    )
    assert home.outcome == "succeeded", home.reason
    return scene, home


def search(
    flat: tuple[Any, Any], tree: str, target: str, skip: bool
) -> tuple[Any, dict[str, Any], list[Any]]:
    """(result, summary, base path rows) of ``tree``'s search for ``target`` from the explored flat."""
    scene, home = flat
    world = DarkoWorld(scene=scene, fidelity="kinematic")
    explored.restore_robot(world, home)
    events: list[dict[str, Any]] = []
    entries = {**explored.fresh_blackboard(home), absolute_key("target"): target, absolute_key("seed"): 0}
    spec = load_spec(resolve_spec_path(tree))
    session = Session(
        spec, tree="search", world=world, blackboard=entries, llm="prior", llm_time="paused", skip=skip
    )
    session.events.listen(events.append)
    with session:
        result = session.run(max_ticks=20_000, max_wall_s=300)
    path = [row for event in events if event["event"] == "path" for row in event["base"]]
    return result, search_summary(events, scene, target), path


@pytest.mark.parametrize(("tree", "target"), [("godhs", "orange"), ("nearest", "orange")])
def test_a_skipped_run_records_what_a_ticked_run_does(flat: tuple[Any, Any], tree: str, target: str) -> None:
    ticked, ticked_summary, ticked_path = search(flat, tree, target, skip=False)
    skipped, skipped_summary, skipped_path = search(flat, tree, target, skip=True)
    assert ticked.skipped_ticks == 0 and skipped.skipped_ticks > 0.3 * skipped.ticks
    assert skipped.outcome == ticked.outcome and skipped_summary["found"] == ticked_summary["found"] is True
    assert {rate: skipped_summary[rate] for rate in RATES} == {rate: ticked_summary[rate] for rate in RATES}
    assert skipped_summary["base_path_m"] == pytest.approx(ticked_summary["base_path_m"], abs=PATH_M)
    assert skipped_summary["ee_path_m"] == pytest.approx(ticked_summary["ee_path_m"], abs=PATH_M)
    assert abs(skipped.sim_time_s - ticked.sim_time_s) <= 0.1 + 1e-9
    # The path is sampled at the same poses (the ticks' numbers differ by the ticks that went by,
    # the world paused, while a planner worked: as many as its wall time took).
    assert len(skipped_path) == len(ticked_path)
    for (_, *pose), (_, *ticked_pose) in zip(skipped_path, ticked_path, strict=True):
        assert pose == pytest.approx(ticked_pose, abs=PATH_M)
