"""The occupancy grid the robot builds from its sensors: LidarToMap of the paper's Algorithm 1.

GODHS explores an unknown home and turns LiDAR scans into a room map M_R, merged into the scene
map M_S (:mod:`godhs_bt.mapping.scene_map`); the base plans its paths on it
(:mod:`godhs_bt.mapping.paths`), the rooms are cut out of it (:mod:`godhs_bt.mapping.rooms`) and
exploration goes to its frontiers (:mod:`godhs_bt.mapping.frontiers`). An
:class:`OccupancyGrid` holds one log-odds value per cell, 0.05 m cells by default as in the
GODHS code, so that repeated observations add up and a noisy beam is outvoted by the next ones.

The world <-> cell transform is explicit and the same for every grid: cell (i, j) of a grid
with ``offset_cells`` (i0, j0) covers x in [(i0 + i) r, (i0 + i + 1) r) and y in
[(j0 + j) r, (j0 + j + 1) r) for the resolution r. Arrays are indexed [i, j], i along x and j
along y. Every grid's cells thus lie on one lattice anchored at the world's origin, so two
grids of the same resolution merge cell for cell, whatever their extents.

Why two layers: a horizontal beam at 0.62 m that passes over a coffee table (0.45 m) or under
a table's top (0.75 m) is evidence that nothing stands *at 0.62 m* there, not that the cell is
free, yet in a single layer its misses outvote the camera's hits within a few scans and the
table is washed out of the map. So the grid holds two log-odds layers on the same cells:

* the *plane layer* (``log_odds``): every ray clears the band stretch it passes and marks the
  cell it ends in (:mod:`godhs_bt.mapping.ray_tracing`). It is the occupancy the rooms are cut
  out of and the frontiers are found on (:meth:`OccupancyGrid.occupied`,
  :meth:`~OccupancyGrid.free`).
* the *off-plane layer* (``off_plane_log_odds``): what lies in the band off the LiDAR's
  horizontal plane. Only rays that are not horizontal update it (depth-camera points, the
  tilted channels of a multi-channel LiDAR; a ray rising or falling by less than
  :data:`~godhs_bt.mapping.ray_tracing.PLANE_SLOPE` of its length counts as horizontal): a hit
  in the band marks its cell, and a ray that ends on the floor clears the cells it passes below
  the band's bottom, where it has seen the floor and so that nothing stands there. A ray
  passing over a cell higher up says nothing about it here (nothing shorter than the ray would
  have stopped it), and a horizontal beam never touches this layer. The robot's own footprint
  clears it too.

The base plans on the union of the two (:meth:`OccupancyGrid.obstacles`): a cell is an
obstacle when either layer holds it occupied. A cell no off-plane ray has seen is *unknown* in
that layer and adds nothing: the planning map there is the plane layer's (free where the LiDAR
saw free floor), so a LiDAR-only map plans as before, optimistically about what only the camera
could show; the camera, turned to where the base drives, adds the low furniture on the way.

How a scan, a depth camera's points or the robot's own footprint update the two layers is
:mod:`godhs_bt.mapping.ray_tracing`'s (:meth:`OccupancyGrid.integrate`,
:meth:`~OccupancyGrid.integrate_points`, :meth:`~OccupancyGrid.clear_footprint` call it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from godhs_bt.mapping import ray_tracing
from godhs_bt.mapping.errors import MappingError
from godhs_bt.mapping.ray_tracing import DEFAULT_BAND_M, PLANE_SLOPE, IntegrationReport
from godhs_bt.sensing import LidarScan

# The GODHS code's map resolution [m].
DEFAULT_RESOLUTION_M = 0.05
# A grid that must grow grows by this much more on the side it grows [cells], so that a robot
# driving out of its map does not reallocate it at every scan.
GROW_MARGIN_CELLS = 40
# A log-odds value this close to 0 is "never observed" (probability 0.5).
UNKNOWN_EPS = 1e-6
Bounds = tuple[tuple[float, float], tuple[float, float]]


def _log_odds(probability: float) -> float:
    return math.log(probability / (1.0 - probability))


@dataclass(frozen=True)
class LogOddsModel:
    """How one observation changes a cell, as probabilities (OctoMap's defaults).

    Attributes:
        hit: the probability that a cell is occupied after one beam ended in it.
        miss: that probability after one beam passed through it.
        clamp_min: the lowest probability a cell keeps, so that a moved obstacle is re-learnt.
        clamp_max: the highest probability a cell keeps.
    """

    hit: float = 0.7
    miss: float = 0.4
    clamp_min: float = 0.12
    clamp_max: float = 0.97

    def __post_init__(self) -> None:
        if not 0.0 < self.clamp_min < self.miss < 0.5 < self.hit < self.clamp_max < 1.0:
            raise MappingError(
                f"log-odds model: need 0 < clamp_min < miss < 0.5 < hit < clamp_max < 1, got "
                f"clamp_min={self.clamp_min}, miss={self.miss}, hit={self.hit}, clamp_max={self.clamp_max}"
            )

    @property
    def hit_log_odds(self) -> float:
        return _log_odds(self.hit)

    @property
    def miss_log_odds(self) -> float:
        return _log_odds(self.miss)

    @property
    def limits_log_odds(self) -> tuple[float, float]:
        return _log_odds(self.clamp_min), _log_odds(self.clamp_max)


class OccupancyGrid:
    """A 2D log-odds occupancy grid on the world's cell lattice, in two layers (see the module docstring).

    ``log_odds`` is the plane layer, ``off_plane_log_odds`` the off-plane layer; both indexed [i, j].

    Args:
        resolution_m: the side of a cell [m].
        bounds_m: ((x_min, x_max), (y_min, y_max)) to cover from the start [m]; None: empty,
            grown by the first scan.
        model: how observations update a cell.

    Raises:
        MappingError: a resolution that is not positive, or bounds with min > max.
    """

    def __init__(
        self,
        resolution_m: float = DEFAULT_RESOLUTION_M,
        bounds_m: Bounds | None = None,
        model: LogOddsModel | None = None,
    ) -> None:
        if not (math.isfinite(resolution_m) and resolution_m > 0.0):
            raise MappingError(f"an occupancy grid needs a resolution above 0 m, got {resolution_m!r}")
        self.resolution_m = float(resolution_m)
        self.model = model or LogOddsModel()
        self.offset_cells = (0, 0)
        self.log_odds = np.zeros((0, 0), dtype=np.float32)
        self.off_plane_log_odds = np.zeros((0, 0), dtype=np.float32)
        if bounds_m is not None:
            (x0, x1), (y0, y1) = bounds_m
            if not (x0 <= x1 and y0 <= y1):
                raise MappingError(f"grid bounds must be ((x_min, x_max), (y_min, y_max)), got {bounds_m}")
            r = self.resolution_m
            # The cells that overlap the bounds; the upper bounds are the grid's edge, not in a cell beyond.
            low = (math.floor(x0 / r + 1e-9), math.floor(y0 / r + 1e-9))
            high = (math.ceil(x1 / r - 1e-9), math.ceil(y1 / r - 1e-9))
            self.offset_cells = low
            self.log_odds = np.zeros((max(high[0] - low[0], 1), max(high[1] - low[1], 1)), dtype=np.float32)
            self.off_plane_log_odds = np.zeros_like(self.log_odds)

    # -- building ------------------------------------------------------------------------------

    @classmethod
    def from_log_odds(
        cls,
        log_odds: np.ndarray,
        offset_cells: tuple[int, int],
        resolution_m: float = DEFAULT_RESOLUTION_M,
        model: LogOddsModel | None = None,
        off_plane_log_odds: np.ndarray | None = None,
    ) -> OccupancyGrid:
        """A grid of ``log_odds`` (indexed [i, j]), its cell (0, 0) at ``offset_cells`` of the lattice.

        ``off_plane_log_odds`` (the same shape) is its off-plane layer; None: unknown throughout.
        """
        grid = cls(resolution_m, model=model)
        values = np.asarray(log_odds, dtype=np.float32)
        if values.ndim != 2:
            raise MappingError(f"log-odds must be a 2D array indexed [i, j], got shape {values.shape}")
        grid.log_odds = values.copy()
        if off_plane_log_odds is None:
            grid.off_plane_log_odds = np.zeros_like(grid.log_odds)
        else:
            off_plane = np.asarray(off_plane_log_odds, dtype=np.float32)
            if off_plane.shape != values.shape:
                raise MappingError(
                    f"the off-plane layer must have the plane layer's shape {values.shape}, "
                    f"got {off_plane.shape}"
                )
            grid.off_plane_log_odds = off_plane.copy()
        grid.offset_cells = (int(offset_cells[0]), int(offset_cells[1]))
        return grid

    @classmethod
    def from_masks(
        cls,
        occupied: np.ndarray,
        free: np.ndarray,
        offset_cells: tuple[int, int] = (0, 0),
        resolution_m: float = DEFAULT_RESOLUTION_M,
        model: LogOddsModel | None = None,
    ) -> OccupancyGrid:
        """A grid certain of its cells: occupied ones at the top clamp, free ones at the bottom.

        Cells in neither mask are unknown, cells in both occupied. For maps known beforehand (a
        floor plan, a test's ground truth).
        """
        occupied = np.asarray(occupied, dtype=bool)
        free = np.asarray(free, dtype=bool)
        if occupied.shape != free.shape:
            raise MappingError(f"occupied and free masks differ in shape: {occupied.shape} vs {free.shape}")
        model = model or LogOddsModel()
        low, high = model.limits_log_odds
        values = np.where(occupied, high, np.where(free, low, 0.0))
        return cls.from_log_odds(values, offset_cells, resolution_m, model)

    def to_record(self) -> dict[str, object]:
        """The grid as a small JSON-able record: each cell's state (unknown, free, occupied) packed.

        For the episode log (``godhs-bt map show`` draws it): the states of each layer, one byte
        a cell, zlib-compressed and base64-encoded (``states`` the plane layer's,
        ``off_plane_states`` the off-plane layer's), with the shape, offset and resolution;
        :meth:`from_record` reads it back (as a grid certain of its cells).
        """
        return {
            "resolution_m": self.resolution_m,
            "offset_cells": list(self.offset_cells),
            "shape": list(self.shape),
            "states": _packed_states(self.log_odds),
            "off_plane_states": _packed_states(self.off_plane_log_odds),
        }

    @classmethod
    def from_record(cls, record: dict[str, object]) -> OccupancyGrid:
        """The grid of a :meth:`to_record` record (one without ``off_plane_states``, from a log
        written before the grid had two layers, has that layer unknown).

        Raises:
            MappingError: the record lacks a field or its states do not fill its shape.
        """
        try:
            shape = tuple(int(n) for n in record["shape"])  # type: ignore[attr-defined]
            offset = tuple(int(n) for n in record["offset_cells"])  # type: ignore[attr-defined]
            resolution = float(record["resolution_m"])  # type: ignore[arg-type]
            states = _unpacked_states(record["states"], shape)
            off_plane = record.get("off_plane_states")
            off_plane_states = None if off_plane is None else _unpacked_states(off_plane, shape)
        except (KeyError, TypeError, ValueError) as exc:
            raise MappingError(
                f"not a grid record (resolution_m, offset_cells, shape, states): {type(exc).__name__}: {exc}"
            ) from None
        grid = cls.from_masks(states == 2, states == 1, (offset[0], offset[1]), resolution)
        if off_plane_states is not None:
            grid.off_plane_log_odds = cls.from_masks(off_plane_states == 2, off_plane_states == 1).log_odds
        return grid

    def copy(self) -> OccupancyGrid:
        """An independent copy."""
        return OccupancyGrid.from_log_odds(
            self.log_odds, self.offset_cells, self.resolution_m, self.model, self.off_plane_log_odds
        )

    # -- the world <-> cell transform ------------------------------------------------------------

    @property
    def shape(self) -> tuple[int, int]:
        """(cells along x, cells along y)."""
        return (int(self.log_odds.shape[0]), int(self.log_odds.shape[1]))

    @property
    def origin_m(self) -> tuple[float, float]:
        """The (x, y) of the corner of cell (0, 0) [m]."""
        return (self.offset_cells[0] * self.resolution_m, self.offset_cells[1] * self.resolution_m)

    @property
    def cell_bounds(self) -> tuple[int, int, int, int]:
        """(i_min, j_min, i_end, j_end) on the world's lattice, ends exclusive."""
        i0, j0 = self.offset_cells
        return (i0, j0, i0 + self.shape[0], j0 + self.shape[1])

    @property
    def bounds_m(self) -> Bounds:
        """((x_min, x_max), (y_min, y_max)) covered by the grid [m]."""
        i0, j0, i1, j1 = self.cell_bounds
        r = self.resolution_m
        return ((i0 * r, i1 * r), (j0 * r, j1 * r))

    def lattice_cells(self, xy: np.ndarray | Sequence[float]) -> np.ndarray:
        """The world-lattice cells (k_x, k_y) of points (N x 2, or one (x, y)) [m]; int64."""
        # The tiny shift keeps a point on a cell's lower edge in that cell despite rounding (0.15 / 0.05).
        return np.floor(np.asarray(xy, dtype=float) / self.resolution_m + 1e-9).astype(np.int64)

    def cell_coordinates(self, xy: np.ndarray) -> np.ndarray:
        """Points (N x 2) [m] in grid-cell units: cell (i, j) spans [i, i + 1) x [j, j + 1)."""
        return xy / self.resolution_m + 1e-9 - np.asarray(self.offset_cells, dtype=float)

    def cells_of(self, xy: np.ndarray | Sequence[float]) -> np.ndarray:
        """The grid cells (i, j) of points (N x 2, or one (x, y)) [m]; may lie outside the grid."""
        return self.lattice_cells(xy) - np.asarray(self.offset_cells, dtype=np.int64)

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """The grid cell (i, j) of the point (x, y) [m]; may lie outside the grid (see :meth:`in_grid`)."""
        i, j = self.cells_of((x, y))
        return int(i), int(j)

    def centres_of(self, cells: np.ndarray | Sequence[int]) -> np.ndarray:
        """The (x, y) centres of grid cells (N x 2, or one (i, j)) [m]."""
        index = np.asarray(cells, dtype=float) + np.asarray(self.offset_cells, dtype=float)
        return (index + 0.5) * self.resolution_m

    def centre_of(self, i: int, j: int) -> tuple[float, float]:
        """The (x, y) centre of grid cell (i, j) [m]."""
        x, y = self.centres_of((i, j))
        return float(x), float(y)

    def in_grid(self, i: int, j: int) -> bool:
        """Whether (i, j) is a cell of the grid."""
        return 0 <= i < self.shape[0] and 0 <= j < self.shape[1]

    # -- what the cells hold ------------------------------------------------------------------------

    def probability(self) -> np.ndarray:
        """The occupancy probability of every cell, 0.5 where unknown."""
        return np.asarray(1.0 / (1.0 + np.exp(-self.log_odds.astype(np.float64))))

    def occupied(self) -> np.ndarray:
        """Cells more likely occupied than not (bool, indexed [i, j])."""
        return np.asarray(self.log_odds > UNKNOWN_EPS)

    def free(self) -> np.ndarray:
        """Cells more likely free than not."""
        return np.asarray(self.log_odds < -UNKNOWN_EPS)

    def unknown(self) -> np.ndarray:
        """Cells never observed (or observed as often free as occupied)."""
        return np.asarray(np.abs(self.log_odds) <= UNKNOWN_EPS)

    def known(self) -> np.ndarray:
        """Cells free or occupied."""
        return ~self.unknown()

    def off_plane_occupied(self) -> np.ndarray:
        """Cells the off-plane layer holds more likely occupied than not: low furniture, table tops."""
        return np.asarray(self.off_plane_log_odds > UNKNOWN_EPS)

    def off_plane_free(self) -> np.ndarray:
        """Cells where a ray off the plane saw the floor more often than an obstacle."""
        return np.asarray(self.off_plane_log_odds < -UNKNOWN_EPS)

    def obstacles(self) -> np.ndarray:
        """The planning map's obstacles: cells occupied in either layer (see the module docstring)."""
        return self.occupied() | self.off_plane_occupied()

    # -- growing ------------------------------------------------------------------------------------

    def expanded(self, cell_bounds: tuple[int, int, int, int]) -> OccupancyGrid:
        """A copy covering at least ``cell_bounds`` (i_min, j_min, i_end, j_end); new cells unknown."""
        i0, j0, i1, j1 = self.cell_bounds
        if self.log_odds.size == 0:
            i0, j0, i1, j1 = cell_bounds
        low_i, low_j = min(i0, cell_bounds[0]), min(j0, cell_bounds[1])
        high_i, high_j = max(i1, cell_bounds[2]), max(j1, cell_bounds[3])
        values = np.zeros((high_i - low_i, high_j - low_j), dtype=np.float32)
        off_plane = np.zeros_like(values)
        if self.log_odds.size:
            values[i0 - low_i : i1 - low_i, j0 - low_j : j1 - low_j] = self.log_odds
            off_plane[i0 - low_i : i1 - low_i, j0 - low_j : j1 - low_j] = self.off_plane_log_odds
        return OccupancyGrid.from_log_odds(values, (low_i, low_j), self.resolution_m, self.model, off_plane)

    def window(self, cell_bounds: tuple[int, int, int, int]) -> OccupancyGrid:
        """A copy of the cells within ``cell_bounds`` (i_min, j_min, i_end, j_end, on the world's
        lattice, ends exclusive), cut to the grid's own: the same cells at the same places."""
        i0, j0, i1, j1 = self.cell_bounds
        low_i, low_j = min(max(cell_bounds[0], i0), i1), min(max(cell_bounds[1], j0), j1)
        high_i, high_j = max(min(cell_bounds[2], i1), low_i), max(min(cell_bounds[3], j1), low_j)
        rows, columns = slice(low_i - i0, high_i - i0), slice(low_j - j0, high_j - j0)
        return OccupancyGrid.from_log_odds(
            self.log_odds[rows, columns],
            (low_i, low_j),
            self.resolution_m,
            self.model,
            self.off_plane_log_odds[rows, columns],
        )

    def grow_to_include(self, xy: np.ndarray, margin_cells: int = GROW_MARGIN_CELLS) -> bool:
        """Grow the grid (in place) so that every point of ``xy`` (N x 2) [m] lies in it.

        The grid grows by ``margin_cells`` beyond the points on each side where it grows.

        Returns:
            Whether it grew.
        """
        points = np.asarray(xy, dtype=float).reshape(-1, 2)
        if not len(points):
            return False
        cells = self.lattice_cells(points)
        low, high = cells.min(axis=0), cells.max(axis=0) + 1
        i0, j0, i1, j1 = self.cell_bounds
        if self.log_odds.size and low[0] >= i0 and low[1] >= j0 and high[0] <= i1 and high[1] <= j1:
            return False
        if self.log_odds.size:
            # Only the sides that must grow get the margin; the others keep their extent.
            want = (
                int(low[0]) - margin_cells if low[0] < i0 else i0,
                int(low[1]) - margin_cells if low[1] < j0 else j0,
                int(high[0]) + margin_cells if high[0] > i1 else i1,
                int(high[1]) + margin_cells if high[1] > j1 else j1,
            )
        else:
            want = (
                int(low[0]) - margin_cells,
                int(low[1]) - margin_cells,
                int(high[0]) + margin_cells,
                int(high[1]) + margin_cells,
            )
        grown = self.expanded(want)
        self.log_odds, self.offset_cells = grown.log_odds, grown.offset_cells
        self.off_plane_log_odds = grown.off_plane_log_odds
        return True

    # -- observations (traced by godhs_bt.mapping.ray_tracing) -------------------------------------

    def integrate(
        self,
        scan: LidarScan,
        world_from_lidar: np.ndarray | None = None,
        band_m: tuple[float, float] = DEFAULT_BAND_M,
        clear_range_m: float | None = None,
    ) -> IntegrationReport:
        """Ray-trace every beam of ``scan`` into the grid:
        :func:`~godhs_bt.mapping.ray_tracing.integrate_scan`."""
        return ray_tracing.integrate_scan(self, scan, world_from_lidar, band_m, clear_range_m)

    def clear_footprint(self, pose: Sequence[float], size_m: Sequence[float]) -> int:
        """Observe the floor under the robot as free:
        :func:`~godhs_bt.mapping.ray_tracing.clear_footprint`."""
        return ray_tracing.clear_footprint(self, pose, size_m)

    def integrate_points(
        self,
        points_m: np.ndarray,
        sensor_origin_m: Sequence[float] | np.ndarray | None = None,
        band_m: tuple[float, float] = DEFAULT_BAND_M,
    ) -> IntegrationReport:
        """Fuse 3D points as obstacles where they lie in the obstacle band:
        :func:`~godhs_bt.mapping.ray_tracing.integrate_points`."""
        return ray_tracing.integrate_points(self, points_m, sensor_origin_m, band_m)


def _packed_states(log_odds: np.ndarray) -> str:
    """A layer's cell states (0 unknown, 1 free, 2 occupied), a byte a cell, compressed and base64-encoded."""
    import base64
    import zlib

    states = np.where(log_odds > UNKNOWN_EPS, 2, np.where(log_odds < -UNKNOWN_EPS, 1, 0)).astype(np.uint8)
    return base64.b64encode(zlib.compress(states.tobytes(), 9)).decode("ascii")


def _unpacked_states(packed: object, shape: tuple[int, ...]) -> np.ndarray:
    """The states of :func:`_packed_states`, of ``shape``.

    Raises:
        ValueError: ``packed`` is not such states, or does not fill ``shape``.
    """
    import base64
    import binascii
    import zlib

    try:
        raw = zlib.decompress(base64.b64decode(str(packed)))
    except (binascii.Error, zlib.error) as exc:
        raise ValueError(f"states that do not unpack ({exc})") from None
    states = np.frombuffer(raw, dtype=np.uint8)
    if len(shape) != 2 or states.size != shape[0] * shape[1]:
        raise MappingError(f"a grid record of shape {shape} holds {states.size} cells")
    return states.reshape(shape)


__all__ = [
    "DEFAULT_BAND_M",
    "DEFAULT_RESOLUTION_M",
    "PLANE_SLOPE",
    "IntegrationReport",
    "LogOddsModel",
    "MappingError",
    "OccupancyGrid",
]
