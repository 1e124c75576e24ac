"""What keeps the base off the floor round a carrier: the words of a CH stage that found no pose.

A candidate CH pose is refused when a point of the base's rectangle, or of the folded arm past
its rear, is off the free floor (:func:`~godhs_bt.planning.chassis_candidates.floor_test`). A
planner that finds none free, or none free near enough, says on which sides of the carrier the
poses that would do stand and what takes their floor there (:func:`no_pose_reason`): another
carrier, by its name where the free space knows it
(:attr:`~godhs_bt.planning.chassis.FreeSpace.occupants`); a wall, by the line where the home's
floor ends before it ("the wall at y = 0.05": the face of a 0.1 m wall round a room from
y = 0); occupied floor that nothing names, by where it lies; the carrier itself and its door's
sweep; the carrier at the folded arm's height; or a place no route from the robot ends at. A
user reads from it what to move, or that the robot cannot serve the carrier where it stands (a
nightstand between two beds 0.55 m apart, where the base is 0.665 m wide).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.planning.chassis import ArmReach, ChassisOptions, CHPose, FreeSpace, in_polygon
from godhs_bt.planning.chassis_candidates import FloorTest, floor_test, reach_matrix
from godhs_bt.planning.features import FootprintGrid
from godhs_bt.planning.viewpoints import EEPose
from godhs_bt.robots.config import RobotConfig

if TYPE_CHECKING:
    from godhs_bt.catalogue import CarrierBox

# How far outside an occupant's outline, or the carrier's footprint, a blocked point is still
# theirs [m]: a floor map marks every cell a footprint touches, up to a cell past its outline.
OUTLINE_TOLERANCE_M = 0.08
# A run of cells that are no floor at most this deep behind the floor's edge is a wall [m]
# (0.1 m thick between rooms, a little more round the outside); furniture is deeper.
WALL_DEPTH_M = 0.3
# How far from a blocked point the floor's edge is looked for [m].
EDGE_SEARCH_M = 1.5
# The cells blocked points are named by, one name a cell [m].
NAMING_CELL_M = 0.05
# The sides of a carrier in its own frame (+x its front), by the heading of a pose there.
SIDES = ("before its front", "at its left", "at its back", "at its right")
# Without the carrier's box, the sides in the world's axes, by the same headings.
WORLD_SIDES = ("on its +x side", "on its +y side", "on its -x side", "on its -y side")
SIDE_ORDER = SIDES + WORLD_SIDES
# What unnamed floor behind no wall is called, before its extent is added.
OCCUPIED = "occupied floor"
# What floor off the map, with the map's floor out of reach, is called.
BEYOND = "floor beyond the map"


def no_pose_reason(
    ee_poses: Sequence[EEPose],
    carrier: FootprintGrid,
    free: FreeSpace,
    config: RobotConfig,
    reach: ArmReach,
    options: ChassisOptions,
    carrier_points: np.ndarray | None = None,
    name: str = "the carrier",
    box: CarrierBox | None = None,
) -> str:
    """Why no free CH candidate round the carrier reaches any of ``ee_poses`` by the fast reach
    test, in words; empty when one does.

    The candidates that would reach one, free or not, tell where the base must stand; when
    none of them is free, what takes their floor, side by side (:func:`blocked_by`); when free
    ones stand elsewhere, how far they are. With no ``ee_poses``, why no candidate at all is
    free. The arguments are :func:`~godhs_bt.planning.chassis_candidates.free_ch_candidates`'
    and the carrier's name and box (its sides named by its front; without it, by the world's
    axes).
    """
    test = floor_test(carrier, free, config, options, reach.overhang, carrier_points)
    if not test.poses:
        return f"no candidate chassis pose stands round {name}"
    is_free = test.free
    if ee_poses:
        reaches, distances = reach_matrix(ee_poses, test.poses, reach, options)
        wanted, nearest = reaches.any(axis=1), distances.min(axis=1)
    else:
        wanted, nearest = np.ones(len(test.poses), dtype=bool), np.zeros(len(test.poses))
    if (wanted & is_free).any():
        return ""
    low, high = reach.min_reach_m, options.reach_scale * reach.max_reach_m
    if not wanted.any():
        return (
            f"no chassis pose round {name}, free or not, has the arm within reach: the nearest "
            f"needs the wrist {float(nearest.min()):.2f} m from the shoulder, the arm reaches "
            f"{low:.2f}..{high:.2f} m"
        )
    heights = reach.overhang.z_m if reach.overhang is not None else None
    rows = [int(row) for row in np.flatnonzero(wanted)]
    blocked = blockers_text(blocked_by(test, rows, free, carrier, name, box, heights))
    length, width = config.base.footprint_m
    base = f"the base ({length:g} x {width:g} m, {options.margin_m:g} m to spare round it)"
    if not is_free.any():
        where = " where the arm would reach the feature" if ee_poses else ""
        return f"{base} has no room round {name}{where}: {blocked}"
    free_rows = np.flatnonzero(is_free)
    sides = sorted(
        {side_of(test.poses[r], box, float(test.turn_rad[r])) for r in free_rows}, key=SIDE_ORDER.index
    )
    return (
        f"the {len(free_rows)} free chassis poses round {name} ({_joined(sides)}) are out of the arm's "
        f"reach: the nearest needs the wrist {float(nearest[free_rows].min()):.2f} m from the shoulder, "
        f"the arm reaches {low:.2f}..{high:.2f} m; {base} has no room where it would reach: {blocked}"
    )


def side_of(pose: CHPose, box: CarrierBox | None, turn_rad: float = 0.0) -> str:
    """The side of the carrier a CH pose stands at: its heading, less ``turn_rad`` (a candidate
    turned where it was not free), points away from the carrier (the arm, at the base's rear,
    towards it), so that heading in the carrier's frame tells."""
    heading = pose.theta - turn_rad - (box.yaw_rad if box is not None else 0.0)
    quarter = round(math.atan2(math.sin(heading), math.cos(heading)) / (math.pi / 2)) % 4
    return (SIDES if box is not None else WORLD_SIDES)[quarter]


def blocked_by(
    test: FloorTest,
    rows: Sequence[int],
    free: FreeSpace,
    carrier_grid: FootprintGrid,
    carrier: str,
    box: CarrierBox | None = None,
    arm_height_m: tuple[float, float] | None = None,
) -> dict[str, Counter[str]]:
    """For the candidates ``rows`` of ``test``: side of the carrier -> what blocks them there,
    each with the number of candidates it blocks.

    ``carrier_grid``: the carrier's footprint; ``carrier``: its name; ``arm_height_m``: the
    folded arm's heights (bottom, top) [m], named where the carrier stands in its way.
    """
    rows = [int(row) for row in rows]
    chunks = [
        np.concatenate([test.base_points[row][test.base_off[row]], test.arm_points[row][test.arm_off[row]]])
        for row in rows
    ]
    points = np.concatenate(chunks) if chunks else np.zeros((0, 2))
    ends = np.cumsum([len(chunk) for chunk in chunks]).tolist()
    # The floor map's cells round the carrier are its own: they touch its footprint.
    mine = _near(carrier_grid, points, OUTLINE_TOLERANCE_M)
    # Each point's name as an index into ``names``; -1 for the carrier's own.
    label = np.full(len(points), -1)
    names: list[str] = []
    if (~mine).any():
        # One name a cell: the base's blocked points are hundreds a candidate, their names few.
        cells = np.floor(points[~mine] / NAMING_CELL_M).astype(np.int64)
        cells -= cells.min(axis=0)
        keys = cells[:, 0] * (cells[:, 1].max() + 1) + cells[:, 1]
        _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
        cell_names = point_names(points[~mine][first], free, carrier_grid)
        names = sorted(set(cell_names))
        of_cell = [names.index(name) for name in cell_names]
        label[~mine] = np.asarray(of_cell)[inverse.ravel()]
    occupied_label = names.index(OCCUPIED) if OCCUPIED in names else -2
    own = f"{carrier} itself" + (
        f" and the sweep of its {box.opening}" if box is not None and box.opening else ""
    )
    sides: dict[str, Counter[str]] = {}
    occupied: dict[str, list[np.ndarray]] = {}
    for k, row in enumerate(rows):
        side = side_of(test.poses[row], box, float(test.turn_rad[row]))
        span = slice(ends[k - 1] if k else 0, ends[k])
        found = {names[index] for index in np.unique(label[span]) if index >= 0}
        if OCCUPIED in found:
            occupied.setdefault(side, []).append(points[span][label[span] == occupied_label])
        if test.arm_on_carrier[row].any():
            heights = f" ({arm_height_m[0]:.2f}..{arm_height_m[1]:.2f} m up)" if arm_height_m else ""
            found.add(f"{carrier} at the folded arm's height{heights}")
        if test.unreachable[row]:
            found.add("no route from where the robot stands")
        # The nearest ring's base reaches the floor map's cells round the carrier, which its
        # footprint rounds off: news only where nothing else is in the way (a door's sweep).
        if not found and (test.base_on_carrier[row].any() or mine[span].any()):
            found.add(own)
        sides.setdefault(side, Counter()).update(found)
    for side, parts in occupied.items():
        where = np.concatenate(parts)
        (x0, y0), (x1, y1) = where.min(axis=0), where.max(axis=0)
        sides[side][f"{OCCUPIED} at x {x0:.2f}..{x1:.2f}, y {y0:.2f}..{y1:.2f}"] = sides[side].pop(OCCUPIED)
    return {side: _merged_walls(counts) for side, counts in sides.items()}


def blockers_text(sides: dict[str, Counter[str]], limit: int = 3) -> str:
    """:func:`blocked_by`'s sides in words, at most ``limit`` names a side, most blocking first:
    "before its front the floor is taken by fridge_1 and the wall at y = 0.05; at its left by
    ..."."""
    parts = []
    for index, side in enumerate(sorted(sides, key=SIDE_ORDER.index)):
        names = [name for name, _ in sides[side].most_common(limit)]
        parts.append(f"{side} {'the floor is taken by ' if index == 0 else 'by '}{_joined(names)}")
    return "; ".join(parts)


def point_names(points: np.ndarray, free: FreeSpace, carrier: FootprintGrid | None = None) -> list[str]:
    """What takes the floor at each of ``points`` (N x 2, each off the free floor): an occupant
    by name, else the wall behind whose edge it lies, else :data:`OCCUPIED`.

    The edge is that of the home's floor, the free floor and what the occupants and the carrier
    (its footprint ``carrier``) stand on, looked for along the axes: behind a nightstand against
    a wall, the floor before the nightstand is not the wall's edge.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    names = [""] * len(points)
    for name, outline in free.occupants.items():
        near = in_polygon(outline, points) | (_to_outline(outline, points) <= OUTLINE_TOLERANCE_M)
        for hit in np.flatnonzero(near):
            names[hit] = names[hit] or name
    unnamed = [i for i, name in enumerate(names) if not name]
    if not unnamed:
        return names
    if free.grid is None:
        assert free.polygon is not None
        for index in unnamed:
            names[index] = _polygon_edge_name(free.polygon, points[index])
        return names
    floor = _home_floor(free.grid, free, carrier, points[unnamed])
    for index, name in zip(unnamed, _edge_names(points[unnamed], free.grid, floor), strict=True):
        names[index] = name
    return names


def _joined(names: Sequence[str]) -> str:
    if len(names) <= 1:
        return "".join(names)
    return ", ".join(names[:-1]) + " and " + names[-1]


def _near(grid: FootprintGrid, points: np.ndarray, tolerance_m: float) -> np.ndarray:
    """Which points lie on the grid's cells or within ``tolerance_m`` of one, along the axes and
    the diagonals."""
    near = grid.covers(points) if len(points) else np.zeros(0, dtype=bool)
    for dx in (-tolerance_m, 0.0, tolerance_m):
        for dy in (-tolerance_m, 0.0, tolerance_m):
            if len(points) and (dx or dy):
                near |= grid.covers(points + np.array([dx, dy]))
    return near


def _to_outline(outline: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The distance of each point to the outline's edges [m]."""
    start, end = outline, np.roll(outline, -1, axis=0)
    edge = end - start
    length2 = np.maximum((edge**2).sum(axis=1), 1e-12)
    t = np.clip(((points[:, None] - start[None]) * edge[None]).sum(axis=-1) / length2, 0.0, 1.0)
    nearest = start[None] + t[..., None] * edge[None]
    return np.asarray(np.linalg.norm(points[:, None] - nearest, axis=-1).min(axis=1))


def _home_floor(
    grid: FootprintGrid, free: FreeSpace, carrier: FootprintGrid | None, points: np.ndarray
) -> np.ndarray:
    """The cells of ``grid`` (the free floor's) that are the home's floor: free, or under an
    occupant or the carrier (the cell's centre in its outline or footprint), within
    :data:`EDGE_SEARCH_M` of ``points``."""
    floor = np.array(grid.cells, dtype=bool)
    r, origin = grid.resolution_m, np.asarray(grid.origin_xy)
    low = np.maximum(np.floor((points.min(axis=0) - EDGE_SEARCH_M - origin) / r).astype(int), 0)
    high = np.minimum(np.ceil((points.max(axis=0) + EDGE_SEARCH_M - origin) / r).astype(int), floor.shape)
    if np.any(high <= low):
        return floor
    i, j = (
        part.ravel()
        for part in np.meshgrid(np.arange(low[0], high[0]), np.arange(low[1], high[1]), indexing="ij")
    )
    centres = origin + (np.stack([i, j], axis=1) + 0.5) * r
    under = carrier.covers(centres) if carrier is not None else np.zeros(len(centres), dtype=bool)
    for outline in free.occupants.values():
        under |= in_polygon(outline, centres)
    floor[i[under], j[under]] = True
    return floor


def _edge_names(points: np.ndarray, grid: FootprintGrid, floor: np.ndarray) -> list[str]:
    """For each of ``points``: the wall behind whose edge of the home's ``floor`` (bool cells of
    ``grid``) it lies, found along the axes; :data:`OCCUPIED` behind an edge with a run of cells
    that are no floor deeper than a wall; :data:`BEYOND` off the map with no edge in reach."""
    r, origin = grid.resolution_m, np.asarray(grid.origin_xy)
    cells = np.floor((points - origin) / r).astype(int)
    steps = np.arange(1, int(EDGE_SEARCH_M / r) + 1)

    def on_floor(ij: np.ndarray) -> np.ndarray:
        """1 for floor, 0 for a cell that is none, -1 beyond the grid (ij: ... x 2)."""
        inside = (
            (ij[..., 0] >= 0)
            & (ij[..., 0] < floor.shape[0])
            & (ij[..., 1] >= 0)
            & (ij[..., 1] < floor.shape[1])
        )
        out = np.full(ij.shape[:-1], -1, dtype=int)
        out[inside] = floor[ij[..., 0][inside], ij[..., 1][inside]]
        return out

    best_step = np.full(len(points), len(steps) + 1)
    best_dir = np.zeros((len(points), 2), dtype=int)
    for direction in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        unit = np.array(direction)
        found = on_floor(cells[:, None] + steps[None, :, None] * unit) == 1
        first = np.where(found.any(axis=1), steps[np.argmax(found, axis=1)], len(steps) + 1)
        better = first < best_step
        best_step[better], best_dir[better] = first[better], unit
    names: list[str] = []
    # The cells that are no floor run from the edge back past the point to floor again or the
    # map's border: counted in the map, not to the point, which may lie off it (a base beyond
    # an outer wall; a floor map reaches a wall's thickness past them).
    depths = np.arange(0, int(2 * EDGE_SEARCH_M / r) + len(steps))
    for index, (step, unit) in enumerate(zip(best_step, best_dir, strict=True)):
        if step > len(steps):
            names.append(BEYOND if on_floor(cells[index]) == -1 else OCCUPIED)
            continue
        run = on_floor(cells[index] + (step - 1 - depths)[:, None] * unit)
        depth = int(np.argmax(run != 0)) if (run != 0).any() else len(run)
        axis = 0 if unit[0] else 1
        edge = cells[index][axis] + unit[axis] * step + (1 if unit[axis] < 0 else 0)
        face = origin[axis] + edge * r
        names.append(f"the wall at {'xy'[axis]} = {face:.2f}" if depth * r <= WALL_DEPTH_M else OCCUPIED)
    return names


def _polygon_edge_name(polygon: np.ndarray, point: np.ndarray) -> str:
    """The floor polygon's edge nearest ``point``: a wall along an axis by its line."""
    start, end = polygon, np.roll(polygon, -1, axis=0)
    distances = [
        float(_to_outline(np.array([a, b]), point[None])[0]) for a, b in zip(start, end, strict=True)
    ]
    a, b = start[int(np.argmin(distances))], end[int(np.argmin(distances))]
    if abs(a[0] - b[0]) < 1e-6:
        return f"the wall at x = {a[0]:.2f}"
    if abs(a[1] - b[1]) < 1e-6:
        return f"the wall at y = {a[1]:.2f}"
    return f"the wall from ({a[0]:.2f}, {a[1]:.2f}) to ({b[0]:.2f}, {b[1]:.2f})"


def _merged_walls(counts: Counter[str]) -> Counter[str]:
    """Walls named by lines a cell or two apart are one wall (the base's points fall on either
    side of a cell's edge): each counted under the line named most."""
    walls = [name for name, _ in counts.most_common() if name.startswith("the wall at ")]
    merged: Counter[str] = Counter({name: n for name, n in counts.items() if name not in walls})
    kept: list[tuple[str, float, str]] = []
    for name in walls:
        axis, value = name[len("the wall at ")], float(name.rsplit("=", 1)[1])
        same = next((k for k in kept if k[0] == axis and abs(k[1] - value) <= 0.1), None)
        if same is None:
            kept.append((axis, value, name))
        target = same[2] if same is not None else name
        merged[target] = max(merged[target], counts[name])
    return merged


__all__ = [
    "BEYOND",
    "OCCUPIED",
    "OUTLINE_TOLERANCE_M",
    "SIDES",
    "WORLD_SIDES",
    "blocked_by",
    "blockers_text",
    "no_pose_reason",
    "point_names",
    "side_of",
]
