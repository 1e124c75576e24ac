"""Moving DARKO's arm: the MoveArm behaviour.

It talks to the world only through ``move_arm``, ``arm_joints`` and
``stop_arm``, as MoveBase does through the base's methods, so the same tree
moves the simulated and the real arm. The world checks the target (joint names,
limits) and refuses what the arm cannot take with the reason; the behaviour
only checks that the target has one of the accepted shapes, so that a spec
error reads as one.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from godhs_bt.bt.params import Key, Param
from godhs_bt.errors import ParameterError

from .motion import FollowMotion


def _target(value: Any) -> Mapping[str, Any] | list[Any] | str:
    if isinstance(value, (Mapping, str)):
        return value
    if isinstance(value, (list, tuple)):
        return list(value)
    raise ParameterError(
        "MoveArm target must be a list of the arm's joint positions (rad), a mapping joint name -> rad "
        f"or 'home', got {value!r}"
    )


class MoveArm(FollowMotion):
    """Move the arm to a joint configuration: RUNNING while it moves, SUCCESS on arrival.

    FAILURE with the reason when the arm touches itself or the scene (it stops there), or
    when the target is refused (an unknown joint, a position beyond a joint's limits).
    Interrupted (a higher priority takes over), it stops the arm.
    """

    type_id = "MoveArm"
    params = (
        Param(
            "target",
            None,
            "the configuration: [7 joint positions] (rad) in the arm's joint order, "
            "{joint name: rad} (the other joints stay), or 'home'",
        ),
    )
    keys = (
        Key(
            "joints",
            "write",
            "the arm's joint positions {name: rad} on arrival",
            default="{arm_joints}",
            log=True,
        ),
    )

    def start_motion(self) -> Any:
        target = _target(self.p.target)
        world = self.require_world("move_arm", "arm_joints", "stop_arm")
        return world.move_arm(target)

    def progress(self, motion: Any) -> str:
        joints = self.world.arm_joints()
        name, error_rad = max(
            ((name, abs(value - joints[name])) for name, value in motion.target.items()),
            key=lambda item: item[1],
        )
        return f"{error_rad:.3f} rad to go ({name})"

    def finish(self, motion: Any) -> str:
        joints = self.world.arm_joints()
        self.write("joints", joints)
        return "at " + ", ".join(f"{value:.2f}" for value in joints.values())

    def stop_motion(self, motion: Any) -> None:
        self.world.stop_arm()
