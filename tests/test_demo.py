"""The bundled demo tree: it runs in the fake world, finds the orange and reorders mid-run."""

from __future__ import annotations

from godhs_bt.bt.runner import Episode, Outcome
from godhs_bt.bt.spec import bundled_trees, load_spec
from godhs_bt.events import Recorder
from godhs_bt.world import create_world


def test_demo_finds_the_orange_after_reordering_the_rooms() -> None:
    spec = load_spec(bundled_trees()["demo.yaml"])
    assert spec.world is not None
    world = create_world(spec.world)
    episode = Episode(spec.build(), world, spec.blackboard)
    recorder = Recorder()
    episode.events.listen(recorder)
    result = episode.run(max_ticks=2000)
    world.close()

    assert result.outcome is Outcome.FOUND
    reorders = recorder.of_kind("reorder")
    assert len(reorders) == 1
    assert reorders[0]["old"] == ["living_room", "bedroom", "bathroom", "kitchen"]
    assert reorders[0]["new"] == ["living_room", "kitchen", "bedroom", "bathroom"]
    assert "fruit_bowl" in reorders[0]["reason"]
    found = [e for e in recorder.of_kind("write") if e["key"] == "/found"]
    assert found[-1]["value"] == {"item": "orange", "place": "kitchen"}
    # The kitchen was searched second, not last: bedroom and bathroom were never entered.
    entered = [e["value"] for e in recorder.of_kind("write") if e["key"] == "/robot_place"]
    assert entered == ["living_room", "kitchen"]
