"""Moving DARKO's arm: the MoveArm behaviour.

It talks to the world only through the :class:`~godhs_bt.capabilities.Arm`
capability, as MoveBase does through Base, so the same tree moves the simulated
and the real arm. The world checks the target (joint names,
limits) and refuses what the arm cannot take with the reason; the behaviour
only checks that the target has one of the accepted shapes, so that a spec
error reads as one.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from godhs_bt.capabilities import Arm, Motion
from godhs_bt.errors import ParameterError
from godhs_bt.params import Key, Param

from .follow import FollowMotion


# The target as the spec gave it (any YAML value), handed on to the world, which checks its values.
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

    requires = (Arm,)

    def start_motion(self) -> Motion:
        target = _target(self.p.target)
        return self.capability(Arm).move_arm(target)

    def finish(self) -> str:
        joints = self.capability(Arm).arm_joints()
        self.write("joints", joints)
        return "at " + ", ".join(f"{value:.2f}" for value in joints.values())

    def stop_motion(self) -> None:
        self.capability(Arm).stop_arm()
