"""Where the robot fits on the floor map: its configuration space at a heading, and the planners over it.

The robot drives with its arm folded. It is then two boxes: the base's rectangle, which must keep
off every occupied cell (the carrier as it is now among them: an open door), and the folded arm's
overhang past the rear (:class:`~godhs_bt.planning.chassis.ArmOverhang`), 1 m up, which must keep
off what stands at its height (:func:`drive_obstacles`). Each occupied grid is dilated by its box
turned to the heading (:func:`drive_space`), which is exact for a base that holds its heading; a
grid path planner on that space (:func:`drive_planner`) plans the straight motions, a lattice of
headings (:func:`lattice_planner`) the turns a little at a time where no place to turn in fits.
The routes planned on one floor map and cloud share their planners (:class:`RoutePlanners`).

The robot model, the dilations' spectra and the structuring elements come from the session's
:class:`~godhs_bt.caches.Caches`, which every function here takes as ``caches``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from godhs_bt.mapping.dilation import dilate, grown
from godhs_bt.mapping.floor import OWN_CELLS_M, cell_centres
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.mapping.lattice import LatticePlanner
from godhs_bt.mapping.paths import PathPlanner
from godhs_bt.planning.features import FootprintGrid

if TYPE_CHECKING:
    from godhs_bt.caches import Caches
    from godhs_bt.capabilities import FloorMap
    from godhs_bt.planning.chassis import ArmOverhang
    from godhs_bt.planning.inspection import CarrierCloud

BoolGrid = NDArray[np.bool_]
# (what the base keeps off, what the folded arm keeps off) on a floor map's grid.
Obstacles = tuple[BoolGrid, BoolGrid]
Box = tuple[tuple[float, float], tuple[float, float]]
Point = tuple[float, float]
Pose = tuple[float, float, float]
# A pose as callers hold one: a tuple, a spec's list, a row of an N x 3 array.
PoseLike = Sequence[float] | NDArray[np.float64]

# The clearance a path keeps round the robot's outline [m]. The base stops at each corner of a
# route (one motion per straight segment), so it never cuts one, and the margin only covers the
# grid's cells; wider, it shut the CH poses in a corner between a cabinet and a wall (0.95 m for
# the 0.76 m base) and the gaps between a sofa and its coffee table.
DRIVE_MARGIN_M = 0.05
# The clearance a turn on the spot keeps round the robot's outline on the lattice [m]: between two
# of its headings the corners bulge past both rectangles, and a route without the margin turned
# a corner into the leaf of the fridge's open door.
TURN_MARGIN_M = 0.05
# How far below the folded arm's overhang the top of what it passes over must be [m].
ARM_CLEARANCE_M = 0.1


def drive_obstacles(
    floor: FloorMap, cloud: CarrierCloud | None, overhang: ArmOverhang | None, sweep: bool = False
) -> Obstacles:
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
    occupied = np.asarray(floor.occupied, dtype=bool).copy()
    low = np.zeros_like(occupied)
    if floor.top_m is not None and overhang is not None:
        with np.errstate(invalid="ignore"):
            low = np.asarray(floor.top_m) < overhang.z_m[0] - ARM_CLEARANCE_M
    if cloud is None:
        return occupied, occupied & ~low
    r = floor.resolution_m
    centres = cell_centres(floor).reshape(-1, 2)
    footprint, points = cloud.footprint, cloud.occupied_points
    if not sweep and cloud.sweep is not None:
        points = cloud.points
        footprint = FootprintGrid.from_points(points, cloud.footprint.resolution_m)
    carrier = footprint.covers(centres).reshape(occupied.shape)
    tall = occupied & ~_own_cells(floor, cloud, carrier) & ~low
    band = overhang.band(points, r) if overhang is not None else None
    if band is not None:
        tall |= band.covers(centres).reshape(occupied.shape)
    return occupied | carrier, tall


def _own_cells(floor: FloorMap, cloud: CarrierCloud, carrier: BoolGrid) -> BoolGrid:
    """The floor map's cells that are the carrier's: its footprint's (``carrier``), grown by
    :data:`~godhs_bt.mapping.floor.OWN_CELLS_M` for the map's cells on its faces, but not past
    its back face (the wall it stands against). The map rounds a face out by a cell where the
    cloud's footprint does not: those cells, of no known height, stood for something tall at the
    arm's height, and a CH pose the folded arm reaches over the carrier's edge (a bathroom
    cabinet's side, between it and the toilet) had no room on the map."""
    from scipy import ndimage

    own: BoolGrid = ndimage.binary_dilation(
        carrier, iterations=max(1, round(OWN_CELLS_M / floor.resolution_m))
    )
    box = cloud.box
    if box is not None:
        centres = cell_centres(floor)
        ahead = (centres[..., 0] - box.center_xy[0]) * math.cos(box.yaw_rad) + (
            centres[..., 1] - box.center_xy[1]
        ) * math.sin(box.yaw_rad)
        own &= carrier | (ahead >= -box.size_m[0] / 2)
    return own


def drive_space(
    floor: FloorMap,
    heading_rad: float,
    cloud: CarrierCloud | None = None,
    obstacles: Obstacles | None = None,
    margin_m: float = 0.0,
    sweep: bool = False,
    *,
    caches: Caches,
) -> BoolGrid:
    """The floor map's cells where the robot, driving at ``heading_rad`` with its arm folded, would
    touch something: its configuration space at that heading, as a bool grid of the floor's shape.

    See the module docstring. ``obstacles``: :func:`drive_obstacles` of this floor and cloud,
    when the caller has them already. ``margin_m``: the space grown by this much more, for a
    robot that keeps it to spare. ``sweep``: keep off the carrier's door's sweep too (see
    :func:`drive_obstacles`).
    """
    kinematics, reach = caches.robot_model()
    length, width = kinematics.config.base.footprint_m
    r = floor.resolution_m
    grow = round(margin_m / r)
    base_box = ((-length / 2, length / 2), (-width / 2, width / 2))
    occupied, tall = drive_obstacles(floor, cloud, reach.overhang, sweep) if obstacles is None else obstacles
    space = dilate(occupied, _drive_kernel(base_box, heading_rad, r, grow, caches), caches.spectra)
    if reach.overhang is not None and tall.any():
        arm_box = (reach.overhang.x_m, reach.overhang.y_m)
        space |= dilate(tall, _drive_kernel(arm_box, heading_rad, r, grow, caches), caches.spectra)
    return space


def _drive_kernel(box: Box, heading_rad: float, r: float, grow: int, caches: Caches) -> BoolGrid:
    """:func:`_box_kernel` grown by ``grow`` cells, built once per box, heading and margin
    (``caches.kernels``): the route planners ask for the same few headings on every floor map.
    Read only."""

    def make() -> BoolGrid:
        kernel = grown(_box_kernel(box, heading_rad, r), grow)
        kernel.flags.writeable = False
        return kernel

    return caches.kernels.get_or_make((box, heading_rad, r, grow), make)


def _box_kernel(box: Box, heading_rad: float, r: float) -> BoolGrid:
    """The structuring element that dilates obstacles into where the centre of ``box`` (in the
    base frame [m]) turned to ``heading_rad`` may not stand, on cells of ``r`` [m]."""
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
    floor: FloorMap,
    heading_rad: float,
    cloud: CarrierCloud | None = None,
    margin_m: float = DRIVE_MARGIN_M,
    obstacles: Obstacles | None = None,
    sweep: bool = False,
    *,
    caches: Caches,
) -> PathPlanner:
    """A grid path planner for the robot holding ``heading_rad`` (its :func:`drive_space`), with
    ``margin_m`` to spare; with ``sweep``, off the carrier's door's sweep too (:func:`drive_obstacles`).

    Its start may lie in the dilated band: the robot stands where its arm overhangs the
    carrier it has just inspected, and leaves it straight ahead.
    """
    space = drive_space(floor, heading_rad, cloud, obstacles, sweep=sweep, caches=caches)
    grid = OccupancyGrid.from_masks(space, ~space & floor.free, floor.offset_cells, floor.resolution_m)
    return PathPlanner(grid, radius_m=0.0, margin_m=margin_m, start_tolerance_m=0.6)


def lattice_planner(
    floor: FloorMap,
    cloud: CarrierCloud | None,
    margin_m: float = DRIVE_MARGIN_M,
    obstacles: Obstacles | None = None,
    *,
    caches: Caches,
) -> LatticePlanner:
    """A :class:`~godhs_bt.mapping.lattice.LatticePlanner` over the floor map for the robot with its
    arm folded: at each heading, its :func:`drive_space` grown by ``margin_m``, and what the
    floor map does not know to be free; it turns only where :data:`TURN_MARGIN_M` is to spare."""
    kinematics, reach = caches.robot_model()
    length, width = kinematics.config.base.footprint_m
    r = floor.resolution_m
    unknown = ~np.asarray(floor.free, dtype=bool)
    shared = drive_obstacles(floor, cloud, reach.overhang) if obstacles is None else obstacles

    def blocked(heading_rad: float, margin: float = margin_m) -> BoolGrid:
        return drive_space(floor, heading_rad, cloud, shared, margin, caches=caches) | unknown

    def turn_blocked(heading_rad: float) -> BoolGrid:
        return blocked(heading_rad, TURN_MARGIN_M)

    origin = (floor.offset_cells[0] * r, floor.offset_cells[1] * r)
    turns = turn_blocked if margin_m < TURN_MARGIN_M else None
    return LatticePlanner(blocked, origin, r, math.hypot(length, width) / 2, turn_blocked=turns)


@dataclass
class RoutePlanners:
    """What the routes planned on one floor map and cloud share, each built once when first asked.

    Attributes:
        obstacles: :func:`~godhs_bt.navigation.space.drive_obstacles`, the same for every heading.
        turnable: the cells where the robot can turn in place.
        paths: the grid path planners by (heading [rad], margin [m]).
        lattices: the lattice planners by margin [m].
    """

    obstacles: Obstacles | None = None
    turnable: BoolGrid | None = None
    paths: dict[tuple[float, float], PathPlanner] = field(default_factory=dict)
    lattices: dict[float, LatticePlanner] = field(default_factory=dict)

    def obstacles_of(self, floor: FloorMap, cloud: CarrierCloud | None, caches: Caches) -> Obstacles:
        """:attr:`obstacles`, made on first use."""
        if self.obstacles is None:
            self.obstacles = drive_obstacles(floor, cloud, caches.robot_model().reach.overhang)
        return self.obstacles

    def path(
        self, floor: FloorMap, cloud: CarrierCloud | None, heading_rad: float, margin_m: float, caches: Caches
    ) -> PathPlanner:
        """The path planner at ``heading_rad`` with ``margin_m``, made on first use."""
        if (heading_rad, margin_m) not in self.paths:
            obstacles = self.obstacles_of(floor, cloud, caches)
            self.paths[heading_rad, margin_m] = drive_planner(
                floor, heading_rad, cloud, margin_m, obstacles, caches=caches
            )
        return self.paths[heading_rad, margin_m]


__all__ = [
    "ARM_CLEARANCE_M",
    "DRIVE_MARGIN_M",
    "TURN_MARGIN_M",
    "BoolGrid",
    "Obstacles",
    "Point",
    "Pose",
    "PoseLike",
    "RoutePlanners",
    "drive_obstacles",
    "drive_planner",
    "drive_space",
    "lattice_planner",
]
