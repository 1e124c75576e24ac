"""Explore: GODHS's exploration of an unknown home (Algorithm 1, lines 2-8) in the tree.

The exploration itself (frontiers, look-arounds, lookouts, the drives) is
:class:`godhs_bt.mapping.exploration.Exploration`, a state machine stepped once per tick through
the world's capabilities. This behaviour starts it in ``initialise``, steps it in ``update``,
writes the maps and lists it changed, and reports; interrupted, it stops the robot. The grid,
the robot's path and the carriers are logged once, in a ``map`` event, when it ends.
"""

from __future__ import annotations

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Arm, Base, Camera, Lidar
from godhs_bt.events import Map
from godhs_bt.mapping.exploration import Exploration, ExplorationSettings, Step
from godhs_bt.mapping.looking import LOOK_POSE, LOOK_TURNS_RAD
from godhs_bt.mapping.records import carrier_records
from godhs_bt.navigation.following import Progress
from godhs_bt.params import Key, Param

from .common import CARRIERS, GRID, ITEMS, RESOLUTION, SCENE_MAP, SEMSEG, STATUS, perception, settings

_DEFAULT = ExplorationSettings()


class Explore(Behaviour):
    """Nearest-frontier exploration of an unknown home (Algorithm 1, lines 2-8): RUNNING while it works.

    Tick by tick, one step at most per tick (:mod:`godhs_bt.mapping.exploration`): scan and
    update the grid and the scene map M_S; look around where the robot has not looked yet (the
    wrist camera turned through ``look_turns_rad`` of panda_joint1 in ``look_pose``, SemSeg into
    the carrier list and the depth points into the grid); drive to the nearest frontier, scanning
    every ``scan_every`` ticks and capturing every ``capture_every`` ticks on the way; when no
    frontier is left, visit the floor no look-around had in sight within ``look_range_m``.

    SUCCESS when no reachable frontier nor unlooked floor is left, or when the map covers
    ``coverage_target`` of ``free_area_m2`` (when given); the carriers seen only in parts that the
    finished map does not tell apart are then joined. FAILURE with the reason after ``max_goals``
    goals (frontiers and lookouts), or when the base cannot plan from where it stands.
    Interrupted, it stops the base and the arm. The grid, the robot's path and the carriers are
    logged once, in a ``map`` event, when it ends.
    """

    type_id = "Explore"
    params = (
        Param("max_goals", int, "frontiers to drive to at most", default=_DEFAULT.max_goals, minimum=1),
        Param(
            "coverage_target",
            float,
            "stop once the map covers this share of free_area_m2",
            default=_DEFAULT.coverage_target,
            minimum=0.0,
            maximum=1.0,
        ),
        Param(
            "free_area_m2",
            float,
            "the home's free floor [m²] (0: not known; explore every frontier)",
            default=_DEFAULT.free_area_m2,
            minimum=0.0,
        ),
        Param(
            "scan_every",
            int,
            "ticks between two scans while the base drives",
            default=_DEFAULT.scan_every,
            minimum=1,
        ),
        Param(
            "capture_every",
            int,
            "ticks between two captures while the base drives (0: none)",
            default=_DEFAULT.capture_every,
            minimum=0,
        ),
        Param(
            "look_pose",
            list,
            "the arm's joint positions for looking out (panda_joint1 is turned)",
            default=LOOK_POSE,
        ),
        Param(
            "look_turns_rad", list, "panda_joint1 positions of a look-around [rad]", default=LOOK_TURNS_RAD
        ),
        Param(
            "look_spacing_m",
            float,
            "no look-around within this of an earlier one [m]",
            default=_DEFAULT.look_spacing_m,
            minimum=0.0,
        ),
        Param(
            "look_range_m",
            float,
            "a look-around has the floor this far in sight; farther floor is visited (0: not)",
            default=_DEFAULT.look_range_m,
            minimum=0.0,
        ),
        Param(
            "min_unlooked_m2",
            float,
            "smaller parts of the floor out of every look-around's sight are left [m²]",
            default=_DEFAULT.min_unlooked_m2,
            minimum=0.0,
        ),
        Param(
            "fuse_camera", bool, "fuse the captures' depth points into the grid", default=_DEFAULT.fuse_camera
        ),
        Param(
            "cloud_stride",
            int,
            "camera points from every stride-th pixel",
            default=_DEFAULT.cloud_stride,
            minimum=1,
        ),
        Param(
            "min_frontier_m",
            float,
            "smaller frontiers are ignored [m]",
            default=_DEFAULT.min_frontier_m,
            minimum=0.0,
        ),
        Param(
            "view_range_m",
            float,
            "a goal where the base cannot stand in a frontier may be this far from it [m]",
            default=_DEFAULT.view_range_m,
            minimum=0.0,
        ),
        Param(
            "max_replans",
            int,
            "replans of one drive before the frontier is given up",
            default=_DEFAULT.max_replans,
            minimum=0,
        ),
        RESOLUTION,
        *SEMSEG,
    )
    keys = (
        GRID,
        SCENE_MAP,
        CARRIERS,
        ITEMS,
        Key("trajectory", "write", "the base's path so far [[x, y], ...]", default="{trajectory}"),
        Key(
            "report",
            "write",
            "what the exploration did (goals, path length, coverage, carriers)",
            default="{explore_report}",
            log=True,
        ),
    )
    requires = (Base, Arm, Lidar, Camera)

    # Until the node first runs: the exploration is made in initialise, each time it starts.
    exploration: Exploration | None = None
    _map_logged = False

    def initialise(self) -> None:
        from godhs_bt.robots.config import load_robot_config

        camera = self.capability(Camera)
        self.exploration = Exploration(
            settings(ExplorationSettings, self.p),
            self.capability(Base),
            self.capability(Arm),
            self.capability(Lidar),
            camera,
            perception(camera, self.p, self.read("carriers", None), self.read("items", None)),
            self.read("grid", None),
            self.read("scene_map", None),
            load_robot_config().base.footprint_m,
            self.events.sim_time_s,
        )
        self._map_logged = False
        self.exploration.start()

    def update(self) -> Status:
        exploration = self.exploration
        assert exploration is not None
        step = exploration.step(self.events.sim_time_s)
        self._write(step)
        if step.progress is Progress.SUCCEEDED:
            self.write("trajectory", exploration.trajectory)
            self.write("report", exploration.final_report)
        self.feedback_message = step.message
        return STATUS[step.progress]

    def terminate(self, new_status: Status) -> None:
        exploration = self.exploration
        if exploration is None:
            return
        if new_status == Status.INVALID:
            exploration.stop()
        if not self._map_logged and exploration.grid is not None:
            self._map_logged = True
            self.events.emit(
                Map(
                    node=self.name,
                    grid=exploration.grid.to_record(),
                    trajectory=exploration.trajectory,
                    carriers=carrier_records(exploration.perception.carriers),
                )
            )

    def _write(self, step: Step) -> None:
        exploration = self.exploration
        assert exploration is not None
        if step.mapped:
            self.write("grid", exploration.grid)
            self.write("scene_map", exploration.scene_map)
        if step.carriers_changed:
            self.write("carriers", exploration.perception.carriers)
        if step.items_changed:
            self.write("items", exploration.perception.items)
