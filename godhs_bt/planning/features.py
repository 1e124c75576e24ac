"""PredictFeatureMap: the feature maps M_F of a carrier (paper Sec. III-B, stage 1, eqs. 1-3).

From the carrier's point cloud M_C (N x 3, world frame) and its occupied footprint grid M_C*
(:class:`FootprintGrid`), each feature the reasoning layer may rank becomes a set of points
the camera has to see:

* ``top`` (eq. 1): for each occupied footprint cell, the highest point of M_C in it. The point
  is put at the cell's centre at that height, so the map is a regular grid on the surface. Cells
  ringed by the carrier's cloud that it does not reach, under a rim one can look over (the
  floor of a bathtub's or a sink's basin, which its walls hid from the views the cloud was fused
  from), get a point at ``bottom_z_m``: where an item in the basin may lie, at the deepest.
  A shelf's top is its top board (the box's last level): a cell whose highest point is lower
  (a lower board seen through the open front of a shelf whose top no capture reached) is put at
  the board's height. Where no camera gets above a top, :func:`standing_on` lifts its points to
  stand for what stands on it, which a camera below sees over the edge.
* ``sides``: the floor beside the carrier, within ``sides_depth_m`` (0.3 m) of it, sampled on
  a grid at ``bottom_z_m``: with the carrier's box, the strips along its left and right (the
  model's +-y faces); without one, the ring of cells round the footprint. The paper's eq. 2
  takes the carrier's vertical boundary surfaces instead, the points from z = 0 up to the
  top over the footprint's boundary dM_C*. The scenes here (``godhs_bt.catalogue``, the
  regions of ``godhs_bt.sim.models``) put an item on ``sides`` on the floor within 0.3 m
  beside the carrier, which is where people leave a bag by a sofa or a towel by a bathtub,
  and an item lies on a surface rather than stands on a vertical face: a plan that covers
  the faces (eq. 2) would see the floor there only by chance, and the search would miss the
  item. With ``floor`` (the free floor), points off it (in a wall, under another carrier)
  are dropped, since no item can be there and no camera pose could see them.
* ``bottom`` (eq. 3): the footprint cells' centres at a fixed height ``z_F0`` (the floor under
  a table or a bed, seen from the side).
* ``inside``: the interior volume of the carrier's box (:class:`CarrierBox`), sampled on a
  grid :data:`INSIDE_CLEARANCE_M` off its walls and boards: behind the front of a cabinet
  with a door (the door open), in the tray of a drawer pulled out by its travel, or between
  the boards of a shelf. The paper names "a dedicated
  geometric analysis" without giving it; this one assumes the carrier's box, its panel
  thickness and its board heights are known (from its model), not found in the cloud.

Each map also carries, per point, the outward normal of the surface it lies on (up for top,
bottom and inside, horizontal for sides), for viewpoint generation. Degenerate input (an empty
cloud, points on a line or a single point, an empty footprint, a cloud that misses the
footprint) raises :class:`FeatureMapError` naming what is wrong.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from godhs_bt.catalogue import CarrierBox
from godhs_bt.planning.errors import FeatureMapError
from godhs_bt.vocabulary import FEATURES

# Four neighbours of a cell as (di, dj): +x, -x, +y, -y.
_NEIGHBOURS = ((1, 0), (-1, 0), (0, 1), (0, -1))
# The highest rim of a basin whose unseen floor the top includes [m]: a kitchen sink's counter
# (0.9) with room; above it a ring of unseen cells is a top no view reached, not a basin.
BASIN_RIM_MAX_M = 1.1
# How far below a shelf's top board the highest point of a cell may lie and still be the top [m]:
# a board seen from below shows its front edge, a few centimetres of it.
TOP_BOARD_TOLERANCE_M = 0.05


@dataclass(frozen=True)
class FootprintGrid:
    """M_C*: the floor cells a carrier occupies.

    Attributes:
        cells: boolean grid, ``cells[i, j]`` for the cell ``i`` along x and ``j`` along y.
        origin_xy: the world position of the lower corner of cell (0, 0) [m].
        resolution_m: the side of a cell [m].
    """

    cells: np.ndarray
    origin_xy: tuple[float, float]
    resolution_m: float

    def __post_init__(self) -> None:
        cells = np.asarray(self.cells)
        if cells.ndim != 2 or cells.dtype != bool:
            raise FeatureMapError(
                f"a footprint grid must be a 2D boolean array, got {cells.ndim}D of {cells.dtype}"
            )
        if not (math.isfinite(self.resolution_m) and self.resolution_m > 0):
            raise FeatureMapError(f"a footprint grid's resolution must be positive, got {self.resolution_m}")
        if not all(math.isfinite(v) for v in self.origin_xy) or len(self.origin_xy) != 2:
            raise FeatureMapError(f"a footprint grid's origin must be a finite (x, y), got {self.origin_xy}")

    @classmethod
    def from_points(cls, points: np.ndarray, resolution_m: float, padding_cells: int = 1) -> FootprintGrid:
        """The footprint of a cloud: the cells its points fall in, projected onto the floor.

        Args:
            points: N x 3 points [m].
            resolution_m: the side of a cell [m].
            padding_cells: free cells around the occupied ones, so the boundary is inside the grid.
        """
        points = checked_cloud(points)
        if not (math.isfinite(resolution_m) and resolution_m > 0):
            raise FeatureMapError(f"a footprint grid's resolution must be positive, got {resolution_m}")
        low = points[:, :2].min(axis=0) - padding_cells * resolution_m
        index = np.floor((points[:, :2] - low) / resolution_m).astype(int)
        cells = np.zeros(tuple(index.max(axis=0) + 1 + padding_cells), dtype=bool)
        cells[index[:, 0], index[:, 1]] = True
        return cls(cells, (float(low[0]), float(low[1])), float(resolution_m))

    def cell_of(self, xy: np.ndarray) -> np.ndarray:
        """The (i, j) cell of each point (N x 2 ints); may lie outside the grid."""
        return np.floor((np.asarray(xy)[:, :2] - np.asarray(self.origin_xy)) / self.resolution_m).astype(int)

    def covers(self, xy: np.ndarray) -> np.ndarray:
        """Which points (N x 2 or N x 3) fall in a True cell (bool mask); outside the grid is False."""
        ij = self.cell_of(xy)
        shape = self.cells.shape
        inside = (ij[:, 0] >= 0) & (ij[:, 0] < shape[0]) & (ij[:, 1] >= 0) & (ij[:, 1] < shape[1])
        result = np.zeros(len(ij), dtype=bool)
        result[inside] = self.cells[ij[inside, 0], ij[inside, 1]]
        return result

    def center_of(self, ij: np.ndarray) -> np.ndarray:
        """The world (x, y) of the centres of cells ``ij`` (N x 2)."""
        return np.asarray(self.origin_xy) + (np.asarray(ij, dtype=float) + 0.5) * self.resolution_m

    def occupied(self) -> np.ndarray:
        """The (i, j) of the occupied cells, N x 2."""
        return np.argwhere(self.cells)

    def boundary(self) -> np.ndarray:
        """dM_C*: the occupied cells with at least one free 4-neighbour (outside the grid is free)."""
        padded = np.pad(self.cells, 1, constant_values=False)
        free_neighbour = np.zeros_like(self.cells)
        for di, dj in _NEIGHBOURS:
            free_neighbour |= ~padded[1 + di : padded.shape[0] - 1 + di, 1 + dj : padded.shape[1] - 1 + dj]
        return self.cells & free_neighbour

    def free_sides(self, ij: np.ndarray) -> np.ndarray:
        """For cells ``ij``: the sum of the directions (+-1, 0), (0, +-1) to their free 4-neighbours (N x 2).

        Half a cell along it from the centre is the cell's outer edge (its corner for a corner
        cell); normalised, it is the outward normal. A cell free on opposite sides only (a wall
        one cell thin) gets +x, having no net direction.
        """
        padded = np.pad(self.cells, 1, constant_values=False)
        sides = np.zeros((len(ij), 2))
        for di, dj in _NEIGHBOURS:
            free = ~padded[ij[:, 0] + 1 + di, ij[:, 1] + 1 + dj]
            sides[free] += (di, dj)
        sides[~sides.any(axis=1)] = (1.0, 0.0)
        return sides


@dataclass(frozen=True)
class FeatureMap:
    """M_F of one feature: the points to see and the outward normal of each.

    Attributes:
        feature: ``top``, ``sides``, ``bottom`` or ``inside``.
        points: N x 3 world positions [m].
        normals: N x 3 unit outward normals.
        on_surface: the points lie on the carrier's surface (top, sides), so its own cloud is
            right at them; bottom and inside points are in free space.
    """

    feature: str
    points: np.ndarray
    normals: np.ndarray
    on_surface: bool = False

    def __len__(self) -> int:
        return len(self.points)

    @property
    def centroid(self) -> np.ndarray:
        return np.asarray(self.points.mean(axis=0))


def checked_cloud(points: np.ndarray) -> np.ndarray:
    """``points`` as an N x 3 float array, refused if empty, not finite or degenerate.

    Degenerate: a single point, or all points on one line (their spread has fewer than two
    directions), from which no surface can be told.

    Raises:
        FeatureMapError: naming what is wrong.
    """
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or array.shape[1] != 3:
        raise FeatureMapError(f"a carrier cloud must be an N x 3 array of points, got shape {array.shape}")
    if len(array) == 0:
        raise FeatureMapError("the carrier cloud is empty: the carrier was not seen")
    if not np.all(np.isfinite(array)):
        raise FeatureMapError(f"the carrier cloud has {int(np.sum(~np.isfinite(array)))} non-finite values")
    spread = np.linalg.svd(array - array.mean(axis=0), compute_uv=False)
    if len(array) < 3 or spread[1] <= 1e-9 * max(spread[0], 1e-12):
        raise FeatureMapError(
            f"the carrier cloud's {len(array)} points lie on a line or at one point: no surface to plan for"
        )
    return array


def predict_feature_map(
    feature: str,
    cloud: np.ndarray,
    footprint: FootprintGrid,
    carrier: CarrierBox | None = None,
    bottom_z_m: float = 0.05,
    step_m: float | None = None,
    floor: FootprintGrid | None = None,
    sides_depth_m: float = 0.3,
) -> FeatureMap:
    """PredictFeatureMap: the points of ``feature`` (see the module docstring).

    Args:
        feature: ``top``, ``sides``, ``bottom`` or ``inside``.
        cloud: M_C, N x 3 world points of the carrier [m].
        footprint: M_C*, the carrier's occupied cells.
        carrier: the carrier's box; needed for ``inside`` only.
        bottom_z_m: z_F0 of eq. 3, the height of the bottom and the sides maps [m].
        step_m: spacing of the inside and sides samples (default: the grid's resolution) [m].
        floor: the free floor; sides points off it are dropped.
        sides_depth_m: how far beside the carrier the sides reach [m].

    Raises:
        FeatureMapError: an unknown feature, degenerate input, or ``inside`` without a box.
    """
    if feature not in FEATURES:
        raise FeatureMapError(f"unknown feature '{feature}'", choices=FEATURES)
    cloud = checked_cloud(cloud)
    occupied = footprint.occupied()
    if len(occupied) == 0:
        raise FeatureMapError("the carrier's footprint grid has no occupied cell")
    if feature == "inside":
        if carrier is None:
            raise FeatureMapError("the inside feature needs the carrier's box (CarrierBox)")
        return _inside(carrier, step_m or footprint.resolution_m)
    if feature == "bottom":
        points = np.column_stack([footprint.center_of(occupied), np.full(len(occupied), bottom_z_m)])
        return FeatureMap("bottom", points, np.tile([0.0, 0.0, 1.0], (len(points), 1)))
    if feature == "sides":
        return _floor_sides(
            footprint, carrier, floor, step_m or footprint.resolution_m, bottom_z_m, sides_depth_m
        )
    top_z = _highest_per_cell(cloud, footprint)
    if carrier is not None and carrier.levels_m:
        # A shelf's top is its top board: a cell whose highest point is lower is one where the
        # captures saw a lower board through the open front and never the top board, which
        # stands above every camera of a tall shelf.
        board = float(carrier.levels_m[-1])
        top_z = np.where(footprint.cells & ~(top_z >= board - TOP_BOARD_TOLERANCE_M), board, top_z)
    seen = np.isfinite(top_z) & footprint.cells
    ij = np.argwhere(seen)
    points = np.column_stack([footprint.center_of(ij), top_z[ij[:, 0], ij[:, 1]]])
    basin = _basin_cells(seen, top_z)
    if len(basin):
        # Below the rim, where no view reached: the basin's floor, at the deepest it could be.
        low = np.column_stack([footprint.center_of(basin), np.full(len(basin), bottom_z_m)])
        points = np.vstack([points, low])
    return FeatureMap("top", points, np.tile([0.0, 0.0, 1.0], (len(points), 1)), on_surface=True)


def _basin_cells(seen: np.ndarray, top_z: np.ndarray) -> np.ndarray:
    """The cells of an open basin's floor that the cloud does not reach (ij rows): those ringed by
    cells of the carrier that it does, under a rim low enough to look over.

    A bathtub's or a sink's walls hide its floor from every view but one from above and close
    by, so the cloud a search fused has the rim and no floor; the highest point per cell would
    make the top a ring, and an item in the basin would lie in no feature point. A carrier whose
    top is seen has no such ring of unseen cells; one seen only from some sides (a shelf against
    a wall) has no closed ring; one taller than :data:`BASIN_RIM_MAX_M` is not looked into."""
    if not seen.any() or float(np.nanmax(np.where(seen, top_z, np.nan))) > BASIN_RIM_MAX_M:
        return np.zeros((0, 2), dtype=int)
    from scipy import ndimage

    return np.argwhere(ndimage.binary_fill_holes(seen) & ~seen)


def _highest_per_cell(cloud: np.ndarray, footprint: FootprintGrid) -> np.ndarray:
    """max z of M_C per footprint cell (NaN where no point falls), as a grid like ``cells``."""
    ij = footprint.cell_of(cloud)
    inside = footprint.covers(cloud)
    if not inside.any():
        raise FeatureMapError(
            f"no point of the carrier cloud ({len(cloud)} points) falls in an occupied cell of its footprint"
        )
    top = np.full(footprint.cells.shape, -np.inf)
    np.maximum.at(top, (ij[inside, 0], ij[inside, 1]), cloud[inside, 2])
    top[np.isinf(top)] = np.nan
    return top


def _floor_sides(
    footprint: FootprintGrid,
    carrier: CarrierBox | None,
    floor: FootprintGrid | None,
    step_m: float,
    z_m: float,
    depth_m: float,
) -> FeatureMap:
    """The floor beside the carrier (see the module docstring)."""
    if carrier is not None:
        half_x, half_y = carrier.size_m[0] / 2, carrier.size_m[1] / 2
        xs = _samples(-half_x, half_x, step_m)
        ys = _samples(half_y, half_y + depth_m, step_m)
        grid = np.stack(np.meshgrid(xs, np.concatenate([ys, -ys]), indexing="ij"), axis=-1).reshape(-1, 2)
        points = carrier.to_world(np.column_stack([grid, np.full(len(grid), z_m)]))
    else:
        # Cells within depth_m of the footprint: the footprint grown by that many cells, less itself.
        reach = math.ceil(depth_m / footprint.resolution_m)
        padded = np.pad(footprint.cells, reach, constant_values=False)
        grown = np.zeros_like(padded)
        for di in range(-reach, reach + 1):
            for dj in range(-reach, reach + 1):
                if di * di + dj * dj <= reach * reach:
                    grown |= np.roll(np.roll(padded, di, axis=0), dj, axis=1)
        ring = grown & ~padded
        origin = np.asarray(footprint.origin_xy) - reach * footprint.resolution_m
        xy = origin + (np.argwhere(ring) + 0.5) * footprint.resolution_m
        points = np.column_stack([xy, np.full(len(xy), z_m)])
    points = points[~footprint.covers(points)]
    if floor is not None:
        points = points[floor.covers(points)]
    if len(points) == 0:
        raise FeatureMapError(
            f"the carrier has no free floor within {depth_m:g} m beside it: "
            "its sides are walls or other carriers"
        )
    return FeatureMap("sides", points, np.tile([0.0, 0.0, 1.0], (len(points), 1)))


# How far the inside's samples keep off its walls and boards [m]. Samples a few millimetres off
# a wall lie in the occluder's voxel cubes of that wall (which stand up to a voxel, 2 cm, proud
# of it), so no ray reached them: a fifth of a cabinet's inside counted unobservable from any
# pose. An item's centre keeps that far off the walls anyway.
INSIDE_CLEARANCE_M = 0.03


def _inside(carrier: CarrierBox, step_m: float) -> FeatureMap:
    samples = []
    for low, high in carrier.interiors():
        # A volume thinner than twice the clearance keeps its midplane.
        inset = np.minimum(INSIDE_CLEARANCE_M, (high - low) / 2)
        low, high = low + inset, high - inset
        axes = [_samples(a, b, step_m) for a, b in zip(low, high, strict=True)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        samples.append(grid)
    points = carrier.to_world(np.concatenate(samples))
    return FeatureMap("inside", points, np.tile([0.0, 0.0, 1.0], (len(points), 1)))


# How far above a top its points stand in for what stands on it, when no camera gets above the
# top [m]: the upper part of a thing at least this tall shows over the top's edge to a camera
# below (a 0.2 m candlestick, a 0.3 m plant on a 1.8 m shelf); a flat thing (a key) does not,
# and no view of DARKO's finds it there.
STANDING_LIFT_M = 0.1


def standing_on(top: FeatureMap, lift_m: float = STANDING_LIFT_M) -> FeatureMap:
    """What stands on ``top`` where no camera pose gets above it: its points lifted by ``lift_m``,
    in free space (seen from any side the carrier does not hide), in the same order."""
    if top.feature != "top":
        raise FeatureMapError(f"only a top has things standing on it, not the {top.feature}")
    return FeatureMap("top", top.points + np.array([0.0, 0.0, lift_m]), top.normals, on_surface=False)


def _samples(low: float, high: float, step_m: float) -> np.ndarray:
    """Points every ``step_m`` over [low, high], centred in it (at least the midpoint)."""
    count = max(1, math.floor((high - low) / step_m) + 1)
    span = (count - 1) * step_m
    return np.asarray(low + (high - low - span) / 2 + np.arange(count) * step_m)


def box_cloud(
    low: Sequence[float], high: Sequence[float], spacing_m: float, faces: Sequence[str] = ("all",)
) -> np.ndarray:
    """Points on the faces of an axis-aligned box every ``spacing_m``: a carrier cloud with a known answer.

    Args:
        low: the box's lower corner [m].
        high: its upper corner [m].
        spacing_m: the spacing of the points on each face [m].
        faces: which faces: ``+x``, ``-x``, ``+y``, ``-y``, ``+z``, ``-z`` or ``all``.
    """
    names = ("-x", "+x", "-y", "+y", "-z", "+z") if "all" in faces else tuple(faces)
    low_a, high_a = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    axes = [_samples(a, b, spacing_m) for a, b in zip(low_a, high_a, strict=True)]
    points = []
    for name in names:
        axis = "xyz".index(name[1])
        others = [k for k in range(3) if k != axis]
        grid = np.meshgrid(axes[others[0]], axes[others[1]], indexing="ij")
        face = np.empty((grid[0].size, 3))
        face[:, others[0]] = grid[0].ravel()
        face[:, others[1]] = grid[1].ravel()
        face[:, axis] = high_a[axis] if name[0] == "+" else low_a[axis]
        points.append(face)
    return np.concatenate(points)


__all__ = [
    "FEATURES",
    "INSIDE_CLEARANCE_M",
    "STANDING_LIFT_M",
    "FeatureMap",
    "FootprintGrid",
    "box_cloud",
    "checked_cloud",
    "predict_feature_map",
    "standing_on",
]
