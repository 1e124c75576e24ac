"""Nearest-frontier exploration of an unknown home (Algorithm 1, lines 2-8), one step per tick.

The robot starts in a home it knows nothing of. Step by step, at most one thing per tick: it
scans and updates the grid and the scene map M_S; looks around where it has not looked yet (the
wrist camera turned through ``look_turns_rad`` of panda_joint1, a capture at each, SemSeg into the
carrier list and the depth points into the grid); ranks the frontiers by path cost and drives to
the nearest (a :class:`~godhs_bt.navigation.following.Route`), scanning every ``scan_every`` steps
and capturing every ``capture_every`` steps on the way, the camera turned to where the base
drives. A frontier explored meanwhile (no frontier cell left near its goal) ends that drive early.
When no frontier is left, the floor no look-around had in sight within ``look_range_m``
(:mod:`~godhs_bt.mapping.lookouts`: a room the LiDAR mapped through its doorway, never entered)
is visited, nearest part first, and looked around from, so that the camera names its carriers.
The base keeps its heading on a drive (its sides along the walls); where nothing is reachable at
that heading and something is at the heading turned a quarter (a doorway across the base's
length), it turns in place first.

It ends when no reachable frontier nor unlooked floor is left, or when the map covers
``coverage_target`` of ``free_area_m2`` (when given); then the carriers seen only in parts that the
finished map does not tell apart are joined
(:meth:`~godhs_bt.mapping.instances.CarrierMap.join_unseparated`). It fails after ``max_goals``
goals (frontiers and lookouts), or when the base cannot plan from where it stands.

:class:`Exploration` holds that work as a state machine over :class:`Phase`, driven through the
capability protocols (Base, Arm, Lidar, Camera) and stepped once per tick by :meth:`Exploration.step`,
which returns a :class:`Step`. It knows nothing of trees: the Explore behaviour starts it, steps
it, writes what changed to the blackboard and reports.
"""

from __future__ import annotations

import enum
import math
import statistics
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

from godhs_bt.mapping.fusion import camera_points, updated_maps
from godhs_bt.mapping.looking import LOOK_POSE, LOOK_TURNS_RAD, joint1_towards, look_joints
from godhs_bt.navigation.following import (
    GOAL_CLEARANCE_M,
    Progress,
    Route,
    base_planner,
    motion_progress,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from godhs_bt.capabilities import Arm, Base, Camera, Lidar, Motion
    from godhs_bt.mapping.fusion import Perception
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.paths import PathPlanner

# A frontier goal is explored once no frontier cell lies within this of it [m].
GOAL_EXPLORED_M = 0.5
# No goal lies this near one the base failed to reach, or reached and saw nothing new from [m].
FAILED_GOAL_M = 0.5
# Quarter turns of the base in place an exploration may make to open ways (see _quarter_turn).
MAX_QUARTER_TURNS = 8


class Phase(enum.Enum):
    """What the exploration is doing; one step of it per tick."""

    # The arm takes the look pose (straightening up first, not turning).
    ARM = "arm"
    # A scan into the maps; a look-around begins where the robot has not looked yet.
    SCAN = "scan"
    # The camera turns from view to view of a look-around, a capture at each.
    LOOKING = "looking"
    # The next goal: the nearest frontier, or else the nearest unlooked floor.
    PLAN = "plan"
    # The base drives to the goal.
    DRIVE = "drive"
    # The base turns a quarter where it stands: at its heading no goal is reachable (its length
    # lies across the doorways), turned one is.
    TURN = "turn"
    # Succeeded or failed: nothing more to do.
    ENDED = "ended"


@dataclass(frozen=True)
class ExplorationSettings:
    """How the exploration goes (the Explore behaviour's parameters of the same names).

    Attributes:
        max_goals: frontiers (and lookouts) to drive to at most.
        coverage_target: stop once the map covers this share of ``free_area_m2``.
        free_area_m2: the home's free floor [m²] (0: not known; explore every frontier).
        scan_every: steps between two scans while the base drives.
        capture_every: steps between two captures while the base drives (0: none).
        look_pose: the arm's joint positions for looking out (panda_joint1 is turned) [rad].
        look_turns_rad: panda_joint1 positions of a look-around [rad].
        look_spacing_m: no look-around within this of an earlier one [m].
        look_range_m: a look-around has the floor this far in sight; farther floor is visited (0: not) [m].
        min_unlooked_m2: smaller parts of the floor out of every look-around's sight are left [m²].
        fuse_camera: fuse the captures' depth points into the grid.
        cloud_stride: camera points from every stride-th pixel.
        min_frontier_m: smaller frontiers are ignored [m].
        view_range_m: a goal where the base cannot stand in a frontier may be this far from it [m].
        max_replans: replans of one drive before the frontier is given up.
        resolution_m: the grid's cell size [m].
        max_depth_m: camera points farther than this are not fused [m].
    """

    max_goals: int = 120
    coverage_target: float = 1.0
    free_area_m2: float = 0.0
    scan_every: int = 5
    capture_every: int = 10
    look_pose: Sequence[float] = tuple(LOOK_POSE)
    look_turns_rad: Sequence[float] = tuple(LOOK_TURNS_RAD)
    look_spacing_m: float = 1.5
    look_range_m: float = 3.5
    min_unlooked_m2: float = 1.0
    fuse_camera: bool = True
    cloud_stride: int = 4
    min_frontier_m: float = 0.5
    view_range_m: float = 1.5
    max_replans: int = 3
    resolution_m: float = 0.05
    max_depth_m: float = 6.0


@dataclass(frozen=True)
class Step:
    """What one step did.

    Attributes:
        progress: running, succeeded or failed.
        message: what the step did or why the work failed, for a person.
        mapped: the grid and the scene map were replaced (new objects).
        carriers_changed: the carrier list changed (a capture, carriers joined).
        items_changed: the item sightings changed (a capture).
        errors: what went wrong on the way without failing the work, for the episode log.
    """

    progress: Progress
    message: str
    mapped: bool = False
    carriers_changed: bool = False
    items_changed: bool = False
    errors: tuple[str, ...] = ()


class Exploration:
    """The exploration of the module docstring, stepped once per tick.

    Args:
        settings: how it goes.
        base, arm, lidar, camera: the world's capabilities it drives and senses through.
        perception: SemSeg and the carrier list and item sightings it extends.
        grid: the occupancy grid to extend (None: a new one from the first scan).
        scene_map: the scene map M_S to extend (None: a new one).
        base_size_m: the base's footprint (length, width) [m], observed free under the base.
        started_s: the world's time when it starts [s].

    Attributes:
        grid, scene_map: the maps now (replaced, never changed in place).
        trajectory: the base's path so far, [[x, y], ...] rounded to the millimetre [m].
        final_report: what it did (see :meth:`report`), once it succeeded.
    """

    def __init__(
        self,
        settings: ExplorationSettings,
        base: Base,
        arm: Arm,
        lidar: Lidar,
        camera: Camera,
        perception: Perception,
        grid: OccupancyGrid | None,
        scene_map: OccupancyGrid | None,
        base_size_m: tuple[float, float],
        started_s: float,
    ) -> None:
        self.settings = settings
        self.base, self.arm, self.lidar, self.camera = base, arm, lidar, camera
        self.perception = perception
        self.grid = grid
        self.scene_map = scene_map
        self.base_size_m = base_size_m
        self.phase = Phase.ARM
        self.steps = 0
        self.goals = 0
        self.lookouts = 0
        self.failed_goals: list[tuple[float, float]] = []
        self.looks: list[tuple[float, float]] = []
        self.turns: list[float] = [float(t) for t in settings.look_turns_rad]
        self.look_index = 0
        self.route: Route | None = None
        self.goal: tuple[float, float] | None = None
        self.target: tuple[float, float] = (0.0, 0.0)
        # The goal is a lookout: look around on arrival, however near an earlier look-around.
        self.lookout = False
        self.arm_motion: Motion | None = None
        self.turn_motion: Motion | None = None
        self.quarter_turns = 0
        self.trajectory: list[list[float]] = []
        self.path_m = 0.0
        self.joined: list[tuple[str, str]] = []
        self.final_report: dict[str, Any] | None = None
        self.started_s = started_s
        self.now_s = started_s
        self.wall_started = time.monotonic()
        self.timings: dict[str, list[float]] = {"scan_update_ms": [], "capture_ms": [], "plan_ms": []}
        self.message = ""
        self._mapped = False
        self._carriers_changed = False
        self._items_changed = False
        self._last: Step | None = None

    def start(self) -> None:
        """Note where the base stands and have the arm take the look pose."""
        self._track()
        # Straighten up first, not turning: turning the folded arm sweeps its elbow out of the footprint.
        self._look(self.arm.arm_joints().get("panda_joint1", 0.0))

    def step(self, now_s: float) -> Step:
        """One step of the phase the exploration is in, at the world's time ``now_s`` [s]."""
        if self.phase is Phase.ENDED:
            assert self._last is not None
            return self._last
        self.steps += 1
        self.now_s = now_s
        progress = self._phases[self.phase](self)
        self._track()
        step = Step(progress, self.message, self._mapped, self._carriers_changed, self._items_changed)
        self._mapped = self._carriers_changed = self._items_changed = False
        if progress is not Progress.RUNNING:
            self.phase = Phase.ENDED
            self._last = step
        return step

    def stop(self) -> None:
        """Stop the base and the arm where they are, if the exploration's motions still run."""
        if self.route is not None:
            self.route.stop()
        if self.arm_motion is not None and not self.arm_motion.state.done:
            self.arm.stop_arm()

    def report(self, why: str) -> dict[str, Any]:
        """What the exploration did so far: why it ended, goals, look-arounds, path [m], times
        [s], carriers and items, and the median times of its scans, captures and plans [ms]."""
        return {
            "why": why,
            "goals": self.goals,
            "failed_goals": len(self.failed_goals),
            "look_arounds": len(self.looks),
            "lookouts": self.lookouts,
            "base_path_m": round(self.path_m, 3),
            "sim_s": round(self.now_s - self.started_s, 3),
            "wall_s": round(time.monotonic() - self.wall_started, 3),
            "carriers": len(self.perception.carriers.instances),
            "joined_carriers": [f"{part} into {piece}" for piece, part in self.joined],
            "items": len(self.perception.items.sightings),
            **{
                name: round(statistics.median(values), 3) if values else None
                for name, values in self.timings.items()
            },
        }

    # -- the phases: each does one step and returns where the exploration stands ---------------

    def _arm(self) -> Progress:
        assert self.arm_motion is not None
        progress, message = motion_progress(self.arm_motion)
        if progress is Progress.RUNNING:
            self.message = f"arm to the look pose: {message}"
            return Progress.RUNNING
        self.phase = Phase.SCAN
        if progress is Progress.FAILED:
            # Furniture next to the start: the look-arounds further on try again.
            self.message = f"the arm cannot take the look pose here: {message}"
            self._update_map()
            self.phase = Phase.PLAN
            return Progress.RUNNING
        return self._scan()

    def _scan(self) -> Progress:
        self._update_map()
        x, y, _ = self.base.base_pose()
        lookout, self.lookout = self.lookout, False
        if lookout or all(math.dist((x, y), p) > self.settings.look_spacing_m for p in self.looks):
            self.looks.append((x, y))
            # Sweep from the end of the turns nearest where the camera points now.
            joint1 = self.arm.arm_joints().get("panda_joint1", 0.0)
            if abs(joint1 - self.turns[-1]) < abs(joint1 - self.turns[0]):
                self.turns.reverse()
            self.look_index = 0
            self.phase = Phase.LOOKING
            self._look(self.turns[0])
            self.message = f"looking around at ({x:.1f}, {y:.1f})"
            return Progress.RUNNING
        self.phase = Phase.PLAN
        self.message = f"scanned at ({x:.1f}, {y:.1f})"
        return Progress.RUNNING

    def _looking(self) -> Progress:
        assert self.arm_motion is not None
        progress, message = motion_progress(self.arm_motion)
        if progress is Progress.RUNNING:
            self.message = f"looking around, view {self.look_index + 1} of {len(self.turns)}: {message}"
            return Progress.RUNNING
        if progress is Progress.FAILED:
            # A shelf in the arm's way ends this look-around, not the exploration.
            self.message = f"look-around cut short: {message}"
            self.phase = Phase.PLAN
            return Progress.RUNNING
        seen = self._capture()
        self.message = f"view {self.look_index + 1} of {len(self.turns)}: {seen}"
        self.look_index += 1
        if self.look_index < len(self.turns):
            self._look(self.turns[self.look_index])
        else:
            self.phase = Phase.PLAN
        return Progress.RUNNING

    def _plan(self) -> Progress:
        from godhs_bt.mapping.frontiers import coverage
        from godhs_bt.mapping.paths import PathError

        assert self.grid is not None
        settings = self.settings
        started = time.perf_counter()
        x, y, _ = self.base.base_pose()
        if settings.free_area_m2 > 0:
            covered = coverage(self.grid, settings.free_area_m2)
            if covered >= settings.coverage_target:
                return self._done(
                    f"the map covers {covered:.0%} of the {settings.free_area_m2:g} m² of floor"
                )
        planner = base_planner(self.grid, self.base, None)
        try:
            ranked = self._frontiers(planner, (x, y))
        except PathError as exc:
            self.message = f"cannot plan from where the base stands: {exc}"
            return Progress.FAILED
        self.timings["plan_ms"].append((time.perf_counter() - started) * 1e3)
        if not ranked:
            return self._to_lookout(planner, (x, y))
        if self.goals >= settings.max_goals:
            self.message = (
                f"gave up after {self.goals} frontiers (max_goals) with {len(ranked)} reachable one(s) left"
            )
            return Progress.FAILED
        best = ranked[0]
        assert best.goal_m is not None and best.target_m is not None
        error = self._start_drive(best.goal_m, best.target_m, lookout=False)
        if error is not None:
            self.message = f"frontier {self.goals} unreachable: {error}"
            return Progress.RUNNING
        self.message = (
            f"frontier {self.goals} ({best.size_m:.1f} m) at ({best.goal_m[0]:.1f}, {best.goal_m[1]:.1f}), "
            f"{best.cost_m:.1f} m away; {len(ranked) - 1} more"
        )
        return Progress.RUNNING

    def _frontiers(self, planner: PathPlanner, robot_m: tuple[float, float]) -> list[Any]:
        """The frontiers ``planner`` reaches from ``robot_m``, the best first."""
        from godhs_bt.mapping.frontiers import rank_frontiers

        assert self.grid is not None
        return rank_frontiers(
            self.grid,
            robot_m,
            planner,
            self.settings.min_frontier_m,
            stand_clearance_m=GOAL_CLEARANCE_M,
            view_range_m=self.settings.view_range_m,
            avoid_m=self.failed_goals,
            avoid_radius_m=FAILED_GOAL_M,
        )

    def _lookouts(self, planner: PathPlanner, robot_m: tuple[float, float]) -> list[Any]:
        """The lookouts ``planner`` reaches from ``robot_m``, the nearest first; none without a
        look range."""
        from godhs_bt.mapping.lookouts import rank_lookouts

        assert self.grid is not None
        if not self.settings.look_range_m > 0.0:
            return []
        return rank_lookouts(
            self.grid,
            robot_m,
            self.looks,
            self.settings.look_range_m,
            planner,
            self.settings.min_unlooked_m2,
            stand_clearance_m=GOAL_CLEARANCE_M,
            avoid_m=self.failed_goals,
            avoid_radius_m=FAILED_GOAL_M,
        )

    def _quarter_turn(self, robot_m: tuple[float, float]) -> bool:
        """Turn the base a quarter where it stands when, turned, it reaches a frontier or a lookout
        that it does not at its heading; whether it turns. The base keeps its heading on a drive
        (its sides along the walls), and a 1 m doorway across its 0.76 m length leaves its planner
        no way through: a home entered by the doors of one wall would otherwise end its exploration
        in the hall."""
        if self.quarter_turns >= MAX_QUARTER_TURNS:
            return False
        assert self.grid is not None
        turned = base_planner(self.grid, self.base, None, turned_rad=math.pi / 2)
        if not (self._frontiers(turned, robot_m) or self._lookouts(turned, robot_m)):
            return False
        x, y, yaw = self.base.base_pose()
        self.quarter_turns += 1
        self.turn_motion = self.base.move_base((x, y, yaw + math.pi / 2))
        self.phase = Phase.TURN
        self.message = "no goal reachable at this heading: the base turns a quarter, which opens a way"
        return True

    def _turn(self) -> Progress:
        assert self.turn_motion is not None
        progress, message = motion_progress(self.turn_motion)
        if progress is Progress.RUNNING:
            self.message = f"turning a quarter: {message}"
            return Progress.RUNNING
        if progress is Progress.FAILED:
            # Where it cannot turn it will not turn again: the exploration ends at the next plan.
            self.quarter_turns = MAX_QUARTER_TURNS
            self.message = f"the quarter turn failed: {message}"
        self.phase = Phase.PLAN
        return Progress.RUNNING

    def _to_lookout(self, planner: PathPlanner, robot_m: tuple[float, float]) -> Progress:
        """No frontier is left: drive to the nearest unlooked floor, turn the base where that opens
        a way, or end the exploration."""
        settings = self.settings
        lookouts = self._lookouts(planner, robot_m)
        if not lookouts:
            if self._quarter_turn(robot_m):
                return Progress.RUNNING
            if not settings.look_range_m > 0.0:
                return self._done("no reachable frontier is left")
            return self._done("no reachable frontier nor unlooked floor is left")
        if self.goals >= settings.max_goals:
            self.message = (
                f"gave up after {self.goals} goals (max_goals) with {len(lookouts)} unlooked part(s) "
                "of the floor left"
            )
            return Progress.FAILED
        best = lookouts[0]
        self.lookouts += 1
        error = self._start_drive(best.goal_m, best.goal_m, lookout=True)
        if error is not None:
            gx, gy = best.goal_m
            self.message = f"unlooked floor at ({gx:.1f}, {gy:.1f}) unreachable: {error}"
            return Progress.RUNNING
        self.message = (
            f"no frontier left; {best.area_m2:.1f} m² out of sight, to look around from "
            f"({best.goal_m[0]:.1f}, {best.goal_m[1]:.1f}), {best.cost_m:.1f} m away; "
            f"{len(lookouts) - 1} more"
        )
        return Progress.RUNNING

    def _start_drive(
        self, goal_m: tuple[float, float], target_m: tuple[float, float], lookout: bool
    ) -> str | None:
        """Start the route to the next goal (a frontier's, or a lookout's); None, or why no route
        leads there (the goal is then given up)."""
        from godhs_bt.mapping.paths import PathError

        assert self.grid is not None
        self.goals += 1
        self.goal, self.target = goal_m, target_m
        self.route = Route(self.base, (*goal_m, None), self.settings.max_replans, 1.0, GOAL_CLEARANCE_M)
        try:
            self.route.start(self.grid)
        except PathError as exc:
            self.failed_goals.append(goal_m)
            return str(exc)
        self._face_route()
        self.phase = Phase.DRIVE
        self.lookout = lookout
        return None

    def _drive(self) -> Progress:
        assert self.route is not None and self.goal is not None and self.grid is not None
        settings = self.settings
        seen = ""
        if self.steps % settings.scan_every == 0:
            self._update_map()
            if not self.lookout and self._explored(self.target):
                self.route.stop()
                self.phase = Phase.SCAN
                self.message = f"frontier {self.goals} explored on the way"
                return Progress.RUNNING
        elif settings.capture_every and self.steps % settings.capture_every == 1:
            seen = "; " + self._capture()
        if self.route.blocked:
            # Blocked: a fresh scan first, so that the route replans on a map that shows why.
            self._update_map()
        replans = self.route.all_replans
        progress, message = self.route.update(self.grid)
        if self.route.all_replans != replans:
            self._face_route()
        if progress is Progress.FAILED:
            self.failed_goals.append(self.goal)
            self.phase = Phase.SCAN
            self.lookout = False
            self.message = f"goal {self.goals} given up here: {message}"
            return Progress.RUNNING
        if progress is Progress.SUCCEEDED:
            self.phase = Phase.SCAN
            message = "arrived"
            self._update_map()
            if not self.lookout and not self._explored(self.target):
                # Seen from here and still a frontier: what stays is not seen from anywhere near.
                self.failed_goals += [self.goal, self.target]
        self.message = f"to frontier {self.goals}: {message}{seen}"
        return Progress.RUNNING

    _phases: ClassVar[dict[Phase, Callable[[Exploration], Progress]]] = {
        Phase.ARM: _arm,
        Phase.SCAN: _scan,
        Phase.LOOKING: _looking,
        Phase.PLAN: _plan,
        Phase.DRIVE: _drive,
        Phase.TURN: _turn,
    }

    # -- the parts -----------------------------------------------------------------------------

    def _look(self, joint1: float) -> None:
        self.arm_motion = self.arm.move_arm(look_joints(self.settings.look_pose, joint1))

    def _update_map(self) -> None:
        started = time.perf_counter()
        scan = self.lidar.lidar_scan()
        self.grid, self.scene_map, _ = updated_maps(
            self.grid,
            self.scene_map,
            scan,
            self.settings.resolution_m,
            footprint=(self.base.base_pose(), self.base_size_m),
        )
        self._mapped = True
        self.timings["scan_update_ms"].append((time.perf_counter() - started) * 1e3)

    def _capture(self) -> str:
        settings = self.settings
        started = time.perf_counter()
        images = self.camera.capture()
        seen = self.perception.see(images)
        if settings.fuse_camera and self.grid is not None:
            points = camera_points(images, self.camera, settings.cloud_stride, settings.max_depth_m)
            self.grid, self.scene_map, _ = updated_maps(
                self.grid,
                self.scene_map,
                None,
                settings.resolution_m,
                points,
                images.world_from_optical[:3, 3],
            )
            self._mapped = True
        self._carriers_changed = self._items_changed = True
        self.timings["capture_ms"].append((time.perf_counter() - started) * 1e3)
        return seen

    def _face_route(self) -> None:
        """Turn the camera to where the base drives first, so that it sees what lies ahead."""
        assert self.route is not None and self.route.path is not None
        (x0, y0), (x1, y1) = self.route.path.waypoints_m[:2]
        _, _, yaw = self.base.base_pose()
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
        x, y, _ = self.base.base_pose()
        if self.trajectory:
            moved = math.dist(self.trajectory[-1], (x, y))
            if moved < 0.1:
                return
            self.path_m += moved
        self.trajectory.append([round(x, 3), round(y, 3)])

    def _done(self, why: str) -> Progress:
        assert self.grid is not None
        # On the finished map: a piece seen only in parts, the gap between them never seen, is one.
        self.joined = self.perception.carriers.join_unseparated(self.grid)
        if self.joined:
            self._carriers_changed = True
        self.final_report = self.report(why)
        self.message = (
            f"explored: {why}; {self.goals - self.lookouts} frontiers, {self.lookouts} lookouts, "
            f"{self.path_m:.1f} m driven, "
            f"{len(self.perception.carriers.instances)} carriers"
        )
        return Progress.SUCCEEDED


__all__ = ["FAILED_GOAL_M", "GOAL_EXPLORED_M", "Exploration", "ExplorationSettings", "Phase", "Step"]
