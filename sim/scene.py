"""Scene files: a home's rooms, doors, carriers and items, checked when they are loaded.

A scene is a YAML file::

    version: 1
    name: studio
    description: A three-room studio.
    start: [1.0, 1.0, 0.0]                  # the robot's (x, y, yaw); optional
    rooms:
      - {id: main, type: living_room, x: [0, 6], y: [0, 4]}
      - {id: bath, type: bathroom, x: [6, 8], y: [0, 4]}
    doors:
      - {rooms: [main, bath], at: [6, 2], width_m: 0.9, open: false}
    carriers:
      - {id: table_1, model: table, room: main, pose: [2, 2, 0], size_m: [1.2, 0.8, 0.75]}
    items:
      - {type: orange, carrier: table_1, feature: top}

Rooms are axis-aligned rectangles (metres) with a type; a door is an opening
of ``width_m`` centred at ``at`` on the wall two rooms share (``open: true`` for
a doorway without a door leaf). A carrier has a model from the catalogue, a
room, a pose (x, y, yaw) and optionally a size (the model's default
otherwise). An item has a type from the catalogue, the carrier it is on or in,
and one of that carrier's features.

A scene may declare item types and carrier models the catalogue lacks, so that a user can search
for a stapler on a workbench without editing the catalogue::

    item_types:
      stapler: {shape: box, size_m: [0.15, 0.04, 0.06], rgba: [0.8, 0.1, 0.1], category: stationery}
    carrier_models:
      workbench: {features: [top, bottom], size_m: [0.8, 1.6, 0.9], opening: none}

An item type has a shape (sphere, box, cylinder), its sizes (a sphere's diameter; a box's x, y, z; a
cylinder's diameter and height) and a colour (rgb or rgba, 0 to 1), and optionally a category and
``like:``, names of things it is kept like (``teddy: {..., like: [stuffed_toy]}``), which the
offline reasoner takes as its evidence when it knows the name itself no better; a carrier model has
its features, its default size and its opening: ``door`` (one leaf, hinged at a front corner),
``double_door`` (two leaves, each half the width, hinged at the two front corners: what a wide
cabinet needs, whose single leaf would sweep further out than the robot can stand and still look
in), ``drawer`` or ``none``. A declared name may not be one of the catalogue's, nor name both an
item type and a carrier model: segmentation labels must tell them apart.

Loading checks the structure against the JSON schema shipped beside this
module (``scene.schema.json``), then the rules a home must follow; a bad scene
raises :class:`SceneError` with the file, the line and the rule broken.
"""

from __future__ import annotations

import difflib
import json
import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Protocol

from godhs_bt import yaml_lines
from godhs_bt.catalogue import (
    ITEM_CATEGORIES,
    ITEM_SHAPES,
    ITEMS,
    MODELS,
    ROOM_TYPES,
    UNGROUPED,
    CarrierModel,
    ItemType,
    declared_model,
)
from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.phrases import resolve_room_type

_log = logging.getLogger(__name__)
# Two lengths closer than this are the same (walls that meet, a door on a wall).
EPS_M = 1e-6
# The least side of a declared carrier model's default size [m]: its panels, boards and legs must fit.
MIN_CARRIER_SIDE_M = 0.2
# What a shape's sizes are, for messages.
_SIZES = {"sphere": "(diameter)", "box": "(x, y, z)", "cylinder": "(diameter, height)"}


class SceneError(GodhsError):
    """A scene file breaks the format or a rule of homes; the message names file, line and rule."""


@dataclass(frozen=True)
class Room:
    """An axis-aligned room [m] with its type (ground truth)."""

    id: str
    type: str
    x: tuple[float, float]
    y: tuple[float, float]

    def contains(self, x: float, y: float, margin_m: float = 0.0) -> bool:
        """Whether (x, y) lies inside the room, ``margin_m`` away from its walls."""
        return (
            self.x[0] + margin_m - EPS_M <= x <= self.x[1] - margin_m + EPS_M
            and self.y[0] + margin_m - EPS_M <= y <= self.y[1] - margin_m + EPS_M
        )


@dataclass(frozen=True)
class Door:
    """An opening of ``width_m`` centred at ``at`` in the wall shared by two rooms."""

    rooms: tuple[str, str]
    at: tuple[float, float]
    width_m: float
    open: bool


@dataclass(frozen=True)
class Carrier:
    """A piece of furniture placed in a room."""

    id: str
    model: CarrierModel
    room: str
    pose: tuple[float, float, float]
    size_m: tuple[float, float, float]

    def footprint(self) -> list[tuple[float, float]]:
        """The corners of its footprint in the world [m], counter-clockwise."""
        x, y, yaw = self.pose
        length, width = self.size_m[0] / 2, self.size_m[1] / 2
        cos, sin = math.cos(yaw), math.sin(yaw)
        return [
            (x + dx * cos - dy * sin, y + dx * sin + dy * cos)
            for dx, dy in ((-length, -width), (length, -width), (length, width), (-length, width))
        ]


@dataclass(frozen=True)
class Item:
    """An item of a type, on or in a feature of a carrier."""

    type: str
    carrier: str
    feature: str


@dataclass(frozen=True)
class Scene:
    """A checked scene."""

    name: str
    description: str
    rooms: tuple[Room, ...]
    doors: tuple[Door, ...]
    carriers: tuple[Carrier, ...]
    items: tuple[Item, ...]
    start: tuple[float, float, float] | None
    source: str
    # The scene's own item types and carrier models (its ``item_types:`` and ``carrier_models:``).
    item_types: Mapping[str, ItemType] = field(default_factory=dict)
    carrier_models: Mapping[str, CarrierModel] = field(default_factory=dict)

    def item_type(self, name: str) -> ItemType:
        """The item type ``name``: the scene's own, else the catalogue's."""
        found = self.item_types.get(name) or ITEMS.get(name)
        if found is None:
            raise SceneError(f"{self.source}: no item type '{name}'", choices=[*ITEMS, *self.item_types])
        return found

    def room(self, room_id: str) -> Room:
        """The room called ``room_id``."""
        for room in self.rooms:
            if room.id == room_id:
                return room
        raise SceneError(f"{self.source}: no room '{room_id}'", choices=[r.id for r in self.rooms])

    def carrier(self, carrier_id: str) -> Carrier:
        """The carrier called ``carrier_id``."""
        for carrier in self.carriers:
            if carrier.id == carrier_id:
                return carrier
        raise SceneError(f"{self.source}: no carrier '{carrier_id}'", choices=[c.id for c in self.carriers])

    @property
    def bounds_m(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """((x_min, x_max), (y_min, y_max)) of all rooms."""
        return (
            (min(r.x[0] for r in self.rooms), max(r.x[1] for r in self.rooms)),
            (min(r.y[0] for r in self.rooms), max(r.y[1] for r in self.rooms)),
        )


# ---------------------------------------------------------------------------------------------
# Loading
# ---------------------------------------------------------------------------------------------


def schema() -> dict[str, Any]:
    """The JSON schema of scene files (shipped as ``godhs_bt/sim/scene.schema.json``)."""
    text = resources.files("godhs_bt.sim").joinpath("scene.schema.json").read_text(encoding="utf-8")
    loaded: dict[str, Any] = json.loads(text)
    return loaded


def bundled_scenes() -> dict[str, Path]:
    """The scenes shipped in the package (``godhs_bt/sim/scenes``), by name."""
    folder = resources.files("godhs_bt.sim").joinpath("scenes")
    if not folder.is_dir():
        return {}
    names = (item for item in folder.iterdir() if item.name.endswith(".yaml"))
    return {item.name.removesuffix(".yaml"): Path(str(item)) for item in names}


def find_scene(scene: str) -> tuple[Path | None, dict[str, Path]]:
    """Where the scene ``scene`` (a file, or the name of a bundled scene) is, and the bundled scenes.

    The path is None when ``scene`` is neither; nothing is parsed.
    """
    path = Path(scene)
    if path.is_file():
        return path, {}
    bundled = bundled_scenes()
    return bundled.get(scene.removesuffix(".yaml")), bundled


def find_scene_beside(scene: str, folder: Path) -> tuple[Path | None, dict[str, Path]]:
    """As :func:`find_scene`, for a scene named in a file of ``folder`` (a target file, a sweep):
    a path relative to that folder first."""
    relative = folder / scene
    return (relative, {}) if relative.is_file() else find_scene(scene)


def resolve_scene_path(scene: str) -> Path:
    """A scene given on the command line or in a spec: a file, or the name of a bundled scene."""
    path, bundled = find_scene(scene)
    if path is None:
        raise SceneError(f"no scene file '{scene}' (not a file, not a bundled scene)", choices=bundled)
    return path


def read_text(path: str | Path, what: str) -> str:
    """The text of a scene-related file; SceneError naming ``what`` and the path when it cannot be read."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"cannot read {what} {path}: {exc}") from None


def parse_yaml(text: str, source: str) -> Any:
    """Line-aware YAML of a scene-related file; SceneError with the line when it is not YAML."""
    try:
        return yaml_lines.load(text)
    except yaml_lines.YamlError as exc:
        raise SceneError(f"{source}:{exc.line}: {exc.problem}") from None


def load_scene(path: str | Path) -> Scene:
    """Load and check a scene file.

    Raises:
        SceneError: with the file, the line and the rule broken.
    """
    return loads_scene(read_text(path, "scene file"), str(path))


def loads_scene(text: str, source: str = "<scene>") -> Scene:
    """Check a scene given as YAML text (see :func:`load_scene`)."""
    document = parse_yaml(text, source)
    if document is None:
        raise SceneError(
            f"{source}: the scene is empty (nothing but blanks or comments): a scene is a mapping "
            "with rooms, doors, carriers and items"
        )
    _check_schema(document, source)
    return _build(document, source)


def _line(document: Any, path: Sequence[Any]) -> int:
    """The line of the value at ``path`` (keys and indices) in a line-aware document."""
    line, node = getattr(document, "line", 0), document
    for part in path:
        line_of = getattr(node, "line_of", None)
        if line_of is not None:
            line = line_of(part) or line
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            break
        line = getattr(node, "line", 0) or line
    return int(line)


def _check_schema(document: Any, source: str) -> None:
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema())
    errors = sorted(validator.iter_errors(document), key=lambda e: list(e.absolute_path))
    if errors:
        error = errors[0]
        where = "/".join(str(p) for p in error.absolute_path) or "the document"
        message = error.message
        if error.validator == "enum":
            # A name off the list, which the message lists (an opening written 'double door'): the
            # closest valid names too.
            valid = [str(v) for v in error.validator_value]
            close = difflib.get_close_matches(str(error.instance), valid, n=2, cutoff=0.6)
            message += f" (did you mean {', '.join(close)}?)" if close else ""
        raise SceneError(f"{source}:{_line(document, list(error.absolute_path))}: {where}: {message}")


def _build(document: Mapping[str, Any], source: str) -> Scene:
    def fail(path: Sequence[Any], rule: str, choices: Any = None) -> SceneError:
        return SceneError(f"{source}:{_line(document, path)}: {rule}", choices=choices)

    rooms: list[Room] = []
    for index, raw in enumerate(document["rooms"]):
        if raw["type"] not in ROOM_TYPES:
            raw = {**raw, "type": _room_type(raw, source, ["rooms", index, "type"], document, fail)}
        x, y = (float(raw["x"][0]), float(raw["x"][1])), (float(raw["y"][0]), float(raw["y"][1]))
        if x[1] - x[0] <= EPS_M or y[1] - y[0] <= EPS_M:
            raise fail(["rooms", index], f"room '{raw['id']}' must have x and y as [min, max] with min < max")
        if any(r.id == raw["id"] for r in rooms):
            raise fail(["rooms", index, "id"], f"room id '{raw['id']}' is used twice")
        room = Room(raw["id"], raw["type"], x, y)
        for other in rooms:
            if _overlap(room.x, other.x) > EPS_M and _overlap(room.y, other.y) > EPS_M:
                raise fail(["rooms", index], f"rooms overlap: '{room.id}' and '{other.id}'")
        rooms.append(room)
    by_id = {room.id: room for room in rooms}

    doors: list[Door] = []
    for index, raw in enumerate(document.get("doors", [])):
        first, second = raw["rooms"]
        for which, room_id in enumerate((first, second)):
            if room_id not in by_id:
                raise fail(["doors", index, "rooms", which], f"door between unknown room '{room_id}'", by_id)
        door = Door((first, second), (float(raw["at"][0]), float(raw["at"][1])), float(raw["width_m"]),
                    bool(raw.get("open", False)))  # fmt: skip
        problem = _door_problem(door, by_id[first], by_id[second])
        if problem:
            raise fail(["doors", index], problem)
        doors.append(door)

    start = document.get("start")
    start_pose = (float(start[0]), float(start[1]), float(start[2])) if start is not None else None
    first_room = rooms[0]
    if start_pose is not None:
        holding = [r for r in rooms if r.contains(start_pose[0], start_pose[1])]
        if not holding:
            raise fail(["start"], f"the start ({start_pose[0]:g}, {start_pose[1]:g}) is in no room")
        first_room = holding[0]
    unreachable = _unreachable(first_room.id, rooms, doors)
    if unreachable:
        raise fail(
            ["rooms", next(i for i, r in enumerate(rooms) if r.id == unreachable[0])],
            f"unreachable room: no door leads to '{unreachable[0]}' from '{first_room.id}'",
        )

    models = _declared_models(document, fail)
    item_types = _declared_items(document, fail, models)

    carriers: list[Carrier] = []
    for index, raw in enumerate(document.get("carriers", [])):
        model = models.get(raw["model"]) or MODELS.get(raw["model"])
        if model is None:
            rule = _unknown("carrier model", raw["model"], [*MODELS, *models], "carrier_models")
            raise fail(["carriers", index, "model"], rule, [*MODELS, *models])
        if raw["room"] not in by_id:
            raise fail(["carriers", index, "room"], f"carrier '{raw['id']}' is in an unknown room", by_id)
        if any(c.id == raw["id"] for c in carriers):
            raise fail(["carriers", index, "id"], f"carrier id '{raw['id']}' is used twice")
        size, pose = raw.get("size_m", model.size_m), raw["pose"]
        carrier = Carrier(
            raw["id"],
            model,
            raw["room"],
            (float(pose[0]), float(pose[1]), float(pose[2])),
            (float(size[0]), float(size[1]), float(size[2])),
        )
        home = by_id[carrier.room]
        if not all(home.contains(x, y) for x, y in carrier.footprint()):
            raise fail(
                ["carriers", index],
                f"carrier '{carrier.id}' is outside its room '{home.id}' or through a wall",
            )
        for placed in carriers:
            if footprints_overlap(carrier.footprint(), placed.footprint()):
                raise fail(["carriers", index], f"carriers overlap: '{carrier.id}' and '{placed.id}'")
        carriers.append(carrier)
    carriers_by_id = {carrier.id: carrier for carrier in carriers}

    items: list[Item] = []
    for index, raw in enumerate(document.get("items", [])):
        if raw["type"] not in ITEMS and raw["type"] not in item_types:
            rule = _unknown("item type", raw["type"], [*ITEMS, *item_types], "item_types")
            raise fail(["items", index, "type"], rule, [*ITEMS, *item_types])
        carrier_found = carriers_by_id.get(raw["carrier"])
        if carrier_found is None:
            rule = f"item on a carrier that does not exist: '{raw['carrier']}'"
            raise fail(["items", index, "carrier"], rule, carriers_by_id)
        if raw["feature"] not in carrier_found.model.features:
            rule = (
                f"item on a feature its carrier lacks: a {carrier_found.model.name} has no '{raw['feature']}'"
            )
            raise fail(["items", index, "feature"], rule, carrier_found.model.features)
        items.append(Item(raw["type"], raw["carrier"], raw["feature"]))

    return Scene(
        name=document["name"],
        description=document.get("description", ""),
        rooms=tuple(rooms),
        doors=tuple(doors),
        carriers=tuple(carriers),
        items=tuple(items),
        start=start_pose,
        source=source,
        item_types=item_types,
        carrier_models=models,
    )


class _Fail(Protocol):
    """The error for a rule broken at ``path`` of the document being checked (its file and line)."""

    def __call__(self, path: Sequence[Any], rule: str, choices: Any = None) -> SceneError: ...


def _room_type(
    raw: Mapping[str, Any], source: str, path: Sequence[Any], document: Mapping[str, Any], fail: _Fail
) -> str:
    """A room type the catalogue lacks: the known type it denotes, or itself, with a log line.

    A home may call a room what its people do (a pantry, a nursery, a mudroom): the type is read as
    the known type it names (:func:`godhs_bt.reasoning.phrases.resolve_room_type`), and a type that
    names none is kept as written, which the reasoner ranks as a room it knows nothing of. One
    that names none and is a near miss of a known type (``bathrom``) is an error.
    """
    written = str(raw["type"])
    known, how = resolve_room_type(written, ROOM_TYPES)
    where = f"{source}:{_line(document, path)}: room '{raw['id']}'"
    typo = difflib.get_close_matches(written, ROOM_TYPES, n=1, cutoff=0.8) if known is None else []
    if typo:
        raise fail(
            path, f"room '{raw['id']}' has an unknown type {written!r} (did you mean {typo[0]}?)", ROOM_TYPES
        )
    if known is None:
        _log.warning(
            "%s: the room type %r is none the reasoner knows (%s); its rooms are ranked as rooms it "
            "knows nothing of",
            where,
            written,
            ", ".join(ROOM_TYPES),
        )
        return written
    _log.info("%s: the room type %r is read as %s (%s)", where, written, known, how)
    return known


def _unknown(what: str, name: str, known: Sequence[str], section: str) -> str:
    """The rule for a name neither the catalogue nor the scene declares, with the closest names."""
    close = difflib.get_close_matches(name, known, n=3, cutoff=0.6)
    hint = f" (did you mean {', '.join(close)}?)" if close else ""
    return f"unknown {what} {name!r}{hint}: not in the catalogue, and the scene's {section}: declares no such"


def _declared_models(document: Mapping[str, Any], fail: _Fail) -> dict[str, CarrierModel]:
    """The scene's ``carrier_models:``, checked (schema-valid already)."""
    models: dict[str, CarrierModel] = {}
    for name, raw in document.get("carrier_models", {}).items():
        where = ["carrier_models", name]
        if name in MODELS:
            rule = f"carrier model '{name}' is in the catalogue already: use it, or name yours otherwise"
            raise fail(where, rule)
        if name in ITEMS:
            raise fail(
                where, f"carrier model '{name}' is the name of a catalogue item type: labels would clash"
            )
        opening = "" if raw["opening"] == "none" else str(raw["opening"])
        features = tuple(str(f) for f in raw["features"])
        if opening and "inside" not in features:
            rule = (
                f"carrier model '{name}' has a {opening.replace('_', ' ')}, which opens onto an inside: "
                "add 'inside'"
            )
            raise fail([*where, "features"], rule)
        size = tuple(float(v) for v in raw["size_m"])
        if min(size) < MIN_CARRIER_SIDE_M:
            rule = (
                f"carrier model '{name}': every side of size_m must be at least {MIN_CARRIER_SIDE_M:g} m "
                f"(its panels, boards and legs must fit), got {list(size)}"
            )
            raise fail([*where, "size_m"], rule)
        models[name] = declared_model(name, features, (size[0], size[1], size[2]), opening)
    return models


def _declared_items(
    document: Mapping[str, Any], fail: _Fail, models: Mapping[str, CarrierModel]
) -> dict[str, ItemType]:
    """The scene's ``item_types:``, checked (schema-valid already)."""
    items: dict[str, ItemType] = {}
    for name, raw in document.get("item_types", {}).items():
        where = ["item_types", name]
        if name in ITEMS:
            rule = f"item type '{name}' is in the catalogue already: use it, or name yours otherwise"
            raise fail(where, rule)
        if name in MODELS or name in models:
            raise fail(where, f"item type '{name}' is the name of a carrier model: labels would clash")
        shape, size = str(raw["shape"]), tuple(float(v) for v in raw["size_m"])
        if len(size) != ITEM_SHAPES[shape]:
            rule = (
                f"item type '{name}': a {shape} takes {ITEM_SHAPES[shape]} size(s) {_SIZES[shape]} [m], "
                f"got {len(size)}"
            )
            raise fail([*where, "size_m"], rule)
        category = str(raw.get("category", UNGROUPED))
        if category not in ITEM_CATEGORIES:
            rule = f"item type '{name}' has an unknown category {category!r}"
            raise fail([*where, "category"], rule, ITEM_CATEGORIES)
        rgba = [float(v) for v in raw["rgba"]] + [1.0] * (4 - len(raw["rgba"]))
        like = tuple(str(v) for v in raw.get("like", ()))
        items[name] = ItemType(name, shape, size, (rgba[0], rgba[1], rgba[2], rgba[3]), category, like)
    return items


def _overlap(a: tuple[float, float], b: tuple[float, float]) -> float:
    return min(a[1], b[1]) - max(a[0], b[0])


def _door_problem(door: Door, first: Room, second: Room) -> str | None:
    """Why the door is not on a wall the two rooms share, or None."""
    names = f"'{first.id}' and '{second.id}'"
    off_wall = f"door not on the wall shared by {names}"
    half = door.width_m / 2
    # A shared wall is where one room's max edge meets the other's min edge along one axis ("x" or
    # "y"); the door must lie on that line and fit in the stretch the rooms share along the other.
    for axis, along in (("x", "y"), ("y", "x")):
        for a, b in ((first, second), (second, first)):
            wall = getattr(a, axis)[1]
            if abs(wall - getattr(b, axis)[0]) > EPS_M:
                continue
            a_along, b_along = getattr(a, along), getattr(b, along)
            shared = (max(a_along[0], b_along[0]), min(a_along[1], b_along[1]))
            if shared[1] - shared[0] <= EPS_M:
                continue
            on_wall = door.at[0] if axis == "x" else door.at[1]
            position = door.at[1] if axis == "x" else door.at[0]
            if abs(on_wall - wall) > EPS_M:
                return f"{off_wall}: that wall is at {axis} = {wall:g}"
            if position - half < shared[0] - EPS_M or position + half > shared[1] + EPS_M:
                return f"{off_wall}: it must fit in {along} {shared[0]:g} .. {shared[1]:g}"
            return None
    return f"door not on a wall shared by its two rooms: {names} share no wall"


def _unreachable(start: str, rooms: Sequence[Room], doors: Sequence[Door]) -> list[str]:
    """The rooms no chain of doors leads to from ``start``, in file order."""
    reached, frontier = {start}, [start]
    while frontier:
        room = frontier.pop()
        for door in doors:
            if room in door.rooms:
                other = door.rooms[1] if door.rooms[0] == room else door.rooms[0]
                if other not in reached:
                    reached.add(other)
                    frontier.append(other)
    return [r.id for r in rooms if r.id not in reached]


def footprints_overlap(a: Sequence[tuple[float, float]], b: Sequence[tuple[float, float]]) -> bool:
    """Whether two convex polygons' interiors overlap (separating axis test)."""
    for polygon in (a, b):
        for i in range(len(polygon)):
            (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % len(polygon)]
            normal = (y1 - y2, x2 - x1)
            a_proj = [normal[0] * x + normal[1] * y for x, y in a]
            b_proj = [normal[0] * x + normal[1] * y for x, y in b]
            if max(a_proj) <= min(b_proj) + EPS_M or max(b_proj) <= min(a_proj) + EPS_M:
                return False
    return True
