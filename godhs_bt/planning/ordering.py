"""PosesSorting: the order in which the robot visits its CH and EE poses (paper Sec. III-B, stage 5).

The dictionary P_CH^EE has no order; the paper gives it one so the robot moves little:

* EE poses of one CH pose in lexicographic order of (z, y, x, psi, theta, phi): the arm sweeps
  a row at one height before it changes height (:func:`lexicographic_order`). Keys are
  compared after rounding to ``position_resolution_m`` and ``angle_resolution_rad``, so that
  poses a rounding error apart count as one row, as the paper's sort on planner output does;
* CH poses by their polar angle rho = atan2(y_CH - y_bar, x_CH - x_bar) around the centroid
  of the carrier's cloud (eq. 4, :func:`polar_order`), so the base goes round the carrier in
  one direction instead of hopping across it to the nearest pose.

:func:`optimal_order` is the yardstick of the paper's Table II (path length / shortest path
through the same poses): a shortest open tour, exact by Held-Karp dynamic programming for up
to ``exact_limit`` poses (10 by default), else the best of the given orders and a nearest
neighbour tour, each improved by 2-opt, which is never longer than any order it was given.
Distances are Euclidean between positions unless a distance matrix is given (for CH poses,
path lengths around the carrier from an occupancy grid are the honest distances).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from godhs_bt.planning.errors import OrderingError
from godhs_bt.planning.viewpoints import EEPose


def lexicographic_order(
    poses: Sequence[EEPose],
    position_resolution_m: float = 0.01,
    angle_resolution_rad: float = math.radians(1.0),
) -> list[int]:
    """Indices of ``poses`` sorted by (z, y, x, psi, theta, phi), each rounded to its resolution."""

    def key(index: int) -> tuple[int, ...]:
        pose = poses[index]
        return (
            *(round(v / position_resolution_m) for v in (pose.z, pose.y, pose.x)),
            *(round(v / angle_resolution_rad) for v in (pose.psi, pose.theta, pose.phi)),
        )

    return sorted(range(len(poses)), key=key)


def carrier_centroid(cloud: np.ndarray) -> np.ndarray:
    """(x_bar, y_bar): the mean of the carrier cloud's points in the plane (eq. 4's centroid)."""
    cloud = np.asarray(cloud, dtype=float)
    if cloud.ndim != 2 or cloud.shape[1] < 2 or len(cloud) == 0:
        raise OrderingError(f"a carrier centroid needs N x 2 or N x 3 points, got shape {cloud.shape}")
    return np.asarray(cloud[:, :2].mean(axis=0))


def polar_order(
    positions_xy: np.ndarray,
    centroid_xy: Sequence[float],
    clockwise: bool = False,
    start_xy: Sequence[float] | None = None,
) -> list[int]:
    """Indices of CH poses by their polar angle rho around the carrier's centroid (eq. 4).

    Args:
        positions_xy: (x_CH, y_CH) of each pose, N x 2 (more columns are ignored) [m].
        centroid_xy: (x_bar, y_bar) [m].
        clockwise: sort by decreasing rho. The paper's text asks for clockwise motion while its
            eq. 4 sorts by increasing atan2 (counter-clockwise); either goes round the carrier
            in one direction, the default follows the equation.
        start_xy: where the robot is: the order starts at the first pose at or past its angle,
            instead of at rho = -pi, so the robot does not cross to the far side first.
    """
    positions = _positions(positions_xy)[:, :2]
    offsets = positions - np.asarray(centroid_xy, dtype=float)[:2]
    rho = np.arctan2(offsets[:, 1], offsets[:, 0])
    if start_xy is not None:
        start = np.asarray(start_xy, dtype=float)[:2] - np.asarray(centroid_xy, dtype=float)[:2]
        start_rho = math.atan2(start[1], start[0])
        # Angles measured from the robot's own, in the direction of travel.
        rho = np.mod((start_rho - rho) if clockwise else (rho - start_rho), 2 * math.pi)
        return [int(i) for i in np.argsort(rho, kind="stable")]
    order = np.argsort(-rho if clockwise else rho, kind="stable")
    return [int(i) for i in order]


def path_length(points: np.ndarray, order: Sequence[int], start: Sequence[float] | None = None) -> float:
    """Length of the open path through ``points`` (N x d) in ``order``, from ``start`` if given [m]."""
    points = _positions(points)
    path = points[list(order)]
    if start is not None:
        path = np.vstack([np.asarray(start, dtype=float)[: points.shape[1]], path])
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def distance_matrix(points: np.ndarray, start: Sequence[float] | None = None) -> np.ndarray:
    """Euclidean distances between ``points`` (N x d); with ``start``, it is row and column 0."""
    points = _positions(points)
    if start is not None:
        points = np.vstack([np.asarray(start, dtype=float)[: points.shape[1]], points])
    return np.asarray(np.linalg.norm(points[:, None, :] - points[None, :, :], axis=-1))


def optimal_order(
    points: np.ndarray | None = None,
    distances: np.ndarray | None = None,
    start: Sequence[float] | None = None,
    initial_orders: Sequence[Sequence[int]] = (),
    exact_limit: int = 10,
    first_fixed: bool = False,
) -> list[int]:
    """A shortest open path through all poses (see the module docstring).

    Args:
        points: positions, N x d [m]; or
        distances: an N x N matrix of path lengths between the poses (instead of ``points``).
        start: where the robot is (with ``points`` only); the path starts there.
        initial_orders: orders to improve on (e.g. the paper's) when the set is too big for
            the exact search; the result is never longer than any of them.
        exact_limit: at most this many poses are solved exactly (Held-Karp, O(2^n n^2)).
        first_fixed: with ``distances``, row 0 is where the robot is: the path starts there
            and the result, like with ``start``, leaves it out.

    Raises:
        OrderingError: neither or both of ``points`` and ``distances``, or a bad matrix.
    """
    if (points is None) == (distances is None):
        raise OrderingError("give the poses' positions (points) or a distance matrix (distances), not both")
    if distances is not None:
        if start is not None:
            raise OrderingError("start goes with points; with a distance matrix, make it row 0 (first_fixed)")
        matrix = np.asarray(distances, dtype=float)
        if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1] or not np.all(np.isfinite(matrix)):
            raise OrderingError(f"a distance matrix must be square and finite, got shape {matrix.shape}")
    else:
        matrix = distance_matrix(np.asarray(points), start)
    fixed = start is not None or (distances is not None and first_fixed)
    offset = 1 if fixed else 0
    count = len(matrix) - offset
    for order in initial_orders:
        if sorted(order) != list(range(count)):
            raise OrderingError(
                f"an initial order must be a permutation of 0..{count - 1}, got {list(order)}"
            )
    if count <= 1:
        return list(range(count))
    if count <= exact_limit:
        nodes = _held_karp(matrix, fixed_start=fixed)
    else:
        # With a fixed start every tour begins at it (node 0), as the two-opt and the length
        # comparison assume; an initial order names the poses only.
        head = [0] if fixed else []
        tours = [head + [i + offset for i in order] for order in initial_orders]
        tours.append(_nearest_neighbour(matrix))
        improved = [_two_opt(matrix, tour, fixed_start=fixed) for tour in tours]
        nodes = min(improved, key=lambda tour: _length(matrix, tour))
    return [node - offset for node in nodes if node >= offset]


def _positions(points: np.ndarray) -> np.ndarray:
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or not np.all(np.isfinite(array)):
        raise OrderingError(f"positions must be a finite N x d array, got shape {array.shape}")
    return array


def _length(matrix: np.ndarray, tour: Sequence[int]) -> float:
    return float(sum(matrix[a, b] for a, b in itertools.pairwise(tour)))


def _held_karp(matrix: np.ndarray, fixed_start: bool) -> list[int]:
    """The shortest open path through all nodes (from node 0 when ``fixed_start``), exactly."""
    n = len(matrix)
    full = 1 << n
    cost = np.full((full, n), np.inf)
    parent = np.full((full, n), -1, dtype=int)
    starts = [0] if fixed_start else range(n)
    for node in starts:
        cost[1 << node, node] = 0.0
    for mask in range(1, full):
        ends = [j for j in range(n) if mask >> j & 1 and np.isfinite(cost[mask, j])]
        for j in ends:
            base = cost[mask, j]
            for k in range(n):
                if mask >> k & 1:
                    continue
                extended = mask | 1 << k
                value = base + matrix[j, k]
                if value < cost[extended, k]:
                    cost[extended, k] = value
                    parent[extended, k] = j
    mask, node = full - 1, int(np.argmin(cost[full - 1]))
    tour = []
    while node >= 0:
        tour.append(node)
        mask, node = mask & ~(1 << node), int(parent[mask, node])
    return tour[::-1]


def _nearest_neighbour(matrix: np.ndarray) -> list[int]:
    """Greedy path from node 0 (the start, when there is one) to the nearest node not yet visited."""
    tour = [0]
    left = set(range(1, len(matrix)))
    while left:
        here = tour[-1]
        nearest = min(left, key=lambda k: (matrix[here, k], k))
        tour.append(nearest)
        left.remove(nearest)
    return tour


def _two_opt(matrix: np.ndarray, tour: list[int], fixed_start: bool) -> list[int]:
    """Reverse sections of an open path while that shortens it (the first node stays if fixed)."""
    tour = list(tour)
    n = len(tour)
    first = 1 if fixed_start else 0
    improved = True
    while improved:
        improved = False
        for i in range(first, n - 1):
            for k in range(i + 1, n):
                # Reversing tour[i..k] changes the edges (i-1, i) and (k, k+1), if they exist.
                before = (matrix[tour[i - 1], tour[i]] if i > 0 else 0.0) + (
                    matrix[tour[k], tour[k + 1]] if k < n - 1 else 0.0
                )
                after = (matrix[tour[i - 1], tour[k]] if i > 0 else 0.0) + (
                    matrix[tour[i], tour[k + 1]] if k < n - 1 else 0.0
                )
                if after < before - 1e-12:
                    tour[i : k + 1] = tour[i : k + 1][::-1]
                    improved = True
    return tour


__all__ = [
    "carrier_centroid",
    "distance_matrix",
    "lexicographic_order",
    "optimal_order",
    "path_length",
    "polar_order",
]
