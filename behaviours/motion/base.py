"""Moving DARKO's base: the MoveBase behaviour.

It talks to the world only through the :class:`~godhs_bt.capabilities.Base`
capability (the pybullet world has it; a real robot's world would too), so the
same tree drives the simulated and the real base.
"""

from __future__ import annotations

import math
from typing import Any

from godhs_bt.capabilities import Base, Motion
from godhs_bt.errors import ParameterError
from godhs_bt.params import Key, Param

from .follow import FollowMotion


# The two checks below take a parameter's value as the spec gave it (any YAML value), hence Any.
def _pose(value: Any, what: str) -> tuple[float, float, float]:
    if (
        isinstance(value, (list, tuple))
        and len(value) == 3
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    ):
        return float(value[0]), float(value[1]), float(value[2])
    raise ParameterError(f"{what} must be [x, y, yaw] (m, m, rad), got {value!r}")


def _points(value: Any, what: str) -> list[tuple[float, float]]:
    points = []
    for item in value:
        if not (
            isinstance(item, (list, tuple))
            and len(item) == 2
            and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in item
            )
        ):
            raise ParameterError(f"{what} must be a list of [x, y] points (m), got the item {item!r}")
        points.append((float(item[0]), float(item[1])))
    return points


class MoveBase(FollowMotion):
    """Drive the base to [x, y, yaw] through optional waypoints: RUNNING while moving, SUCCESS on arrival.

    FAILURE with the reason when the base is blocked by an obstacle or the target lies in
    one. Interrupted (a higher priority takes over), it stops the base.
    """

    type_id = "MoveBase"
    params = (
        Param("target", list, "the pose to reach: [x, y, yaw] (m, m, rad)"),
        Param("path", list, "waypoints [[x, y], ...] (m) to pass first", default=[]),
    )
    keys = (Key("pose", "write", "the base pose [x, y, yaw] on arrival", default="{base_pose}", log=True),)
    requires = (Base,)

    def start_motion(self) -> Motion:
        target = _pose(self.p.target, "MoveBase target")
        path = _points(self.p.path, "MoveBase path")
        return self.capability(Base).move_base(target, path)

    def finish(self) -> str:
        pose = list(self.capability(Base).base_pose())
        self.write("pose", pose)
        return f"at ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})"

    def stop_motion(self) -> None:
        self.capability(Base).stop_base()
