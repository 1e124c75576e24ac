"""Where to open a door or drawer from: the DoorPoses behaviour.

An inside behind a door is planned twice: with the front closed, for where to stand while the
door opens (its sweep kept free of the base), then open, for the views. The first plan's CH
poses are the places to open it from, in the order the plan visits them. One of them can still
fail: the mapped box stands a few centimetres off the carcass, so the real leaf can meet a base
at the edge of the sweep the map drew, and the drive to a pose can fail. So the door is tried
from the next CH pose, and the next, a few of them: each try costs a drive and a swing, and the
poses of one plan stand close together, so that beyond a few a failure is the door's, not the
pose's. A plan with one CH pose leaves one more to try: the carrier's approach pose, before its
front where the robot fits, kept off the door's sweep as the plan's poses are.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.params import Key, Param

# How many poses the door is tried from, by default.
MOST_POSES = 3
# A pose this close to one already listed [m] is the same place to open from.
SAME_PLACE_M = 0.1


def door_poses(plan: dict[str, Any], most: int, approach: Sequence[float] = ()) -> list[dict[str, Any]]:
    """The distinct CH poses of an ordered plan (``{views: [{ch_index, ch, ...}]}``), in the order
    its views visit them, then ``approach`` (a pose before the front where the robot fits) unless
    one of them stands there already, at most ``most``: ``[{id, ch}]``, ``id`` the CH pose's
    ``ch<index>`` or ``approach``."""
    poses: list[dict[str, Any]] = []
    seen: set[int] = set()
    for view in plan.get("views", []):
        index = int(view["ch_index"])
        if index not in seen:
            seen.add(index)
            poses.append({"id": f"ch{index}", "ch": list(view["ch"])})
    if len(approach) == 3 and all(math.dist(pose["ch"][:2], approach[:2]) > SAME_PLACE_M for pose in poses):
        poses.append({"id": "approach", "ch": [float(v) for v in approach]})
    return poses[:most]


class DoorPoses(Behaviour):
    """The poses to open a carrier's door or drawer from (see the module docstring): SUCCESS
    writing them, the plan's CH poses in visiting order and then the approach pose, at most
    ``most``; FAILURE when there is none."""

    type_id = "DoorPoses"
    params = (
        Param("most", int, "how many poses to try at most", default=MOST_POSES, minimum=1),
        Param("approach", list, "[x, y, theta]: a pose before the front where the robot fits, tried "
              "after the plan's ([] for none)", default=[]),
    )  # fmt: skip
    keys = (
        Key("plan", "read", "the ordered plan of the closed carrier (SortPoses)", default="{pose_plan}"),
        Key("poses", "write", "the poses to open it from, [{id, ch: [x, y, theta]}]", default="{door_poses}",
            log=True),
    )  # fmt: skip

    def update(self) -> Status:
        poses = door_poses(self.read("plan"), self.p.most, self.p.approach)
        self.write("poses", poses)
        if not poses:
            self.feedback_message = "no CH pose in the plan, and no approach pose, to open the carrier from"
            return Status.FAILURE
        self.feedback_message = f"{len(poses)} pose{'s' if len(poses) != 1 else ''} to open it from"
        return Status.SUCCESS


__all__ = ["DoorPoses", "door_poses"]
