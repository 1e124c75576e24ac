"""GetCarrierPCL's work (Algorithm 1, line 12): each carrier's cloud M_C and footprint M_C*, stepped per tick.

The planner plans a carrier's views on its cloud M_C and footprint M_C*. For every carrier asked
for, the points its views already gave the carrier instance are fused (:func:`cloud_entry`,
through :func:`~godhs_bt.mapping.carrier_cloud.fuse_carrier_cloud`). A carrier seen in too few
points is looked at again from a ring of ``ring_views`` poses around its box, ``ring_distance_m``
beyond it (:func:`ring_poses`): the base drives to each (a
:class:`~godhs_bt.navigation.following.Route` on the grid), the wrist camera is turned to the
carrier in ``look_pose`` and a capture goes through SemSeg into the carrier list; then the fusion
is tried again. A carrier still too sparse is skipped, with the reason: not a failure, the search
passes over it.

The ring's poses lie where the robot may not have been, behind the carrier or in a room seen
through its doorway, so the map they are planned on may not show the way there. While it drives,
the LiDAR is scanned into the grid and the scene map every ``scan_every`` steps, and at once when
the base is blocked, so that a blocked route is replanned on a map that shows why (on the map the
path came from, the planner would give the same path again).

:class:`CarrierClouds` holds that work as a state machine over :class:`Phase`, stepped once per
tick through the capability protocols; the GetCarrierPCL behaviour starts it, steps it and
writes what it made.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, TypedDict

from godhs_bt.mapping.exploration import Step
from godhs_bt.mapping.fusion import updated_maps
from godhs_bt.mapping.looking import LOOK_POSE, joint1_towards, look_joints
from godhs_bt.navigation.following import GOAL_CLEARANCE_M, Progress, Route, motion_progress

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    import numpy as np
    from numpy.typing import NDArray

    from godhs_bt.capabilities import Arm, Base, Camera, Lidar, Motion
    from godhs_bt.mapping.fusion import Perception
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.instances import CarrierInstance
    from godhs_bt.planning.features import FootprintGrid

# A view's drive: replans after a blocked motion, and how far a goal in an obstacle may move [m].
VIEW_MAX_REPLANS = 2
VIEW_GOAL_TOLERANCE_M = 0.5


class CloudEntry(TypedDict):
    """A carrier's cloud M_C (M x 3, world frame [m]) and footprint M_C*, as the planner reads them."""

    cloud: NDArray[np.float64]
    footprint: FootprintGrid


def cloud_entry(
    instance: CarrierInstance, voxel_m: float, min_points: int, footprint_resolution_m: float
) -> CloudEntry:
    """The carrier's fused cloud and its footprint on a grid of ``footprint_resolution_m`` cells.

    Raises:
        SparseCloudError: the carrier was seen in too few points (the message says how many).
    """
    from godhs_bt.mapping.carrier_cloud import fuse_carrier_cloud
    from godhs_bt.planning.features import FootprintGrid

    cloud = fuse_carrier_cloud(instance.points, voxel_m=voxel_m, min_points=min_points, what=instance.id)
    return {"cloud": cloud, "footprint": FootprintGrid.from_points(cloud, footprint_resolution_m)}


def ring_poses(
    instance: CarrierInstance, views: int, distance_m: float, near: tuple[float, float]
) -> list[tuple[float, float]]:
    """``views`` poses round the carrier's box, ``distance_m`` beyond its half diagonal, nearest
    ``near`` first [m]."""
    import numpy as np

    cx, cy = float(instance.center[0]), float(instance.center[1])
    half = float(np.hypot(*(instance.box_max[:2] - instance.box_min[:2]))) / 2
    radius = half + distance_m
    poses = [
        (cx + radius * math.cos(a), cy + radius * math.sin(a))
        for a in np.linspace(0.0, math.tau, views, endpoint=False)
    ]
    return sorted(poses, key=lambda p: math.dist(p, near))


class Phase(enum.Enum):
    """What the carrier clouds' work is doing; one step of it per tick."""

    # Fuse the next carrier's cloud (or the current one's again, after its ring of views).
    NEXT = "next"
    # The base drives to a view of the current carrier.
    DRIVE = "drive"
    # The camera turns to the carrier; a capture once it looks.
    AIM = "aim"
    # Every carrier fused or skipped.
    ENDED = "ended"


@dataclass(frozen=True)
class CarrierCloudSettings:
    """How the clouds are made (the GetCarrierPCL behaviour's parameters of the same names).

    Attributes:
        min_points: a carrier cloud needs this many points after fusion.
        voxel_m: the voxel side the cloud is thinned to [m].
        ring_views: views around a sparse carrier (0: none).
        ring_distance_m: the ring's poses stand this far beyond the carrier's box [m].
        look_pose: the arm's joint positions for a view (panda_joint1 is turned) [rad].
        footprint_resolution_m: the footprint grid's cell [m].
        scan_every: steps between two scans while the base drives.
        resolution_m: the grid's cell size [m].
    """

    min_points: int = 200
    voxel_m: float = 0.01
    ring_views: int = 4
    ring_distance_m: float = 0.9
    look_pose: Sequence[float] = tuple(LOOK_POSE)
    footprint_resolution_m: float = 0.05
    scan_every: int = 5
    resolution_m: float = 0.05


class CarrierClouds:
    """The clouds of the carriers ``pending``, made as the module docstring says.

    Args:
        settings: how the clouds are made.
        pending: the IDs of the carriers to fuse, in order (each in the carrier list).
        perception: SemSeg for the ring's captures, and the carrier list and item sightings it extends.
        base, arm, lidar, camera: the world's capabilities it drives and senses through.
        grid: the occupancy grid the ring's drives plan on (None: no ring of views).
        scene_map: the scene map M_S the drives' scans extend.
        base_size_m: the base's footprint (length, width) [m], observed free under the base.

    Attributes:
        clouds: carrier ID -> its cloud and footprint, for those fused so far.
        skipped: carrier ID -> why it has no cloud (seen too little).
        grid, scene_map: the maps now (replaced, never changed in place).
    """

    def __init__(
        self,
        settings: CarrierCloudSettings,
        pending: Sequence[str],
        perception: Perception,
        base: Base,
        arm: Arm,
        lidar: Lidar,
        camera: Camera,
        grid: OccupancyGrid | None,
        scene_map: OccupancyGrid | None,
        base_size_m: tuple[float, float],
    ) -> None:
        self.settings = settings
        self.pending = list(pending)
        self.perception = perception
        self.carriers = perception.carriers
        self.base, self.arm, self.lidar, self.camera = base, arm, lidar, camera
        self.grid = grid
        self.scene_map = scene_map
        self.base_size_m = base_size_m
        self.phase = Phase.NEXT
        self.drive_steps = 0
        self.clouds: dict[str, CloudEntry] = {}
        self.skipped: dict[str, str] = {}
        self.current: str | None = None
        self.ring: list[tuple[float, float]] = []
        self.route: Route | None = None
        self.arm_motion: Motion | None = None
        self.message = ""
        self._errors: list[str] = []
        self._mapped = False
        self._seen = False

    def step(self) -> Step:
        """One step of the phase the work is in."""
        if self.phase is Phase.ENDED:
            return Step(Progress.SUCCEEDED, self.message)
        progress = self._phases[self.phase](self)
        step = Step(progress, self.message, self._mapped, self._seen, self._seen, tuple(self._errors))
        self._mapped = self._seen = False
        self._errors = []
        if progress is not Progress.RUNNING:
            self.phase = Phase.ENDED
        return step

    def stop(self) -> None:
        """Stop the base and the arm where they are, if the work's motions still run."""
        if self.route is not None:
            self.route.stop()
        if self.arm_motion is not None and not self.arm_motion.state.done:
            self.arm.stop_arm()

    # -- the phases ---------------------------------------------------------------------------

    def _next(self) -> Progress:
        from godhs_bt.mapping.carrier_cloud import SparseCloudError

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
            return Progress.RUNNING
        settings = self.settings
        try:
            self.clouds[instance.id] = cloud_entry(
                instance, settings.voxel_m, settings.min_points, settings.footprint_resolution_m
            )
        except SparseCloudError as exc:
            if tried_ring or not settings.ring_views or self.grid is None:
                self.skipped[instance.id] = str(exc)
                self._errors.append(f"{instance.id} skipped: {exc}")
                self.current = None
                self.message = f"{instance.id} skipped: {exc}"
                return Progress.RUNNING
            x, y, _ = self.base.base_pose()
            self.ring = ring_poses(instance, settings.ring_views, settings.ring_distance_m, (x, y))
            self.message = f"{instance.id} too sparse ({exc}); {len(self.ring)} views around it"
            return self._drive_next()
        self.message = f"{instance.id}: {len(self.clouds[instance.id]['cloud'])} points"
        self.current = None
        return Progress.RUNNING

    def _drive_next(self) -> Progress:
        from godhs_bt.mapping.paths import PathError

        assert self.grid is not None
        while self.ring:
            goal = self.ring.pop(0)
            self.route = Route(
                self.base, (*goal, None), VIEW_MAX_REPLANS, VIEW_GOAL_TOLERANCE_M, GOAL_CLEARANCE_M
            )
            try:
                self.route.start(self.grid)
            except PathError:
                continue
            self.phase = Phase.DRIVE
            return Progress.RUNNING
        self.phase = Phase.NEXT  # the last fusion attempt
        return Progress.RUNNING

    def _drive(self) -> Progress:
        assert self.route is not None and self.current is not None
        self.drive_steps += 1
        if self.route.blocked or self.drive_steps % self.settings.scan_every == 0:
            self._update_map()
        assert self.grid is not None
        progress, message = self.route.update(self.grid)
        if progress is Progress.RUNNING:
            self.message = f"to a view of {self.current}: {message}"
            return Progress.RUNNING
        instance = self.carriers.instances.get(self.current)
        if progress is Progress.FAILED or instance is None:
            return self._drive_next()
        joint1 = joint1_towards(self.base.base_pose(), *map(float, instance.center[:2]))
        self.arm_motion = self.arm.move_arm(look_joints(self.settings.look_pose, joint1))
        self.phase = Phase.AIM
        return Progress.RUNNING

    def _aim(self) -> Progress:
        assert self.arm_motion is not None
        progress, message = motion_progress(self.arm_motion)
        if progress is Progress.RUNNING:
            self.message = f"turning the camera to {self.current}: {message}"
            return Progress.RUNNING
        if progress is Progress.SUCCEEDED:
            self.message = f"view of {self.current}: {self.perception.see(self.camera.capture())}"
            self._seen = True
        return self._drive_next()

    _phases: ClassVar[dict[Phase, Callable[[CarrierClouds], Progress]]] = {
        Phase.NEXT: _next,
        Phase.DRIVE: _drive,
        Phase.AIM: _aim,
    }

    # -- the parts ----------------------------------------------------------------------------

    def _update_map(self) -> None:
        scan = self.lidar.lidar_scan()
        self.grid, self.scene_map, _ = updated_maps(
            self.grid,
            self.scene_map,
            scan,
            self.settings.resolution_m,
            footprint=(self.base.base_pose(), self.base_size_m),
        )
        self._mapped = True

    def _done(self) -> Progress:
        self.message = f"{len(self.clouds)} carrier clouds" + (
            f"; skipped (seen too little): {', '.join(self.skipped)}" if self.skipped else ""
        )
        return Progress.SUCCEEDED


__all__ = [
    "CarrierCloudSettings",
    "CarrierClouds",
    "CloudEntry",
    "Phase",
    "cloud_entry",
    "ring_poses",
]
