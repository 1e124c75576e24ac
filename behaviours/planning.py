"""The pose planner in the tree: a carrier's cloud, its feature map, EE and CH poses, their order,
and the motions and the check that inspect one feature (paper Sec. III-B and Algorithm 1's Feature).

The behaviours are thin adapters round :mod:`godhs_bt.planning.inspection`, each one stage:

* ``GetCarrierCloud``: M_C and M_C* of a carrier, and the floor map, from the world's
  :class:`~godhs_bt.capabilities.SceneGeometry` (the carrier's surfaces sampled every 1 cm, the
  door or drawer where it is now; see :mod:`godhs_bt.sim.geometry` for why not captures). It
  stands in for the mapping's GetCarrierPCL and the explored map;
* ``PredictFeatureMap``, ``DetermineEEPoses``, ``DetermineCHPoses`` (with the IK of each pair)
  and ``SortPoses`` (``order``: the paper's four configurations of Table II and ``optimal``),
  which writes the ordered CH -> EE plan as a list of views, one per EE pose in visiting order,
  each naming its CH pose and its arm configuration;
* ``NavigateToCHPose`` (the arm folded home, then the base along a path planned on the floor
  map, through Base), ``NavigateToEEPose`` (the IK solution as an arm trajectory through Arm,
  which stops on contact) and ``TargetVisible`` (a capture's detections through SemSeg).

The slow stages (EE and CH poses with their ray casting and IK) run on a worker thread and
return RUNNING until done, so a tick never waits. Every failure (an empty cloud, a feature no
pose can see, no free CH pose, IK failing everywhere, a path that does not exist) ends the
behaviour with FAILURE, the reason as its feedback, an ``error`` event in the log and the reason
on the blackboard (``{plan_reason}``), so a search can move on to the next feature.

Heavy libraries (numpy, pinocchio, open3d, scikit-image) are imported when a behaviour first
runs, never when the registry or the CLI imports this module.
"""

# mypy flags a protocol passed where type[C] is expected (python/mypy#4717), which is what
# Behaviour.capability(Base) takes by design.

from __future__ import annotations

import concurrent.futures
import copy
import functools
import itertools
import math
import threading
from collections.abc import Callable
from typing import Any

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Arm, Articulation, Base, Camera, Motion, MotionState, SceneGeometry
from godhs_bt.errors import GodhsError
from godhs_bt.params import Key, Param
from godhs_bt.planning.memo import Memo
from godhs_bt.vocabulary import FEATURES

from .motion import FollowMotion

ORDERS = ("unsorted", "ee", "ch", "both", "optimal")
MAP_RESOLUTION_M = 0.05
# How close the base must be to a CH pose to count as there (it is then not driven again).
AT_POSE_M, AT_POSE_RAD = 0.03, 0.05
# The clearance a path keeps round the robot's outline [m]. The base stops at each corner of a
# route (one motion per straight segment), so it never cuts one, and the margin only covers the
# grid's cells; wider, it shut the CH poses in a corner between a cabinet and a wall (0.95 m for
# the 0.76 m base) and the gaps between a sofa and its coffee table.
DRIVE_MARGIN_M = 0.05
# The clearance a turn on the spot keeps round the robot's outline on the lattice [m]: between two
# of its headings the corners bulge past both rectangles, and a route without the margin turned
# a corner into the leaf of the fridge's open door.
TURN_MARGIN_M = 0.05
# The margin of the base's rectangle in the step out's test [m]: a floor-map cell is free when its
# centre is, so a rectangle on free cells may still reach half a cell into a carrier.
DEPART_MARGIN_M = 0.05
# How far round a carrier's footprint the floor map's cells are its own, not what hides it [m]:
# two cells, the map's rounding of its faces and the cloud's.
OWN_CELLS_M = 0.1
# A door or drawer opened less than this is shut [rad or m].
SHUT_POSITION = 0.02
# How far below the folded arm's overhang the top of what it passes over must be [m].
ARM_CLEARANCE_M = 0.1

_POOL = concurrent.futures.ThreadPoolExecutor(max_workers=2, thread_name_prefix="godhs-plan")

_REASON = Key(
    "reason", "write", "why the plan failed, for the search to move on", default="{plan_reason}", log=True
)
_CLOUD = Key("cloud", "read", "the carrier's cloud (CarrierCloud)", default="{carrier_cloud}")
_FLOOR = Key("floor", "read", "the floor map (FloorMap)", default="{floor_map}")


# -- shared pieces --------------------------------------------------------------------------


def opened_cloud(cloud: Any, position: float) -> Any:
    """``cloud``, captured with its carrier shut, as the carrier stands opened to ``position``
    (:func:`~godhs_bt.mapping.carrier_box.opened_points`): the door where it is, no sweep."""
    from godhs_bt.mapping.carrier_box import opened_points
    from godhs_bt.planning.features import FootprintGrid
    from godhs_bt.planning.inspection import CarrierCloud

    points = opened_points(cloud.points, cloud.box, position)
    footprint = FootprintGrid.from_points(points, cloud.footprint.resolution_m)
    return CarrierCloud(cloud.carrier, points, footprint, cloud.box, f"{cloud.source}, opened", None)


@functools.lru_cache(maxsize=2)
def robot_model(urdf: str | None = None) -> tuple[Any, Any]:
    """(Kinematics, ArmReach) of DARKO, built once per process (the reach samples 4000 configurations)."""
    from godhs_bt.planning.chassis import ArmReach
    from godhs_bt.planning.kinematics import Kinematics
    from godhs_bt.robots.config import load_robot_config

    kinematics = Kinematics(load_robot_config(urdf) if urdf else load_robot_config())
    return kinematics, ArmReach.from_kinematics(kinematics)


def carrier_cloud(geometry: SceneGeometry, carrier: str, spacing_m: float = 0.01, swept: bool = False) -> Any:
    """The :class:`~godhs_bt.planning.inspection.CarrierCloud` of ``carrier`` from ``geometry``:
    its surfaces (M_C), their footprint (M_C*) and its box, the adapter from the world's
    CarrierSurface to the planner's CarrierCloud."""
    import numpy as np

    from godhs_bt.planning.inspection import CarrierCloud

    surface = geometry.carrier_surface(carrier, spacing_m, swept=swept)
    box = surface.box
    from godhs_bt.planning.features import FootprintGrid, checked_cloud

    points = checked_cloud(surface.points)
    # The sweep widens M_C* only (where the base must not stand), not M_C: a door half open
    # does not hide the inside from a camera once it is open.
    occupied = points if surface.sweep is None else np.concatenate([points, surface.sweep])
    source = f"the {surface.model}'s model surfaces every {spacing_m:g} m"
    footprint = FootprintGrid.from_points(occupied, MAP_RESOLUTION_M)
    return CarrierCloud(carrier, points, footprint, box, source, surface.sweep)


def floor_grid(floor: Any) -> Any:
    """The free cells of a :class:`~godhs_bt.capabilities.FloorMap` as a planner FootprintGrid."""
    from godhs_bt.planning.features import FootprintGrid

    r = floor.resolution_m
    return FootprintGrid(floor.free, (floor.offset_cells[0] * r, floor.offset_cells[1] * r), r)


def drive_space(
    floor: Any,
    heading_rad: float,
    cloud: Any = None,
    obstacles: Any = None,
    margin_m: float = 0.0,
    sweep: bool = False,
) -> Any:
    """The floor map's cells where the robot, driving at ``heading_rad`` with its arm folded, would
    touch something: its configuration space at that heading, as a bool grid of the floor's shape.

    The robot is two boxes (:func:`drive_obstacles`): the base's rectangle, which must keep off
    every occupied cell (the carrier as it is now among them: an open door), and the folded
    arm's overhang past the rear (:class:`~godhs_bt.planning.chassis.ArmOverhang`), 1 m up,
    which must keep off what stands at its height. Each occupied grid is dilated by its box
    turned to the heading, which is exact for a base that holds its heading. ``obstacles``:
    :func:`drive_obstacles` of this floor and cloud, when the caller has them already.
    ``margin_m``: the space grown by this much more, for a robot that keeps it to spare.
    ``sweep``: keep off the carrier's door's sweep too (see :func:`drive_obstacles`).
    """
    from godhs_bt.mapping.dilation import dilate

    kinematics, reach = robot_model()
    length, width = kinematics.config.base.footprint_m
    r = floor.resolution_m
    grow = round(margin_m / r)
    base_box = ((-length / 2, length / 2), (-width / 2, width / 2))
    occupied, tall = drive_obstacles(floor, cloud, reach.overhang, sweep) if obstacles is None else obstacles
    space = dilate(occupied, _drive_kernel(base_box, heading_rad, r, grow))
    if reach.overhang is not None and tall.any():
        arm_box = (reach.overhang.x_m, reach.overhang.y_m)
        space |= dilate(tall, _drive_kernel(arm_box, heading_rad, r, grow))
    return space


# The route planners' lattices by the content of the floor map and cloud they were made for (a
# few, some megabytes each), and the reachable grids by that and the start (tens of kilobytes
# each): every feature of a carrier gets a floor map object of its own (GetMappedCarrier makes
# one each time), of the same content while no contact was marked; DetermineEEPoses and
# DetermineCHPoses ask for the same grid one after the other; and a search of an explored home
# for another target asks for the grids the last one asked for, from the same poses.
LATTICES, REACHABLE = 4, 512
_LATTICES: Memo[list[Any]] = Memo(LATTICES)
_REACHABLE: Memo[tuple[Any]] = Memo(REACHABLE)


def reachable_grid(floor: Any, cloud: Any, start: Any) -> Any:
    """The cells a route of NavigateToCHPose from ``start`` (x, y, yaw) can end in, as a
    FootprintGrid (:meth:`~godhs_bt.mapping.lattice.LatticePlanner.reach_from` on the lattice
    without a margin, and on the map without the contacts marked on it, which a route gives up
    when they close the way); None when the start has no room on either (the base backs off
    before it plans). Remembered by the content of the floor map and cloud
    (:mod:`godhs_bt.planning.memo`): the lattices for later starts, the grid for this one."""
    start = tuple(float(v) for v in start)
    content = content_of(floor, cloud)
    key = (content, start)
    grid = _REACHABLE.get(key)
    if grid is None:
        maps = _LATTICES.get_or_make(content, lambda: _lattices(floor, cloud))
        grid = _reachable_grid(floor, maps, start)
        _REACHABLE.put(key, (grid,))
        return grid
    return grid[0]


def _lattices(floor: Any, cloud: Any) -> list[Any]:
    """The margin-free lattice planners of the floor map and of the map without its contacts."""
    maps = [floor] + ([floor.unmarked] if getattr(floor, "unmarked", None) is not None else [])
    return [lattice_planner(each, cloud, 0.0) for each in maps]


def _reachable_grid(floor: Any, planners: list[Any], start: tuple[float, ...]) -> Any:
    import numpy as np

    from godhs_bt.mapping.paths import PathError
    from godhs_bt.planning.features import FootprintGrid

    cells = None
    for planner in planners:
        try:
            reach = planner.reach_from(start)
        except PathError:
            continue
        cells = reach if cells is None else cells | reach
    if cells is None:
        return None
    r = floor.resolution_m
    return FootprintGrid(
        np.asarray(cells, dtype=bool), (floor.offset_cells[0] * r, floor.offset_cells[1] * r), r
    )


def drive_obstacles(floor: Any, cloud: Any, overhang: Any, sweep: bool = False) -> tuple[Any, Any]:
    """(what the base keeps off, what the folded arm keeps off) on the floor's grid.

    The base keeps off the floor's occupied cells and ``cloud``'s footprint: the carrier as it
    is now, an open door among its points. With ``sweep``, also where its door or drawer passes
    as it opens (:attr:`~godhs_bt.planning.inspection.CarrierCloud.sweep`): that is no place to
    stand while it opens (the approach to a door), but a route may cross it while the door is
    shut, as it is whenever the cloud has a sweep (a cloud of the carrier opened has its door
    among its points instead). A bathroom cabinet's sweep across the one passage between the
    sink and the cabinet cut the room in two. The arm, 1 m up, passes over a low carrier: it keeps off
    the occupied cells but those of the carrier, those where the floor map knows the top
    (:attr:`~godhs_bt.capabilities.FloorMap.top_m`) lies :data:`ARM_CLEARANCE_M` below the
    overhang, and it keeps off the cells where the carrier's cloud has points at the arm's
    height. What the map knows no height of counts as tall.
    """
    import numpy as np

    occupied = np.asarray(floor.occupied, dtype=bool).copy()
    low = np.zeros_like(occupied)
    top = getattr(floor, "top_m", None)
    if top is not None and overhang is not None:
        with np.errstate(invalid="ignore"):
            low = np.asarray(top) < overhang.z_m[0] - ARM_CLEARANCE_M
    if cloud is None:
        return occupied, occupied & ~low
    from godhs_bt.planning.features import FootprintGrid

    r = floor.resolution_m
    centres = cell_centres(floor).reshape(-1, 2)
    footprint, points = cloud.footprint, cloud.occupied_points
    if not sweep and getattr(cloud, "sweep", None) is not None:
        points = cloud.points
        footprint = FootprintGrid.from_points(points, cloud.footprint.resolution_m)
    carrier = footprint.covers(centres).reshape(occupied.shape)
    tall = occupied & ~_own_cells(floor, cloud, carrier) & ~low
    band = overhang.band(points, r) if overhang is not None else None
    if band is not None:
        tall |= band.covers(centres).reshape(occupied.shape)
    return occupied | carrier, tall


def _own_cells(floor: Any, cloud: Any, carrier: Any) -> Any:
    """The floor map's cells that are the carrier's: its footprint's (``carrier``), grown by
    :data:`OWN_CELLS_M` for the map's cells on its faces, but not past its back face (the wall
    it stands against). The map rounds a face out by a cell where the cloud's footprint does
    not: those cells, of no known height, stood for something tall at the arm's height, and a
    CH pose the folded arm reaches over the carrier's edge (a bathroom cabinet's side, between
    it and the toilet) had no room on the map."""
    from scipy import ndimage

    own = ndimage.binary_dilation(carrier, iterations=max(1, round(OWN_CELLS_M / floor.resolution_m)))
    box = getattr(cloud, "box", None)
    if box is not None:
        centres = cell_centres(floor)
        ahead = (centres[..., 0] - box.center_xy[0]) * math.cos(box.yaw_rad) + (
            centres[..., 1] - box.center_xy[1]
        ) * math.sin(box.yaw_rad)
        own &= carrier | (ahead >= -box.size_m[0] / 2)
    return own


def cell_centres(floor: Any) -> Any:
    """The (x, y) of every cell's centre of a floor map, (nx, ny, 2) [m]."""
    import numpy as np

    r = floor.resolution_m
    shape = np.asarray(floor.occupied).shape
    i, j = np.meshgrid(np.arange(shape[0]), np.arange(shape[1]), indexing="ij")
    return np.stack([(floor.offset_cells[0] + i + 0.5) * r, (floor.offset_cells[1] + j + 0.5) * r], -1)


def sight_columns(floor: Any, cloud: Any, points: Any, within_m: float) -> Any:
    """What else on the floor map hides the carrier from a camera, as
    :class:`~godhs_bt.planning.viewpoints.Occluder` columns: the occupied cells within
    ``within_m`` of the feature's ``points`` but the carrier's own (its footprint, grown by
    :data:`OWN_CELLS_M` for the map's cells on its faces, but not past its back face), each as
    high as the floor map knows it (:attr:`~godhs_bt.capabilities.FloorMap.top_m`), or a wall."""
    import numpy as np
    from scipy import ndimage

    from godhs_bt.planning.viewpoints import map_columns

    occupied = np.asarray(floor.occupied, dtype=bool)
    r = floor.resolution_m
    centres = cell_centres(floor)
    own = cloud.footprint.covers(centres.reshape(-1, 2)).reshape(occupied.shape)
    own = ndimage.binary_dilation(own, iterations=max(1, round(OWN_CELLS_M / r)))
    # ... but for what stands behind its back face: the wall a cabinet stands against, which
    # hides it from the room beyond.
    box = cloud.box
    ahead = (centres[..., 0] - box.center_xy[0]) * math.cos(box.yaw_rad) + (
        centres[..., 1] - box.center_xy[1]
    ) * math.sin(box.yaw_rad)
    own &= ahead >= -box.size_m[0] / 2
    around = np.asarray(points, dtype=float).reshape(-1, 3)[:, :2]
    return map_columns(
        occupied & ~own, floor.offset_cells, r, around, within_m, getattr(floor, "top_m", None)
    )


@functools.lru_cache(maxsize=512)
def _drive_kernel(
    box: tuple[tuple[float, float], tuple[float, float]], heading_rad: float, r: float, grow: int
) -> Any:
    """:func:`_box_kernel` grown by ``grow`` cells, built once per box, heading and margin: the
    route planners ask for the same few headings on every floor map. Read only."""
    from godhs_bt.mapping.dilation import grown

    kernel = grown(_box_kernel(box, heading_rad, r), grow)
    kernel.flags.writeable = False
    return kernel


def _box_kernel(box: tuple[tuple[float, float], tuple[float, float]], heading_rad: float, r: float) -> Any:
    """The structuring element that dilates obstacles into where the centre of ``box`` (in the
    base frame [m]) turned to ``heading_rad`` may not stand, on cells of ``r`` [m]."""
    import numpy as np

    (x0, x1), (y0, y1) = box
    xs = np.linspace(x0, x1, max(2, math.ceil((x1 - x0) / (r / 2)) + 1))
    ys = np.linspace(y0, y1, max(2, math.ceil((y1 - y0) / (r / 2)) + 1))
    local = np.stack(np.meshgrid(xs, ys, indexing="ij"), -1).reshape(-1, 2)
    cos, sin = math.cos(heading_rad), math.sin(heading_rad)
    world = local @ np.array([[cos, sin], [-sin, cos]])
    offsets = np.unique(np.round(world / r).astype(int), axis=0)
    reach = int(np.abs(offsets).max())
    kernel = np.zeros((2 * reach + 1, 2 * reach + 1), dtype=bool)
    # Dilation puts an obstacle's cell c into every cell c - o: a box at c - o covers c.
    kernel[reach - offsets[:, 0], reach - offsets[:, 1]] = True
    return kernel


def drive_planner(
    floor: Any,
    heading_rad: float,
    cloud: Any = None,
    margin_m: float = DRIVE_MARGIN_M,
    obstacles: Any = None,
    sweep: bool = False,
) -> Any:
    """A grid path planner for the robot holding ``heading_rad`` (its :func:`drive_space`), with
    ``margin_m`` to spare; with ``sweep``, off the carrier's door's sweep too (:func:`drive_obstacles`).

    Its start may lie in the dilated band: the robot stands where its arm overhangs the
    carrier it has just inspected, and leaves it straight ahead.
    """
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.paths import PathPlanner

    space = drive_space(floor, heading_rad, cloud, obstacles, sweep=sweep)
    grid = OccupancyGrid.from_masks(space, ~space & floor.free, floor.offset_cells, floor.resolution_m)
    return PathPlanner(grid, radius_m=0.0, margin_m=margin_m, start_tolerance_m=0.6)


Leg = tuple[list[tuple[float, float]], tuple[float, float, float]]


# How many routes a process remembers by the content of their floor map and cloud and their two
# ends (:func:`content_of`): a search of an explored home for another target drives the routes
# the last one drove, and each one planned takes tens of milliseconds of the tick.
ROUTES = 4096
_ROUTES: Memo[list[Leg]] = Memo(ROUTES)


def ch_route(
    floor: Any, cloud: Any, start: Any, goal: Any, planners: dict[float, Any] | None = None
) -> list[Leg]:
    """The base's motions from ``start`` to ``goal`` (x, y, yaw): (waypoints, target) legs; a
    route planned before on a floor map and cloud of the same content is remembered (a copy).
    See :func:`plan_route` for how it is planned.

    Raises:
        PathError: no path at all.
    """
    key = (content_of(floor, cloud), tuple(float(v) for v in start), tuple(float(v) for v in goal))
    legs = _ROUTES.get(key)
    if legs is None:
        legs = plan_route(floor, cloud, start, goal, planners)
        _ROUTES.put(key, legs)
    return copy.deepcopy(legs)


def plan_route(
    floor: Any, cloud: Any, start: Any, goal: Any, planners: dict[float, Any] | None = None
) -> list[Leg]:
    """The base's motions from ``start`` to ``goal`` (x, y, yaw): (waypoints, target) legs.

    Holding the start's heading to a place where the robot turns in place (its base's
    half-diagonal clear of every obstacle, its folded arm's reach clear of what stands at the
    arm's height), turning there, holding the goal's heading to the goal; the place is the
    one of least total path cost. When the headings agree, one path. When neither heading fits
    the whole way, a turn nearest each end and a heading that fits between. When the robot fits
    no such route, a path that keeps half the base's width clear, each segment driven lengthwise
    (turned in place at its start: a doorway passed narrow side first), on which the robot may
    touch something.

    A start or a goal inside the margin's band (a CH pose in a slot between a cabinet and a
    wall) is left or entered along a path without the margin, not in a straight line to the
    nearest cell with it, which may cut through the carrier.

    ``planners``: a cache of :func:`drive_planner` by heading and margin (and of what every
    heading shares: the obstacles, where the robot turns), for many routes on one floor and
    cloud (:func:`route_distances`, :func:`route_cache`).

    Raises:
        PathError: no path at all.
    """
    import numpy as np
    from scipy import ndimage

    from godhs_bt.mapping.paths import PathError

    sx, sy, syaw = (float(v) for v in start)
    gx, gy, gyaw = (float(v) for v in goal)
    final: Leg = ([], (gx, gy, gyaw))
    cache: dict[Any, Any] = {} if planners is None else planners

    def planner(heading: float, margin_m: float = DRIVE_MARGIN_M) -> Any:
        if (heading, margin_m) not in cache:
            cache[heading, margin_m] = drive_planner(floor, heading, cloud, margin_m, obstacles())
        return cache[heading, margin_m]

    def plan(heading: float, a: tuple[float, float], b: tuple[float, float]) -> list[tuple[float, float]]:
        points = [(float(x), float(y)) for x, y in planner(heading).plan(a, b).waypoints_m]
        lead, tail = [a], [b]
        if math.dist(points[0], a) > 1e-6:
            lead = _escape(planner(heading, 0.0), a, points[0])
        if math.dist(points[-1], b) > 1e-6:
            tail = _escape(planner(heading, 0.0), points[-1], b)
        return [*lead[:-1], *points, *tail[1:]]

    def obstacles() -> Any:
        # The same for every heading and every route on this floor and cloud.
        if "obstacles" not in cache:
            cache["obstacles"] = drive_obstacles(floor, cloud, robot_model()[1].overhang)
        return cache["obstacles"]

    def turnable() -> Any:
        """The cells where the robot can turn in place: its half-diagonal clear of every obstacle,
        its folded arm's reach clear of what stands at the arm's height."""
        if "turnable" not in cache:
            kinematics, reach = robot_model()
            length, width = kinematics.config.base.footprint_m
            occupied, tall = obstacles()
            r = floor.resolution_m
            clear = ndimage.distance_transform_edt(~occupied) * r >= math.hypot(length, width) / 2 + 0.05
            if reach.overhang is not None and tall.any():
                (x0, x1), (y0, y1) = reach.overhang.x_m, reach.overhang.y_m
                arm = max(math.hypot(x, y) for x in (x0, x1) for y in (y0, y1))
                clear &= ndimage.distance_transform_edt(~tall) * r >= arm + 0.05
            cache["turnable"] = clear
        return cache["turnable"]

    def place(costs: Any, what: str) -> tuple[float, float]:
        costs = np.where(turnable(), costs, np.inf)
        if not np.isfinite(costs).any():
            raise PathError(f"no place on the way where the robot can turn {what}")
        i, j = np.unravel_index(int(np.argmin(costs)), costs.shape)
        r = floor.resolution_m
        return ((floor.offset_cells[0] + i + 0.5) * r, (floor.offset_cells[1] + j + 0.5) * r)

    def via() -> list[Leg]:
        # Neither heading fits the whole way (a doorway the base passes only narrow side first):
        # turn where it can nearest the start, cross at a heading that fits, turn again nearest
        # the goal.
        first_turn = place(planner(syaw).costs_from((sx, sy)), "after the start")
        last_turn = place(planner(gyaw).costs_from((gx, gy)), "before the CH pose")
        best: tuple[float, float, list[tuple[float, float]]] | None = None
        for h in {round(math.remainder(syaw + k * math.pi / 2, math.tau), 9) for k in range(4)}:
            try:
                middle = plan(h, first_turn, last_turn)
            except PathError:
                continue
            length = sum(math.dist(a, b) for a, b in itertools.pairwise(middle))
            if best is None or length < best[0]:
                best = (length, h, middle)
        if best is None:
            raise PathError("no heading fits the way between the turns")
        _, h, middle = best
        return [
            *_legs(plan(syaw, (sx, sy), first_turn), syaw),
            ([], (first_turn[0], first_turn[1], h)),
            *_legs(middle, h),
            ([], (last_turn[0], last_turn[1], gyaw)),
            *_legs(plan(gyaw, last_turn, (gx, gy)), gyaw),
            final,
        ]

    try:
        ahead = planner(syaw)
        if abs(math.remainder(gyaw - syaw, math.tau)) <= AT_POSE_RAD:
            return [*_legs(plan(syaw, (sx, sy), (gx, gy)), syaw), final]
        behind = planner(gyaw)
        turn = place(ahead.costs_from((sx, sy)) + behind.costs_from((gx, gy)), "to the CH pose's heading")
        first, second = plan(syaw, (sx, sy), turn), plan(gyaw, turn, (gx, gy))
        return [*_legs(first, syaw), ([], (turn[0], turn[1], gyaw)), *_legs(second, gyaw), final]
    except PathError:
        pass
    try:
        return via()
    except PathError:
        pass
    # No single place on the way to turn in: turn a little and move a little (a tight kitchen),
    # on the lattice of headings; without the margin where the margin leaves no way.
    failure: PathError | None = None
    for margin_m in (DRIVE_MARGIN_M, 0.0):
        if ("lattice", margin_m) not in cache:
            cache["lattice", margin_m] = lattice_planner(floor, cloud, margin_m, obstacles())
        try:
            route = cache["lattice", margin_m].plan((sx, sy, syaw), (gx, gy, gyaw))
        except PathError as exc:
            failure = failure or exc
            continue
        return [([], pose) for pose in route.poses[1:]]
    assert failure is not None
    raise failure


def lattice_planner(floor: Any, cloud: Any, margin_m: float = DRIVE_MARGIN_M, obstacles: Any = None) -> Any:
    """A :class:`~godhs_bt.mapping.lattice.LatticePlanner` over the floor map for the robot with its
    arm folded: at each heading, its :func:`drive_space` grown by ``margin_m``, and what the
    floor map does not know to be free; it turns only where :data:`TURN_MARGIN_M` is to spare."""
    import numpy as np

    from godhs_bt.mapping.lattice import LatticePlanner

    kinematics, _ = robot_model()
    length, width = kinematics.config.base.footprint_m
    r = floor.resolution_m
    unknown = ~np.asarray(floor.free, dtype=bool)
    shared = drive_obstacles(floor, cloud, robot_model()[1].overhang) if obstacles is None else obstacles

    def blocked(heading_rad: float, margin: float = margin_m) -> Any:
        return drive_space(floor, heading_rad, cloud, shared, margin) | unknown

    def turn_blocked(heading_rad: float) -> Any:
        return blocked(heading_rad, TURN_MARGIN_M)

    origin = (floor.offset_cells[0] * r, floor.offset_cells[1] * r)
    turns = turn_blocked if margin_m < TURN_MARGIN_M else None
    return LatticePlanner(blocked, origin, r, math.hypot(length, width) / 2, turn_blocked=turns)


def _escape(planner: Any, a: tuple[float, float], b: tuple[float, float]) -> list[tuple[float, float]]:
    """From ``a`` to ``b`` on ``planner`` (without a margin), or straight where it finds no path."""
    from godhs_bt.mapping.paths import PathError

    try:
        points = [(float(x), float(y)) for x, y in planner.plan(a, b).waypoints_m]
    except PathError:
        return [a, b]
    return [a, *points[1:-1], b]


def _legs(points: list[tuple[float, float]], heading_rad: float) -> list[Leg]:
    """A path's points (the start first) as base motions, one per straight segment, holding
    ``heading_rad``.

    A motion through waypoints passes each within 0.15 m and swings round it at speed, which
    puts the base's corner into the furniture a path skirts (a coffee table beside a sofa);
    stopping at each corner drives the path as planned, and as long as :func:`route_distances`
    says.
    """
    return [([], (x, y, heading_rad)) for x, y in points[1:]]


def depart_pose(floor: Any, cloud: Any, pose: Any, depart_m: float) -> tuple[float, float, float]:
    """Where NavigateToCHPose's step out of ``pose`` ends: ``depart_m`` ahead, or ``pose`` itself
    when the base's rectangle there (with :data:`DEPART_MARGIN_M`) is off the free floor or on
    the carrier (the world would refuse it, or the base touch a neighbour on the way)."""
    import numpy as np

    from godhs_bt.planning.chassis import CHPose, base_footprint_points

    x, y, yaw = (float(v) for v in pose)
    ahead = (x + depart_m * math.cos(yaw), y + depart_m * math.sin(yaw), yaw)
    kinematics, _ = robot_model()
    points = base_footprint_points(CHPose(*ahead), kinematics.config.base.footprint_m, DEPART_MARGIN_M, 0.05)
    free = floor_grid(floor).covers(points).all() and not np.any(cloud.footprint.covers(points))
    return ahead if depart_m > 0 and free else (x, y, yaw)


def route_distances(floor: Any, cloud: Any, depart_m: float = 0.4) -> Callable[[Any], Any]:
    """N x 3 poses (x, y, yaw) -> N x N lengths of what NavigateToCHPose drives from each to each [m].

    The optimal order's CH metric (SortPoses) and Table II's yardstick (``bench planner``): the
    step out (:func:`depart_pose`) and the :func:`ch_route` from there, which holds a heading
    and turns only where the robot can, so it is longer than a path on the grid and not the
    same both ways. A pair with no route costs its straight line plus 1 km, so that a tour
    takes it last.
    """
    import numpy as np

    from godhs_bt.mapping.paths import PathError

    def distances(nodes: Any) -> Any:
        nodes = np.asarray(nodes, dtype=float).reshape(-1, 3)
        planners: dict[float, Any] = {}
        matrix = np.zeros((len(nodes), len(nodes)))
        for a in range(len(nodes)):
            start = depart_pose(floor, cloud, nodes[a], depart_m)
            step = math.hypot(start[0] - nodes[a][0], start[1] - nodes[a][1])
            for b in range(len(nodes)):
                if a == b:
                    continue
                try:
                    legs = ch_route(floor, cloud, start, nodes[b], planners)
                except PathError:
                    matrix[a, b] = float(np.linalg.norm(nodes[b, :2] - nodes[a, :2])) + 1e3
                    continue
                points = [start[:2], *(p for waypoints, target in legs for p in (*waypoints, target[:2]))]
                matrix[a, b] = step + float(np.linalg.norm(np.diff(np.array(points), axis=0), axis=1).sum())
        return matrix

    return distances


class _Stage(Behaviour):
    """A planning stage: its work on a worker thread, RUNNING until done; GodhsErrors are reasons.

    Subclasses give ``work()``, run on the thread, and ``done(result)``, run in the tick, which
    writes and returns the feedback. Not registered itself.
    """

    _future: concurrent.futures.Future[Any] | None = None

    def work(self) -> Any:
        raise NotImplementedError

    def done(self, result: Any) -> str:
        raise NotImplementedError

    def initialise(self) -> None:
        self._future = _POOL.submit(self.work)
        # The runner paces the world's time by pending work as by a pending query (llm_time):
        # by default a robot waits as long for its planner as the planner takes.
        self.services.pending_queries.add(self._future)

    def update(self) -> Status:
        future = self._future
        if future is None or not future.done():
            self.feedback_message = "planning"
            return Status.RUNNING
        self.services.pending_queries.discard(future)
        self._future = None
        try:
            result = future.result()
        except GodhsError as exc:
            return self.refuse(str(exc))
        finally:
            self._release()
        self.feedback_message = self.done(result)
        return Status.SUCCESS

    def _release(self) -> None:
        """Let go of the inputs the work was given: the behaviour stays in the tree for the rest of
        the episode, one per carrier feature, and would hold every feature's cloud, floor map and
        plans (some megabytes each) to its end."""
        for name in ("_args", "_inputs"):
            if name in self.__dict__:
                setattr(self, name, None)

    def refuse(self, reason: str) -> Status:
        """FAILURE with ``reason`` as the feedback, on the blackboard and as an error event."""
        self.feedback_message = reason
        self.write("reason", f"{self.name}: {reason}")
        self.events.emit("error", node=self.name, message=reason)
        return Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if self._future is not None:
            # The thread cannot be interrupted; its result is dropped.
            self._future.cancel()
            self.services.pending_queries.discard(self._future)
            self._future = None

    def options(self) -> Any:
        from godhs_bt.planning.inspection import InspectionOptions
        from godhs_bt.planning.viewpoints import CameraModel

        kinematics, _ = robot_model()
        config = kinematics.config
        fov = tuple(self.p.fov_deg) if self.p.fov_deg else config.camera.fov_deg
        return InspectionOptions(CameraModel(fov[0], fov[1], config.camera.near_m, self.p.max_depth_m))


_CAMERA_PARAMS = (
    Param(
        "fov_deg",
        list,
        "[horizontal, vertical] field of view to plan for (deg); [] for darko.yaml's",
        default=[],
    ),
    Param("max_depth_m", float, "the farthest a feature point counts as seen (m)", default=1.5, minimum=0.1),
)


# -- the stages -----------------------------------------------------------------------------


class GetCarrierCloud(_Stage):
    """M_C and M_C* of a carrier and the floor map, from the world's model of the scene: SUCCESS at once.

    Stands in for the mapping's GetCarrierPCL (see the module docstring). FAILURE with the
    reason for a carrier the world does not know.
    """

    type_id = "GetCarrierCloud"
    params = (
        Param("carrier", str, "the carrier (its name in the world)"),
        Param("spacing_m", float, "the spacing of the cloud's points (m), at most half the occluder's voxel",
              default=0.01, minimum=0.002),
        Param("swept", bool, "add the door's or drawer's sweep from closed to open to the footprint, "
              "so that CH poses leave it room to open", default=True),
    )  # fmt: skip
    keys = (
        Key("cloud", "write", "the carrier's cloud (CarrierCloud)", default="{carrier_cloud}"),
        Key("floor", "write", "the floor map (FloorMap)", default="{floor_map}"),
        Key("opening", "write", "what opens the carrier: door, drawer, or '' for nothing (a shelf, a table)",
            default="{carrier_opening}"),
        _REASON,
    )  # fmt: skip
    requires = (SceneGeometry,)

    def initialise(self) -> None:
        self._future = None

    def update(self) -> Status:
        geometry = self.capability(SceneGeometry)
        try:
            cloud = carrier_cloud(geometry, self.p.carrier, self.p.spacing_m, self.p.swept)
            floor = geometry.floor_map(MAP_RESOLUTION_M)
        except GodhsError as exc:
            return self.refuse(str(exc))
        self.write("cloud", cloud)
        self.write("floor", floor)
        self.write("opening", cloud.box.opening)
        self.feedback_message = (
            f"{len(cloud.points)} points, {int(cloud.footprint.cells.sum())} footprint cells"
        )
        return Status.SUCCESS


class PredictFeatureMap(_Stage):
    """M_F of one feature of the carrier (top, bottom, sides, inside): SUCCESS at once.

    FAILURE with the reason for a degenerate cloud or a feature the carrier has not (an inside
    without an opening or shelves, sides with no free floor beside it).
    """

    type_id = "PredictFeatureMap"
    params = (Param("feature", str, "the feature", choices=FEATURES),)
    keys = (
        _CLOUD,
        _FLOOR,
        Key("feature_map", "write", "the feature's points (FeatureMap)", default="{feature_map}"),
        _REASON,
    )

    def initialise(self) -> None:
        self._future = None

    def update(self) -> Status:
        from godhs_bt.planning.features import predict_feature_map

        cloud = self.read("cloud")
        try:
            feature = predict_feature_map(
                self.p.feature, cloud.points, cloud.footprint, cloud.box, floor=floor_grid(self.read("floor"))
            )
        except GodhsError as exc:
            return self.refuse(str(exc))
        self.write("feature_map", feature)
        self.feedback_message = f"{len(feature)} points of {self.p.feature}"
        return Status.SUCCESS


class DetermineEEPoses(_Stage):
    """EE (camera) poses that together see the feature, among those the arm can reach: RUNNING, then SUCCESS.

    FAILURE with the reason when no candidate is within reach or none sees the feature.
    """

    type_id = "DetermineEEPoses"
    params = (
        *_CAMERA_PARAMS,
        Param("occlusion", bool, "test sight lines against the carrier; false plans where to stand before "
              "a door is opened (the inside is hidden behind it)", default=True),
    )  # fmt: skip
    keys = (
        _CLOUD,
        _FLOOR,
        Key("feature_map", "read", "the feature's points", default="{feature_map}"),
        Key("ee_plan", "write", "the EE poses and what each sees (EEPlan)", default="{ee_plan}"),
        _REASON,
    )

    def initialise(self) -> None:
        start = self.world.base_pose() if isinstance(self.world, Base) else None
        self._args = (self.read("cloud"), self.read("feature_map"), self.read("floor"), self.options(), start)
        super().initialise()

    def work(self) -> Any:
        from godhs_bt.planning.chassis import FreeSpace
        from godhs_bt.planning.inspection import ee_stage

        from .plan_memo import PLAN_MEMO, inputs_digest

        cloud, feature, floor, options, start = self._args
        kinematics, reach = robot_model()
        occlusion = self.p.occlusion
        # The EE poses kept are those a CH candidate reaches, and DetermineCHPoses keeps to the
        # candidates a route from here can end at: so does this stage.
        reachable = reachable_grid(floor, cloud, start) if start is not None else None

        def make() -> Any:
            free = FreeSpace(grid=floor_grid(floor), reachable=reachable)
            depth = options.camera.max_depth_m
            columns = sight_columns(floor, cloud, feature.points, depth) if occlusion else None
            plan = ee_stage(
                cloud, feature, free, kinematics, reach, options, occlusion=occlusion, columns=columns
            )
            return plan[0]

        key = inputs_digest("ee", cloud, feature, floor, reachable, options, occlusion)
        return PLAN_MEMO.ee_plan(key, make)

    def done(self, result: Any) -> str:
        self.write("ee_plan", result)
        note = f" ({result.reason})" if result.reason else ""
        return f"{len(result.poses)} EE poses cover {result.share:.0%}{note}"


class DetermineCHPoses(_Stage):
    """CH poses from which the arm reaches the EE poses, each pair verified by IK: RUNNING, then SUCCESS.

    FAILURE with the reason when no free CH pose stands round the carrier, none reaches an EE
    pose, or IK fails for every EE pose.
    """

    type_id = "DetermineCHPoses"
    keys = (
        _CLOUD,
        _FLOOR,
        Key(
            "ee_plan",
            "readwrite",
            "the EE poses; written with the replacements of those IK refused",
            default="{ee_plan}",
        ),
        Key("ch_plan", "write", "the CH poses and their EE poses with IK (CHPlan)", default="{ch_plan}"),
        _REASON,
    )

    def initialise(self) -> None:
        start = self.world.base_pose() if isinstance(self.world, Base) else None
        self._args = (self.read("cloud"), self.read("ee_plan"), self.read("floor"), start)
        super().initialise()

    def work(self) -> Any:
        from godhs_bt.planning.chassis import FreeSpace
        from godhs_bt.planning.inspection import InspectionOptions, ch_stage
        from godhs_bt.planning.viewpoints import CameraModel

        from .plan_memo import PLAN_MEMO, inputs_digest

        cloud, ee, floor, start = self._args
        kinematics, reach = robot_model()
        options = InspectionOptions(CameraModel.from_config(kinematics.config))
        # Only where a route from here can end: a CH pose beyond an opened door that closes the
        # way to it was planned, and no route reached it.
        reachable = reachable_grid(floor, cloud, start) if start is not None else None
        free = FreeSpace(grid=floor_grid(floor), reachable=reachable)
        inputs = inputs_digest("ch", cloud, floor, reachable, options)
        return PLAN_MEMO.ch_plan(
            ee, inputs, lambda plan: ch_stage(cloud, plan, free, kinematics, reach, options)
        )

    def done(self, result: Any) -> str:
        ee, ch = result
        self.write("ee_plan", ee)
        self.write("ch_plan", ch)
        pairs = sum(len(a) for a in ch.assignments)
        unreached = f", {len(ch.unreached)} EE poses unreached" if ch.unreached else ""
        return f"{len(ch.poses)} CH poses reach {pairs} EE poses{unreached}"


class SortPoses(_Stage):
    """Order the plan's CH and EE poses and write it as views to visit: RUNNING, then SUCCESS.

    ``order``: ``unsorted`` (the planner's own), ``ee`` (lexicographic EE poses per CH pose),
    ``ch`` (CH poses by polar angle round the carrier, eq. 4), ``both`` (the paper's) or
    ``optimal`` (the shortest tours): CH distances are the routes NavigateToCHPose drives
    (:func:`route_distances`, with its default step out), EE distances the camera's path as
    the arm moves between the IK solutions (``camera_distances``).
    """

    type_id = "SortPoses"
    params = (Param("order", str, "the order", default="both", choices=ORDERS),)
    keys = (
        _CLOUD,
        _FLOOR,
        Key("ee_plan", "read", "the EE poses", default="{ee_plan}"),
        Key("ch_plan", "read", "the CH poses", default="{ch_plan}"),
        Key("plan", "write", "the ordered plan: {carrier, order, views: [{id, ch, ee, joints}]}",
            default="{pose_plan}", log=False),
        _REASON,
    )  # fmt: skip
    requires = (Base,)

    def initialise(self) -> None:
        self._args = (
            self.read("cloud"),
            self.read("ee_plan"),
            self.read("ch_plan"),
            self.read("floor"),
            self.capability(Base).base_pose(),
        )
        super().initialise()

    def work(self) -> Any:
        from godhs_bt.planning.inspection import InspectionPlan, camera_distances, sort_plan

        cloud, ee, ch, floor, start = self._args
        plan = InspectionPlan(cloud.carrier, None, ee, ch, (0, 0), {})  # type: ignore[arg-type]
        arc = camera_distances(robot_model()[0])
        steps = sort_plan(plan, self.p.order, start, cloud.centroid_xy, route_distances(floor, cloud), arc)
        return plan_views(cloud.carrier, self.p.order, steps)

    def done(self, result: Any) -> str:
        self.write("plan", result)
        views = result["views"]
        return f"{len({v['ch_index'] for v in views})} CH poses, {len(views)} views, order {self.p.order}"


def plan_views(carrier: str, order: str, steps: Any) -> dict[str, Any]:
    """An ordered plan as plain data for the blackboard and the log: one view per EE pose."""
    kinematics, _ = robot_model()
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


# -- motions and the check ------------------------------------------------------------------


class NavigateToCHPose(Behaviour):
    """Drive the base to a CH pose: arm folded home, a back off when needed, a step out, then a
    route on the floor map.

    The base first steps ``depart_m`` forward (away from the carrier its arm faced), then
    follows :func:`ch_route`: holding its heading to a place where it can turn in place, turning
    there, and holding the CH pose's heading to it. A base that holds its heading is planned
    for exactly, as its rectangle and the folded arm's overhang past its rear
    (:func:`drive_space`); turning sweeps both round, which only the place chosen for it leaves
    room for. The depart step is left out where :func:`depart_pose` finds no room for it on
    the floor map, or the world refuses it (something in front). The route's corners are
    driven one straight motion each.

    Recoveries, each logged as a ``recovery`` event with why, so that one contact does not
    fail every route planned after it:

    * the arm cannot fold (it touches what it inspected): the base steps ``depart_m`` ahead,
      away from it, where the floor map has room, and the arm folds again;
    * the base stands where the floor map has no room for it (it stopped against something,
      or a contact was marked there): it backs off in a straight line to the nearest pose at
      its heading that is free (:func:`free_pose`), before it plans;
    * a motion is blocked: the base backs off :data:`BACKOFF_STEP_M` the way it came, and the
      cells before its leading side are marked occupied in ``{contacts}`` and the floor map
      (:func:`mark_contacts`), so that routes planned after keep off what the map did not
      show (a door left open, furniture the LiDAR saw only in part). The behaviour then fails
      with the reason;
    * a leg of the route is refused (its end would put the base into something the map does not
      show): the leading side of the base's outline there is marked the same way and the route
      planned again from where the base stands, up to :data:`MAX_REPLANS` times;
    * no route leads there on the map with the contacts marked, but one does without them (a
      contact at a doorway's jamb closed the doorway on the map): the contacts are forgotten,
      logged as a recovery, and the base drives that route.

    RUNNING while the arm or the base moves, SUCCESS at the pose (at once when already there),
    FAILURE with the reason when no route leads there or a motion is blocked or refused.
    """

    type_id = "NavigateToCHPose"
    params = (
        Param("pose", list, "the CH pose [x, y, theta] (m, m, rad)"),
        Param("depart_m", float, "the straight step out of the last pose, ahead (m)", default=0.4,
              minimum=0.0),
    )  # fmt: skip
    keys = (
        Key("floor", "readwrite", "the floor map (FloorMap); written with the contacts marked",
            default="{floor_map}"),
        _CLOUD,
        Key("contacts", "readwrite", "[x, y] points where the base touched what the map did not show",
            default="{contacts}"),
        _REASON,
    )  # fmt: skip
    requires = (Base, Arm)

    def initialise(self) -> None:
        self.motion: Motion | None = None
        self.phases: list[str] = []
        self.legs: list[tuple[list[tuple[float, float]], tuple[float, float, float]]] = []
        self._recovered: set[str] = set()
        self._leg_from: tuple[float, float, float] | None = None
        self._leg_target = (0.0, 0.0, 0.0)
        self._replans = 0
        self._failure = ""
        self._opened_cloud: tuple[Any, Any] = (None, None)
        x, y, yaw = self.capability(Base).base_pose()
        tx, ty, tyaw = (float(v) for v in self.p.pose)
        if math.hypot(tx - x, ty - y) > AT_POSE_M or abs(math.remainder(tyaw - yaw, math.tau)) > AT_POSE_RAD:
            self.phases = ["arm", "free", "depart", "route"]
            self.motion = self.capability(Arm).move_arm("home")

    def update(self) -> Status:
        while True:
            if not self.phases:
                x, y, yaw = self.capability(Base).base_pose()
                self.feedback_message = f"at ({x:.2f}, {y:.2f}, {yaw:.2f})"
                return Status.SUCCESS
            assert self.motion is not None
            if self.motion.state is MotionState.RUNNING:
                self.feedback_message = f"{self.phases[0]}: {self.motion.feedback}"
                return Status.RUNNING
            phase = self.phases[0]
            base = self.capability(Base)
            x, y, yaw = base.base_pose()
            state = self.motion.state
            if phase == "back off":
                # The step back after a blocked motion: the behaviour fails with that reason.
                if state is not MotionState.SUCCEEDED:
                    return self._refuse(f"{self._failure}; backing off failed too: {self.motion.reason}")
                return self._refuse(f"{self._failure}; backed off {BACKOFF_STEP_M:g} m")
            if phase == "arm" and state is not MotionState.SUCCEEDED and "arm" not in self._recovered:
                self._recovered.add("arm")
                floor, cloud = self.read("floor"), self._cloud()
                steps = (depart_pose(floor, cloud, (x, y, yaw), d) for d in (self.p.depart_m, BACKOFF_STEP_M))
                # Where the floor map has no room ahead (the carrier it inspected is not the one
                # the map holds now), the short step all the same: the world stops it on contact.
                ahead = (x + BACKOFF_STEP_M * math.cos(yaw), y + BACKOFF_STEP_M * math.sin(yaw), yaw)
                step = next((s for s in steps if s != (x, y, yaw)), ahead)
                self._recover(
                    f"the arm cannot fold ({self.motion.reason}): stepping the base "
                    f"{math.dist(step[:2], (x, y)):.2f} m ahead, away from it, to fold again"
                )
                self.phases[:0] = ["unfold"]
                self.motion = base.move_base(step)
                continue
            if phase == "unfold":
                # Whether or not the step ahead succeeded, the arm tries to fold once more.
                self.phases.pop(0)
                self.motion = self.capability(Arm).move_arm("home")
                continue
            optional = phase in ("depart", "free") and state is MotionState.REFUSED
            if state is MotionState.REFUSED and phase == "route" and self._replans < MAX_REPLANS:
                self._replans += 1
                self._mark_refused((x, y))
                continue
            if state is not MotionState.SUCCEEDED and not optional:
                if state is MotionState.BLOCKED and self._leg_from is not None:
                    return self._back_off(f"{phase}: {self.motion.reason}", (x, y, yaw))
                return self._refuse(f"{phase}: {self.motion.reason}")
            if phase == "arm":
                self.phases.pop(0)
                floor, cloud = self.read("floor"), self._cloud()
                target = free_pose(floor, cloud, (x, y, yaw), planners=route_cache(floor, cloud))
                if target is None:
                    self._recover(
                        f"the base at ({x:.2f}, {y:.2f}) has no room on the floor map and no free pose "
                        f"lies within {BACKOFF_M:g} m: planning from where it stands"
                    )
                elif target != (x, y, yaw):
                    self._recover(
                        f"the base at ({x:.2f}, {y:.2f}) has no room on the floor map (it stopped against "
                        f"something): backing off {math.dist(target[:2], (x, y)):.2f} m to "
                        f"({target[0]:.2f}, {target[1]:.2f}) before planning"
                    )
                    self._move(base, target)
                    continue
                phase = self.phases[0]
            if phase == "free":
                self.phases.pop(0)
                # Decided on the floor map as route_distances decides it, so that the tour's
                # lengths are what the base drives.
                step = depart_pose(self.read("floor"), self._cloud(), (x, y, yaw), self.p.depart_m)
                self._move(base, step)
                continue
            if phase == "depart":
                self.phases.pop(0)
                try:
                    floor, cloud = self.read("floor"), self._cloud()
                    self.legs = ch_route(floor, cloud, (x, y, yaw), self.p.pose, route_cache(floor, cloud))
                except GodhsError as exc:
                    legs = self._route_unmarked(floor, cloud, (x, y, yaw))
                    if legs is None:
                        return self._refuse(f"no route to the CH pose: {exc}")
                    self.legs = legs
                    self._recover(
                        f"no route on the floor map with the contacts marked so far ({exc}): they close "
                        "the way, so they are forgotten and the route is planned on the map without them"
                    )
            if not self.legs:
                self.phases.pop(0)
                continue
            waypoints, target = self.legs.pop(0)
            self._move(base, target, waypoints)

    def _cloud(self) -> Any:
        """The carrier's cloud as the world stands now. A cloud planned with the carrier shut
        (it has a sweep, which routes may cross) while its door or drawer stands open, left so
        by a plan that failed after it opened it, gets the door where it stands: else the
        routes cross the open door and the base runs into it."""
        cloud = self.read("cloud")
        box = getattr(cloud, "box", None)
        if getattr(cloud, "sweep", None) is None or box is None or not box.opening:
            return cloud
        if not isinstance(self.world, Articulation):
            return cloud
        handle = self.world.articulated_at(float(box.center_xy[0]), float(box.center_xy[1]))
        if handle is None:
            return cloud
        position = float(self.world.carrier_state(handle).position)
        if abs(position) < SHUT_POSITION:
            return cloud
        key = (id(cloud), round(position, 3))
        if self._opened_cloud[0] != key:
            self._opened_cloud = (key, opened_cloud(cloud, position))
        return self._opened_cloud[1]

    def _move(self, base: Any, target: Any, waypoints: Any = ()) -> None:
        self._leg_from = base.base_pose()
        self._leg_target = (float(target[0]), float(target[1]), float(target[2]))
        self.motion = base.move_base(target, waypoints)

    def _route_unmarked(self, floor: Any, cloud: Any, start: tuple[float, float, float]) -> list[Leg] | None:
        """The route on the floor map without the contacts marked on it, which then replaces the
        map and the contacts (they are forgotten); None when there were none or it has no route
        either. A contact at a doorway's jamb, marked a cell or two into the opening, can close
        the doorway on the map for good, and with it every room behind."""
        unmarked = getattr(floor, "unmarked", None)
        if unmarked is None:
            return None
        try:
            legs = ch_route(unmarked, cloud, start, self.p.pose, route_cache(unmarked, cloud))
        except GodhsError:
            return None
        self.write("floor", unmarked)
        self.write("contacts", [])
        return legs

    def _mark_refused(self, here: tuple[float, float]) -> None:
        """A leg the world refused (its end puts the base into something the map does not show,
        low furniture the LiDAR passes over): the leading side of the base's outline there is
        marked like a contact, and the route is planned again from here on the marked map."""
        assert self.motion is not None
        tx, ty, tyaw = self._leg_target
        heading = math.atan2(ty - here[1], tx - here[0]) if math.dist((tx, ty), here) > 1e-6 else tyaw
        self._mark(contact_points((tx, ty, tyaw), heading, depth_m=0.0))
        self._recover(
            f"route: {self.motion.reason}: marked the refused leg's leading side on the floor map, "
            f"planning again ({self._replans} of {MAX_REPLANS})"
        )
        self.phases = ["depart", "route"]
        self.legs = []

    def _mark(self, points: Any) -> None:
        """Add ``points`` (N x 2 [m]) to ``{contacts}`` and mark them occupied on the floor map."""
        marked = [[round(float(px), 3), round(float(py), 3)] for px, py in points]
        self.write("contacts", [*list(self.read("contacts", None) or []), *marked])
        floor = self.read("floor", None)
        if floor is not None:
            self.write("floor", mark_contacts(floor, points))

    def _back_off(self, reason: str, pose: tuple[float, float, float]) -> Status:
        """Mark the contact, step back away from it (the way the blocked motion came when the
        world does not say where it touched), then fail with ``reason``."""
        import numpy as np

        assert self._leg_from is not None
        x, y, yaw = pose
        fx, fy, _ = self._leg_from
        tx, ty, _ = self._leg_target
        travelled = math.hypot(x - fx, y - fy)
        touched = np.asarray(getattr(self.motion, "contacts_m", ()), dtype=float).reshape(-1, 2)
        if len(touched):
            # The world says where the base touched: it backs away from there. The way it came
            # would be wrong for a corner that a turn swept into an open door, and a turn moves
            # the base's centre a little too.
            cx, cy = touched.mean(axis=0)
            heading = math.atan2(float(cy) - y, float(cx) - x)
        elif travelled < 1e-3:
            # Blocked at once: the way it was going is the motion's target.
            heading = math.atan2(ty - y, tx - x)
        else:
            heading = math.atan2(y - fy, x - fx)
        points = contact_points((x, y, yaw), heading)
        if len(touched):
            # The world says where the base touched: only the leading side there is marked, so a
            # corner that touched a door's jamb does not close the doorway on the map.
            gaps = np.linalg.norm(points[:, None, :] - touched[None, :, :], axis=2).min(axis=1)
            near = gaps <= CONTACT_SPAN_M
            points = points[near] if near.any() else points
        self._mark(points)
        back = (x - BACKOFF_STEP_M * math.cos(heading), y - BACKOFF_STEP_M * math.sin(heading), yaw)
        self._recover(
            f"{reason}: marked the contact on the floor map, backing off {BACKOFF_STEP_M:g} m to "
            f"({back[0]:.2f}, {back[1]:.2f})"
        )
        self._failure = reason
        self.phases = ["back off"]
        self._leg_from = None
        self.motion = self.capability(Base).move_base(back)
        return self.update()

    def _recover(self, message: str) -> None:
        self.events.emit("recovery", node=self.name, message=message)

    def _refuse(self, reason: str) -> Status:
        self.feedback_message = reason
        self.write("reason", f"{self.name}: {reason}")
        self.events.emit("error", node=self.name, message=reason)
        return Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        motion = getattr(self, "motion", None)
        if new_status == Status.INVALID and motion is not None and not motion.state.done:
            self.capability(Base).stop_base()
            self.capability(Arm).stop_arm()


# How far a start the floor map has no room for may back off to a free pose [m]: as far as the
# path planner's start tolerance, so that what it would have escaped is now a checked motion.
BACKOFF_M = 0.6
# How far along the base's leading side from where the world says it touched a contact is
# marked [m].
CONTACT_SPAN_M = 0.15
# How often a route a leg of which the world refused is planned again, the leg marked [count].
MAX_REPLANS = 2
# The step back after a blocked motion [m]: off the contact, two cells of the floor map.
BACKOFF_STEP_M = 0.1
# How far before the base's leading side a contact is marked [m]: one floor-map cell.
CONTACT_DEPTH_M = 0.05


# How many floor maps and clouds keep their route caches: the carrier being inspected, and the
# one before (a route back to it after a step out).
ROUTE_CACHES = 2
_ROUTE_CACHES: Memo[dict[Any, Any]] = Memo(ROUTE_CACHES)
# The last floor map and cloud each thread digested, by identity, with their digest: a behaviour
# asks for its routes at each of its phases, and SortPoses for every pair of its CH poses, with
# the same objects (the planner's thread and the tick's each with their own). Weak references:
# the planner's threads outlive the episode, whose maps are not to be kept past its end.
_LAST_DIGESTED = threading.local()


def content_of(floor: Any, cloud: Any) -> str:
    """The :func:`~godhs_bt.planning.memo.digest` of a floor map and cloud, the last one of this
    thread by identity. Floor maps and clouds are never changed in place (a contact marked is a
    new floor map)."""
    import weakref

    from godhs_bt.planning.memo import digest

    last = getattr(_LAST_DIGESTED, "pair", None)
    if last is not None and last[0]() is floor and last[1]() is cloud:
        return str(last[2])
    content = digest(floor, cloud)
    try:
        _LAST_DIGESTED.pair = (weakref.ref(floor), weakref.ref(cloud), content)
    except TypeError:  # an object without weak references (None for no cloud) is digested each time
        _LAST_DIGESTED.pair = None
    return content


def route_cache(floor: Any, cloud: Any) -> dict[Any, Any]:
    """The :func:`ch_route` cache of this floor map and cloud, so that the routes round a carrier
    plan on planners built once. Kept by content (:func:`content_of`): each feature's
    GetCarrierCloud reads a new floor map and cloud from the world, equal to the last ones while
    nothing moved, and the features of one carrier (its top, its inside, its sides) then share
    their planners (in a random search of the studio, 200 of 322 planners built were ones built
    before). The last :data:`ROUTE_CACHES` are kept."""
    cache: dict[Any, Any] = _ROUTE_CACHES.get_or_make(content_of(floor, cloud), dict)
    return cache


def forget_routes() -> None:
    """Drop the :func:`route_cache` and the lattices of :func:`reachable_grid`: their floor maps,
    clouds and planners belong to the episode that drove on them, and would stay in memory into
    the next episode (and the next home's exploration). The grids and the routes remembered, a
    few kilobytes each, stay for the next search."""
    _LAST_DIGESTED.pair = None
    for memo in (_ROUTE_CACHES, _LATTICES):
        memo.clear()


def free_pose(
    floor: Any, cloud: Any, pose: Any, within_m: float = BACKOFF_M, planners: dict[Any, Any] | None = None
) -> tuple[float, float, float] | None:
    """The pose at ``pose``'s heading nearest it where the robot has room on the floor map (its
    :func:`drive_space` with :data:`DRIVE_MARGIN_M`): ``pose`` itself when it has, None when no
    such pose lies within ``within_m``. ``planners``: a :func:`ch_route` cache to share."""
    import numpy as np

    x, y, yaw = (float(v) for v in pose)
    cache: dict[Any, Any] = {} if planners is None else planners
    if (yaw, DRIVE_MARGIN_M) not in cache:
        if "obstacles" not in cache:
            cache["obstacles"] = drive_obstacles(floor, cloud, robot_model()[1].overhang)
        cache[yaw, DRIVE_MARGIN_M] = drive_planner(floor, yaw, cloud, DRIVE_MARGIN_M, cache["obstacles"])
    planner = cache[yaw, DRIVE_MARGIN_M]
    grid = planner.grid
    cell = grid.cell_of(x, y)
    if grid.in_grid(*cell) and planner.traversable[cell]:
        return (x, y, yaw)
    cells = np.argwhere(planner.traversable)
    if not len(cells):
        return None
    centres = grid.centres_of(cells)
    distance = np.hypot(centres[:, 0] - x, centres[:, 1] - y)
    best = int(np.argmin(distance))
    if distance[best] > within_m:
        return None
    return (float(centres[best, 0]), float(centres[best, 1]), yaw)


def contact_points(pose: Any, heading_rad: float, depth_m: float = CONTACT_DEPTH_M) -> Any:
    """Where a base at ``pose`` (x, y, yaw) driving at ``heading_rad`` touched something: points
    of its outline's leading part, ``depth_m`` before it, every half cell (N x 2 [m])."""
    import numpy as np

    from godhs_bt.planning.chassis import CHPose, base_footprint_points

    x, y, yaw = (float(v) for v in pose)
    kinematics, _ = robot_model()
    points = base_footprint_points(
        CHPose(x, y, yaw), kinematics.config.base.footprint_m, 0.0, MAP_RESOLUTION_M / 2
    )
    direction = np.array([math.cos(heading_rad), math.sin(heading_rad)])
    ahead = (points - (x, y)) @ direction
    # The outline's part that leads (a side, or a corner for a diagonal motion), pushed forward.
    leading = points[ahead >= ahead.max() - MAP_RESOLUTION_M]
    return np.asarray(leading + direction * depth_m)


def mark_contacts(floor: Any, points: Any) -> Any:
    """``floor`` with the cells of ``points`` (N x 2 [m]) occupied and not free (a new FloorMap)."""
    import dataclasses

    import numpy as np

    points = np.asarray(points, dtype=float).reshape(-1, 2)
    r = floor.resolution_m
    ij = np.floor(points / r).astype(int) - np.asarray(floor.offset_cells)
    shape = np.asarray(floor.occupied).shape
    inside = (ij[:, 0] >= 0) & (ij[:, 0] < shape[0]) & (ij[:, 1] >= 0) & (ij[:, 1] < shape[1])
    occupied = np.array(floor.occupied, dtype=bool)
    free = np.array(floor.free, dtype=bool)
    occupied[ij[inside, 0], ij[inside, 1]] = True
    free[ij[inside, 0], ij[inside, 1]] = False
    unmarked = getattr(floor, "unmarked", None) or floor
    return dataclasses.replace(floor, occupied=occupied, free=free, unmarked=unmarked)


class NavigateToEEPose(FollowMotion):
    """Move the arm to an EE pose's IK solution (a joint trajectory): RUNNING, SUCCESS on arrival.

    FAILURE with the reason when the arm touches the scene or itself (it stops there) or the
    configuration is refused; an EE pose without a solution fails at once.
    """

    type_id = "NavigateToEEPose"
    params = (Param("joints", dict, "the IK solution {joint name: rad}"),)
    keys = (_REASON,)
    requires = (Arm,)

    def start_motion(self) -> Motion:
        if not self.p.joints:
            raise GodhsError("this EE pose has no IK solution")
        return self.capability(Arm).move_arm(dict(self.p.joints))

    def finish(self) -> str:
        return "at the EE pose"

    def update(self) -> Status:
        status = super().update()
        if status == Status.FAILURE:
            self.write("reason", f"{self.name}: {self.feedback_message}")
        return status

    def stop_motion(self) -> None:
        self.capability(Arm).stop_arm()


class TargetVisible(Behaviour):
    """SUCCESS when an item of the target's type is among the capture's detections (SemSeg), else FAILURE.

    Writes what was found (``{found}``: the type, its pixels and position) on success; the
    detections are the perception adapter's, so only class labels are read, never the world's
    instance names.
    """

    type_id = "TargetVisible"
    params = (
        Param("target", str, "the item type searched for"),
        Param("min_pixels", int, "the smallest segment that counts as seen", default=20, minimum=1),
    )
    keys = (
        Key("images", "read", "the capture (CameraImages)", default="{images}"),
        Key("found", "write", "what was found: {type, pixels, position}", default="{found}", log=True),
    )
    requires = (Camera,)

    def update(self) -> Status:
        from godhs_bt.mapping.perception import SemSeg, SemSegConfig

        seg = SemSeg(self.capability(Camera).class_of, SemSegConfig(min_pixels=self.p.min_pixels))
        detections = seg.detect(self.read("images"))
        for detection in detections:
            if detection.label == self.p.target:
                position = [round(float(v), 3) for v in detection.center]
                self.write("found", {"type": self.p.target, "pixels": detection.pixels, "position": position})
                self.feedback_message = f"{self.p.target} seen ({detection.pixels} px) at {position}"
                return Status.SUCCESS
        labels = sorted({d.label for d in detections})
        self.feedback_message = f"no {self.p.target}; seen: {', '.join(labels) or 'nothing'}"
        return Status.FAILURE
