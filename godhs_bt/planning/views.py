"""An ordered inspection plan as the tree carries it: one view per EE pose, as plain data.

SortPoses writes the plan it ordered to the blackboard and the episode log, and the motion
behaviours read it by path (``{pose_plan.views.0.ch}``): so it is plain lists and numbers, not
the planner's objects. Each view names its CH pose, its EE pose and the arm configuration that
reaches it, by joint name.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from godhs_bt.planning.inspection import Step
    from godhs_bt.planning.kinematics import Kinematics


def plan_views(carrier: str, order: str, steps: Sequence[Step], kinematics: Kinematics) -> dict[str, Any]:
    """``{carrier, order, views: [{id, ch_index, ch, ee, joints}]}``: one view per EE pose of
    ``steps``, in visiting order; ``joints`` by name of ``kinematics``' arm joints, {} for an EE
    pose without an IK solution."""
    arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
    names = kinematics.config.arm.joints
    views = []
    for index, step in enumerate(steps):
        for ee_index, pose, q in step.ee:
            views.append(
                {
                    "id": f"ch{index}_ee{ee_index}",
                    "ch_index": index,
                    "ch": [round(step.ch.x, 4), round(step.ch.y, 4), round(step.ch.theta, 4)],
                    "ee": [pose.x, pose.y, pose.z, pose.phi, pose.theta, pose.psi],
                    "joints": {name: float(q[arm.q_index(name)]) for name in names} if q is not None else {},
                }
            )
    return {"carrier": carrier, "order": order, "views": views}


__all__ = ["plan_views"]
