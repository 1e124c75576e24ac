"""DoorPoses: the CH poses of a closed carrier's plan to open its door or drawer from."""

from __future__ import annotations

from godhs_bt.behaviours.planning.door_poses import door_poses
from godhs_bt.testing import Harness


def view(ch_index: int, x: float) -> dict[str, object]:
    return {"id": f"ch{ch_index}_ee{x}", "ch_index": ch_index, "ch": [x, 1.0, 0.5], "joints": {}}


# Three CH poses, the first with two views: in visiting order.
PLAN = {
    "carrier": "fridge_1",
    "order": "both",
    "views": [view(2, 0.2), view(2, 0.2), view(0, 0.4), view(1, 0.6)],
}


def test_the_distinct_ch_poses_in_visiting_order_at_most_as_many_as_asked() -> None:
    assert door_poses(PLAN, 5) == [
        {"id": "ch2", "ch": [0.2, 1.0, 0.5]},
        {"id": "ch0", "ch": [0.4, 1.0, 0.5]},
        {"id": "ch1", "ch": [0.6, 1.0, 0.5]},
    ]
    assert [pose["id"] for pose in door_poses(PLAN, 2)] == ["ch2", "ch0"]


def test_the_approach_pose_comes_after_the_plan_s_unless_one_stands_there() -> None:
    one = {"views": [view(0, 0.4)]}
    assert door_poses(one, 3, [2.0, 1.0, 0.0]) == [
        {"id": "ch0", "ch": [0.4, 1.0, 0.5]},
        {"id": "approach", "ch": [2.0, 1.0, 0.0]},
    ]
    assert [pose["id"] for pose in door_poses(one, 3, [0.45, 1.0, 0.0])] == ["ch0"]
    assert [pose["id"] for pose in door_poses(PLAN, 3, [2.0, 1.0, 0.0])] == ["ch2", "ch0", "ch1"]


def test_the_behaviour_writes_them_and_fails_for_a_plan_without_views() -> None:
    result = Harness.behaviour("DoorPoses", {"most": 2}, blackboard={"pose_plan": PLAN}).run()
    assert result.statuses == ["success"]
    assert result.writes == [("/door_poses", door_poses(PLAN, 2))]
    empty = Harness.behaviour("DoorPoses", {}, blackboard={"pose_plan": {"views": []}}).run()
    assert empty.statuses == ["failure"] and "no CH pose in the plan" in empty.feedback[-1]
