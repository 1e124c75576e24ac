"""The exploration phase of GODHS as behaviours: UpdateMap, DetectCarriers, SegmentRooms,
InferRoomTypes, ListCarriers, NavigateTo and Explore.

Algorithm 1 of the paper (lines 2-8) explores an unknown home until the scene map is complete:
go to a frontier, turn LiDAR scans into a room map M_R, merge it into the scene map
(M_S <- M_S ∪ (M_R \\ M_S)), detect objects with SemSeg and infer each room's type (lines 11-12:
the rooms R and their types). The algorithms are :mod:`godhs_bt.mapping`'s; these behaviours are
the adapters that take sensor data from the blackboard or the world's capabilities and put maps,
carriers and rooms on the blackboard:

* ``UpdateMap``: a scan (and, optionally, a capture's depth points) into the occupancy grid, and
  the grid merged into the scene map M_S.
* ``DetectCarriers``: a capture through SemSeg into the carrier list (:class:`CarrierMap`) and the
  item sightings (:class:`ItemMap`).
* ``SegmentRooms``: the grid cut into rooms; every carrier and item gets its room.
* ``InferRoomTypes``: one ``infer_room`` query per room with the labels seen in it.
* ``ListCarriers``: the carrier list as plain data, for the search and for a person.
* ``NavigateTo``: a goal planned on the grid and driven through the Base capability, replanned
  when the base is blocked or the map changes under the path.
* ``Explore``: nearest-frontier exploration, tick by tick: scan, map, rank frontiers, drive to the
  nearest, look around with the wrist camera and detect carriers on the way.
* ``GetCarrierPCL``: each carrier's cloud M_C, fused from its views (more views around it when
  too few), and its footprint M_C* for the planner.

The grid on the blackboard is replaced by a new object at every update, never changed in place,
so a behaviour holding the grid it planned on sees that the map changed by its identity, and a
reader never sees a half-updated map. The heavy libraries (numpy, scipy, scikit-image) are
imported when a behaviour first runs: the registry and the CLI import this module to list and
check the types.

What ``godhs-bt map show`` draws is logged as ``map`` events, each once, when it is final:
Explore's grid, path and carriers when it ends, SegmentRooms' rooms, InferRoomTypes' types.
"""

# mypy flags a protocol passed where type[C] is expected (python/mypy#4717), which is what
# Behaviour.capability(Base) takes by design.

from __future__ import annotations

import concurrent.futures
import math
import time
from typing import TYPE_CHECKING, Any

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Arm, Base, Camera, Lidar, Motion, MotionState
from godhs_bt.errors import GodhsError, ParameterError
from godhs_bt.params import Key, Param

from .motion import follow
from .reasoning import _POOL, emit_answer

if TYPE_CHECKING:
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.instances import CarrierMap, ItemMap
    from godhs_bt.mapping.paths import Path, PathPlanner
    from godhs_bt.mapping.perception import SemSeg
    from godhs_bt.mapping.rooms import RoomSegmentation
    from godhs_bt.sensing import CameraImages, LidarScan


class NavigationError(GodhsError):
    """A goal the base cannot be driven to: malformed, or no path leads there."""


# The Panda's pose whose wrist camera looks out over the floor, 18 deg down, from 1.7 m right above
# the arm's mount: the arm stands nearly upright, every link within 0.11 m of panda_joint1's axis, so
# turning that joint turns the view while the arm stays inside the base's footprint; the robot looks
# around, and drives through doorways, without touching a wall.
LOOK_POSE = [0.0, -0.26, 0.0, -0.2, 0.0, 1.2, 0.785]
# panda_joint1 positions of a look-around [rad]: with the D435's 87 deg, five views cover the circle.
LOOK_TURNS_RAD = [2.8, 1.4, 0.0, -1.4, -2.8]
# panda_joint1's limit, less a margin [rad].
JOINT1_LIMIT_RAD = 2.85
# A waypoint counts as passed this close [m] (the base passes intermediate ones within 0.15 m).
WAYPOINT_PASSED_M = 0.3
# A frontier goal is explored once no frontier cell lies within this of it [m].
GOAL_EXPLORED_M = 0.5
# No goal lies this near one the base failed to reach, or reached and saw nothing new from [m].
FAILED_GOAL_M = 0.5
# Explore's goals keep this far from every obstacle: the base's half diagonal (0.505 m) and a margin,
# so that it stands there whatever its heading. The planner keeps the base's centre half its width
# from obstacles, which lets it through doorways but not round a door jamb's corner at any heading.
GOAL_CLEARANCE_M = 0.55
# Closer to an obstacle than this (the base's half diagonal and a margin), the base is in a tight
# spot: the planner keeps it to the middle and has it cross straight (see PathPlanner's tight_m).
TIGHT_M = 0.55
# Replans of one drive because a newer map blocked the path, at most: each scan of a new room can
# show furniture on the path, but a drive whose every scan blocks it is going nowhere.
MAX_MAP_REPLANS = 20

_RESOLUTION = Param("resolution_m", float, "the grid's cell size [m]", default=0.05, minimum=0.01)
_SEMSEG = (
    Param(
        "miss_rate", float, "SemSeg: the share of segments not reported", default=0.0, minimum=0, maximum=1
    ),
    Param(
        "label_noise", float, "SemSeg: the share named as another class", default=0.0, minimum=0, maximum=1
    ),
    Param("min_pixels", int, "SemSeg: smaller segments are not reported", default=50, minimum=1),
    Param("seed", int, "SemSeg: seeds the misses and the noise", default=0),
    Param(
        "max_depth_m",
        float,
        "SemSeg: surfaces farther than this are not detected [m]",
        default=6.0,
        minimum=0.2,
    ),
    Param(
        "merge_margin_m",
        float,
        "carriers of one model whose boxes come this close are one carrier [m]",
        default=0.02,
        minimum=0.0,
    ),
)
_GRID = Key(
    "grid", "readwrite", "the occupancy grid (OccupancyGrid), replaced at every update", default="{grid}"
)
_GRID_IN = Key("grid", "read", "the occupancy grid (OccupancyGrid)", default="{grid}")
_SCENE_MAP = Key("scene_map", "readwrite", "the scene map M_S (OccupancyGrid)", default="{scene_map}")
_CARRIERS = Key("carriers", "readwrite", "the carrier list (CarrierMap)", default="{carrier_map}")
_ITEMS = Key("items", "readwrite", "the item sightings (ItemMap)", default="{items_seen}")


# -- the shared parts --------------------------------------------------------------------------


def updated_maps(
    grid: OccupancyGrid | None,
    scene_map: OccupancyGrid | None,
    scan: LidarScan | None,
    resolution_m: float,
    points: Any = None,
    origin: Any = None,
    footprint: tuple[Any, Any] | None = None,
) -> tuple[OccupancyGrid, OccupancyGrid, str]:
    """LidarToMap and UpdateSceneMap: a new grid with the scan (and points) traced in, the new M_S.

    With ``footprint``, the base's ((x, y, yaw), (length, width)), the floor under the base is
    observed free too (:meth:`~godhs_bt.mapping.grid.OccupancyGrid.clear_footprint`).

    Returns:
        (the grid, the scene map, what the update did, for a feedback message).
    """
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.scene_map import update_scene_map

    new = grid.copy() if grid is not None else OccupancyGrid(resolution_m)
    done = []
    if scan is not None:
        report = new.integrate(scan)
        done.append(f"{report.rays - report.dropped} of {report.rays} rays")
    if points is not None and len(points):
        report = new.integrate_points(points, origin)
        done.append(f"{report.obstacles} camera points as obstacles")
    if footprint is not None:
        new.clear_footprint(*footprint)
    merged = update_scene_map(scene_map, new)
    return new, merged, ", ".join(done) or "nothing to add"


def camera_points(images: CameraImages, camera: Any, stride: int, max_depth_m: float) -> Any:
    """The capture's points for the grid, less those on the robot itself (a real robot filters
    them with its own model; here the camera's segmentation names them ``darko``)."""
    import numpy as np

    cloud = images.point_cloud(stride=stride, max_depth_m=max_depth_m)
    if isinstance(camera, Camera) and len(cloud.labels):
        own = [label for label in np.unique(cloud.labels).tolist() if camera.label_of(int(label)) == "darko"]
        if own:
            return cloud.points[~np.isin(cloud.labels, own)]
    return cloud.points


class Perception:
    """SemSeg on captures, folded into the carrier list and the item sightings.

    Args:
        camera: the world's camera (its ``class_of`` is SemSeg's only view of the ground truth).
        params: the behaviour's parameters (the SemSeg settings of ``_SEMSEG``).
        carriers: the carrier list to extend (None: a new one).
        items: the item sightings to extend (None: new ones).
    """

    def __init__(
        self, camera: Camera, params: Any, carriers: CarrierMap | None, items: ItemMap | None
    ) -> None:
        from godhs_bt.mapping.instances import CarrierMap, ItemMap
        from godhs_bt.mapping.perception import SemSeg, SemSegConfig

        config = SemSegConfig(
            miss_rate=params.miss_rate,
            label_noise=params.label_noise,
            min_pixels=params.min_pixels,
            seed=params.seed,
        )
        self.semseg: SemSeg = SemSeg(camera.class_of, config)
        self.max_depth_m = float(params.max_depth_m)
        # The detector's carrier classes: the catalogue's and the scene's own.
        models = camera.carrier_classes()
        self.carriers = (
            carriers
            if carriers is not None
            else CarrierMap(merge_margin_m=params.merge_margin_m, models=models)
        )
        self.items = items if items is not None else ItemMap(carrier_models=models)

    def see(self, images: CameraImages) -> str:
        """Detect in one capture and fold the detections in; returns what it saw."""
        detections = self.semseg.detect(images, max_depth_m=self.max_depth_m)
        before = len(self.carriers.instances)
        self.carriers.update(detections)
        new_items = self.items.update(detections)
        found = len(self.carriers.instances) - before
        return (
            f"{len(detections)} detections, {found} new carrier(s), {new_items} new item(s); "
            f"{len(self.carriers.instances)} carriers so far"
        )


def carrier_records(carriers: CarrierMap) -> list[dict[str, Any]]:
    """The carrier list as plain data: ID, model, room, centre and box size [m], footprint [m]."""
    return [
        {
            "id": c.id,
            "model": c.label,
            "room": c.room,
            "xy": [round(float(c.center[0]), 3), round(float(c.center[1]), 3)],
            "size_m": [round(float(v), 3) for v in (c.box_max - c.box_min)],
            "footprint": [[round(float(x), 3), round(float(y), 3)] for x, y in c.footprint()],
        }
        for c in carriers.instances.values()
    ]


def look_joints(look_pose: list[float], joint1: float) -> list[float]:
    """The arm's look pose with panda_joint1 at ``joint1`` (within its limit) [rad]."""
    pose = [float(v) for v in look_pose]
    pose[0] = max(-JOINT1_LIMIT_RAD, min(JOINT1_LIMIT_RAD, joint1))
    return pose


def joint1_towards(base_pose: tuple[float, float, float], x: float, y: float) -> float:
    """panda_joint1 in the look pose for the camera to look at (x, y) from ``base_pose`` [rad]:
    it looks along yaw + pi + panda_joint1 (the arm is mounted facing backwards)."""
    bx, by, yaw = base_pose
    return (math.atan2(y - by, x - bx) - yaw) % math.tau - math.pi


def room_id(label: int) -> str:
    """The ID of the room with segmentation label ``label``."""
    return f"room_{label}"


def base_planner(
    grid: OccupancyGrid, base: Base, goal_yaw: float | None, goal_tolerance_m: float = 1.0
) -> PathPlanner:
    """The planner for a drive of ``base`` on ``grid``: with the base's rectangle at its heading
    when it keeps its heading (``goal_yaw`` None), so that its corners clear every door jamb; with
    the disc of half its width when it turns on the way (see :class:`~godhs_bt.mapping.paths.PathPlanner`)."""
    from godhs_bt.mapping.paths import PathPlanner

    heading = base.base_pose()[2] if goal_yaw is None else None
    return PathPlanner(grid, goal_tolerance_m=goal_tolerance_m, tight_m=TIGHT_M, heading_rad=heading)


def _clear_point(grid: OccupancyGrid, path: Path, clearance_m: float) -> tuple[float, float] | None:
    """The last cell of ``path`` at least ``clearance_m`` from every obstacle, when its goal is nearer
    one; None when the goal is clear enough (or no cell of the path is)."""
    import numpy as np
    from scipy import ndimage

    occupied = grid.obstacles()
    if not occupied.any():
        return None
    clearance = np.asarray(ndimage.distance_transform_edt(~occupied)) * grid.resolution_m
    cells = path.cells
    clear = clearance[cells[:, 0], cells[:, 1]] >= clearance_m
    if clear[-1] or not clear.any():
        return None
    last = int(np.flatnonzero(clear)[-1])
    return grid.centre_of(int(cells[last, 0]), int(cells[last, 1]))


def _goal(value: Any) -> tuple[float, float, float | None]:
    if (
        isinstance(value, (list, tuple))
        and len(value) in (2, 3)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    ):
        return float(value[0]), float(value[1]), (float(value[2]) if len(value) == 3 else None)
    raise ParameterError(f"NavigateTo goal must be [x, y] or [x, y, yaw] (m, m, rad), got {value!r}")


class Route:
    """A goal driven to on the robot's map: plan, drive through the waypoints, replan when needed.

    The path is planned on the grid (:class:`~godhs_bt.mapping.paths.PathPlanner`) and handed to
    the base as one motion through its waypoints; the motion is followed with
    :func:`~godhs_bt.behaviours.motion.follow`, as MoveBase follows its own. It is replanned from
    where the base stands when the base is blocked (on a map newer than the path: on the same map
    the same path would come back) or when a newer map no longer keeps the rest of the path clear
    (:meth:`~godhs_bt.mapping.paths.PathPlanner.is_clear`).

    Args:
        base: the world's base.
        goal: (x, y, yaw); yaw None keeps the base's heading (the omnidirectional base need not turn,
            and with its sides along the walls it fits wherever the planner lets its centre go).
        max_replans: replans after a blocked or refused motion allowed before the route fails (those
            for a newer map are bounded by MAX_MAP_REPLANS).
        goal_tolerance_m: how far a goal in an obstacle or unknown space may move to free space [m].
        goal_clearance_m: stop short of the goal, at the last point of the path this far from every
            obstacle, when the goal is nearer one (0: drive to the goal).
    """

    def __init__(
        self,
        base: Base,
        goal: tuple[float, float, float | None],
        max_replans: int,
        goal_tolerance_m: float,
        goal_clearance_m: float = 0.0,
    ) -> None:
        self.base = base
        self.goal = goal
        self.max_replans = max_replans
        self.goal_tolerance_m = goal_tolerance_m
        self.goal_clearance_m = goal_clearance_m
        self.replans = 0
        self.map_replans = 0
        self.grid: OccupancyGrid | None = None
        self.planned_on: OccupancyGrid | None = None
        self.path: Path | None = None
        self.motion: Motion | None = None
        self.next_waypoint = 1

    def start(self, grid: OccupancyGrid) -> None:
        """Plan on ``grid`` from where the base stands and start driving.

        Raises:
            PathError: no path (the message names the point and what is there).
        """
        x, y, yaw = self.base.base_pose()
        planner = self._planner(grid)
        path = planner.plan((x, y), self.goal[:2])
        if self.goal_clearance_m > 0:
            short = _clear_point(grid, path, self.goal_clearance_m)
            if short is not None:
                path = planner.plan((x, y), short)
        self.grid = self.planned_on = grid
        self.path, self.next_waypoint = path, 1
        heading = self.goal[2] if self.goal[2] is not None else yaw
        gx, gy = path.goal_m
        self.motion = self.base.move_base((gx, gy, heading), list(path.waypoints_m[1:-1]))

    def update(self, grid: OccupancyGrid) -> tuple[Status, str]:
        """Follow the motion; replan as the class docstring says. Returns the status and feedback."""
        assert self.path is not None and self.motion is not None
        x, y, _ = self.base.base_pose()
        waypoints = self.path.waypoints_m
        while (
            self.next_waypoint < len(waypoints) - 1
            and math.dist((x, y), waypoints[self.next_waypoint]) < WAYPOINT_PASSED_M
        ):
            self.next_waypoint += 1
        if grid is not self.grid:
            rest = self._rest((x, y))
            self.grid = grid
            if not self._planner(grid).is_clear(rest):
                return self._replan(
                    grid, "the map changed and the path ahead is no longer clear", map_changed=True
                )
        status, message = follow(self.motion)
        if status == Status.FAILURE:
            return self._replan(grid, message)
        if status == Status.RUNNING:
            message = f"waypoint {self.next_waypoint} of {len(waypoints) - 1}: {message}"
        return status, message

    def _planner(self, grid: OccupancyGrid) -> PathPlanner:
        return base_planner(grid, self.base, self.goal[2], goal_tolerance_m=self.goal_tolerance_m)

    def stop(self) -> None:
        """Stop the base if the route's motion still runs."""
        if self.motion is not None and not self.motion.state.done:
            self.base.stop_base()

    def _rest(self, here: tuple[float, float]) -> Path:
        import dataclasses

        assert self.path is not None
        # From the waypoint last passed, which was clear when planned: the base itself may stand in
        # the band the planner keeps clear (it stopped near a wall, or a scan found one near it).
        points = self.path.waypoints_m[self.next_waypoint - 1 :]
        return dataclasses.replace(self.path, waypoints_m=points)

    def _replan(self, grid: OccupancyGrid, why: str, map_changed: bool = False) -> tuple[Status, str]:
        from godhs_bt.mapping.paths import PathError

        self.stop()
        if map_changed:
            if self.map_replans >= MAX_MAP_REPLANS:
                return Status.FAILURE, f"{why}; gave up after {self.map_replans} replans for newer maps"
            self.map_replans += 1
        elif self.replans >= self.max_replans:
            return Status.FAILURE, f"{why}; gave up after {self.replans} replan(s)"
        elif grid is self.planned_on:
            # Blocked on the map the path was planned on: the planner would give the same path.
            return (
                Status.FAILURE,
                f"{why}; the map has not changed since the path was planned, so no other way is known",
            )
        else:
            self.replans += 1
        try:
            self.start(grid)
        except PathError as exc:
            return Status.FAILURE, f"{why}; replanning failed: {exc}"
        return Status.RUNNING, f"replanned ({why})"


# -- the behaviours ----------------------------------------------------------------------------


class UpdateMap(Behaviour):
    """LidarToMap and UpdateSceneMap: the scan into the occupancy grid, the grid into M_S; SUCCESS at once.

    With ``fuse_cloud``, the capture's depth points (``cloud`` and the camera pose of ``images``)
    are fused too, as obstacles where they lie between the floor and the robot's height: the
    planar LiDAR misses beds and coffee tables. FAILURE with the reason when the blackboard has no
    scan (nor, with ``fuse_cloud``, a cloud).
    """

    type_id = "UpdateMap"
    params = (
        Param("fuse_cloud", bool, "also fuse the point cloud of the last capture", default=False),
        _RESOLUTION,
    )
    keys = (
        Key("scan", "read", "the LiDAR scan (LidarScan)", default="{scan}"),
        Key("cloud", "read", "the point cloud (PointCloud), with fuse_cloud", default="{cloud}"),
        Key("images", "read", "the capture the cloud is from (its camera pose)", default="{images}"),
        _GRID,
        _SCENE_MAP,
    )

    def update(self) -> Status:
        scan = self.read("scan", None)
        points = origin = None
        if self.p.fuse_cloud:
            cloud, images = self.read("cloud", None), self.read("images", None)
            if cloud is None:
                self.feedback_message = (
                    f"no point cloud at {self.key_name('cloud')} to fuse (take a Capture first)"
                )
                return Status.FAILURE
            points = cloud.points
            if images is not None:
                origin = images.world_from_optical[:3, 3]
                points = camera_points(images, self.world, 1, images.far_m)
        if scan is None and points is None:
            self.feedback_message = f"no LiDAR scan at {self.key_name('scan')} (take a Scan first)"
            return Status.FAILURE
        grid, scene_map, done = updated_maps(
            self.read("grid", None), self.read("scene_map", None), scan, self.p.resolution_m, points, origin
        )
        self.write("grid", grid)
        self.write("scene_map", scene_map)
        (x0, x1), (y0, y1) = grid.bounds_m
        self.feedback_message = f"{done}; map x {x0:.1f} .. {x1:.1f}, y {y0:.1f} .. {y1:.1f} m"
        return Status.SUCCESS


class DetectCarriers(Behaviour):
    """SemSeg on the last capture, into the carrier list and the item sightings; SUCCESS at once.

    Carriers are told apart by where they stand, not by the world's IDs (see
    :class:`~godhs_bt.mapping.instances.CarrierMap`); SemSeg can be made fallible (``miss_rate``,
    ``label_noise``, ``min_pixels``, ``seed``). FAILURE with the reason when there is no capture.
    """

    type_id = "DetectCarriers"
    params = _SEMSEG
    keys = (Key("images", "read", "the capture (CameraImages)", default="{images}"), _CARRIERS, _ITEMS)
    requires = (Camera,)

    def initialise(self) -> None:
        if getattr(self, "perception", None) is None:
            # One SemSeg for the episode: its seeded draws go on from capture to capture.
            self.perception = Perception(
                self.capability(Camera), self.p, self.read("carriers", None), self.read("items", None)
            )

    def update(self) -> Status:
        images = self.read("images", None)
        if images is None:
            self.feedback_message = f"no capture at {self.key_name('images')} (take a Capture first)"
            return Status.FAILURE
        self.feedback_message = self.perception.see(images)
        self.write("carriers", self.perception.carriers)
        self.write("items", self.perception.items)
        return Status.SUCCESS


class SegmentRooms(Behaviour):
    """Cut the grid's free space into rooms, and give each carrier and item its room; SUCCESS at once.

    The rooms R of Algorithm 1 come from the robot's own map (:func:`~godhs_bt.mapping.rooms.segment_rooms`),
    the detected carriers' footprints taken as obstacles (the LiDAR passes over beds and bathtubs);
    a room's ID is ``room_<label>``. A carrier's centre lies in its own footprint, an obstacle, so it
    gets the room whose floor lies nearest, within ``carrier_room_m``. FAILURE with the reason when
    there is no grid or it holds no room.
    """

    type_id = "SegmentRooms"
    params = (
        Param(
            "max_door_width_m",
            float,
            "the widest gap in a wall that is a doorway [m]",
            default=2.5,
            minimum=0.1,
        ),
        Param(
            "min_room_area_m2", float, "a smaller part is no room of its own [m²]", default=2.0, minimum=0.1
        ),
        Param(
            "carrier_room_m",
            float,
            "a carrier's centre lies at most this far from its room's floor [m]",
            default=1.0,
            minimum=0.0,
        ),
    )
    keys = (
        _GRID_IN,
        Key("rooms", "write", "the rooms (RoomSegmentation)", default="{rooms}"),
        Key("room_ids", "write", "the rooms' IDs, largest room first", default="{room_ids}", log=True),
        _CARRIERS,
        _ITEMS,
    )

    def update(self) -> Status:
        from godhs_bt.mapping.rooms import segment_rooms

        grid = self.read("grid", None)
        if grid is None:
            self.feedback_message = (
                f"no occupancy grid at {self.key_name('grid')} (explore or UpdateMap first)"
            )
            return Status.FAILURE
        carriers, items = self.read("carriers", None), self.read("items", None)
        rooms = segment_rooms(
            grid,
            max_door_width_m=self.p.max_door_width_m,
            min_room_area_m2=self.p.min_room_area_m2,
            furniture_m=[c.footprint() for c in carriers.instances.values()] if carriers is not None else (),
        )
        if not rooms.rooms:
            self.feedback_message = "the map holds no room: no free area is enclosed (explore first)"
            return Status.FAILURE
        self.write("rooms", rooms)
        self.write("room_ids", [room_id(r.label) for r in rooms.rooms])

        def room_of(x: float, y: float) -> str | None:
            region = rooms.nearest_room(x, y, self.p.carrier_room_m)
            return room_id(region.label) if region is not None else None

        if carriers is not None:
            carriers.assign_rooms(room_of)
            self.write("carriers", carriers)
        if items is not None:
            items.assign_rooms(room_of)
            self.write("items", items)
        self.events.emit("map", node=self.name, rooms=_room_records(rooms))
        shown = ", ".join(f"{room_id(r.label)} {r.area_m2:.0f} m²" for r in rooms.rooms[:8])
        self.feedback_message = f"{len(rooms.rooms)} rooms: {shown}" + (
            ", ..." if len(rooms.rooms) > 8 else ""
        )
        return Status.SUCCESS


def _room_records(rooms: RoomSegmentation) -> list[dict[str, Any]]:
    return [
        {
            "id": room_id(r.label),
            "area_m2": round(r.area_m2, 2),
            "centroid": [round(r.centroid_m[0], 3), round(r.centroid_m[1], 3)],
            "polygon": [[round(x, 3), round(y, 3)] for x, y in r.polygon_m],
        }
        for r in rooms.rooms
    ]


def _room_objects(
    rooms: RoomSegmentation, carriers: CarrierMap | None, items: ItemMap | None
) -> dict[str, list[str]]:
    objects: dict[str, list[str]] = {room_id(r.label): [] for r in rooms.rooms}
    for room, labels in objects.items():
        if carriers is not None:
            labels += [c.label for c in carriers.in_room(room)]
        if items is not None:
            labels += [s.label for s in items.in_room(room)]
    return objects


# A corridor by its shape: at least this many times longer than wide, and no wider than this [m],
# opening into this many rooms or more.
CORRIDOR = "corridor"
CORRIDOR_ELONGATION = 3.0
CORRIDOR_MAX_WIDTH_M = 2.2
CORRIDOR_MIN_NEIGHBOURS = 3
# A corridor by its place: opening into this many rooms or more, with at most one carrier per this
# many square metres (a passage is kept clear; a living room that many rooms open into is furnished).
HUB_MIN_NEIGHBOURS = 4
HUB_M2_PER_CARRIER = 8.0


def _neighbours(rooms: RoomSegmentation, room: Any) -> int:
    """How many rooms a room touches cell to cell: through a doorway (walls lie between rooms)."""
    import numpy as np
    from scipy import ndimage

    near = ndimage.binary_dilation(rooms.labels == room.label)
    return len(set(np.unique(rooms.labels[near]).tolist()) - {0, room.label})


def _corridor_shaped(rooms: RoomSegmentation, room: Any) -> bool:
    """Whether a room is a corridor by its shape: long and narrow (along its cells' principal
    axis), with doorways into ``CORRIDOR_MIN_NEIGHBOURS`` rooms or more (a narrow laundry room
    has one)."""
    import numpy as np

    resolution_m = rooms.grid.resolution_m
    cells = room.cells.astype(float) * resolution_m
    if len(cells) < 3:
        return False
    centred = cells - cells.mean(axis=0)
    _, vectors = np.linalg.eigh(np.cov(centred.T))
    along = centred @ vectors[:, -1]
    length = float(along.max() - along.min()) + resolution_m
    width = room.area_m2 / length
    if length < CORRIDOR_ELONGATION * width or width > CORRIDOR_MAX_WIDTH_M:
        return False
    return _neighbours(rooms, room) >= CORRIDOR_MIN_NEIGHBOURS


def _hub(rooms: RoomSegmentation, room: Any, carriers: int) -> bool:
    """Whether a room is a corridor by its place: the room most others open into, kept clear
    (``HUB_MIN_NEIGHBOURS`` rooms or more, at most one carrier per ``HUB_M2_PER_CARRIER``)."""
    return carriers * HUB_M2_PER_CARRIER <= room.area_m2 and _neighbours(rooms, room) >= HUB_MIN_NEIGHBOURS


class InferRoomTypes(Behaviour):
    """InferRoom for every segmented room: the room's type from the carriers and items seen in it.

    One ``infer_room`` query per room (the labels seen in it as ``objects``, ``candidates`` the
    room types), asked together on the reasoning layer's worker threads: RUNNING until all are
    answered, then SUCCESS with room ID -> type written. A room where nothing was detected is not
    asked about (a model would only guess): its type is the explicit ``unknown``. A room shaped
    like a corridor (at least ``CORRIDOR_ELONGATION`` times longer than wide, no wider than
    ``CORRIDOR_MAX_WIDTH_M``, opening into ``CORRIDOR_MIN_NEIGHBOURS`` rooms or more), or placed
    like one (opening into ``HUB_MIN_NEIGHBOURS`` rooms or more and holding at most one carrier per
    ``HUB_M2_PER_CARRIER`` m²), is a corridor by that rule, when ``corridor`` is a candidate, and
    not asked about: the objects in a corridor (a shelf, a coat rack) say little, and a model told
    only them names the room they suggest, but a corridor is what its shape and place make it.
    FAILURE with the reason when a query fails or no answer came within ``timeout_s``; a model that
    cannot be reached gives each room the first candidate (the pipeline's fallback), logged as an
    error.
    """

    type_id = "InferRoomTypes"
    params = (
        Param(
            "candidates",
            list,
            "the room types to choose from ([]: every room type of the catalogue)",
            default=[],
        ),
        Param("timeout_s", float, "wall-clock time to wait for all answers [s]", default=120.0, minimum=0.0),
    )
    keys = (
        Key("rooms", "read", "the rooms (RoomSegmentation)", default="{rooms}"),
        Key("carriers", "read", "the carrier list (CarrierMap), rooms assigned", default="{carrier_map}"),
        Key("items", "read", "the item sightings (ItemMap), rooms assigned", default="{items_seen}"),
        Key("room_types", "write", "room ID -> its inferred type", default="{room_types}", log=True),
        Key("room_objects", "write", "room ID -> the labels seen in it", default="{room_objects}", log=True),
    )

    UNKNOWN = "unknown"

    def initialise(self) -> None:
        from godhs_bt.reasoning.pipeline import ask
        from godhs_bt.reasoning.query import Query

        self._futures: dict[str, concurrent.futures.Future[Any]] = {}
        self._started = time.monotonic()
        rooms = self.read("rooms", None)
        self._objects = (
            _room_objects(rooms, self.read("carriers", None), self.read("items", None))
            if rooms is not None
            else None
        )
        backend = self.services.llm
        if self._objects is None or backend is None:
            return
        candidates = tuple(str(c) for c in self.p.candidates)
        if not candidates:
            from godhs_bt.catalogue import ROOM_TYPES

            candidates = ROOM_TYPES
        self._model = f"{getattr(backend, 'name', '?')}:{getattr(backend, 'model', '?')}"
        carriers: CarrierMap | None = self.read("carriers", None)

        def passage(region: Any) -> bool:
            held = len(carriers.in_room(room_id(region.label))) if carriers is not None else 0
            return _corridor_shaped(rooms, region) or _hub(rooms, region, held)

        self._shaped = (
            {room_id(r.label): CORRIDOR for r in rooms.rooms if passage(r)}
            if rooms is not None and CORRIDOR in candidates
            else {}
        )
        for room, labels in self._objects.items():
            if not labels or room in self._shaped:
                continue
            query = Query("infer_room", candidates, objects=tuple(labels))
            future = _POOL.submit(
                ask, query, backend, prompts=self.services.prompts, cache=self.services.cache
            )
            self._futures[room] = future
            self.services.pending_queries.add(future)

    def update(self) -> Status:
        from godhs_bt.reasoning.query import ModelUnreachable

        if self._objects is None:
            self.feedback_message = f"no rooms at {self.key_name('rooms')} (SegmentRooms first)"
            return Status.FAILURE
        if self.services.llm is None:
            self.feedback_message = (
                "InferRoomTypes needs a language model: run the tree with one (services.llm)"
            )
            return Status.FAILURE
        pending = [room for room, future in self._futures.items() if not future.done()]
        waited = time.monotonic() - self._started
        if pending:
            if waited > self.p.timeout_s:
                self.feedback_message = (
                    f"no answer from {self._model} for {', '.join(pending)} within {self.p.timeout_s:g} s"
                )
                self.events.emit("error", node=self.name, message=self.feedback_message)
                return Status.FAILURE
            self.feedback_message = (
                f"asking {self._model} about {len(pending)} of {len(self._futures)} rooms ({waited:.1f} s)"
            )
            return Status.RUNNING
        types: dict[str, str] = {}
        for room in self._objects:
            future = self._futures.get(room)
            if future is None:
                types[room] = self._shaped.get(room, self.UNKNOWN)
                continue
            try:
                answer = future.result()
            except ModelUnreachable as exc:
                self.events.emit("error", node=self.name, message=str(exc))
                types[room] = str(self.p.candidates[0]) if self.p.candidates else self.UNKNOWN
                continue
            except Exception as exc:  # the pipeline never raises for a bad reply; this is a real failure
                self.feedback_message = f"infer_room for {room} failed: {type(exc).__name__}: {exc}"
                self.events.emit("error", node=self.name, message=self.feedback_message)
                return Status.FAILURE
            emit_answer(self.events, self.name, "infer_room", waited, answer, room=room)
            types[room] = answer.answer[0] if answer.answer else self.UNKNOWN
        self.write("room_objects", self._objects)
        self.write("room_types", types)
        self.events.emit("map", node=self.name, room_types=types)
        self.feedback_message = ", ".join(f"{room} {kind}" for room, kind in types.items())
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        for future in getattr(self, "_futures", {}).values():
            self.services.pending_queries.discard(future)
            if new_status == Status.INVALID:
                future.cancel()


class ListCarriers(Behaviour):
    """The carrier list as plain data (ID, model, room, centre, size, footprint): SUCCESS at once.

    The search ranks these carriers (Algorithm 1, line 12); the list is written and logged, so a
    person reads in the episode log what the robot found. FAILURE when there is no carrier list.
    """

    type_id = "ListCarriers"
    keys = (
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key(
            "carrier_list",
            "write",
            "the carriers: [{id, model, room, xy, size_m, footprint}]",
            default="{carrier_list}",
            log=True,
        ),
    )

    def update(self) -> Status:
        carriers = self.read("carriers", None)
        if carriers is None:
            self.feedback_message = (
                f"no carrier list at {self.key_name('carriers')} (DetectCarriers or Explore first)"
            )
            return Status.FAILURE
        records = carrier_records(carriers)
        self.write("carrier_list", records)
        self.events.emit("map", node=self.name, carriers=records)
        shown = ", ".join(f"{r['id']} ({r['room'] or 'no room'})" for r in records[:6])
        self.feedback_message = f"{len(records)} carriers: {shown}" + (", ..." if len(records) > 6 else "")
        return Status.SUCCESS


class NavigateTo(Behaviour):
    """Drive the base to a goal on the robot's map: RUNNING while it drives, SUCCESS on arrival.

    The path is planned on the occupancy grid and driven waypoint by waypoint through the Base
    capability; it is replanned (at most ``max_replans`` times) when the base is blocked or the
    map changes so that the rest of the path is no longer clear. A goal in an obstacle or in
    unknown space goes to the nearest reachable cell within ``goal_tolerance_m``; beyond it, and
    when no path leads there, FAILURE names the goal and what is there. Interrupted, it stops the base.
    """

    type_id = "NavigateTo"
    params = (
        Param("goal", list, "where to go: [x, y] (m), or [x, y, yaw] (m, m, rad) to arrive facing yaw"),
        Param("max_replans", int, "replans allowed before giving up", default=5, minimum=0),
        Param(
            "goal_tolerance_m",
            float,
            "how far a blocked goal may move to free space [m]",
            default=1.0,
            minimum=0.0,
        ),
    )
    keys = (
        _GRID_IN,
        Key("pose", "write", "the base pose [x, y, yaw] on arrival", default="{base_pose}", log=True),
        Key("path", "write", "the waypoints planned [[x, y], ...]", default="{path}", log=True),
    )
    requires = (Base,)

    def initialise(self) -> None:
        self.route: Route | None = None

    def update(self) -> Status:
        grid = self.read("grid", None)
        if grid is None:
            self.feedback_message = (
                f"no occupancy grid at {self.key_name('grid')} to plan on (UpdateMap first)"
            )
            return Status.FAILURE
        if self.route is None:
            from godhs_bt.mapping.paths import PathError

            self.route = Route(
                self.capability(Base), _goal(self.p.goal), self.p.max_replans, self.p.goal_tolerance_m
            )
            try:
                self.route.start(grid)
            except PathError as exc:
                self.feedback_message = f"no path: {exc}"
                return Status.FAILURE
            self._write_path()
        replans = self.route.replans + self.route.map_replans
        status, message = self.route.update(grid)
        if self.route.replans + self.route.map_replans != replans:
            self._write_path()
        if status == Status.SUCCESS:
            pose = list(self.capability(Base).base_pose())
            self.write("pose", pose)
            message = f"at ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})"
            if self.route.replans + self.route.map_replans:
                message += f" after {self.route.replans + self.route.map_replans} replan(s)"
        self.feedback_message = message
        return status

    def _write_path(self) -> None:
        assert self.route is not None and self.route.path is not None
        self.write("path", [[round(x, 3), round(y, 3)] for x, y in self.route.path.waypoints_m])

    def terminate(self, new_status: Status) -> None:
        route = getattr(self, "route", None)
        if new_status == Status.INVALID and route is not None:
            route.stop()


class Explore(Behaviour):
    """Nearest-frontier exploration of an unknown home (Algorithm 1, lines 2-8): RUNNING while it works.

    Tick by tick, one step at most per tick: scan and update the grid and the scene map M_S; look
    around where the robot has not looked yet (the wrist camera turned through ``look_turns_rad``
    of panda_joint1 in ``look_pose``, a capture at each, SemSeg into the carrier list and the depth
    points into the grid); rank the frontiers by path cost and drive to the nearest (a Route: replanned
    when blocked or when a scan shows the path blocked), scanning every ``scan_every`` ticks and
    capturing every ``capture_every`` ticks on the way, the camera turned to where the base drives.
    A frontier explored meanwhile (no frontier cell left near its goal) ends that drive early.
    When no frontier is left, the floor no look-around had in sight within ``look_range_m``
    (:mod:`~godhs_bt.mapping.lookouts`: a room the LiDAR mapped through its doorway, never
    entered) is visited, nearest part first, and looked around from, so that the camera names
    its carriers.

    SUCCESS when no reachable frontier nor unlooked floor is left, or when the map covers
    ``coverage_target`` of ``free_area_m2`` (when given); then the carriers seen only in parts
    that the finished map does not tell apart are joined
    (:meth:`~godhs_bt.mapping.instances.CarrierMap.join_unseparated`).
    FAILURE with the reason after ``max_goals`` goals (frontiers and lookouts), or when the base
    cannot plan from where it stands. Interrupted, it stops the base and the arm. The grid, the
    robot's path and the carriers are logged once, in a ``map`` event, when it ends.
    """

    type_id = "Explore"
    params = (
        Param("max_goals", int, "frontiers to drive to at most", default=120, minimum=1),
        Param(
            "coverage_target",
            float,
            "stop once the map covers this share of free_area_m2",
            default=1.0,
            minimum=0.0,
            maximum=1.0,
        ),
        Param(
            "free_area_m2",
            float,
            "the home's free floor [m²] (0: not known; explore every frontier)",
            default=0.0,
            minimum=0.0,
        ),
        Param("scan_every", int, "ticks between two scans while the base drives", default=5, minimum=1),
        Param(
            "capture_every",
            int,
            "ticks between two captures while the base drives (0: none)",
            default=10,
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
            default=1.5,
            minimum=0.0,
        ),
        Param(
            "look_range_m",
            float,
            "a look-around has the floor this far in sight; farther floor is visited (0: not)",
            default=3.5,
            minimum=0.0,
        ),
        Param(
            "min_unlooked_m2",
            float,
            "smaller parts of the floor out of every look-around's sight are left [m²]",
            default=1.0,
            minimum=0.0,
        ),
        Param("fuse_camera", bool, "fuse the captures' depth points into the grid", default=True),
        Param("cloud_stride", int, "camera points from every stride-th pixel", default=4, minimum=1),
        Param("min_frontier_m", float, "smaller frontiers are ignored [m]", default=0.5, minimum=0.0),
        Param(
            "view_range_m",
            float,
            "a goal where the base cannot stand in a frontier may be this far from it [m]",
            default=1.5,
            minimum=0.0,
        ),
        Param(
            "max_replans", int, "replans of one drive before the frontier is given up", default=3, minimum=0
        ),
        _RESOLUTION,
        *_SEMSEG,
    )
    keys = (
        _GRID,
        _SCENE_MAP,
        _CARRIERS,
        _ITEMS,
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

    # -- life cycle ----------------------------------------------------------------------------

    def initialise(self) -> None:
        self.phase = "arm"
        self.ticks = 0
        self.goals = 0
        self.failed_goals: list[tuple[float, float]] = []
        self.looks: list[tuple[float, float]] = []
        self.turns: list[float] = [float(t) for t in self.p.look_turns_rad]
        self.look_index = 0
        self.route: Route | None = None
        self.goal: tuple[float, float] | None = None
        self.target: tuple[float, float] = (0.0, 0.0)
        # The goal is a lookout: look around on arrival, however near an earlier look-around.
        self.lookout = False
        self.lookouts = 0
        self.arm_motion: Motion | None = None
        self.trajectory: list[list[float]] = []
        self.path_m = 0.0
        self.logged = False
        self.joined: list[tuple[str, str]] = []
        self.grid: OccupancyGrid | None = self.read("grid", None)
        self.scene_map: OccupancyGrid | None = self.read("scene_map", None)
        self.perception = Perception(
            self.capability(Camera), self.p, self.read("carriers", None), self.read("items", None)
        )
        from godhs_bt.robots.config import load_robot_config

        self.base_size_m = load_robot_config().base.footprint_m
        self.started_s = self.events.sim_time_s
        self.wall_started = time.monotonic()
        self.timings: dict[str, list[float]] = {"scan_update_ms": [], "capture_ms": [], "plan_ms": []}
        self._track()
        # Straighten up first, not turning: turning the folded arm sweeps its elbow out of the footprint.
        self._look(self.capability(Arm).arm_joints().get("panda_joint1", 0.0))

    def update(self) -> Status:
        self.ticks += 1
        step = getattr(self, f"_{self.phase}")
        status: Status = step()
        self._track()
        return status

    def terminate(self, new_status: Status) -> None:
        if not hasattr(self, "phase"):
            return
        if new_status == Status.INVALID:
            if self.route is not None:
                self.route.stop()
            if self.arm_motion is not None and not self.arm_motion.state.done:
                self.capability(Arm).stop_arm()
        self._log_map()

    # -- the phases: each does one step and returns the status --------------------------------

    def _arm(self) -> Status:
        assert self.arm_motion is not None
        status, message = follow(self.arm_motion)
        if status == Status.RUNNING:
            self.feedback_message = f"arm to the look pose: {message}"
            return Status.RUNNING
        self.phase = "scan"
        if status == Status.FAILURE:
            # Furniture next to the start: the look-arounds further on try again.
            self.feedback_message = f"the arm cannot take the look pose here: {message}"
            self._update_map()
            self.phase = "plan"
            return Status.RUNNING
        return self._scan()

    def _scan(self) -> Status:
        self._update_map()
        x, y, _ = self.capability(Base).base_pose()
        lookout, self.lookout = self.lookout, False
        if lookout or all(math.dist((x, y), p) > self.p.look_spacing_m for p in self.looks):
            self.looks.append((x, y))
            # Sweep from the end of the turns nearest where the camera points now.
            joint1 = self.capability(Arm).arm_joints().get("panda_joint1", 0.0)
            if abs(joint1 - self.turns[-1]) < abs(joint1 - self.turns[0]):
                self.turns.reverse()
            self.look_index = 0
            self.phase = "looking"
            self._look(self.turns[0])
            self.feedback_message = f"looking around at ({x:.1f}, {y:.1f})"
            return Status.RUNNING
        self.phase = "plan"
        self.feedback_message = f"scanned at ({x:.1f}, {y:.1f})"
        return Status.RUNNING

    def _look(self, joint1: float) -> None:
        self.arm_motion = self.capability(Arm).move_arm(look_joints(self.p.look_pose, joint1))

    def _looking(self) -> Status:
        assert self.arm_motion is not None
        status, message = follow(self.arm_motion)
        if status == Status.RUNNING:
            self.feedback_message = (
                f"looking around, view {self.look_index + 1} of {len(self.turns)}: {message}"
            )
            return Status.RUNNING
        if status == Status.FAILURE:
            # A shelf in the arm's way ends this look-around, not the exploration.
            self.feedback_message = f"look-around cut short: {message}"
            self.phase = "plan"
            return Status.RUNNING
        seen = self._capture()
        self.feedback_message = f"view {self.look_index + 1} of {len(self.turns)}: {seen}"
        self.look_index += 1
        if self.look_index < len(self.turns):
            self._look(self.turns[self.look_index])
        else:
            self.phase = "plan"
        return Status.RUNNING

    def _plan(self) -> Status:
        from godhs_bt.mapping.frontiers import coverage, rank_frontiers
        from godhs_bt.mapping.paths import PathError

        assert self.grid is not None
        started = time.perf_counter()
        base = self.capability(Base)
        x, y, _ = base.base_pose()
        if self.p.free_area_m2 > 0:
            covered = coverage(self.grid, self.p.free_area_m2)
            if covered >= self.p.coverage_target:
                return self._done(f"the map covers {covered:.0%} of the {self.p.free_area_m2:g} m² of floor")
        planner = base_planner(self.grid, base, None)
        try:
            ranked = rank_frontiers(
                self.grid,
                (x, y),
                planner,
                self.p.min_frontier_m,
                stand_clearance_m=GOAL_CLEARANCE_M,
                view_range_m=self.p.view_range_m,
                avoid_m=self.failed_goals,
                avoid_radius_m=FAILED_GOAL_M,
            )
        except PathError as exc:
            self.feedback_message = f"cannot plan from where the base stands: {exc}"
            return Status.FAILURE
        self.timings["plan_ms"].append((time.perf_counter() - started) * 1e3)
        if not ranked:
            return self._to_lookout(planner, (x, y))
        if self.goals >= self.p.max_goals:
            self.feedback_message = (
                f"gave up after {self.goals} frontiers (max_goals) with {len(ranked)} reachable one(s) left"
            )
            return Status.FAILURE
        best = ranked[0]
        assert best.goal_m is not None and best.target_m is not None
        error = self._start_drive(best.goal_m, best.target_m, lookout=False)
        if error is not None:
            self.feedback_message = f"frontier {self.goals} unreachable: {error}"
            return Status.RUNNING
        self.feedback_message = (
            f"frontier {self.goals} ({best.size_m:.1f} m) at ({best.goal_m[0]:.1f}, {best.goal_m[1]:.1f}), "
            f"{best.cost_m:.1f} m away; {len(ranked) - 1} more"
        )
        return Status.RUNNING

    def _to_lookout(self, planner: Any, robot_m: tuple[float, float]) -> Status:
        """No frontier is left: drive to the nearest unlooked floor, or end the exploration."""
        from godhs_bt.mapping.lookouts import rank_lookouts

        assert self.grid is not None
        if not self.p.look_range_m > 0.0:
            return self._done("no reachable frontier is left")
        lookouts = rank_lookouts(
            self.grid,
            robot_m,
            self.looks,
            self.p.look_range_m,
            planner,
            self.p.min_unlooked_m2,
            stand_clearance_m=GOAL_CLEARANCE_M,
            avoid_m=self.failed_goals,
            avoid_radius_m=FAILED_GOAL_M,
        )
        if not lookouts:
            return self._done("no reachable frontier nor unlooked floor is left")
        if self.goals >= self.p.max_goals:
            self.feedback_message = (
                f"gave up after {self.goals} goals (max_goals) with {len(lookouts)} unlooked part(s) "
                "of the floor left"
            )
            return Status.FAILURE
        best = lookouts[0]
        self.lookouts += 1
        error = self._start_drive(best.goal_m, best.goal_m, lookout=True)
        if error is not None:
            gx, gy = best.goal_m
            self.feedback_message = f"unlooked floor at ({gx:.1f}, {gy:.1f}) unreachable: {error}"
            return Status.RUNNING
        self.feedback_message = (
            f"no frontier left; {best.area_m2:.1f} m² out of sight, to look around from "
            f"({best.goal_m[0]:.1f}, {best.goal_m[1]:.1f}), {best.cost_m:.1f} m away; "
            f"{len(lookouts) - 1} more"
        )
        return Status.RUNNING

    def _start_drive(
        self, goal_m: tuple[float, float], target_m: tuple[float, float], lookout: bool
    ) -> str | None:
        """Start the route to the next goal (a frontier's, or a lookout's); None, or why no route
        leads there (the goal is then given up)."""
        from godhs_bt.mapping.paths import PathError

        assert self.grid is not None
        self.goals += 1
        self.goal, self.target = goal_m, target_m
        self.route = Route(self.capability(Base), (*goal_m, None), self.p.max_replans, 1.0, GOAL_CLEARANCE_M)
        try:
            self.route.start(self.grid)
        except PathError as exc:
            self.failed_goals.append(goal_m)
            return str(exc)
        self._face_route()
        self.phase = "drive"
        self.lookout = lookout
        return None

    def _drive(self) -> Status:
        assert self.route is not None and self.goal is not None and self.grid is not None
        seen = ""
        if self.ticks % self.p.scan_every == 0:
            self._update_map()
            if not self.lookout and self._explored(self.target):
                self.route.stop()
                self.phase = "scan"
                self.feedback_message = f"frontier {self.goals} explored on the way"
                return Status.RUNNING
        elif self.p.capture_every and self.ticks % self.p.capture_every == 1:
            seen = "; " + self._capture()
        motion = self.route.motion
        if motion is not None and motion.state.done and motion.state is not MotionState.SUCCEEDED:
            # Blocked: a fresh scan first, so that the route replans on a map that shows why.
            self._update_map()
        replans = self.route.replans + self.route.map_replans
        status, message = self.route.update(self.grid)
        if self.route.replans + self.route.map_replans != replans:
            self._face_route()
        if status == Status.FAILURE:
            self.failed_goals.append(self.goal)
            self.phase = "scan"
            self.lookout = False
            self.feedback_message = f"goal {self.goals} given up here: {message}"
            return Status.RUNNING
        if status == Status.SUCCESS:
            self.phase = "scan"
            message = "arrived"
            self._update_map()
            if not self.lookout and not self._explored(self.target):
                # Seen from here and still a frontier: what stays is not seen from anywhere near.
                self.failed_goals += [self.goal, self.target]
        self.feedback_message = f"to frontier {self.goals}: {message}{seen}"
        return Status.RUNNING

    # -- the parts -----------------------------------------------------------------------------

    def _update_map(self) -> None:
        started = time.perf_counter()
        scan = self.capability(Lidar).lidar_scan()
        self.grid, self.scene_map, _ = updated_maps(
            self.grid,
            self.scene_map,
            scan,
            self.p.resolution_m,
            footprint=(self.capability(Base).base_pose(), self.base_size_m),
        )
        self.write("grid", self.grid)
        self.write("scene_map", self.scene_map)
        self.timings["scan_update_ms"].append((time.perf_counter() - started) * 1e3)

    def _capture(self) -> str:
        started = time.perf_counter()
        camera = self.capability(Camera)
        images = camera.capture()
        seen = self.perception.see(images)
        if self.p.fuse_camera and self.grid is not None:
            points = camera_points(images, camera, self.p.cloud_stride, self.p.max_depth_m)
            self.grid, self.scene_map, _ = updated_maps(
                self.grid, self.scene_map, None, self.p.resolution_m, points, images.world_from_optical[:3, 3]
            )
            self.write("grid", self.grid)
            self.write("scene_map", self.scene_map)
        self.write("carriers", self.perception.carriers)
        self.write("items", self.perception.items)
        self.timings["capture_ms"].append((time.perf_counter() - started) * 1e3)
        return seen

    def _face_route(self) -> None:
        """Turn the camera to where the base drives first, so that it sees what lies ahead."""
        assert self.route is not None and self.route.path is not None
        (x0, y0), (x1, y1) = self.route.path.waypoints_m[:2]
        _, _, yaw = self.capability(Base).base_pose()
        self._look(joint1_towards((x0, y0, yaw), x1, y1))

    def _explored(self, goal: tuple[float, float]) -> bool:
        from godhs_bt.mapping.frontiers import frontier_cells

        assert self.grid is not None
        i, j = self.grid.cell_of(*goal)
        reach = math.ceil(GOAL_EXPLORED_M / self.grid.resolution_m)
        window = frontier_cells(self.grid)[
            max(i - reach, 0) : i + reach + 1, max(j - reach, 0) : j + reach + 1
        ]
        return not bool(window.any())

    def _track(self) -> None:
        x, y, _ = self.capability(Base).base_pose()
        if self.trajectory:
            moved = math.dist(self.trajectory[-1], (x, y))
            if moved < 0.1:
                return
            self.path_m += moved
        self.trajectory.append([round(x, 3), round(y, 3)])

    def _done(self, why: str) -> Status:
        assert self.grid is not None
        # On the finished map: a piece seen only in parts, the gap between them never seen, is one.
        self.joined = self.perception.carriers.join_unseparated(self.grid)
        if self.joined:
            self.write("carriers", self.perception.carriers)
        self.write("trajectory", self.trajectory)
        self.write("report", self.report(why))
        self.feedback_message = (
            f"explored: {why}; {self.goals - self.lookouts} frontiers, {self.lookouts} lookouts, "
            f"{self.path_m:.1f} m driven, "
            f"{len(self.perception.carriers.instances)} carriers"
        )
        return Status.SUCCESS

    def report(self, why: str) -> dict[str, Any]:
        """What the exploration did so far (written to ``report`` when it succeeds)."""
        import statistics

        return {
            "why": why,
            "goals": self.goals,
            "failed_goals": len(self.failed_goals),
            "look_arounds": len(self.looks),
            "lookouts": self.lookouts,
            "base_path_m": round(self.path_m, 3),
            "sim_s": round(self.events.sim_time_s - self.started_s, 3),
            "wall_s": round(time.monotonic() - self.wall_started, 3),
            "carriers": len(self.perception.carriers.instances),
            "joined_carriers": [f"{part} into {piece}" for piece, part in self.joined],
            "items": len(self.perception.items.sightings),
            **{
                name: round(statistics.median(values), 3) if values else None
                for name, values in self.timings.items()
            },
        }

    def _log_map(self) -> None:
        if self.logged or self.grid is None:
            return
        self.logged = True
        self.events.emit(
            "map",
            node=self.name,
            grid=self.grid.to_record(),
            trajectory=self.trajectory,
            carriers=carrier_records(self.perception.carriers),
        )


class GetCarrierPCL(Behaviour):
    """GetCarrierPCL (Algorithm 1, line 12): each carrier's cloud M_C and footprint M_C* for the planner.

    For every carrier of the carrier list (or those of ``carrier_ids``), the points its views
    already gave the carrier instance are fused (:func:`~godhs_bt.mapping.carrier_cloud.fuse_carrier_cloud`:
    voxel downsampling and statistical outlier removal, open3d). A carrier seen in fewer than
    ``min_points`` is looked at again from a ring of ``ring_views`` poses around its box,
    ``ring_distance_m`` beyond it: the base drives to each (a Route on the grid), the wrist camera
    is turned to the carrier in ``look_pose`` and a capture goes through SemSeg into the carrier list;
    then the fusion is tried again. A carrier still too sparse is reported in ``skipped`` (with
    the reason) and left out of ``clouds``, not a failure: the search skips it.

    The ring's poses lie where the robot may not have been, behind the carrier or in a room seen
    through its doorway, so the map they are planned on may not show the way there. While it
    drives, the LiDAR is scanned into the grid and the scene map every ``scan_every`` ticks, and
    at once when the base is blocked, so that a blocked route is replanned on a map that shows
    why (on the map the path came from, the planner would give the same path again).

    SUCCESS when every carrier is fused or skipped, with ``clouds`` {carrier ID: {"cloud": M x 3
    array [m], "footprint": FootprintGrid}}; RUNNING while it drives and looks. FAILURE when there
    is no carrier list, or a carrier ID asked for is not in it (the message names the valid ones).
    """

    type_id = "GetCarrierPCL"
    params = (
        Param("carrier_ids", list, "the carriers to fuse ([]: every carrier of the list)", default=[]),
        Param(
            "min_points", int, "a carrier cloud needs this many points after fusion", default=200, minimum=1
        ),
        Param("voxel_m", float, "the voxel side the cloud is thinned to [m]", default=0.01, minimum=0.001),
        Param("ring_views", int, "views around a sparse carrier (0: none)", default=4, minimum=0),
        Param(
            "ring_distance_m",
            float,
            "the ring's poses stand this far beyond the carrier's box [m]",
            default=0.9,
            minimum=0.3,
        ),
        Param(
            "look_pose",
            list,
            "the arm's joint positions for a view (panda_joint1 is turned)",
            default=LOOK_POSE,
        ),
        Param("footprint_resolution_m", float, "the footprint grid's cell [m]", default=0.05, minimum=0.005),
        Param("scan_every", int, "ticks between two scans while the base drives", default=5, minimum=1),
        _RESOLUTION,
        *_SEMSEG,
    )
    keys = (
        _GRID,
        _SCENE_MAP,
        _CARRIERS,
        _ITEMS,
        Key("clouds", "write", "carrier ID -> {cloud, footprint}", default="{carrier_clouds}"),
        Key("skipped", "write", "carrier ID -> why it has no cloud", default="{skipped_carriers}", log=True),
    )
    requires = (Base, Arm, Lidar, Camera)

    def initialise(self) -> None:
        self.ticks = 0
        self.clouds: dict[str, dict[str, Any]] = {}
        self.skipped: dict[str, str] = {}
        self.carriers: CarrierMap | None = self.read("carriers", None)
        self.pending: list[str] = []
        self.current: str | None = None
        self.ring: list[tuple[float, float]] = []
        self.route: Route | None = None
        self.arm_motion: Motion | None = None
        self.phase = "next"
        self.perception: Perception | None = None
        if self.carriers is None:
            return
        self.pending = [str(c) for c in self.p.carrier_ids] or list(self.carriers.instances)
        self.unknown = [c for c in self.pending if c not in self.carriers.instances]

    def update(self) -> Status:
        if self.carriers is None:
            self.feedback_message = f"no carrier list at {self.key_name('carriers')} (Explore first)"
            return Status.FAILURE
        if self.unknown:
            self.feedback_message = (
                f"no carrier {', '.join(self.unknown)} in the carrier list; carriers are: "
                f"{', '.join(self.carriers.instances) or 'none'}"
            )
            return Status.FAILURE
        status: Status = getattr(self, f"_{self.phase}")()
        return status

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID:
            route = getattr(self, "route", None)
            if route is not None:
                route.stop()
            motion = getattr(self, "arm_motion", None)
            if motion is not None and not motion.state.done:
                self.capability(Arm).stop_arm()

    # -- the phases ---------------------------------------------------------------------------

    def _next(self) -> Status:
        from godhs_bt.mapping.carrier_cloud import SparseCloudError

        assert self.carriers is not None
        if self.current is None:
            if not self.pending:
                return self._done()
            self.current = self.pending.pop(0)
            self.ring = []
            tried_ring = False
        else:
            tried_ring = True
        instance = self.carriers.instances.get(self.current)
        if instance is None:  # merged into another meanwhile: that one is fused in its turn
            self.current = None
            return Status.RUNNING
        try:
            self._fuse(instance)
        except SparseCloudError as exc:
            if tried_ring or not self.p.ring_views or self.read("grid", None) is None:
                self.skipped[instance.id] = str(exc)
                self.events.emit("error", node=self.name, message=f"{instance.id} skipped: {exc}")
                self.current = None
                self.feedback_message = f"{instance.id} skipped: {exc}"
                return Status.RUNNING
            self.ring = self._ring(instance)
            self.feedback_message = f"{instance.id} too sparse ({exc}); {len(self.ring)} views around it"
            return self._drive_next()
        self.feedback_message = f"{instance.id}: {len(self.clouds[instance.id]['cloud'])} points"
        self.current = None
        return Status.RUNNING

    def _drive_next(self) -> Status:
        from godhs_bt.mapping.paths import PathError

        while self.ring:
            goal = self.ring.pop(0)
            self.route = Route(self.capability(Base), (*goal, None), 2, 0.5, GOAL_CLEARANCE_M)
            try:
                self.route.start(self.read("grid"))
            except PathError:
                continue
            self.phase = "drive"
            return Status.RUNNING
        self.phase = "next"  # the last fusion attempt
        return Status.RUNNING

    def _drive(self) -> Status:
        assert self.route is not None and self.current is not None and self.carriers is not None
        self.ticks += 1
        motion = self.route.motion
        blocked = motion is not None and motion.state.done and motion.state is not MotionState.SUCCEEDED
        if blocked or self.ticks % self.p.scan_every == 0:
            self._update_map()
        status, message = self.route.update(self.read("grid"))
        if status == Status.RUNNING:
            self.feedback_message = f"to a view of {self.current}: {message}"
            return Status.RUNNING
        instance = self.carriers.instances.get(self.current)
        if status == Status.FAILURE or instance is None:
            return self._drive_next()
        joint1 = joint1_towards(self.capability(Base).base_pose(), *map(float, instance.center[:2]))
        self.arm_motion = self.capability(Arm).move_arm(look_joints(self.p.look_pose, joint1))
        self.phase = "aim"
        return Status.RUNNING

    def _aim(self) -> Status:
        assert self.arm_motion is not None
        status, message = follow(self.arm_motion)
        if status == Status.RUNNING:
            self.feedback_message = f"turning the camera to {self.current}: {message}"
            return Status.RUNNING
        if status == Status.SUCCESS:
            if self.perception is None:
                self.perception = Perception(
                    self.capability(Camera), self.p, self.carriers, self.read("items", None)
                )
            self.feedback_message = (
                f"view of {self.current}: {self.perception.see(self.capability(Camera).capture())}"
            )
            self.write("carriers", self.perception.carriers)
            self.write("items", self.perception.items)
        return self._drive_next()

    # -- the parts ----------------------------------------------------------------------------

    def _update_map(self) -> None:
        from godhs_bt.robots.config import load_robot_config

        base = self.capability(Base)
        grid, scene_map, _ = updated_maps(
            self.read("grid", None),
            self.read("scene_map", None),
            self.capability(Lidar).lidar_scan(),
            self.p.resolution_m,
            footprint=(base.base_pose(), load_robot_config().base.footprint_m),
        )
        self.write("grid", grid)
        self.write("scene_map", scene_map)

    def _fuse(self, instance: Any) -> None:
        from godhs_bt.mapping.carrier_cloud import fuse_carrier_cloud
        from godhs_bt.planning.features import FootprintGrid

        cloud = fuse_carrier_cloud(
            instance.points, voxel_m=self.p.voxel_m, min_points=self.p.min_points, what=instance.id
        )
        footprint = FootprintGrid.from_points(cloud, self.p.footprint_resolution_m)
        self.clouds[instance.id] = {"cloud": cloud, "footprint": footprint}

    def _ring(self, instance: Any) -> list[tuple[float, float]]:
        """Poses round the carrier's box, ``ring_distance_m`` beyond its half diagonal, nearest first."""
        import numpy as np

        cx, cy = float(instance.center[0]), float(instance.center[1])
        half = float(np.hypot(*(instance.box_max[:2] - instance.box_min[:2]))) / 2
        radius = half + self.p.ring_distance_m
        x, y, _ = self.capability(Base).base_pose()
        poses = [
            (cx + radius * math.cos(a), cy + radius * math.sin(a))
            for a in np.linspace(0.0, math.tau, self.p.ring_views, endpoint=False)
        ]
        return sorted(poses, key=lambda p: math.dist(p, (x, y)))

    def _done(self) -> Status:
        self.write("clouds", self.clouds)
        self.write("skipped", self.skipped)
        self.feedback_message = f"{len(self.clouds)} carrier clouds" + (
            f"; skipped (seen too little): {', '.join(self.skipped)}" if self.skipped else ""
        )
        return Status.SUCCESS
