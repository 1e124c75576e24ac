"""A checked scene made into pybullet bodies: rooms with walls and doorways, furniture, items.

The search needs a home it can look around in, drive through and open things in, with the
ground truth of where each item is, so that a run can be scored. :func:`build_scene` turns a
:class:`~godhs_bt.sim.scene.Scene` into bodies of a :class:`~godhs_bt.sim.physics.Physics` handle:

* walls, 0.1 m thick and 2.5 m high, along every room edge, with a gap where a door is. A door
  with ``open: false`` is an opening too for now: there is no door leaf yet, and the robot must
  be able to drive through every door. The floor under them (:func:`floor_bounds`) is built
  by the world before anything else, once; a world without a scene has four outer walls
  around its floor instead (:func:`build_outer_walls`).
* each carrier as static boxes, one builder per model family; a cabinet with a door, a double
  door or a drawer is an articulated carrier of :mod:`godhs_bt.sim.carriers`, so it can be
  opened. Every carrier is an obstacle named by its id, so the world's ``label_of`` names it and
  the base stops at it.
* each item as a small dynamic primitive resting in the region of its carrier's feature
  (:func:`feature_regions`), after which the physics settles and each item rests as a static
  body where it lies (:meth:`~godhs_bt.sim.physics.Physics.rest`), dynamic again only while
  the robot or a door comes near it: items are looked at, not handled, and the flat's 52
  items, dynamic, would make every physics step about twelve times dearer.

Exterior walls stand outside the rooms, so furniture flush with an outer wall does not touch
it; a wall between two rooms straddles the line they share (static bodies may overlap).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from godhs_bt.catalogue import ItemType, door_leaves
from godhs_bt.errors import WorldError

from . import carriers as articulated
from .physics import Physics, Ranges
from .scene import EPS_M, Carrier, Scene, SceneError, footprints_overlap

WALL_THICKNESS_M = 0.1
WALL_HEIGHT_M = 2.5
PANEL_M = articulated.PANEL_THICKNESS_M
LEG_M = 0.05  # the side of a square leg
PLATE_M = 0.04  # a table's top
SIDES_DEPTH_M = 0.3  # how far beside a carrier its 'sides' reach
# How much free height above a surface counts as its region when nothing is above it.
CLEARANCE_M = 0.3
# Items start this far above their surface, so that they never start inside it.
DROP_M = 0.002
# Settling ends when every item moves slower than this, or after SETTLE_MAX_STEPS physics steps.
SETTLE_SPEED_MPS = 0.005
SETTLE_MIN_STEPS = 20
SETTLE_MAX_STEPS = 2000
ITEM_MASS_KG = 0.2
# A sphere on a flat surface would otherwise roll off at the slightest push.
ROLLING_FRICTION = 0.01
_RGBA = {
    "wood": (0.6, 0.45, 0.3, 1.0),
    "soft": (0.55, 0.6, 0.75, 1.0),
    "white": (0.92, 0.92, 0.9, 1.0),
    "metal": (0.75, 0.77, 0.8, 1.0),
}
_WALL_RGBA = (0.9, 0.88, 0.84, 1.0)

# A box (half extents, centre) [m] in a carrier's frame: origin at its footprint's centre on
# the floor, +x its front.
Part = tuple[tuple[float, float, float], tuple[float, float, float]]
Vector = tuple[float, float, float]


@dataclass(frozen=True)
class Region:
    """Where items on a feature rest: a box in the carrier's frame, its bottom on the surface.

    Attributes:
        center: the box's centre in the carrier's frame [m].
        half_m: its half extents along the carrier's axes [m].
        yaw: the carrier's heading [rad].
        origin: the carrier's footprint centre (x, y) in the world [m].
    """

    center: Vector
    half_m: Vector
    yaw: float
    origin: tuple[float, float]

    def to_world(self, local: Sequence[float]) -> Vector:
        """A point of the carrier's frame in the world [m]."""
        cos, sin = math.cos(self.yaw), math.sin(self.yaw)
        x, y, z = local
        return (self.origin[0] + x * cos - y * sin, self.origin[1] + x * sin + y * cos, float(z))

    def world_box(self) -> tuple[Vector, Vector]:
        """(centre, half extents) in the world frame; for a yaw off the axes, the enclosing box."""
        cos, sin = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
        hx, hy, hz = self.half_m
        return self.to_world(self.center), (hx * cos + hy * sin, hx * sin + hy * cos, hz)

    @property
    def surface_z(self) -> float:
        """The height items rest on [m]."""
        return self.center[2] - self.half_m[2]


def _region(
    carrier: Carrier, x: tuple[float, float], y: tuple[float, float], z: tuple[float, float]
) -> Region:
    """A region spanning x, y, z (min, max) in the carrier's frame."""
    return Region(
        ((x[0] + x[1]) / 2, (y[0] + y[1]) / 2, (z[0] + z[1]) / 2),
        ((x[1] - x[0]) / 2, (y[1] - y[0]) / 2, (z[1] - z[0]) / 2),
        carrier.pose[2],
        (carrier.pose[0], carrier.pose[1]),
    )


# -- the geometry of each model family ---------------------------------------------------------


def _legs(length: float, width: float, top_z: float) -> list[Part]:
    """Four legs at the corners reaching up to ``top_z``."""
    half = (LEG_M / 2, LEG_M / 2, top_z / 2)
    return [
        (half, (sx * (length / 2 - LEG_M / 2), sy * (width / 2 - LEG_M / 2), top_z / 2))
        for sx in (-1, 1)
        for sy in (-1, 1)
    ]


def _slab_gap_m(model: str, height: float) -> float:
    """The free height under a bed's or a sofa's slab [m]."""
    return min(0.25 if model == "bed" else 0.15, height / 2)


def _seat_z(height: float) -> float:
    """A chair's or a sofa's seat height [m]."""
    return min(0.45, height * 0.55)


def _shelf_levels(height: float) -> list[float]:
    """The heights of a shelf's boards' tops, lowest first [m]; about 0.4 m apart."""
    count = max(1, round(height / 0.4))
    return [PANEL_M + i * (height - PANEL_M) / count for i in range(count)] + [height]


def _parts(carrier: Carrier) -> tuple[list[Part], str]:
    """The static boxes of an open (not articulated) carrier, and their colour."""
    model = carrier.model.body
    length, width, height = carrier.size_m
    lx, ly, t = length / 2, width / 2, PANEL_M
    if model in ("table", "coffee_table", "desk"):
        return [
            ((lx, ly, PLATE_M / 2), (0.0, 0.0, height - PLATE_M / 2)),
            *_legs(length, width, height),
        ], "wood"
    if model in ("bed", "sofa"):
        gap = _slab_gap_m(model, height)
        if model == "bed":
            return [
                ((lx, ly, (height - gap) / 2), (0.0, 0.0, (gap + height) / 2)),
                *_legs(length, width, gap),
            ], "soft"
        seat, back = _seat_z(height), min(0.2, length / 3)
        return [
            ((lx, ly, (seat - gap) / 2), (0.0, 0.0, (gap + seat) / 2)),
            ((back / 2, ly, (height - seat) / 2), (-lx + back / 2, 0.0, (seat + height) / 2)),
            *_legs(length, width, gap),
        ], "soft"
    if model == "chair":
        seat = _seat_z(height)
        return [
            ((lx, ly, PLATE_M / 2), (0.0, 0.0, seat - PLATE_M / 2)),
            ((LEG_M / 2, ly, (height - seat) / 2), (-lx + LEG_M / 2, 0.0, (seat + height) / 2)),
            *_legs(length, width, seat),
        ], "wood"
    if model in ("shelf", "tv_stand"):
        levels = _shelf_levels(height) if model == "shelf" else [t, height]
        boards: list[Part] = [((lx, ly, t / 2), (0.0, 0.0, z - t / 2)) for z in levels]
        return [
            *boards,
            ((t / 2, ly, height / 2), (-lx + t / 2, 0.0, height / 2)),  # the back
            ((lx, t / 2, height / 2), (0.0, -ly + t / 2, height / 2)),
            ((lx, t / 2, height / 2), (0.0, ly - t / 2, height / 2)),
        ], "wood"
    if model in ("bathtub", "sink"):
        basin_z, rim = _basin(model, height)
        wall = 0.06 if model == "bathtub" else 0.04
        depth = height - basin_z
        parts: list[Part] = [
            ((lx, wall / 2, depth / 2), (0.0, -ly + wall / 2, basin_z + depth / 2)),
            ((lx, wall / 2, depth / 2), (0.0, ly - wall / 2, basin_z + depth / 2)),
            ((wall / 2, ly, depth / 2), (-lx + wall / 2, 0.0, basin_z + depth / 2)),
            ((wall / 2, ly, depth / 2), (lx - wall / 2, 0.0, basin_z + depth / 2)),
        ]
        if model == "bathtub":
            parts.append(((lx, ly, basin_z / 2), (0.0, 0.0, basin_z / 2)))
        else:
            parts.append(((lx, ly, rim / 2), (0.0, 0.0, basin_z - rim / 2)))  # the basin's floor
            column = basin_z - rim
            parts.append(((lx * 0.5, ly * 0.5, column / 2), (-lx * 0.3, 0.0, column / 2)))
        return parts, "white"
    if model == "toilet":
        bowl_z, tank = min(0.42, height * 0.55), min(0.2, length / 3)
        return [
            ((lx - tank / 2, ly * 0.8, bowl_z / 2), (tank / 2, 0.0, bowl_z / 2)),
            ((tank / 2, ly, height / 2), (-lx + tank / 2, 0.0, height / 2)),
        ], "white"
    raise SceneError(f"no builder for the carrier model '{model}' (carrier '{carrier.id}')")


def _basin(model: str, height: float) -> tuple[float, float]:
    """(height of a basin's inner floor, thickness of a sink's basin floor) [m]."""
    if model == "bathtub":
        return min(0.1, height / 3), 0.0
    return max(height - 0.15, height / 2), 0.03


def feature_regions(carrier: Carrier, feature: str, scene: Scene | None = None) -> list[Region]:
    """Where an item on ``feature`` of ``carrier`` rests, as one or more regions (see :class:`Region`).

    ``top`` is on the top surface (inside the basin of a bathtub or a sink), ``bottom`` the
    floor under it, ``sides`` the floor within 0.3 m beside it (left and right; with a scene,
    only the sides, or halves of a side, in its room and clear of other carriers, unless none is),
    ``inside`` the inner floor of a cabinet or a drawer or the lowest level of a shelf.

    Raises:
        SceneError: the carrier has no such feature.
    """
    if feature not in carrier.model.features:
        raise SceneError(
            f"a {carrier.model.name} has no feature '{feature}' (carrier '{carrier.id}')",
            choices=carrier.model.features,
        )
    model = carrier.model.body
    length, width, height = carrier.size_m
    lx, ly, t = length / 2, width / 2, PANEL_M

    def inset(margin: float) -> tuple[tuple[float, float], tuple[float, float]]:
        return (-lx + margin, lx - margin), (-ly + margin, ly - margin)

    if feature == "sides":
        across = ((ly, ly + SIDES_DEPTH_M), (-ly - SIDES_DEPTH_M, -ly))
        sides = [_region(carrier, (-lx, lx), y, (0.0, CLEARANCE_M)) for y in across]
        if scene is None:
            return sides
        # A side against a wall or another carrier gives way to its free half, if it has one;
        # with no side free, those in the room, so that items are never placed in a wall.
        free = []
        for y in across:
            for x in ((-lx, lx), (0.0, lx), (-lx, 0.0)):
                candidate = _region(carrier, x, y, (0.0, CLEARANCE_M))
                if _side_is_free(candidate, carrier, scene, carriers=True):
                    free.append(candidate)
                    break
        in_room = [r for r in sides if _side_is_free(r, carrier, scene, carriers=False)]
        return free or in_room or sides
    if feature == "bottom":
        if model in ("bed", "sofa"):
            free_z = _slab_gap_m(model, height)
        elif model == "chair":
            free_z = _seat_z(height) - PLATE_M
        else:
            free_z = height - PLATE_M
        x, y = inset(LEG_M)
        return [_region(carrier, x, y, (0.0, free_z))]
    if feature == "top":
        if model in ("bathtub", "sink"):
            wall = 0.06 if model == "bathtub" else 0.04
            x, y = inset(wall)
            return [_region(carrier, x, y, (_basin(model, height)[0], height))]
        if model == "sofa":
            back = min(0.2, length / 3)
            return [_region(carrier, (-lx + back, lx), (-ly, ly), (_seat_z(height), height))]
        if model == "chair":
            return [_region(carrier, (-lx + LEG_M, lx), (-ly, ly), (_seat_z(height), height))]
        if model == "toilet":
            tank = min(0.2, length / 3)
            return [_region(carrier, (-lx, -lx + tank), (-ly, ly), (height, height + CLEARANCE_M))]
        # Open furniture, cabinets and drawers: the whole top, up to what is above it.
        front = t if carrier.model.opening else 0.0
        return [_region(carrier, (-lx, lx + front), (-ly, ly), (height, height + CLEARANCE_M))]
    # inside
    if model in ("shelf", "tv_stand"):
        levels = _shelf_levels(height) if model == "shelf" else [t, height]
        return [_region(carrier, (-lx + t, lx), (-ly + t, ly - t), (levels[0], levels[1] - t))]
    if carrier.model.opening == "drawer":
        gap = 2 * t
        tray_depth, tray_width, tray_height = length - 2 * t - gap, width - 2 * t - gap, height - 2 * t - gap
        floor_z = height / 2 - tray_height / 2 + t
        return [
            _region(
                carrier,
                (lx - tray_depth + t, lx),
                (-tray_width / 2 + t, tray_width / 2 - t),
                (floor_z, height / 2 + tray_height / 2),
            )
        ]
    return [_region(carrier, (-lx + t, lx), (-ly + t, ly - t), (t, height - t))]


def feature_region(carrier: Carrier, feature: str, scene: Scene | None = None) -> tuple[Vector, Vector]:
    """(centre, half extents) in the world frame of where an item on ``feature`` of ``carrier`` rests.

    For ``sides`` this is the first of :func:`feature_regions`; the others are on the other side.
    """
    return feature_regions(carrier, feature, scene)[0].world_box()


def _side_is_free(region: Region, carrier: Carrier, scene: Scene, carriers: bool) -> bool:
    """Whether the region is in the carrier's room (and, with ``carriers``, clear of the others)."""
    (x, y, _), (hx, hy, _) = region.center, region.half_m
    corners = [
        region.to_world((x + sx * hx, y + sy * hy, 0.0))[:2]
        for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))
    ]
    room = scene.room(carrier.room)
    if not all(room.contains(cx, cy) for cx, cy in corners):
        return False
    return not carriers or not any(
        other.id != carrier.id and footprints_overlap(corners, other.footprint()) for other in scene.carriers
    )


# -- building -------------------------------------------------------------------------------------


@dataclass
class SceneModel:
    """A scene built in a world, with its ground truth.

    Attributes:
        scene: the scene.
        carrier_bodies: carrier id -> pybullet body ID.
        walls: the walls' body IDs.
        item_types: an item's body ID -> its type.
        item_places: an item's body ID -> (carrier id, feature).
        placed_at: an item's body ID -> where it was placed (x, y, z) [m], before settling.
    """

    scene: Scene
    carrier_bodies: dict[str, int] = field(default_factory=dict)
    walls: list[int] = field(default_factory=list)
    item_types: dict[int, str] = field(default_factory=dict)
    item_places: dict[int, tuple[str, str]] = field(default_factory=dict)
    placed_at: dict[int, Vector] = field(default_factory=dict)

    def feature_region(self, carrier_id: str, feature: str) -> tuple[Vector, Vector]:
        """(centre, half extents) in the world of the region of ``feature`` of the carrier ``carrier_id``."""
        return feature_region(self.scene.carrier(carrier_id), feature, self.scene)


def floor_bounds(scene: Scene) -> Ranges:
    """((x_min, x_max), (y_min, y_max)) of the floor a scene stands on [m].

    The scene's bounds and a wall's thickness around them: the floor reaches under the
    exterior walls too, which stand just outside the rooms.
    """
    (x0, x1), (y0, y1) = scene.bounds_m
    margin = WALL_THICKNESS_M
    return (x0 - margin, x1 + margin), (y0 - margin, y1 + margin)


def build_outer_walls(physics: Physics, floor_m: Ranges) -> list[int]:
    """Four walls just outside the floor ((x_min, x_max), (y_min, y_max)) [m]; returns their body IDs."""
    (x0, x1), (y0, y1) = floor_m
    t, h = WALL_THICKNESS_M / 2, WALL_HEIGHT_M / 2
    cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    return [
        physics.add_obstacle(name, center, half)
        for name, center, half in (
            ("the south wall", (cx, y0 - t, h), (hx + 2 * t, t, h)),
            ("the north wall", (cx, y1 + t, h), (hx + 2 * t, t, h)),
            ("the west wall", (x0 - t, cy, h), (t, hy, h)),
            ("the east wall", (x1 + t, cy, h), (t, hy, h)),
        )
    ]


def build_scene(
    physics: Physics, carriers: articulated.Carriers, scene: Scene, rng: np.random.Generator
) -> SceneModel:
    """Build ``scene``'s walls, carriers and items (see the module docstring), then let the items settle.

    Args:
        physics: the physics handle, whose floor is already built (see :func:`floor_bounds`).
        carriers: where the articulated carriers (a cabinet's door, a drawer) are added.
        scene: the scene.
        rng: the world's random generator, which spreads the items of a feature.

    Raises:
        SceneError: a carrier cannot be built (e.g. too small for its model).
    """
    physics.check_open()
    built = SceneModel(scene)
    built.walls = _build_walls(physics, scene)
    for carrier in scene.carriers:
        try:
            built.carrier_bodies[carrier.id] = _build_carrier(physics, carriers, carrier)
        except WorldError as exc:
            raise SceneError(f"{scene.source}: carrier '{carrier.id}' cannot be built: {exc}") from None
    _build_items(physics, scene, built, rng)
    settle_items(physics, list(built.item_types))
    for body in built.item_types:
        physics.rest(body)
    return built


Interval = tuple[float, float]


def _union(intervals: Sequence[Interval]) -> list[Interval]:
    merged: list[Interval] = []
    for low, high in sorted(intervals):
        if merged and low <= merged[-1][1] + EPS_M:
            merged[-1] = (merged[-1][0], max(merged[-1][1], high))
        else:
            merged.append((low, high))
    return merged


def _intersect(a: Sequence[Interval], b: Sequence[Interval]) -> list[Interval]:
    out = []
    for a0, a1 in a:
        for b0, b1 in b:
            low, high = max(a0, b0), min(a1, b1)
            if high - low > EPS_M:
                out.append((low, high))
    return _union(out)


def _subtract(a: Sequence[Interval], b: Sequence[Interval]) -> list[Interval]:
    out = list(a)
    for b0, b1 in b:
        pieces: list[Interval] = []
        for a0, a1 in out:
            if b1 <= a0 + EPS_M or b0 >= a1 - EPS_M:
                pieces.append((a0, a1))
                continue
            if b0 - a0 > EPS_M:
                pieces.append((a0, b0))
            if a1 - b1 > EPS_M:
                pieces.append((b1, a1))
        out = pieces
    return out


def wall_segments(scene: Scene) -> list[tuple[str, float, Interval, float]]:
    """The walls of a scene as (axis, line, span, offset): a wall along the line ``axis`` = ``line``.

    ``axis`` is "x" for a wall on a line x = const running along y, "y" for one running along
    x; ``span`` is its (min, max) along the line and ``offset`` where its middle is across the
    line [m]: 0 between two rooms, half a thickness outward for an exterior wall.
    """
    lines: dict[tuple[str, float], tuple[list[Interval], list[Interval]]] = {}

    def add(axis: str, line: float, span: Interval, room_below: bool) -> None:
        key = next((k for k in lines if k[0] == axis and abs(k[1] - line) <= EPS_M), (axis, line))
        below, above = lines.setdefault(key, ([], []))
        (below if room_below else above).append(span)

    for room in scene.rooms:
        add("x", room.x[0], room.y, False)
        add("x", room.x[1], room.y, True)
        add("y", room.y[0], room.x, False)
        add("y", room.y[1], room.x, True)
    half = WALL_THICKNESS_M / 2
    segments: list[tuple[str, float, Interval, float]] = []
    for (axis, line), (below, above) in lines.items():
        below_u, above_u = _union(below), _union(above)
        shared = _intersect(below_u, above_u)
        doors = [
            (
                door.at[1 if axis == "x" else 0] - door.width_m / 2,
                door.at[1 if axis == "x" else 0] + door.width_m / 2,
            )
            for door in scene.doors
            if abs(door.at[0 if axis == "x" else 1] - line) <= EPS_M
        ]
        segments += [(axis, line, span, 0.0) for span in _subtract(shared, doors)]
        ends = {v for span in shared for v in span}
        for spans, offset in ((_subtract(below_u, shared), half), (_subtract(above_u, shared), -half)):
            for low, high in spans:
                # Closes the corner with the wall across, except where it meets a shared wall.
                low -= 0.0 if any(abs(low - e) <= EPS_M for e in ends) else WALL_THICKNESS_M
                high += 0.0 if any(abs(high - e) <= EPS_M for e in ends) else WALL_THICKNESS_M
                segments.append((axis, line, (low, high), offset))
    return segments


def _build_walls(physics: Physics, scene: Scene) -> list[int]:
    bodies = []
    half_t, half_h = WALL_THICKNESS_M / 2, WALL_HEIGHT_M / 2
    for axis, line, (low, high), offset in wall_segments(scene):
        middle, half_len = (low + high) / 2, (high - low) / 2
        if axis == "x":
            center, half = (line + offset, middle, half_h), (half_t, half_len, half_h)
            name = f"the wall at x = {line:g}"
        else:
            center, half = (middle, line + offset, half_h), (half_len, half_t, half_h)
            name = f"the wall at y = {line:g}"
        bodies.append(physics.add_obstacle(name, center, half, _WALL_RGBA))
    return bodies


def _build_carrier(physics: Physics, carriers: articulated.Carriers, carrier: Carrier) -> int:
    x, y, yaw = carrier.pose
    opening = carrier.model.opening
    if opening in ("door", "double_door"):
        # The reach stand-in is from the base's centre: a base clear of the door's swing stands
        # at least a leaf's width from its hinge, so that width is added to the arm's reach.
        leaf_m = carrier.size_m[1] / door_leaves(opening)
        reach_m = articulated.DEFAULT_REACH_M + leaf_m
        add = carriers.add_hinged_box if opening == "door" else carriers.add_double_door_box
        return add(carrier.id, (x, y), carrier.size_m, yaw=yaw, reach_m=reach_m).body
    if opening == "drawer":
        # A drawer pulls out at most of its depth, so that it stays in its shell.
        tray_depth_m = carrier.size_m[0] - 4 * PANEL_M
        travel_m = min(0.35, 0.9 * tray_depth_m)
        return carriers.add_drawer_box(
            carrier.id, (x, y), carrier.size_m, yaw=yaw, open_travel_m=travel_m
        ).body
    parts, colour = _parts(carrier)
    p, c = physics.p, physics.client
    collision, visual = physics.shape_array(parts, _RGBA[colour])
    body = int(
        p.createMultiBody(
            0, collision, visual, basePosition=[x, y, 0.0],
            baseOrientation=p.getQuaternionFromEuler([0.0, 0.0, yaw]), physicsClientId=c,
        )
    )  # fmt: skip
    physics.obstacles[body] = carrier.id
    return body


def _item_extent_m(item: ItemType) -> Vector:
    """An item's (x, y, z) extent [m]."""
    if item.shape == "sphere":
        return (item.size_m[0],) * 3
    if item.shape == "cylinder":
        return (item.size_m[0], item.size_m[0], item.size_m[1])
    return (item.size_m[0], item.size_m[1], item.size_m[2])


def _spread(region: Region, extents: Sequence[Vector], rng: np.random.Generator) -> list[tuple[float, float]]:
    """Places (x, y) in the region's frame for items of these extents: one cell of a grid each.

    The grid has about as many columns per row as the region is longer than wide; each item sits
    in its cell shifted by a seeded random amount that keeps it within the cell (and centred
    where it does not fit).
    """
    count = len(extents)
    (cx, cy, _), (hx, hy, _) = region.center, region.half_m
    columns = max(1, min(count, round(math.sqrt(count * max(hx, 1e-3) / max(hy, 1e-3)))))
    rows = math.ceil(count / columns)
    cell_x, cell_y = 2 * hx / columns, 2 * hy / rows
    places = []
    for index, (ex, ey, _) in enumerate(extents):
        column, row = index % columns, index // columns
        slack_x, slack_y = max(0.0, (cell_x - ex) / 2), max(0.0, (cell_y - ey) / 2)
        jitter_x, jitter_y = rng.uniform(-1.0, 1.0, 2)
        places.append(
            (
                cx - hx + (column + 0.5) * cell_x + jitter_x * slack_x * 0.5,
                cy - hy + (row + 0.5) * cell_y + jitter_y * slack_y * 0.5,
            )
        )
    return places


def _build_items(physics: Physics, scene: Scene, built: SceneModel, rng: np.random.Generator) -> None:
    groups: dict[tuple[str, str], list[int]] = {}
    for index, item in enumerate(scene.items):
        groups.setdefault((item.carrier, item.feature), []).append(index)
    for (carrier_id, feature), indices in groups.items():
        carrier = scene.carrier(carrier_id)
        regions = feature_regions(carrier, feature, scene)
        # Items of a group alternate between the regions (the two sides of a carrier).
        for which, region in enumerate(regions):
            mine = indices[which :: len(regions)]
            if not mine:
                continue
            extents = [_item_extent_m(scene.item_type(scene.items[i].type)) for i in mine]
            for i, (lx, ly), extent in zip(mine, _spread(region, extents, rng), extents, strict=True):
                item = scene.items[i]
                position = region.to_world((lx, ly, region.surface_z + extent[2] / 2 + DROP_M))
                body = _item_body(physics, scene.item_type(item.type), position, region.yaw)
                built.item_types[body] = item.type
                built.item_places[body] = (carrier_id, feature)
                built.placed_at[body] = position
                physics.labels[body] = item.type


def _item_body(physics: Physics, item: ItemType, position: Vector, yaw: float) -> int:
    p, c = physics.p, physics.client
    rgba = list(item.rgba)
    if item.shape == "sphere":
        radius = item.size_m[0] / 2
        collision = p.createCollisionShape(p.GEOM_SPHERE, radius=radius, physicsClientId=c)
        visual = p.createVisualShape(p.GEOM_SPHERE, radius=radius, rgbaColor=rgba, physicsClientId=c)
    elif item.shape == "cylinder":
        radius, length = item.size_m[0] / 2, item.size_m[1]
        collision = p.createCollisionShape(p.GEOM_CYLINDER, radius=radius, height=length, physicsClientId=c)
        visual = p.createVisualShape(
            p.GEOM_CYLINDER, radius=radius, length=length, rgbaColor=rgba, physicsClientId=c
        )
    else:
        half = [v / 2 for v in item.size_m]
        collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=c)
    body = int(
        p.createMultiBody(
            ITEM_MASS_KG, collision, visual, basePosition=list(position),
            baseOrientation=p.getQuaternionFromEuler([0.0, 0.0, yaw]), physicsClientId=c,
        )
    )  # fmt: skip
    p.changeDynamics(
        body, -1, lateralFriction=0.8, rollingFriction=ROLLING_FRICTION, spinningFriction=ROLLING_FRICTION,
        physicsClientId=c,
    )  # fmt: skip
    return body


def settle_items(physics: Physics, bodies: Sequence[int]) -> int:
    """Step the physics until the items are still (or for at most SETTLE_MAX_STEPS); returns the steps.

    The steps are not ticks: the world's clock does not run, since this happens before the robot acts.
    """
    p, c = physics.p, physics.client
    for step in range(1, SETTLE_MAX_STEPS + 1):
        physics.integrate()
        if step < SETTLE_MIN_STEPS:
            continue
        speeds = [np.linalg.norm(p.getBaseVelocity(b, physicsClientId=c)[0]) for b in bodies]
        if not speeds or max(speeds) < SETTLE_SPEED_MPS:
            return step
    return SETTLE_MAX_STEPS
