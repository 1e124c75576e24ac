"""Moving the base: routes on the robot's floor map, where the base can stand and turn, contacts
and the recovery motions.

Nothing here knows of py_trees or pybullet. The behaviours that drive the base
(``NavigateTo``, ``NavigateToCHPose``, ``Explore``) start work here, poll it and report; the
pybullet world and a real robot carry out the motions it asks for through the ``Base``
capability. What a route planner builds for a floor map (its lattice, the cells it reaches, the
routes it found) is kept by the caches of the session that asked (:mod:`godhs_bt.caches`), never
by this package: every function that uses one takes the :class:`~godhs_bt.caches.Caches` as
``caches``.

One concept per module:

* :mod:`.space`: where the robot fits at a heading (its configuration space with the arm
  folded), and the grid and lattice planners over it;
* :mod:`.routes`: a route from pose to pose, the routes remembered, what a tour of them costs;
* :mod:`.reach`: the cells a route from where the robot stands can end in;
* :mod:`.poses`: the step out of a CH pose, the nearest pose with room, the steps aside, the pose
  to open a carrier from;
* :mod:`.trail`: the poses the base drove through, which a recovery retraces;
* :mod:`.contacts`: where the base touched what the map did not show, marked on the map;
* :mod:`.drive`: the drive to a CH pose (:class:`~godhs_bt.navigation.drive.CHDrive`), which
  NavigateToCHPose starts, steps and reports.

The names are imported on first use, so that importing the package loads no numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.deps import lazy_exports

_EXPORTS = {
    "BoolGrid": "godhs_bt.navigation.space",
    "DRIVE_MARGIN_M": "godhs_bt.navigation.space",
    "RoutePlanners": "godhs_bt.navigation.space",
    "drive_obstacles": "godhs_bt.navigation.space",
    "drive_planner": "godhs_bt.navigation.space",
    "drive_space": "godhs_bt.navigation.space",
    "lattice_planner": "godhs_bt.navigation.space",
    "Leg": "godhs_bt.navigation.routes",
    "ch_route": "godhs_bt.navigation.routes",
    "content_of": "godhs_bt.navigation.routes",
    "plan_route": "godhs_bt.navigation.routes",
    "route_distances": "godhs_bt.navigation.routes",
    "route_planners": "godhs_bt.navigation.routes",
    "reachable_grid": "godhs_bt.navigation.reach",
    "approach_pose": "godhs_bt.navigation.poses",
    "depart_pose": "godhs_bt.navigation.poses",
    "free_pose": "godhs_bt.navigation.poses",
    "sideways_poses": "godhs_bt.navigation.poses",
    "Trail": "godhs_bt.navigation.trail",
    "retrace_poses": "godhs_bt.navigation.trail",
    "contact_points": "godhs_bt.navigation.contacts",
    "mark_contacts": "godhs_bt.navigation.contacts",
    "CHDrive": "godhs_bt.navigation.drive",
    "DriveState": "godhs_bt.navigation.drive",
    "Phase": "godhs_bt.navigation.drive",
}

__all__ = [
    "DRIVE_MARGIN_M",
    "BoolGrid",
    "CHDrive",
    "DriveState",
    "Leg",
    "Phase",
    "RoutePlanners",
    "Trail",
    "approach_pose",
    "ch_route",
    "contact_points",
    "content_of",
    "depart_pose",
    "drive_obstacles",
    "drive_planner",
    "drive_space",
    "free_pose",
    "lattice_planner",
    "mark_contacts",
    "plan_route",
    "reachable_grid",
    "retrace_poses",
    "route_distances",
    "route_planners",
    "sideways_poses",
]

__getattr__ = lazy_exports(globals(), _EXPORTS)


if TYPE_CHECKING:
    from godhs_bt.navigation.contacts import contact_points, mark_contacts
    from godhs_bt.navigation.drive import CHDrive, DriveState, Phase
    from godhs_bt.navigation.poses import approach_pose, depart_pose, free_pose, sideways_poses
    from godhs_bt.navigation.reach import reachable_grid
    from godhs_bt.navigation.routes import (
        Leg,
        ch_route,
        content_of,
        plan_route,
        route_distances,
        route_planners,
    )
    from godhs_bt.navigation.space import (
        DRIVE_MARGIN_M,
        BoolGrid,
        RoutePlanners,
        drive_obstacles,
        drive_planner,
        drive_space,
        lattice_planner,
    )
    from godhs_bt.navigation.trail import Trail, retrace_poses
