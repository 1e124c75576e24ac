"""Random but valid homes: scenes drawn from a seed, for benchmarks that need many different flats.

Hand-written scenes are few; a search strategy tuned on them may only have learnt them. The
generator lays out ``rooms`` rooms along a hub (a hall in small flats, a corridor in larger ones)
with one door from every room onto the hub, furnishes each room from a table of what a room of
its type holds (carriers against the walls, their fronts kept clear, doorways left free), and
puts items where a *placement table* says items of their type are found (see ``placements.yaml``
beside this module for the format). Everything random comes from one ``random.Random(seed)``, so
a seed names a scene: the same seed and arguments give byte-identical YAML.

The output is the text of a scene file; :func:`generate` checks it with
:func:`scene.loads_scene` before returning it, so a generator bug shows up here and not in a
benchmark run.
"""

from __future__ import annotations

import functools
import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from godhs_bt.catalogue import ITEMS, MODELS, ROOM_TYPES

from .scene import SceneError, loads_scene, parse_yaml, read_text

MIN_ROOMS, MAX_ROOMS = 2, 30

# Gap between a carrier's back and its wall, so that rounding never puts it through the wall
# (the bundled homes' 5 cm).
WALL_GAP_M = 0.05
# Free floor in front of a carrier (to open it and for the robot to stand: the bundled homes'
# 0.9 m) and around a table.
FRONT_CLEARANCE_M = 0.9
TABLE_CLEARANCE_M = 0.6
# Free floor on both sides of a doorway, so that no carrier blocks it.
DOOR_CLEARANCE_M = 1.0
# A doorway's width, the bundled homes' 1 m. DARKO's base is 0.665 m wide and its own planner
# keeps a disc of half that and 5 cm round it clear (0.77 m) on a map of 5 cm cells whose walls
# the LiDAR draws up to a cell off: the 0.8 and 0.9 m of many real doors left it no way through on
# its map, and the exploration of a generated home ended in its hall.
DOOR_WIDTH_M = 1.0

# What a room of each type holds: (model, least, most). "free" models stand in the room, away from
# the walls; the others stand with their back to a wall. Required pieces (least >= 1) come first.
FURNITURE: dict[str, tuple[tuple[str, int, int], ...]] = {
    "corridor": (("shelf", 0, 1), ("dresser", 0, 1)),
    "hall": (("shelf", 1, 1), ("dresser", 0, 1), ("chair", 0, 1)),
    "living_room": (
        ("sofa", 1, 1), ("coffee_table", 1, 1), ("tv_stand", 1, 1), ("shelf", 0, 2), ("chair", 0, 1),
    ),
    "kitchen": (
        ("fridge", 1, 1), ("counter", 1, 2), ("kitchen_cabinet", 1, 2), ("table", 0, 1), ("chair", 0, 2),
    ),
    "dining_room": (("table", 1, 1), ("chair", 2, 4), ("shelf", 0, 1), ("kitchen_cabinet", 0, 1)),
    "bedroom": (("bed", 1, 1), ("nightstand", 1, 2), ("wardrobe", 1, 1), ("dresser", 0, 1)),
    "study": (("desk", 1, 1), ("chair", 1, 1), ("shelf", 1, 2)),
    "office": (("desk", 1, 2), ("chair", 1, 2), ("shelf", 0, 2)),
    "bathroom": (("bathtub", 1, 1), ("sink", 1, 1), ("toilet", 0, 1), ("shelf", 0, 1)),
    "restroom": (("toilet", 1, 1), ("sink", 1, 1)),
    "laundry_room": (("shelf", 1, 2), ("counter", 0, 1), ("kitchen_cabinet", 0, 1)),
    "storage_room": (("shelf", 2, 3),),
    "garage": (("shelf", 1, 3), ("table", 0, 1)),
    "kids_room": (("bed", 1, 1), ("shelf", 1, 1), ("desk", 0, 1), ("dresser", 0, 1), ("chair", 0, 1)),
}  # fmt: skip
FREE_STANDING = frozenset({"table", "coffee_table"})

# Room types every flat gets first (in this order), then extras drawn from the rest.
ESSENTIAL_TYPES = ("kitchen", "living_room", "bathroom", "bedroom")
EXTRA_TYPES = (
    "bedroom", "study", "office", "dining_room", "restroom", "laundry_room", "storage_room", "kids_room",
    "garage",
)  # fmt: skip
# (width along the hub, depth away from it) ranges [m] by room type; others use DEFAULT_SIZE.
ROOM_SIZES: dict[str, tuple[tuple[float, float], tuple[float, float]]] = {
    "living_room": ((4.0, 6.0), (3.8, 5.0)),
    "kitchen": ((3.2, 4.5), (3.2, 4.5)),
    "bathroom": ((2.6, 3.4), (2.6, 3.4)),
    "restroom": ((1.8, 2.4), (2.2, 2.8)),
    "storage_room": ((2.0, 2.8), (2.2, 3.0)),
    "garage": ((3.5, 5.0), (4.5, 5.5)),
}
DEFAULT_SIZE = ((3.0, 4.2), (3.2, 4.4))


# ---------------------------------------------------------------------------------------------
# Placement tables
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Placement:
    """A placement table entry: items of a type are found on ``feature`` of ``model`` in ``room_type``."""

    room_type: str
    model: str
    feature: str
    weight: float


@dataclass(frozen=True)
class PlacementTable:
    """Where items of each type are found, with weights; ``source`` names the file."""

    entries: Mapping[str, tuple[Placement, ...]]
    source: str

    def allows(self, item_type: str, room_type: str, model: str, feature: str) -> bool:
        """Whether the table has the entry (room type, model, feature) for ``item_type``."""
        return any(
            (p.room_type, p.model, p.feature) == (room_type, model, feature)
            for p in self.entries.get(item_type, ())
        )


@functools.cache
def default_placements() -> PlacementTable:
    """The placement table shipped beside this module (``placements.yaml``), read once: a sweep
    generates hundreds of homes from it."""
    text = resources.files("godhs_bt.sim").joinpath("placements.yaml").read_text(encoding="utf-8")
    return loads_placements(text, "placements.yaml")


def load_placements(path: str | Path) -> PlacementTable:
    """Load and check a placement table file (format: see ``placements.yaml``).

    Raises:
        SceneError: naming the file, the line and the entry at fault.
    """
    return loads_placements(read_text(path, "placement table"), str(path))


def loads_placements(text: str, source: str = "<placements>") -> PlacementTable:
    """Check a placement table given as YAML text (see :func:`load_placements`)."""
    document = parse_yaml(text, source)
    if not isinstance(document, dict) or not document:
        raise SceneError(f"{source}: a placement table maps item types to lists of entries")
    entries: dict[str, tuple[Placement, ...]] = {}
    for item_type, raw_entries in document.items():
        line = document.line_of(item_type) if hasattr(document, "line_of") else 0
        if item_type not in ITEMS:
            raise SceneError(f"{source}:{line}: unknown item type {item_type!r}", choices=ITEMS)
        if not isinstance(raw_entries, list) or not raw_entries:
            raise SceneError(f"{source}:{line}: '{item_type}' must have a non-empty list of entries")
        entries[str(item_type)] = tuple(
            _placement(
                raw, f"{source}:{_entry_line(raw_entries, index, line)}: '{item_type}' entry {index + 1}"
            )
            for index, raw in enumerate(raw_entries)
        )
    return PlacementTable(entries, source)


def _entry_line(entries: Any, index: int, default: int) -> int:
    line_of = getattr(entries, "line_of", None)
    return int(line_of(index)) if line_of is not None else default


def _placement(raw: Any, where: str) -> Placement:
    """One checked entry; ``where`` names file, line, item type and entry number for errors."""
    keys = ("room_type", "model", "feature", "weight")
    if not isinstance(raw, dict):
        raise SceneError(f"{where}: an entry is a mapping with {', '.join(keys)}")
    missing, unknown = [k for k in keys if k not in raw], [str(k) for k in raw if k not in keys]
    if missing or unknown:
        problem = f"missing {', '.join(missing)}" if missing else f"unknown key(s) {', '.join(unknown)}"
        raise SceneError(f"{where}: {problem}", choices=keys)
    room_type, model, feature, weight = (raw[k] for k in keys)
    label = f"{where} ({room_type}/{model}/{feature})"
    if room_type not in ROOM_TYPES:
        raise SceneError(f"{label}: unknown room type {room_type!r}", choices=ROOM_TYPES)
    if model not in MODELS:
        raise SceneError(f"{label}: unknown carrier model {model!r}", choices=MODELS)
    if feature not in MODELS[model].features:
        raise SceneError(f"{label}: a {model} has no feature {feature!r}", choices=MODELS[model].features)
    if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not 0 < weight < math.inf:
        raise SceneError(f"{label}: the weight must be a positive number, not {weight!r}")
    return Placement(str(room_type), str(model), str(feature), float(weight))


# ---------------------------------------------------------------------------------------------
# Generation
# ---------------------------------------------------------------------------------------------

Box = tuple[float, float, float, float]  # x_min, x_max, y_min, y_max


@dataclass
class _Room:
    id: str
    type: str
    x: tuple[float, float]
    y: tuple[float, float]


@dataclass
class _Carrier:
    id: str
    model: str
    room: str
    pose: tuple[float, float, float]
    footprint: Box


@dataclass(frozen=True)
class EverydayType:
    """A thing the catalogue does not name, as a generated home declares it (``everyday.yaml``).

    Attributes:
        name: its everyday name, the item type the scene declares.
        declaration: its ``item_types:`` entry (shape, size_m, rgba, category).
        placements: where it is kept, as a placement table's entries.
    """

    name: str
    declaration: Mapping[str, Any]
    placements: tuple[Placement, ...]


@functools.cache
def everyday_types() -> tuple[EverydayType, ...]:
    """The everyday things of ``everyday.yaml`` beside this module, checked (read once)."""
    source = "everyday.yaml"
    document = parse_yaml(
        resources.files("godhs_bt.sim").joinpath(source).read_text(encoding="utf-8"), source
    )
    types = []
    for name, raw in document.items():
        line = document.line_of(name)
        if name in ITEMS or name in MODELS:
            raise SceneError(f"{source}:{line}: '{name}' is a catalogue name; everyday names are others")
        entries = raw.get("placements") or []
        placements = tuple(
            _placement(entry, f"{source}:{_entry_line(entries, i, line)}: '{name}' entry {i + 1}")
            for i, entry in enumerate(entries)
        )
        if not placements:
            raise SceneError(f"{source}:{line}: '{name}' needs a non-empty list of placements")
        declaration = {k: v for k, v in raw.items() if k != "placements"}
        types.append(EverydayType(str(name), declaration, placements))
    return tuple(types)


def generate(seed: int, rooms: int, placements: PlacementTable | None = None, everyday: int = 0) -> str:
    """The YAML text of a valid scene with ``rooms`` rooms, drawn from ``seed``.

    ``everyday``: how many things of :func:`everyday_types` to add, each declared in the scene's
    ``item_types:`` under its everyday name and put where it is kept. They are drawn from a random
    stream of their own, so a home with them is the home without them, plus them.

    Raises:
        SceneError: when ``rooms`` is out of range (MIN_ROOMS .. MAX_ROOMS), or ``everyday`` is
            below 0.
    """
    if not MIN_ROOMS <= rooms <= MAX_ROOMS:
        raise SceneError(f"a generated scene has {MIN_ROOMS} to {MAX_ROOMS} rooms, not {rooms}")
    if everyday < 0:
        raise SceneError(f"the everyday count is 0 or more, not {everyday}")
    table = placements if placements is not None else default_placements()
    rng = random.Random(seed)
    layout, doors, start = _layout(rng, rooms)
    carriers = _furnish(rng, layout, doors, start)
    carriers = _reachable_only(seed, rooms, layout, doors, carriers, start)
    items = _items(rng, layout, carriers, table)
    declared: dict[str, Mapping[str, Any]] = {}
    if everyday:
        kinds = {kind.name: kind for kind in everyday_types()}
        table_of = PlacementTable({name: kind.placements for name, kind in kinds.items()}, "everyday.yaml")
        extra = _everyday(random.Random(f"everyday {seed}"), layout, carriers, table_of, everyday)
        declared = {item_type: kinds[item_type].declaration for item_type, _, _ in extra}
        items = [*items, *extra]
    text = _yaml(seed, rooms, layout, doors, carriers, items, start, declared)
    loads_scene(text, f"<generated seed {seed}>")  # a generator bug must not reach a benchmark
    return text


def _reachable_only(
    seed: int,
    rooms: int,
    layout: Sequence[_Room],
    doors: Sequence[tuple[str, str, float, float, float]],
    carriers: Sequence[_Carrier],
    start: tuple[float, float, float],
) -> list[_Carrier]:
    """The carriers whose front the robot can reach from the start by paths of the bundled homes'
    width: the clear floor before each is reserved, but furniture placed round it, or round the
    way to it, can still close it in. The others are left out, as a smaller flat has less
    furniture; leaving one out can only open ways, so one pass suffices."""
    from .route import front_reachable

    scene = loads_scene(_yaml(seed, rooms, layout, doors, carriers, [], start), f"<generated seed {seed}>")
    kept = front_reachable(scene)
    return [carrier for carrier in carriers if carrier.id in kept]


def _draw(rng: random.Random, low: float, high: float, step: float = 0.1) -> float:
    """A length in [low, high] on a grid of ``step``, so that the YAML stays short and exact."""
    return round(round(rng.uniform(low, high) / step) * step, 2)


def _layout(
    rng: random.Random, count: int
) -> tuple[list[_Room], list[tuple[str, str, float, float, float]], tuple[float, float, float]]:
    """Rooms along a hub (the first room) along x, with a door from each onto the hub."""
    types = list(ESSENTIAL_TYPES[: count - 1])
    types += [rng.choice(EXTRA_TYPES) for _ in range(count - 1 - len(types))]
    rng.shuffle(types)  # which room sits where
    south = types[: (len(types) + 1) // 2]
    north = types[len(south) :]
    south_sizes = [_room_size(rng, t) for t in south]
    north_sizes = [_room_size(rng, t) for t in north]
    length = round(max(sum(w for w, _ in south_sizes), sum(w for w, _ in north_sizes), 3.0), 2)
    hub_type = "hall" if count <= 4 else "corridor"
    hub_depth = _draw(rng, 2.4, 3.2) if hub_type == "hall" else _draw(rng, 1.6, 2.0)
    south_depth = max((d for _, d in south_sizes), default=0.0)
    hub_y = (round(south_depth, 2), round(south_depth + hub_depth, 2))
    rooms = [_Room(hub_type, hub_type, (0.0, length), hub_y)]
    seen: dict[str, int] = {hub_type: 1}
    doors: list[tuple[str, str, float, float, float]] = []
    for side, side_types, side_sizes in (("south", south, south_sizes), ("north", north, north_sizes)):
        x = 0.0
        for room_type, (width, depth) in zip(side_types, side_sizes, strict=True):
            seen[room_type] = seen.get(room_type, 0) + 1
            room_id = room_type if seen[room_type] == 1 else f"{room_type}_{seen[room_type]}"
            y = (
                (round(hub_y[0] - depth, 2), hub_y[0])
                if side == "south"
                else (hub_y[1], round(hub_y[1] + depth, 2))
            )
            room = _Room(room_id, room_type, (round(x, 2), round(x + width, 2)), y)
            rooms.append(room)
            door_width = DOOR_WIDTH_M
            margin = 0.2 + door_width / 2
            at_x = round(round(rng.uniform(room.x[0] + margin, room.x[1] - margin) / 0.05) * 0.05, 2)
            wall_y = hub_y[0] if side == "south" else hub_y[1]
            doors.append((hub_type, room_id, at_x, wall_y, door_width))
            x += width
    start = (round(length / 2, 2), round((hub_y[0] + hub_y[1]) / 2, 2), 0.0)
    return rooms, doors, start


def _room_size(rng: random.Random, room_type: str) -> tuple[float, float]:
    (w_low, w_high), (d_low, d_high) = ROOM_SIZES.get(room_type, DEFAULT_SIZE)
    return _draw(rng, w_low, w_high), _draw(rng, d_low, d_high)


def _boxes_overlap(a: Box, b: Box) -> bool:
    return min(a[1], b[1]) > max(a[0], b[0]) + 1e-9 and min(a[3], b[3]) > max(a[2], b[2]) + 1e-9


def _inside(box: Box, room: _Room) -> bool:
    return room.x[0] <= box[0] and box[1] <= room.x[1] and room.y[0] <= box[2] and box[3] <= room.y[1]


def _furnish(
    rng: random.Random,
    rooms: Sequence[_Room],
    doors: Sequence[tuple[str, str, float, float, float]],
    start: tuple[float, float, float],
) -> list[_Carrier]:
    """Carriers for every room, placed by rejection sampling so none overlaps or blocks a door."""
    carriers: list[_Carrier] = []
    numbers: dict[str, int] = {}
    # Floor kept free: a square around each doorway on both sides, and the robot's start.
    keep_free: list[Box] = [(start[0] - 0.6, start[0] + 0.6, start[1] - 0.6, start[1] + 0.6)]
    for _, _, x, y, width in doors:
        half = width / 2 + 0.15
        keep_free.append((x - half, x + half, y - DOOR_CLEARANCE_M, y + DOOR_CLEARANCE_M))
    for room in rooms:
        # Each placed carrier reserves its footprint plus the clear floor around it.
        reserved: list[Box] = [b for b in keep_free if _boxes_overlap(b, (*room.x, *room.y))]
        for model, least, most in FURNITURE[room.type]:
            for _ in range(rng.randint(least, most)):
                placed = _place(rng, room, model, reserved)
                if placed is None:
                    continue  # no room left for it: a smaller flat simply has less furniture
                pose, footprint, zone = placed
                numbers[model] = numbers.get(model, 0) + 1
                carriers.append(_Carrier(f"{model}_{numbers[model]}", model, room.id, pose, footprint))
                reserved.append(zone)
    return carriers


def _place(
    rng: random.Random, room: _Room, model: str, reserved: Sequence[Box]
) -> tuple[tuple[float, float, float], Box, Box] | None:
    """A pose for ``model`` in ``room`` clear of ``reserved``: (pose, footprint, reserved zone)."""
    length, width, _ = MODELS[model].size_m
    for _ in range(60):
        if model in FREE_STANDING:
            yaw = rng.choice((0.0, math.pi / 2))
            ex, ey = (length, width) if yaw == 0.0 else (width, length)
            pad = TABLE_CLEARANCE_M
            low_x, high_x = room.x[0] + pad + ex / 2, room.x[1] - pad - ex / 2
            low_y, high_y = room.y[0] + pad + ey / 2, room.y[1] - pad - ey / 2
            if low_x > high_x or low_y > high_y:
                return None
            x, y = _snap(rng.uniform(low_x, high_x)), _snap(rng.uniform(low_y, high_y))
            footprint = (x - ex / 2, x + ex / 2, y - ey / 2, y + ey / 2)
            zone = (footprint[0] - pad, footprint[1] + pad, footprint[2] - pad, footprint[3] + pad)
        else:
            # Back to a wall, front (+x of the model) facing into the room.
            wall = rng.choice(("west", "east", "south", "north"))
            yaw = {"west": 0.0, "east": math.pi, "south": math.pi / 2, "north": -math.pi / 2}[wall]
            ex, ey = (length, width) if wall in ("west", "east") else (width, length)
            if wall in ("west", "east"):
                low, high = room.y[0] + ey / 2 + 0.05, room.y[1] - ey / 2 - 0.05
                if low > high:
                    continue
                y = _snap(rng.uniform(low, high))
                x = room.x[0] + WALL_GAP_M + ex / 2 if wall == "west" else room.x[1] - WALL_GAP_M - ex / 2
            else:
                low, high = room.x[0] + ex / 2 + 0.05, room.x[1] - ex / 2 - 0.05
                if low > high:
                    continue
                x = _snap(rng.uniform(low, high))
                y = room.y[0] + WALL_GAP_M + ey / 2 if wall == "south" else room.y[1] - WALL_GAP_M - ey / 2
            x, y = round(x, 3), round(y, 3)
            footprint = (x - ex / 2, x + ex / 2, y - ey / 2, y + ey / 2)
            side, front = 0.1, FRONT_CLEARANCE_M
            zone = {
                "west": (footprint[0], footprint[1] + front, footprint[2] - side, footprint[3] + side),
                "east": (footprint[0] - front, footprint[1], footprint[2] - side, footprint[3] + side),
                "south": (footprint[0] - side, footprint[1] + side, footprint[2], footprint[3] + front),
                "north": (footprint[0] - side, footprint[1] + side, footprint[2] - front, footprint[3]),
            }[wall]
        clipped = (
            max(zone[0], room.x[0]),
            min(zone[1], room.x[1]),
            max(zone[2], room.y[0]),
            min(zone[3], room.y[1]),
        )
        if not _inside(footprint, room) or (clipped[1] - clipped[0]) * (clipped[3] - clipped[2]) <= 0:
            continue
        # The front clearance must be floor of this room, not the other side of a wall.
        if model not in FREE_STANDING and clipped != zone:
            continue
        if any(_boxes_overlap(zone, other) for other in reserved):
            continue
        return (x, y, yaw), footprint, zone
    return None


def _snap(value: float) -> float:
    return round(round(value / 0.05) * 0.05, 2)


def _items(
    rng: random.Random, rooms: Sequence[_Room], carriers: Sequence[_Carrier], table: PlacementTable
) -> list[tuple[str, str, str]]:
    """Items (type, carrier, feature) drawn from the placement table for the carriers present."""
    room_types = {room.id: room.type for room in rooms}
    # For each item type, the (weight, carriers, feature) options this scene offers.
    options: dict[str, list[tuple[float, list[str], str]]] = {}
    for item_type, entries in table.entries.items():
        for entry in entries:
            matching = [
                c.id for c in carriers if c.model == entry.model and room_types[c.room] == entry.room_type
            ]
            if matching:
                options.setdefault(item_type, []).append((entry.weight, matching, entry.feature))
    if not options:
        return []
    count = rng.randint(2 * len(rooms), 3 * len(rooms))
    pool: list[str] = []
    items: list[tuple[str, str, str]] = []
    for _ in range(count):
        if not pool:  # every possible type once before any twice, so scenes have variety
            pool = sorted(options)
            rng.shuffle(pool)
        item_type = pool.pop()
        choices = options[item_type]
        weight_sum = sum(w for w, _, _ in choices)
        pick, acc = rng.uniform(0, weight_sum), 0.0
        chosen = choices[-1]
        for choice in choices:
            acc += choice[0]
            if pick <= acc:
                chosen = choice
                break
        items.append((item_type, rng.choice(chosen[1]), chosen[2]))
    return items


def _everyday(
    rng: random.Random,
    rooms: Sequence[_Room],
    carriers: Sequence[_Carrier],
    table: PlacementTable,
    count: int,
) -> list[tuple[str, str, str]]:
    """``count`` items of distinct everyday types (fewer when the home has room for fewer)."""
    room_types = {room.id: room.type for room in rooms}
    possible = sorted(
        name
        for name, entries in table.entries.items()
        if any(c.model == e.model and room_types[c.room] == e.room_type for e in entries for c in carriers)
    )
    rng.shuffle(possible)
    items: list[tuple[str, str, str]] = []
    for name in possible[:count]:
        one = PlacementTable({name: table.entries[name]}, table.source)
        # _items draws at least one item per room; the first is the one this type gets.
        items.append(_items(rng, rooms, carriers, one)[0])
    return items


def _flow(value: Any) -> str:
    """A declaration's value in YAML flow style (numbers as _num writes them)."""
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return _num(float(value))
    return str(value)


def _num(value: float) -> str:
    text = f"{round(value, 4):.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _yaml(
    seed: int,
    count: int,
    rooms: Sequence[_Room],
    doors: Sequence[tuple[str, str, float, float, float]],
    carriers: Sequence[_Carrier],
    items: Sequence[tuple[str, str, str]],
    start: tuple[float, float, float],
    declared: Mapping[str, Mapping[str, Any]] | None = None,
) -> str:
    lines = [
        f"# Generated by godhs-bt scene generate --seed {seed} --rooms {count}.",
        "version: 1",
        f"name: generated_s{seed}_r{count}",
        f"description: A generated flat of {count} rooms (seed {seed}).",
        f"start: [{', '.join(_num(v) for v in start)}]",
        "rooms:",
    ]
    for room in rooms:
        lines.append(
            f"  - {{id: {room.id}, type: {room.type}, x: [{_num(room.x[0])}, {_num(room.x[1])}], "
            f"y: [{_num(room.y[0])}, {_num(room.y[1])}]}}"
        )
    lines.append("doors:")
    for first, second, x, y, width in doors:
        lines.append(
            f"  - {{rooms: [{first}, {second}], at: [{_num(x)}, {_num(y)}], "
            f"width_m: {_num(width)}, open: true}}"
        )
    lines.append("carriers:" if carriers else "carriers: []")
    for c in carriers:
        pose = ", ".join(_num(v) for v in c.pose)
        lines.append(f"  - {{id: {c.id}, model: {c.model}, room: {c.room}, pose: [{pose}]}}")
    if declared:
        lines.append("item_types:")
        for name, entry in declared.items():
            fields = ", ".join(f"{key}: {_flow(value)}" for key, value in entry.items())
            lines.append(f"  {name}: {{{fields}}}")
    lines.append("items:" if items else "items: []")
    for item_type, carrier, feature in items:
        lines.append(f"  - {{type: {item_type}, carrier: {carrier}, feature: {feature}}}")
    return "\n".join(lines) + "\n"
