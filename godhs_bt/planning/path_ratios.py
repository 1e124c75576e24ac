"""Table II's figures of an inspection plan the robot executed: its EE and CH paths against the
shortest through the same poses.

Table II's figures of an executed plan (:func:`executed_ratios`) come from a :class:`Track`,
the base's and the camera's positions sampled while the robot took the views: the EE path
at each CH pose, from its first capture to its last, and the CH path from the start to the
last capture, each over the shortest path through the same poses (exact by Held-Karp for up
to 10, :func:`~godhs_bt.planning.ordering.optimal_order`): the camera positions of the
captures at that CH pose (straight lines), and the CH poses the base stopped at from the
start (``ch_distances``).

``godhs-bt bench planner`` measures the paper's four orders and the optimal one with these;
the plan and its orders are :mod:`godhs_bt.planning.inspection`'s.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from godhs_bt.planning.inspection import Distances, ch_matrix, polyline_m
from godhs_bt.planning.ordering import optimal_order, path_length


@dataclass(frozen=True)
class Track:
    """What the robot did while it took a plan's views, sampled once per tick.

    Attributes:
        base: T x 3 base poses (x, y, yaw) [m, m, rad]; row 0 is the start.
        camera: T x 3 positions of the camera's optical frame [m].
        captures: the rows at which a view was captured, in time order.
        arm: T x J arm configurations (what ``ee_distances`` takes); None when not recorded.
    """

    base: np.ndarray
    camera: np.ndarray
    captures: tuple[int, ...]
    arm: np.ndarray | None = None

    def stops(self, at_pose_m: float = 0.03) -> list[list[int]]:
        """The captures grouped by CH pose: consecutive captures with the base within ``at_pose_m``."""
        groups: list[list[int]] = []
        for row in self.captures:
            if groups and np.linalg.norm(self.base[row, :2] - self.base[groups[-1][-1], :2]) <= at_pose_m:
                groups[-1].append(row)
            else:
                groups.append([row])
        return groups


@dataclass(frozen=True)
class PathRatios:
    """Table II's figures of one executed plan: executed over shortest path lengths [m]."""

    ee_m: float
    ee_shortest_m: float
    ch_m: float
    ch_shortest_m: float

    @property
    def ee_ratio(self) -> float:
        return self.ee_m / self.ee_shortest_m if self.ee_shortest_m > 0 else 1.0

    @property
    def ch_ratio(self) -> float:
        return self.ch_m / self.ch_shortest_m if self.ch_shortest_m > 0 else 1.0


def executed_ratios(
    track: Track,
    ch_distances: Distances | None = None,
    ee_distances: Distances | None = None,
    at_pose_m: float = 0.03,
) -> PathRatios:
    """The EE and CH paths the robot took (``track``) against the shortest through the same poses.

    See the module docstring. Without captures, every length is 0 (and both ratios 1).

    Args:
        track: the executed plan.
        ch_distances: N x 3 poses -> N x N lengths driven (default: straight lines).
        ee_distances: N arm configurations -> N x N lengths of the camera's path between them
            (with ``track.arm``; default: straight lines between the camera's positions).
        at_pose_m: captures with the base this close are at one CH pose [m].
    """
    stops = track.stops(at_pose_m)
    if not stops:
        return PathRatios(0.0, 0.0, 0.0, 0.0)
    ee_m = ee_best = 0.0
    for rows in stops:
        ee_m += polyline_m(track.camera[rows[0] : rows[-1] + 1])
        if ee_distances is not None and track.arm is not None:
            matrix = np.asarray(ee_distances(track.arm[rows]), dtype=float)
            best = optimal_order(distances=matrix)
            ee_best += float(sum(matrix[a, b] for a, b in itertools.pairwise(best)))
        else:
            points = track.camera[rows]
            ee_best += path_length(points, optimal_order(points=points))
    ch_m = polyline_m(track.base[: stops[-1][-1] + 1, :2])
    matrix = ch_matrix(track.base[[rows[0] for rows in stops]], track.base[0], ch_distances)
    tour = [0, *(k + 1 for k in optimal_order(distances=matrix, first_fixed=True))]
    ch_best = float(sum(matrix[a, b] for a, b in itertools.pairwise(tour)))
    return PathRatios(ee_m, ee_best, ch_m, ch_best)


__all__ = ["PathRatios", "Track", "executed_ratios"]
