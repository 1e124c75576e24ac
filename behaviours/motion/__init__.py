"""The behaviours that move the robot or read its sensors, each through one capability of the world.

They talk to the world only through the capability protocols of :mod:`godhs_bt.capabilities`
(the pybullet world has them; a real robot's world would too), so the same tree drives the
simulated and the real robot:

* :mod:`.follow`: :func:`~.follow.follow` and :class:`~.follow.FollowMotion`, how a behaviour
  follows a motion the world carries out between ticks;
* :mod:`.base`: MoveBase; :mod:`.arm`: MoveArm; :mod:`.carriers`: OpenCarrier, CloseCarrier
  and OpeningFailed (what no pose opened, and why);
* :mod:`.sensors`: Scan and Capture, the LiDAR and the camera into the blackboard;
* :mod:`.navigate`: NavigateToCHPose (the drive of :mod:`godhs_bt.navigation.drive`) and
  NavigateToEEPose, the motions of an inspection plan;
* :mod:`.recovery`: Retrace, MoveSideways and ClearContacts, what a ``recovery`` node tries when
  a drive failed.
"""

from __future__ import annotations

from .follow import FollowMotion, follow

__all__ = ["FollowMotion", "follow"]
