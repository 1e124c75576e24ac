"""Routes for a rectangular omnidirectional base through tight places: a lattice over (x, y, heading).

A base that holds one heading is planned for exactly on a grid dilated by its rectangle at that
heading (its configuration space). Where the base must turn on the way and no place on it is
wide enough to turn in place with the whole half-diagonal clear (a kitchen between a counter and
a fridge, a bedroom between a bed and a wardrobe), one heading at a time is not enough: the base
has to turn a little, move a little, and turn again, as a driver does in a tight car park. This
module searches that space.

The lattice's layers are headings: every ``360 / headings`` degrees, plus any heading asked for
(the start's and the goal's, which need not be on the lattice). A layer's blocked cells are given
by the caller (for DARKO: the base's rectangle and the folded arm's overhang dilated at that
heading, with a margin). Nodes are the free cells of every layer; a translation moves to an
8-neighbour in the same layer (a diagonal only when both cells beside it are free, so that no
corner is cut), a rotation moves to the next heading in the same cell. Between two headings
22.5 degrees apart the rectangle's corners bulge past the union of the two rectangles by
r (1 - cos 11.25 deg), 1 cm for DARKO's 0.5 m half-diagonal, which the caller's margin covers;
a caller that plans without a margin (the last resort in a tight kitchen) gives the cells where a
turn may start or end apart (``turn_blocked``), with one: a corner that touches an open door's
leaf while the base turns on the spot stops the base there.
A rotation costs its angle times the half-diagonal (the way a corner travels), so that the
route turns only where turning buys a shorter way.

The shortest path is found with Dijkstra's algorithm on the lattice's graph
(:func:`scipy.sparse.csgraph.dijkstra`), and is then shortened into motions: straight segments
at one heading wherever the straight line stays on free cells of that layer, and one turn in
place for every run of rotations.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .paths import GoalBlockedError, NoPathError, StartBlockedError

# The lattice's headings in a full turn: every 22.5 degrees (see the module docstring).
HEADINGS = 16
# Two headings closer than this are one layer [rad].
SAME_HEADING_RAD = 1e-6
# How far a start without room for the base may move to a cell with room [m]: as far as the grid
# planners' start tolerance (godhs_bt.mapping.paths).
START_TOLERANCE_M = 0.6
# How far from a goal without room on the map a route may end, stepping in straight [m]: three
# cells, the map's rounding of a carrier's face and the margin.
GOAL_TOLERANCE_M = 0.15

Pose = tuple[float, float, float]


@dataclass(frozen=True)
class LatticeRoute:
    """A route on the lattice.

    Attributes:
        poses: (x [m], y [m], heading [rad]) from the start to the goal, both included; between
            two poses the base either moves straight at one heading or turns in place.
        length_m: the length of the translations [m].
        turn_rad: the sum of the turns [rad].
    """

    poses: tuple[Pose, ...]
    length_m: float
    turn_rad: float


class LatticePlanner:
    """Shortest routes over (x, y, heading) on a grid (see the module docstring).

    Args:
        blocked: a function of a heading [rad] to the grid's cells where the base's centre may
            not be at that heading (bool, indexed [i, j], the same shape for every heading).
        origin_m: the (x, y) of cell (0, 0)'s corner [m].
        resolution_m: the cells' size [m].
        half_diagonal_m: the base's half-diagonal, the cost of a rotation per radian [m].
        headings: the lattice's headings in a full turn.
        turn_blocked: like ``blocked``, the cells where the base may not turn from or to that
            heading (None: those of ``blocked``).
    """

    def __init__(
        self,
        blocked: Callable[[float], np.ndarray],
        origin_m: Sequence[float],
        resolution_m: float,
        half_diagonal_m: float,
        headings: int = HEADINGS,
        turn_blocked: Callable[[float], np.ndarray] | None = None,
    ) -> None:
        self._blocked = blocked
        self._turn_blocked = turn_blocked
        self._turn_free: dict[float, np.ndarray] = {}
        self.origin_m = (float(origin_m[0]), float(origin_m[1]))
        self.resolution_m = float(resolution_m)
        self.half_diagonal_m = float(half_diagonal_m)
        self.headings = int(headings)
        self._free: dict[float, np.ndarray] = {}

    def free(self, heading_rad: float) -> np.ndarray:
        """The cells where the base's centre may be at ``heading_rad`` (bool [i, j]), computed once."""
        key = _heading_key(heading_rad)
        if key not in self._free:
            self._free[key] = ~np.asarray(self._blocked(key), dtype=bool)
        return self._free[key]

    def turn_free(self, heading_rad: float) -> np.ndarray:
        """The cells where the base may turn from or to ``heading_rad`` (bool [i, j]), computed once."""
        if self._turn_blocked is None:
            return self.free(heading_rad)
        key = _heading_key(heading_rad)
        if key not in self._turn_free:
            self._turn_free[key] = self.free(key) & ~np.asarray(self._turn_blocked(key), dtype=bool)
        return self._turn_free[key]

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """The cell (i, j) of the point (x, y) [m]."""
        r = self.resolution_m
        return math.floor((x - self.origin_m[0]) / r), math.floor((y - self.origin_m[1]) / r)

    def centre(self, i: int, j: int) -> tuple[float, float]:
        """The (x, y) of the centre of cell (i, j) [m]."""
        r = self.resolution_m
        return self.origin_m[0] + (i + 0.5) * r, self.origin_m[1] + (j + 0.5) * r

    def is_free(self, pose: Sequence[float]) -> bool:
        """Whether the base may stand at ``pose`` (x, y, heading)."""
        free = self.free(float(pose[2]))
        i, j = self.cell(float(pose[0]), float(pose[1]))
        return 0 <= i < free.shape[0] and 0 <= j < free.shape[1] and bool(free[i, j])

    def plan(
        self,
        start: Sequence[float],
        goal: Sequence[float],
        window_m: float | None = 2.0,
        start_tolerance_m: float = START_TOLERANCE_M,
        goal_tolerance_m: float = GOAL_TOLERANCE_M,
    ) -> LatticeRoute:
        """The shortest route from ``start`` to ``goal``, both (x [m], y [m], heading [rad]).

        Args:
            start, goal: the poses.
            window_m: the search keeps to the box round start and goal grown by this, so that a
                route in one room does not search the whole home (and searches it all when the
                way leaves the box) [m]; None: the whole grid.
            start_tolerance_m: how far a start without room may move, straight, to a cell with
                room at its heading [m].
            goal_tolerance_m: how far from a goal without room the route may end, with a
                straight step in to the goal [m].

        Raises:
            StartBlockedError: the start has no room and no cell with room lies within the tolerance.
            GoalBlockedError: the goal has no room and no cell with room lies within the tolerance.
            NoPathError: nothing on the lattice connects them.
        """
        syaw, gyaw = float(start[2]), float(goal[2])
        # The map's cells are coarser than a CH pose's 5 cm from its carrier: a goal without room
        # is entered with a straight last step from the nearest cell with room. A base that
        # stopped against something stands where the map has no room for it: it leaves in a
        # straight line to the nearest cell that has, at its heading.
        gx, gy = self._with_room(goal, goal_tolerance_m, "goal", GoalBlockedError)
        sx, sy = self._with_room(start, start_tolerance_m, "start", StartBlockedError)
        tail = [] if (gx, gy) == (goal[0], goal[1]) else [(float(goal[0]), float(goal[1]), gyaw)]
        lead = [] if (sx, sy) == (start[0], start[1]) else [(float(start[0]), float(start[1]), syaw)]
        layers = self._layers(syaw, gyaw)
        shape = self.free(layers[0]).shape
        if not self._joined(layers, (sx, sy), (gx, gy)):
            # Every lattice move keeps to cells free at some heading: no search can join them.
            raise NoPathError(
                f"no way on the lattice leads from ({sx:.2f}, {sy:.2f}) to ({gx:.2f}, {gy:.2f}): "
                "they lie in parts of the map that no heading of the base connects"
            )
        lo, hi = _window(shape, [self.cell(sx, sy), self.cell(gx, gy)], window_m, self.resolution_m)
        free = np.stack([self.free(h)[lo[0] : hi[0], lo[1] : hi[1]] for h in layers])
        turn = (
            free
            if self._turn_blocked is None
            else np.stack([self.turn_free(h)[lo[0] : hi[0], lo[1] : hi[1]] for h in layers])
        )
        route = self._search(free, turn, layers, lo, (sx, sy, syaw), (gx, gy, gyaw))
        if route is None and window_m is not None and (lo, hi) != ((0, 0), shape):
            # The way round may leave the window: the whole grid.
            return self.plan(start, goal, None, start_tolerance_m, goal_tolerance_m)
        if route is None:
            raise NoPathError(
                f"no way on the lattice leads from ({sx:.2f}, {sy:.2f}) at {math.degrees(syaw):.0f} "
                f"deg to ({gx:.2f}, {gy:.2f}) at {math.degrees(gyaw):.0f} deg, turning and moving a "
                "cell at a time"
            )
        if not (lead or tail):
            return route
        poses = (*lead, *route.poses, *tail)
        length = sum(math.dist(a[:2], b[:2]) for a, b in itertools.pairwise(poses))
        return LatticeRoute(poses, length, route.turn_rad)

    def reach_from(
        self, start: Sequence[float], start_tolerance_m: float = START_TOLERANCE_M,
        goal_tolerance_m: float = GOAL_TOLERANCE_M,
    ) -> np.ndarray:  # fmt: skip
        """The cells a route from ``start`` (x, y, heading) may end in (bool [i, j]): those of the
        part of the map the cells free at some heading join to the start's (the start moved as
        :meth:`plan` moves it), and those within ``goal_tolerance_m`` of it, where a route ends
        with its straight step in. Every other cell is out of reach whatever the heading.

        Raises:
            StartBlockedError: as :meth:`plan`.
        """
        from scipy import ndimage

        sx, sy = self._with_room(start, start_tolerance_m, "start", StartBlockedError)
        parts = self._parts(self._layers(float(start[2])))
        i, j = self.cell(sx, sy)
        part = parts == parts[i, j]
        grow = round(goal_tolerance_m / self.resolution_m)
        return ndimage.binary_dilation(part, iterations=grow) if grow else part

    def _layers(self, *yaws: float) -> list[float]:
        """The lattice's headings and ``yaws``, those closer than a layer's width merged."""
        headings = {_heading_key(k * math.tau / self.headings) for k in range(self.headings)}
        return _merged(sorted(headings | {_heading_key(yaw) for yaw in yaws}))

    def _parts(self, layers: list[float]) -> np.ndarray:
        """The connected parts (labels, 0 for none) of the cells free at any of ``layers``."""
        from scipy import ndimage

        anywhere = np.zeros(self.free(layers[0]).shape, dtype=bool)
        for heading in layers:
            anywhere |= self.free(heading)
        parts, _ = ndimage.label(anywhere, structure=np.ones((3, 3), dtype=bool))
        return np.asarray(parts)

    def _joined(self, layers: list[float], a: tuple[float, float], b: tuple[float, float]) -> bool:
        """Whether ``a`` and ``b`` [m] lie in one connected part of the cells free at any heading."""
        parts = self._parts(layers)
        (ai, aj), (bi, bj) = self.cell(*a), self.cell(*b)
        return bool(parts[ai, aj]) and parts[ai, aj] == parts[bi, bj]

    def _with_room(
        self, pose: Sequence[float], within_m: float, what: str, error: type[Exception]
    ) -> tuple[float, float]:
        """``pose``'s (x, y) when the base has room there, else the nearest cell's with room."""
        x, y, yaw = (float(v) for v in pose)
        if self.is_free(pose):
            return x, y
        moved = self._nearest_free(pose, within_m)
        if moved is None:
            raise error(
                f"the {what} ({x:.2f}, {y:.2f}) at {math.degrees(yaw):.0f} deg has no room for the base "
                f"on the map, nor has any place within {within_m:g} m at that heading"
            )
        return moved

    def _nearest_free(self, pose: Sequence[float], within_m: float) -> tuple[float, float] | None:
        """The centre of the free cell nearest ``pose`` at its heading, None beyond ``within_m`` [m]."""
        free = self.free(float(pose[2]))
        cells = np.argwhere(free)
        if not len(cells):
            return None
        r = self.resolution_m
        centres = np.asarray(self.origin_m) + (cells + 0.5) * r
        distance = np.hypot(centres[:, 0] - float(pose[0]), centres[:, 1] - float(pose[1]))
        best = int(np.argmin(distance))
        if distance[best] > within_m:
            return None
        return float(centres[best, 0]), float(centres[best, 1])

    def _search(
        self,
        free: np.ndarray,
        turn: np.ndarray,
        layers: list[float],
        lo: tuple[int, int],
        start: Pose,
        goal: Pose,
    ) -> LatticeRoute | None:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        n_layers, _nx, _ny = free.shape
        # Nodes are the free cells alone, numbered in the order of the cells (so that Dijkstra
        # breaks ties as it would over every cell), with 32-bit indices: a whole home's lattice
        # has millions of cells, and the graph's arrays, not the search, set a worker's peak memory.
        count = int(free.sum())
        ids = np.full(free.shape, -1, dtype=np.int32)
        ids[free] = np.arange(count, dtype=np.int32)
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        weights: list[np.ndarray] = []

        def link(a: np.ndarray, b: np.ndarray, both: np.ndarray, cost: float) -> None:
            rows.append(a[both])
            cols.append(b[both])
            weights.append(np.full(int(both.sum()), cost))

        r = self.resolution_m
        # Translations within each layer: right, up, and the two diagonals (guarded against
        # cutting a corner).
        link(ids[:, :-1, :], ids[:, 1:, :], free[:, :-1, :] & free[:, 1:, :], r)
        link(ids[:, :, :-1], ids[:, :, 1:], free[:, :, :-1] & free[:, :, 1:], r)
        corner = free[:, :-1, :-1] & free[:, 1:, 1:] & free[:, 1:, :-1] & free[:, :-1, 1:]
        link(ids[:, :-1, :-1], ids[:, 1:, 1:], corner, r * math.sqrt(2))
        link(ids[:, 1:, :-1], ids[:, :-1, 1:], corner, r * math.sqrt(2))
        del corner
        # Rotations between neighbouring headings, round the circle.
        for k in range(n_layers):
            nxt = (k + 1) % n_layers
            if nxt == k:
                continue
            angle = abs(math.remainder(layers[nxt] - layers[k], math.tau))
            link(ids[k], ids[nxt], turn[k] & turn[nxt], max(angle * self.half_diagonal_m, 1e-6))
        row, col, weight = np.concatenate(rows), np.concatenate(cols), np.concatenate(weights)
        # The pieces and the COO form are dropped as soon as they are copied on, so that no two
        # copies of the edges outlive the step that made the next.
        rows.clear()
        cols.clear()
        weights.clear()
        edges = coo_matrix((weight, (row, col)), shape=(count, count))
        del row, col, weight
        graph = edges.tocsr()
        del edges

        def node(pose: Pose) -> int:
            i, j = self.cell(pose[0], pose[1])
            return int(ids[_layer_of(layers, pose[2]), i - lo[0], j - lo[1]])

        source, target = node(start), node(goal)
        if source < 0 or target < 0:
            return None
        cells = np.argwhere(free)
        distances, predecessors = dijkstra(
            graph, directed=False, indices=source, return_predecessors=True, min_only=False
        )
        if not np.isfinite(distances[target]):
            return None
        chain = [target]
        while chain[-1] != source:
            chain.append(int(predecessors[chain[-1]]))
        chain.reverse()
        nodes = [(int(k), int(i), int(j)) for k, i, j in cells[chain]]
        return self._motions(free, layers, lo, nodes, start, goal)

    def _motions(
        self,
        free: np.ndarray,
        layers: list[float],
        lo: tuple[int, int],
        nodes: list[tuple[int, int, int]],
        start: Pose,
        goal: Pose,
    ) -> LatticeRoute:
        """The lattice path as straight moves and turns in place (see the module docstring)."""
        poses: list[Pose] = [start]
        k = 0
        while k < len(nodes) - 1:
            layer = nodes[k][0]
            if nodes[k + 1][0] != layer:
                # A run of rotations in one cell: one turn to the run's last heading.
                m = k
                while m < len(nodes) - 1 and nodes[m + 1][1:] == nodes[k][1:]:
                    m += 1
                poses.append((poses[-1][0], poses[-1][1], layers[nodes[m][0]]))
                k = m
                continue
            # A run of translations in one layer, shortened to the farthest cell in sight.
            m = k
            while m < len(nodes) - 1 and nodes[m + 1][0] == layer:
                m += 1
            a = k
            while a < m:
                b = m
                here = poses[-1][:2]
                while b > a + 1 and not self._in_sight(free[layer], lo, here, self._at(lo, nodes[b])):
                    b -= 1
                x, y = self._at(lo, nodes[b])
                poses.append((x, y, layers[layer]))
                a = b
            k = m
        # The exact goal rather than its cell's centre: turned in the cell (free at the goal's
        # heading, being the goal's), then the step within it.
        last = poses[-1]
        if abs(math.remainder(last[2] - goal[2], math.tau)) > 1e-9:
            poses.append((last[0], last[1], goal[2]))
        poses.append(goal)
        kept: list[Pose] = [poses[0]]
        for pose in poses[1:]:
            if (
                math.dist(pose[:2], kept[-1][:2]) > 1e-9
                or abs(math.remainder(pose[2] - kept[-1][2], math.tau)) > 1e-9
            ):
                kept.append(pose)
        length = sum(math.dist(a[:2], b[:2]) for a, b in itertools.pairwise(kept))
        turn = sum(abs(math.remainder(b[2] - a[2], math.tau)) for a, b in itertools.pairwise(kept))
        return LatticeRoute(tuple(kept), length, turn)

    def _at(self, lo: tuple[int, int], node: tuple[int, int, int]) -> tuple[float, float]:
        return self.centre(node[1] + lo[0], node[2] + lo[1])

    def _in_sight(
        self, free: np.ndarray, lo: tuple[int, int], a: Sequence[float], b: Sequence[float]
    ) -> bool:
        """Whether the straight line from ``a`` to ``b`` [m] stays on free cells of one layer."""
        steps = max(2, math.ceil(math.dist(a, b) / (self.resolution_m / 4)) + 1)
        xs = np.linspace(a[0], b[0], steps)
        ys = np.linspace(a[1], b[1], steps)
        r = self.resolution_m
        i = np.floor((xs - self.origin_m[0]) / r).astype(int) - lo[0]
        j = np.floor((ys - self.origin_m[1]) / r).astype(int) - lo[1]
        inside = (i >= 0) & (i < free.shape[0]) & (j >= 0) & (j < free.shape[1])
        return bool(inside.all() and free[i, j].all())


def _heading_key(heading_rad: float) -> float:
    """A heading in [-pi, pi), rounded so that one heading is one key [rad]."""
    return round(math.remainder(float(heading_rad), math.tau), 9)


def _merged(layers: list[float]) -> list[float]:
    """Sorted headings with near-duplicates (within SAME_HEADING_RAD, round the circle) dropped."""
    kept: list[float] = []
    for h in layers:
        if not kept or abs(h - kept[-1]) > SAME_HEADING_RAD:
            kept.append(h)
    if len(kept) > 1 and abs(math.remainder(kept[-1] - kept[0], math.tau)) <= SAME_HEADING_RAD:
        kept.pop()
    return kept


def _layer_of(layers: list[float], heading_rad: float) -> int:
    """The layer nearest ``heading_rad``."""
    gaps = [abs(math.remainder(h - heading_rad, math.tau)) for h in layers]
    return int(np.argmin(gaps))


def _window(
    shape: tuple[int, ...], cells: Sequence[tuple[int, int]], window_m: float | None, resolution_m: float
) -> tuple[tuple[int, int], tuple[int, int]]:
    """The (low, high) cell corners of the cells' box grown by ``window_m``, within the grid."""
    if window_m is None:
        return (0, 0), (int(shape[0]), int(shape[1]))
    grow = math.ceil(window_m / resolution_m)
    i0 = max(0, min(c[0] for c in cells) - grow)
    j0 = max(0, min(c[1] for c in cells) - grow)
    i1 = min(int(shape[0]), max(c[0] for c in cells) + grow + 1)
    j1 = min(int(shape[1]), max(c[1] for c in cells) + grow + 1)
    return (i0, j0), (i1, j1)


__all__ = ["HEADINGS", "LatticePlanner", "LatticeRoute"]
