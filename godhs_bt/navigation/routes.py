"""Routes of the base on the floor map: the motions from one pose to another, and what they cost.

A route holds the start's heading to a place where the robot turns in place, turns there, and
holds the goal's heading to the goal (:func:`plan_route`); each straight segment is one motion,
so that the base stops at every corner and drives the path as planned. The routes round one
carrier are planned on planners built once for its floor map and cloud (:class:`RoutePlanners`,
kept by :func:`route_planners`), and a route planned once on a floor map and cloud of the same
content is remembered (:func:`ch_route`); both in the session's :class:`~godhs_bt.caches.Caches`.
:func:`route_distances` prices what NavigateToCHPose drives, for the optimal CH order and Table
II's yardstick.
"""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from godhs_bt.mapping.paths import PathError, PathPlanner
from godhs_bt.planning.memo import digest

from .poses import depart_pose
from .space import DRIVE_MARGIN_M, BoolGrid, Point, Pose, PoseLike, RoutePlanners, lattice_planner

if TYPE_CHECKING:
    from godhs_bt.caches import Caches
    from godhs_bt.capabilities import FloorMap
    from godhs_bt.planning.inspection import CarrierCloud

# One motion of the base: the (x, y) waypoints it passes, then the pose it ends in.
Leg = tuple[list[Point], Pose]

# How close the base must be to a CH pose to count as there (it is then not driven again).
AT_POSE_M, AT_POSE_RAD = 0.03, 0.05


def content_of(floor: FloorMap, cloud: CarrierCloud | None, caches: Caches) -> str:
    """The :func:`~godhs_bt.planning.memo.digest` of a floor map and cloud, the last one of this
    thread by identity (:class:`~godhs_bt.caches.LastDigest`). Floor maps and clouds are never
    changed in place (a contact marked is a new floor map)."""
    content = caches.last_digest.get(floor, cloud)
    if content is None:
        content = digest(floor, cloud)
        caches.last_digest.put(floor, cloud, content)
    return content


def route_planners(floor: FloorMap, cloud: CarrierCloud | None, caches: Caches) -> RoutePlanners:
    """The planners the routes on this floor map and cloud share. Kept by content
    (:func:`content_of`): each feature's GetCarrierCloud reads a new floor map and cloud from the
    world, equal to the last ones while nothing moved, and the features of one carrier (its top,
    its inside, its sides) then share their planners (in a random search of the studio, 200 of
    322 planners built were ones built before). The last
    :data:`~godhs_bt.caches.ROUTE_PLANNERS` are kept."""
    return caches.route_planners.get_or_make(content_of(floor, cloud, caches), RoutePlanners)


def ch_route(
    floor: FloorMap,
    cloud: CarrierCloud | None,
    start: PoseLike,
    goal: PoseLike,
    planners: RoutePlanners | None = None,
    *,
    caches: Caches,
) -> list[Leg]:
    """The base's motions from ``start`` to ``goal`` (x, y, yaw): (waypoints, target) legs; a
    route planned before on a floor map and cloud of the same content is remembered (a copy,
    in ``caches.routes``). See :func:`plan_route` for how it is planned.

    Raises:
        PathError: no path at all.
    """
    key = (content_of(floor, cloud, caches), tuple(float(v) for v in start), tuple(float(v) for v in goal))
    legs = caches.routes.get(key)
    if legs is None:
        legs = plan_route(floor, cloud, start, goal, planners, caches=caches)
        caches.routes.put(key, legs)
    return copy.deepcopy(legs)


def plan_route(
    floor: FloorMap,
    cloud: CarrierCloud | None,
    start: PoseLike,
    goal: PoseLike,
    planners: RoutePlanners | None = None,
    *,
    caches: Caches,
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

    ``planners``: what many routes on one floor and cloud share (:func:`route_planners`,
    :func:`route_distances`); None: built for this route alone.

    Raises:
        PathError: no path at all.
    """
    sx, sy, syaw = (float(v) for v in start)
    gx, gy, gyaw = (float(v) for v in goal)
    final: Leg = ([], (gx, gy, gyaw))
    shared = RoutePlanners() if planners is None else planners

    def planner(heading: float, margin_m: float = DRIVE_MARGIN_M) -> PathPlanner:
        return shared.path(floor, cloud, heading, margin_m, caches)

    def plan(heading: float, a: Point, b: Point) -> list[Point]:
        points = [(float(x), float(y)) for x, y in planner(heading).plan(a, b).waypoints_m]
        lead, tail = [a], [b]
        if math.dist(points[0], a) > 1e-6:
            lead = _escape(planner(heading, 0.0), a, points[0])
        if math.dist(points[-1], b) > 1e-6:
            tail = _escape(planner(heading, 0.0), points[-1], b)
        return [*lead[:-1], *points, *tail[1:]]

    def turnable() -> BoolGrid:
        """The cells where the robot can turn in place: its half-diagonal clear of every obstacle,
        its folded arm's reach clear of what stands at the arm's height."""
        if shared.turnable is None:
            kinematics, reach = caches.robot_model()
            length, width = kinematics.config.base.footprint_m
            occupied, tall = shared.obstacles_of(floor, cloud, caches)
            r = floor.resolution_m
            clear = ndimage.distance_transform_edt(~occupied) * r >= math.hypot(length, width) / 2 + 0.05
            if reach.overhang is not None and tall.any():
                (x0, x1), (y0, y1) = reach.overhang.x_m, reach.overhang.y_m
                arm = max(math.hypot(x, y) for x in (x0, x1) for y in (y0, y1))
                clear &= ndimage.distance_transform_edt(~tall) * r >= arm + 0.05
            shared.turnable = clear
        return shared.turnable

    def place(costs: NDArray[np.float64], what: str) -> Point:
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
        best: tuple[float, float, list[Point]] | None = None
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
        if margin_m not in shared.lattices:
            obstacles = shared.obstacles_of(floor, cloud, caches)
            shared.lattices[margin_m] = lattice_planner(floor, cloud, margin_m, obstacles, caches=caches)
        try:
            route = shared.lattices[margin_m].plan((sx, sy, syaw), (gx, gy, gyaw))
        except PathError as exc:
            failure = failure or exc
            continue
        return [([], pose) for pose in route.poses[1:]]
    assert failure is not None
    raise failure


def _escape(planner: PathPlanner, a: Point, b: Point) -> list[Point]:
    """From ``a`` to ``b`` on ``planner`` (without a margin), or straight where it finds no path."""
    try:
        points = [(float(x), float(y)) for x, y in planner.plan(a, b).waypoints_m]
    except PathError:
        return [a, b]
    return [a, *points[1:-1], b]


def _legs(points: list[Point], heading_rad: float) -> list[Leg]:
    """A path's points (the start first) as base motions, one per straight segment, holding
    ``heading_rad``.

    A motion through waypoints passes each within 0.15 m and swings round it at speed, which
    puts the base's corner into the furniture a path skirts (a coffee table beside a sofa);
    stopping at each corner drives the path as planned, and as long as :func:`route_distances`
    says.
    """
    return [([], (x, y, heading_rad)) for x, y in points[1:]]


def route_distances(
    floor: FloorMap, cloud: CarrierCloud, depart_m: float = 0.4, *, caches: Caches
) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    """N x 3 poses (x, y, yaw) -> N x N lengths of what NavigateToCHPose drives from each to each [m].

    The optimal order's CH metric (SortPoses) and Table II's yardstick (``bench planner``): the
    step out (:func:`~godhs_bt.navigation.poses.depart_pose`) and the :func:`ch_route` from there,
    which holds a heading and turns only where the robot can, so it is longer than a path on the
    grid and not the same both ways. A pair with no route costs its straight line plus 1 km, so
    that a tour takes it last.
    """

    def distances(nodes: NDArray[np.float64]) -> NDArray[np.float64]:
        nodes = np.asarray(nodes, dtype=float).reshape(-1, 3)
        planners = RoutePlanners()
        matrix = np.zeros((len(nodes), len(nodes)))
        for a in range(len(nodes)):
            start = depart_pose(floor, cloud, nodes[a], depart_m, caches=caches)
            step = math.hypot(start[0] - nodes[a][0], start[1] - nodes[a][1])
            for b in range(len(nodes)):
                if a == b:
                    continue
                try:
                    legs = ch_route(floor, cloud, start, nodes[b], planners, caches=caches)
                except PathError:
                    matrix[a, b] = float(np.linalg.norm(nodes[b, :2] - nodes[a, :2])) + 1e3
                    continue
                points = [start[:2], *(p for waypoints, target in legs for p in (*waypoints, target[:2]))]
                matrix[a, b] = step + float(np.linalg.norm(np.diff(np.array(points), axis=0), axis=1).sum())
        return matrix

    return distances


__all__ = [
    "AT_POSE_M",
    "AT_POSE_RAD",
    "Leg",
    "ch_route",
    "content_of",
    "plan_route",
    "route_distances",
    "route_planners",
]
