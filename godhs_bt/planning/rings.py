"""Rings of candidate positions around a carrier or a feature (paper Sec. III-B, stages 2 and 3).

Both the candidate EE poses and the candidate CH poses stand around what they look at or
reach: on a closed curve at a fixed distance outside it. The curve used here is the
outline of the points' oriented bounding rectangle (its axes the principal axes of the
points in the plane) grown by the distance, i.e. the rectangle's sides pushed out plus a
quarter circle at each corner. Positions are spaced evenly along it, and each comes with
the inward normal, the direction towards the nearest point of the rectangle, which is where
a camera or the arm should face.
"""

from __future__ import annotations

import math

import numpy as np


def oriented_rectangle(points_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(centre (2,), axes (2 x 2, rows), half extents (2,)) of the points' oriented bounding rectangle."""
    points_xy = np.asarray(points_xy, dtype=float)[:, :2]
    mean = points_xy.mean(axis=0)
    centred = points_xy - mean
    if len(points_xy) >= 2 and np.ptp(centred, axis=0).max() > 0:
        _, _, axes = np.linalg.svd(centred, full_matrices=False)
    else:
        axes = np.eye(2)
    # A right-handed pair, so the ring runs counter-clockwise in the world too.
    axes = np.array([axes[0], [-axes[0][1], axes[0][0]]])
    local = centred @ axes.T
    low, high = local.min(axis=0), local.max(axis=0)
    centre = mean + ((low + high) / 2) @ axes
    return centre, axes, (high - low) / 2


def offset_ring(points_xy: np.ndarray, offset_m: float, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Positions every ``spacing_m`` (at least 8) at ``offset_m`` outside the points' rectangle.

    Args:
        points_xy: the points the ring goes around (N x 2, or N x 3 with z ignored) [m].
        offset_m: the distance from the rectangle [m], > 0.
        spacing_m: the spacing along the ring [m].

    Returns:
        (positions N x 2, inward unit normals N x 2), counter-clockwise.
    """
    centre, axes, half = oriented_rectangle(points_xy)
    corners = np.array([half, half * (-1, 1), -half, half * (1, -1)])
    # Counter-clockwise: side k ends at corner k, then the quarter circle around corner k.
    # Side k's outward normal points at angle k * 90 deg; it runs from corner k-1 to corner k.
    outline: list[tuple[float, int]] = []
    for k in range(4):
        outline.append((float(np.linalg.norm(corners[k] - corners[k - 1])), k))
        outline.append((math.pi / 2 * offset_m, k + 4))
    perimeter = sum(length for length, _ in outline)
    count = max(8, math.ceil(perimeter / spacing_m))
    positions, normals = [], []
    for s in (np.arange(count) + 0.5) * perimeter / count:
        for length, part in outline:
            if s <= length or part == 7:
                break
            s -= length
        k = part % 4
        if part < 4:
            angle = k * math.pi / 2
            normal = np.array([math.cos(angle), math.sin(angle)])
            direction = corners[k] - corners[k - 1]
            point = corners[k - 1] + direction / max(length, 1e-12) * s if length > 0 else corners[k]
        else:
            angle = k * math.pi / 2 + min(s / offset_m, math.pi / 2)
            normal = np.array([math.cos(angle), math.sin(angle)])
            point = corners[k]
        positions.append(centre + (point + normal * offset_m) @ axes)
        normals.append(-(normal @ axes))
    return np.array(positions), np.array(normals)


__all__ = ["offset_ring", "oriented_rectangle"]
