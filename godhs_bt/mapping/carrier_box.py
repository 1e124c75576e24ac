"""A carrier's box from what the robot saw of it: the planner's CarrierBox from M_C and the map.

The pose planner needs more of a carrier than its cloud for two features: the inside (behind a
door or drawer on the front, or between a shelf's boards) and the sides (the floor beside it).
Both are read off the box: its centre, its heading (+x out of its front), its size, what opens
it and its board heights. Here that box is estimated from the fused cloud alone, with no look at
the scene file:

* the footprint is the smallest rectangle round the cloud's points seen from above (the
  rectangle of least area has a side along one of the convex hull's edges);
* the front is the side that faces the room: furniture stands with its back to a wall or to
  other furniture, so of the four sides the one with the most free floor in front of it on the
  map is the front. Floor counts only up to the first obstacle out from the side, so the floor
  of the next room behind a wall the carrier stands against does not. A tie goes to a side
  the model's proportions prefer (the catalogue's default size: a counter opens on a long side, a
  bed's foot is a short side); for a square model (a fridge at the end of a row, free on two
  sides) to the side facing most of the open floor around it that those sides reach and the
  carrier has in sight (not the next room's, through a doorway beside it);
* the depth is the cloud's, unless it is less than half the model's (only the front was seen:
  a wardrobe taller than the camera, whose sides it sees at a grazing angle), then the model's,
  behind the front;
* the height is the cloud's highest point;
* what opens it comes from the model's entry in the catalogue (a fridge has a door on its front),
  as a recogniser's class knowledge would; and
* for a model with an inside but no door or drawer (a shelf), the boards are the heights at
  which the cloud holds a horizontal layer of points spread over the footprint.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.catalogue import CarrierBox
from godhs_bt.errors import GodhsError
from godhs_bt.mapping.grid import OccupancyGrid

if TYPE_CHECKING:
    from godhs_bt.catalogue import CarrierModel

# Rectangles within this factor of the smallest area round a cloud are told apart by fit.
NEAR_MINIMAL = 1.15
# The relative error of a hull's rectangle area against the whole cloud's: far above rounding.
_ROUNDING = 1e-9
# How far in front of a side the free floor is counted [m]: the strip the robot would stand in.
FRONT_STRIP_M = (0.1, 0.6)
# Free shares closer than this count as a tie (see _front).
FRONT_TIE = 0.1
# An obstacle this close beyond a side backs it [m]: the floor beyond does not count as before it.
BACKED_M = 0.15
# A model whose default sizes differ by less than this factor is square: no side to prefer.
SQUARISH = 1.1
# How far round a squarish carrier the open floor is looked for [m].
OPEN_FLOOR_M = 1.5
# A board: a horizontal layer (BOARD_BIN_M thick) holding at least this share of the footprint's
# cells, merged with layers within BOARD_MERGE_M (a board's top and its underside).
BOARD_BIN_M = 0.01
BOARD_COVER = 0.5
BOARD_MERGE_M = 0.04
# The thickness of boards and walls assumed for the inside [m]: the catalogue's panels.
PANEL_M = 0.02
# A cloud less deep than this share of its model's depth was seen from the front only (see
# estimate_box): its box takes the model's depth behind the front.
SEEN_DEPTH = 0.5


class CarrierBoxError(GodhsError):
    """A carrier's box cannot be estimated from its cloud (too few points, or a flat line)."""


def estimate_box(
    points: np.ndarray,
    model: str,
    grid: OccupancyGrid | None = None,
    drawer_travel_m: float = 0.3,
    models: Mapping[str, CarrierModel] | None = None,
) -> CarrierBox:
    """The box of a carrier of ``model`` whose fused cloud is ``points`` (see the module docstring).

    Args:
        points: M_C, N x 3 world points [m] (voxel-thinned, outliers removed).
        model: the carrier's class as perception names it (``fridge``); a class the catalogue
            does not know opens with nothing.
        grid: the robot's occupancy map, for the front; without one, the front is a long side.
        drawer_travel_m: how far a drawer is pulled out when open [m].
        models: the carrier classes with their models (default: the catalogue's; a carrier list's
            :attr:`~godhs_bt.mapping.instances.CarrierMap.models` adds a scene's own).

    Raises:
        CarrierBoxError: fewer than 3 points, non-finite points, or points along one line.
    """
    cloud = np.asarray(points, dtype=float)
    if cloud.ndim != 2 or cloud.shape[1] != 3 or len(cloud) < 3 or not np.isfinite(cloud).all():
        raise CarrierBoxError(
            f"a carrier's box needs an N x 3 cloud of 3 finite points or more, got shape {cloud.shape}"
        )
    centre, axes, half = min_area_rectangle(cloud[:, :2])
    height = float(cloud[:, 2].max())
    if height <= 0.0:
        raise CarrierBoxError(
            f"the carrier's cloud lies at or below the floor (highest point {height:.3f} m)"
        )
    entry = _entry(model, models)
    front = _front(centre, axes, half, grid, entry)
    normal = axes[front // 2] * (1 if front % 2 == 0 else -1)
    depth, width = 2 * half[front // 2], 2 * half[1 - front // 2]
    if entry is not None and depth < SEEN_DEPTH * entry.size_m[0]:
        # Only the front was seen (a wardrobe taller than the camera, its sides at a grazing
        # angle): the carcass stands behind it, as deep as the model's, not as thin as the points.
        centre = centre - normal * (entry.size_m[0] - depth) / 2
        depth = entry.size_m[0]
    opening = entry.opening if entry is not None else ""
    levels: tuple[float, ...] = ()
    if not opening and entry is not None and "inside" in entry.features:
        levels = board_levels(cloud, centre, axes, half, height)
    panel = min(PANEL_M, 0.49 * min(depth, width, height))
    return CarrierBox(
        center_xy=(float(centre[0]), float(centre[1])),
        yaw_rad=math.atan2(float(normal[1]), float(normal[0])),
        size_m=(depth, width, height),
        opening=opening,
        panel_m=panel,
        levels_m=levels,
        drawer_travel_m=drawer_travel_m if opening == "drawer" else 0.0,
    )


def min_area_rectangle(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rectangle round 2D points: its centre, its two unit axes (rows) and half sizes.

    Of the rectangles with a side along a convex hull edge (the smallest is among them), those
    within ``NEAR_MINIMAL`` of the smallest area are candidates, and the one whose sides the
    points lie closest to wins: a carrier in a corner is seen on two faces only, an L whose hull
    is a triangle, and the rectangle along the triangle's long edge is as small as the true one.

    Raises:
        CarrierBoxError: the points lie on a line or at one point.
    """
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = xy[ConvexHull(xy).vertices]
    except (QhullError, ValueError) as exc:
        raise CarrierBoxError(
            "the carrier's cloud seen from above is a line or a point: no footprint"
        ) from exc
    # The extremes along any axis lie on the hull, so its few points give each edge's area to
    # within rounding (points on an edge between two vertices project a bit apart): the edges
    # near the smallest by that are then measured on every point (a cloud has thousands), as
    # every edge once was, so that the choice is the same to the last bit.
    edges: list[tuple[float, np.ndarray]] = []
    for a, b in zip(hull, np.roll(hull, -1, axis=0), strict=True):
        edge = b - a
        length = float(np.hypot(*edge))
        if length == 0.0:
            continue
        u = edge / length
        axes = np.array([u, [-u[1], u[0]]])
        local = hull @ axes.T
        edges.append((float(np.prod(local.max(axis=0) - local.min(axis=0))), axes))
    least = min(area for area, _ in edges)
    candidates: list[tuple[float, float, np.ndarray, np.ndarray, np.ndarray]] = []
    for area, axes in edges:
        if area > NEAR_MINIMAL * least * (1 + _ROUNDING):
            continue
        local = xy @ axes.T
        low, high = local.min(axis=0), local.max(axis=0)
        to_side = np.minimum(local - low, high - local).min(axis=1)
        candidates.append((float(np.prod(high - low)), float(to_side.mean()), axes, low, high))
    smallest = min(c[0] for c in candidates)
    _, _, axes, low, high = min(
        (c for c in candidates if c[0] <= NEAR_MINIMAL * smallest), key=lambda c: c[1]
    )
    centre = ((low + high) / 2) @ axes
    return centre, axes, (high - low) / 2


def _front(
    centre: np.ndarray,
    axes: np.ndarray,
    half: np.ndarray,
    grid: OccupancyGrid | None,
    entry: CarrierModel | None = None,
) -> int:
    """Which side is the front: 0 and 1 are +axes[0] and -axes[0], 2 and 3 +axes[1] and -axes[1]."""
    long_sides = (2, 3) if half[0] > half[1] else (0, 1)
    short_sides = (0, 1) if long_sides == (2, 3) else (2, 3)
    # Which sides a front is on, from the model's proportions: a counter opens on a long side, a
    # bed's foot is a short one, a fridge is square (no side preferred).
    preferred: tuple[int, ...] = long_sides
    if entry is not None:
        depth, width = entry.size_m[0], entry.size_m[1]
        if depth > SQUARISH * width:
            preferred = short_sides
        elif width <= SQUARISH * depth:
            preferred = ()
    if grid is None:
        return (preferred or long_sides)[0]
    strips = [_strip(grid, centre, axes, half, side) for side in range(4)]
    shares = [float(reached.mean()) for _, reached in strips]
    best = max(shares)
    ties = [side for side in range(4) if shares[side] >= best - FRONT_TIE]
    if len(ties) == 1:
        return ties[0]
    preferred_ties = [side for side in ties if side in preferred]
    if preferred_ties:
        return max(preferred_ties, key=lambda side: shares[side])
    toward = _open_floor(grid, centre, axes, half, [strips[side] for side in ties])
    if toward is None:
        return max(ties, key=lambda side: shares[side])
    normals = {0: axes[0], 1: -axes[0], 2: axes[1], 3: -axes[1]}
    return max(ties, key=lambda side: float(normals[side] @ toward))


def _strip(
    grid: OccupancyGrid, centre: np.ndarray, axes: np.ndarray, half: np.ndarray, side: int
) -> tuple[np.ndarray, np.ndarray]:
    """The strip ``FRONT_STRIP_M`` beyond one side, across its span: its points (world, N x 2) and
    whether each is free floor reached from the side (no obstacle between the side and it)."""
    along = side // 2
    sign = 1.0 if side % 2 == 0 else -1.0
    step = grid.resolution_m / 2
    # Out from one cell beyond the side (clear of the carrier's own cells), so that a wall it
    # stands against is met.
    out = np.arange(grid.resolution_m + 0.01, FRONT_STRIP_M[1], step)
    across = np.arange(-half[1 - along], half[1 - along] + 1e-9, step)
    d, s = np.meshgrid(out, across, indexing="ij")
    local = np.zeros((d.size, 2))
    local[:, along] = sign * (half[along] + d.ravel())
    local[:, 1 - along] = s.ravel()
    world = centre + local @ axes
    # Floor to stand on: free in the LiDAR's plane and not under anything the camera saw.
    free = grid.free() & ~grid.obstacles()
    blocked = grid.occupied() | grid.obstacles()
    cells = grid.cells_of(world)
    is_free, is_blocked = _mask_at(free, cells), _mask_at(blocked, cells)
    # Per lane (one across position), nothing standing right behind the side: what a carrier's
    # back stands against (a wall, the next cabinet) hides whatever floor lies beyond it. What
    # stands further out (a chair before a desk) leaves the floor round it counted.
    near = (d <= BACKED_M).ravel()
    backed = (is_blocked & near).reshape(d.shape).any(axis=0)
    clear = ~np.broadcast_to(backed, d.shape).ravel()
    counted = d.ravel() >= FRONT_STRIP_M[0]
    reached = (is_free & clear)[counted]
    return world[counted][reached], reached


def _open_floor(
    grid: OccupancyGrid,
    centre: np.ndarray,
    axes: np.ndarray,
    half: np.ndarray,
    strips: list[tuple[np.ndarray, np.ndarray]],
) -> np.ndarray | None:
    """The unit direction from the carrier to the free floor around it (within ``OPEN_FLOOR_M``)
    that the given sides' strips reach, connected on the map and in sight of the carrier; None
    when there is none.

    In sight: the straight line from the carrier's centre to the floor crosses nothing but the
    carrier itself. Floor connected through a doorway beside the carrier is the next room's, which
    the carrier does not face: a fridge whose side stands by the kitchen's door took the hall
    beyond the wall for open floor, and the side by the door for its front.
    """
    from scipy import ndimage

    reached = [points for points, _ in strips if len(points)]
    if not reached:
        return None
    free = grid.free() & ~grid.obstacles()
    low = grid.cells_of(centre - OPEN_FLOOR_M)
    high = grid.cells_of(centre + OPEN_FLOOR_M) + 1
    low = np.maximum(low, 0)
    high = np.minimum(high, free.shape)
    window = free[low[0] : high[0], low[1] : high[1]]
    labels, _ = ndimage.label(window)
    seeds = grid.cells_of(np.concatenate(reached)) - low
    keep = (seeds >= 0).all(axis=1) & (seeds[:, 0] < window.shape[0]) & (seeds[:, 1] < window.shape[1])
    wanted = set(labels[seeds[keep, 0], seeds[keep, 1]].tolist()) - {0}
    if not wanted:
        return None
    cells = np.argwhere(np.isin(labels, list(wanted))) + low
    points = grid.centres_of(cells)
    points = points[np.hypot(*(points - centre).T) <= OPEN_FLOOR_M]
    points = points[_in_sight(grid, centre, axes, half, points)]
    if not len(points):
        return None
    direction = points.mean(axis=0) - centre
    norm = float(np.hypot(*direction))
    return direction / norm if norm > 1e-6 else None


def _in_sight(
    grid: OccupancyGrid, centre: np.ndarray, axes: np.ndarray, half: np.ndarray, points: np.ndarray
) -> np.ndarray:
    """Whether the segment from ``centre`` to each point (N x 2) crosses no occupied or obstacle
    cell outside the carrier's rectangle (``half`` plus a cell, its own cells)."""
    blocked = grid.occupied() | grid.obstacles()
    step = grid.resolution_m / 2
    samples = max(2, math.ceil(OPEN_FLOOR_M / step))
    # Samples along every segment, the floor cell itself excluded: N x S x 2.
    t = np.linspace(0.0, 1.0, samples, endpoint=False)
    along = centre + (points - centre)[:, None, :] * t[None, :, None]
    local = np.abs((along - centre) @ axes.T)
    own = (local <= half + grid.resolution_m).all(axis=-1)
    hit = _mask_at(blocked, grid.cells_of(along.reshape(-1, 2))).reshape(along.shape[:2])
    return ~(hit & ~own).any(axis=1)


def _mask_at(mask: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """``mask`` at each of ``cells`` (N x 2 grid cells), False at cells outside the grid."""
    inside = (cells >= 0).all(axis=1) & (cells < np.array(mask.shape)).all(axis=1)
    values = np.zeros(len(cells), dtype=bool)
    values[inside] = mask[cells[inside, 0], cells[inside, 1]]
    return values


def board_levels(
    cloud: np.ndarray, centre: np.ndarray, axes: np.ndarray, half: np.ndarray, height: float
) -> tuple[float, ...]:
    """A shelf's board tops, lowest first and the top last, from the layers of its cloud.

    A board shows as a layer of points spread over the footprint (its top seen from above or its
    underside from below); a side panel or a back shows as a thin line in every layer. The
    bottom (the floor board) and the top are always boards.
    """
    local = (cloud[:, :2] - centre) @ axes.T
    cell = 0.05
    shape = np.maximum(np.ceil(2 * half / cell).astype(int), 1)
    ij = np.clip(np.floor((local + half) / cell).astype(int), 0, shape - 1)
    flat = ij[:, 0] * shape[1] + ij[:, 1]
    layers = np.floor(cloud[:, 2] / BOARD_BIN_M).astype(int)
    found: list[float] = []
    for layer in np.unique(layers):
        covered = len(np.unique(flat[layers == layer]))
        if covered >= BOARD_COVER * shape[0] * shape[1]:
            found.append((layer + 1) * BOARD_BIN_M)
    merged: list[float] = []
    for z in found:
        if merged and z - merged[-1] <= BOARD_MERGE_M:
            merged[-1] = z
        else:
            merged.append(z)
    levels = [z for z in merged if PANEL_M * 2 < z < height - BOARD_MERGE_M]
    return (min(PANEL_M, height / 2), *levels, height)


def opening_sweep(box: CarrierBox, spacing_m: float = 0.05) -> np.ndarray | None:
    """Where the carrier's door or drawer may pass while it opens, N x 3 world points [m], or None.

    A leaf sweeps a quarter disc before the front, as wide as itself, from its hinge. Which corner a
    single door hangs on cannot be told from a cloud of it closed, so it sweeps both quarter discs
    (radius: its width, from either front corner); a double door's two leaves, each half the width,
    hang on the two corners, one quarter disc of half the width each. A drawer sweeps the box
    before the front as deep as it travels. Points lie on the floor, at mid-height and at the top,
    where the base and the folded arm would meet them.
    """
    if not box.opening:
        return None
    depth, width, height = box.size_m
    step = max(float(spacing_m), 0.005)
    leaf = width / box.leaves if box.leaves else 0.0
    reach = leaf if box.leaves else box.drawer_travel_m
    if reach <= 0.0:
        return None
    ahead = np.arange(step / 2, reach, step)
    aside = np.arange(-width / 2 + step / 2, width / 2, step)
    a, b = np.meshgrid(ahead, aside, indexing="ij")
    a, b = a.ravel(), b.ravel()
    if box.leaves:
        near_hinge = np.minimum(np.hypot(a, b + width / 2), np.hypot(a, b - width / 2))
        keep = near_hinge <= leaf
        a, b = a[keep], b[keep]
    levels = (0.0, height / 2, height)
    local = np.concatenate([np.stack([depth / 2 + a, b, np.full_like(a, z)], axis=1) for z in levels])
    return box.to_world(local)


# The front corners a single door may hang on, in the box's frame: its +y and its -y corner.
HINGES = (1.0, -1.0)
# A drawn leaf counts as seen with this many captured points within DOOR_NEAR_M of it [m]: the
# capture many_carriers' robot took of its opened fridge door had some 24,000 points of the fridge,
# most of them on the leaf.
DOOR_SEEN_MIN = 200
DOOR_NEAR_M = 0.03
# The strip of a drawn leaf by its hinge that is no evidence of it [m] (the carcass stands there).
HINGE_STRIP_M = 0.1


def opened_front(
    box: CarrierBox, position: float, spacing_m: float = 0.02, hinges: tuple[float, ...] = HINGES
) -> np.ndarray:
    """Where the carrier's door or drawer stands when opened to ``position`` (a door's angle
    [rad], a drawer's travel [m]), N x 3 world points [m] on it; empty when nothing opens it.

    A single door is drawn hung on the front corners of ``hinges`` (+1: the box's +y corner,
    -1: its -y corner), by default on either (which one cannot be told from the closed cloud;
    :func:`door_hinge` tells it from a capture of the opened door), each swung outward by the
    angle: the robot keeps off both. A double door's leaves, each half the width, hang one on
    each corner, both drawn at the angle (the world's joint state is the less open leaf's). A
    drawer is its face and its two sides.
    """
    depth, width, height = box.size_m
    front = depth / 2
    step = max(float(spacing_m), 0.005)
    heights = np.arange(0.0, height + 1e-9, step)
    if box.leaves:
        along = np.arange(0.0, width / box.leaves + 1e-9, step)
        panels = []
        for side in hinges if box.leaves == 1 else HINGES:
            # Hinged at the corner on ``side``; closed, the leaf runs from it across the front.
            hinge = np.array([front, side * width / 2])
            closed = np.array([0.0, -side])
            turn = -side * float(position)
            cos, sin = math.cos(turn), math.sin(turn)
            direction = np.array([cos * closed[0] + sin * closed[1], -sin * closed[0] + cos * closed[1]])
            if direction[0] < 0:  # the door swings outward, away from the carcass
                direction = np.array([-direction[0], direction[1]])
            xy = hinge + along[:, None] * direction
            a, z = np.meshgrid(np.arange(len(xy)), heights, indexing="ij")
            panels.append(np.column_stack([xy[a.ravel()], z.ravel()]))
        return box.to_world(np.concatenate(panels))
    if box.opening == "drawer":
        travel = max(float(position), 0.0)
        aside = np.arange(-width / 2, width / 2 + 1e-9, step)
        a, z = np.meshgrid(aside, heights, indexing="ij")
        face = np.column_stack([np.full(a.size, front + travel), a.ravel(), z.ravel()])
        # And its sides, as high as its face (the closed cloud shows no other height), from the
        # carcass out: they hide the drawer's floor from a camera beside it, which must look in
        # from above.
        out = np.arange(front, front + travel + 1e-9, step)
        o, z = np.meshgrid(out, heights, indexing="ij")
        sides = [
            np.column_stack([o.ravel(), np.full(o.size, side * width / 2), z.ravel()]) for side in (1, -1)
        ]
        return box.to_world(np.concatenate([face, *sides]))
    return np.zeros((0, 3))


def _entry(model: str, models: Mapping[str, CarrierModel] | None) -> CarrierModel | None:
    if models is None:
        from godhs_bt.catalogue import MODELS

        models = MODELS
    return models.get(model)


__all__ = [
    "CarrierBoxError",
    "board_levels",
    "door_hinge",
    "estimate_box",
    "min_area_rectangle",
    "opened_front",
    "opening_sweep",
]


def in_front_panel(points: np.ndarray, box: CarrierBox, margin_m: float = 0.01) -> np.ndarray:
    """Which points lie on the carrier's front panel: within its thickness of the front, or
    beyond it (a handle), across its width (bool per point)."""
    cos, sin = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    dx, dy = points[:, 0] - box.center_xy[0], points[:, 1] - box.center_xy[1]
    ahead, aside = dx * cos + dy * sin, -dx * sin + dy * cos
    front = box.size_m[0] / 2
    return np.asarray(
        (ahead >= front - box.panel_m - margin_m) & (np.abs(aside) <= box.size_m[1] / 2 + margin_m)
    )


def opened_points(
    points: np.ndarray, box: CarrierBox, position: float, hinges: tuple[float, ...] = HINGES
) -> np.ndarray:
    """A cloud captured with the carrier shut, as it stands opened to ``position``: the front
    panel's points (the door or the drawer's face, a handle on it) left out, the door or drawer
    where it stands now (:func:`opened_front`, a single door on ``hinges``) put in."""
    front = opened_front(box, position, hinges=hinges)
    return np.concatenate([points[~in_front_panel(points, box)], front])


def door_hinge(
    box: CarrierBox, position: float, seen: np.ndarray, near_m: float = DOOR_NEAR_M
) -> tuple[float, ...]:
    """Which front corner a single door opened to ``position`` hangs on, from ``seen`` (N x 3
    world points of a capture taken with it open): the corner whose leaf, drawn there, has
    :data:`DOOR_SEEN_MIN` of the points within ``near_m`` of it where the other has none of
    that many; both corners (:data:`HINGES`) when the capture cannot tell (it missed both, or
    sees something at both). A door drawn on the corner it does not hang on walls off half the
    front: many_carriers' fridge, opened to 1.33 rad and planned with both leaves, had 6.6% of its
    inside seen from the views in reach, 33% with its own leaf only (100% once the map's cells of
    its closed front stopped hiding it too:
    :func:`~godhs_bt.planning.occluders.sight_columns`)."""
    seen = np.asarray(seen, dtype=float).reshape(-1, 3)
    # The floor under a leaf's lower edge is no sign of it.
    seen = seen[seen[:, 2] > DOOR_NEAR_M * 2]
    if box.leaves != 1 or not len(seen):
        return HINGES
    from scipy.spatial import cKDTree

    tree = cKDTree(seen)
    depth, width, _ = box.size_m
    support = []
    for side in HINGES:
        leaf = opened_front(box, position, hinges=(side,))
        hinge = box.to_world(np.array([[depth / 2, side * width / 2, 0.0]]))[0]
        leaf = leaf[np.hypot(*(leaf[:, :2] - hinge[:2]).T) > HINGE_STRIP_M]
        support.append(int(np.count_nonzero(tree.query(leaf, distance_upper_bound=near_m)[0] <= near_m)))
    found = [side for side, count in zip(HINGES, support, strict=True) if count >= DOOR_SEEN_MIN]
    return tuple(found) if len(found) == 1 else HINGES
