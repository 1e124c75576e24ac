"""What a room's type is inferred from: the labels seen in it, and, for a corridor, its shape and place.

GODHS types each room of its own map by asking the language model which room type the objects
seen in it suggest (Algorithm 1, lines 11-12). The question needs the labels seen in each room
(:func:`room_objects`: the carriers' models and the items' types assigned to it). A corridor is
the exception: the objects in one (a shelf, a coat rack) say little, and a model told only them
names the room they suggest, whereas a corridor is what its shape and place make it. So a room is
a corridor by rule (:func:`passages`), and not asked about, when it is

* shaped like one (:func:`corridor_shaped`): at least :data:`CORRIDOR_ELONGATION` times longer
  than wide, no wider than :data:`CORRIDOR_MAX_WIDTH_M`, with doorways into
  :data:`CORRIDOR_MIN_NEIGHBOURS` rooms or more (a narrow laundry room has one); or
* placed like one (:func:`hub`): the room most others open into (:data:`HUB_MIN_NEIGHBOURS` or
  more), kept clear (at most one carrier per :data:`HUB_M2_PER_CARRIER` m²: a passage is kept
  clear; a living room that many rooms open into is furnished).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.mapping.records import room_id

if TYPE_CHECKING:
    from godhs_bt.mapping.instances import CarrierMap, ItemMap
    from godhs_bt.mapping.rooms import RoomRegion, RoomSegmentation

CORRIDOR = "corridor"
# A corridor by its shape: at least this many times longer than wide, and no wider than this [m],
# opening into this many rooms or more.
CORRIDOR_ELONGATION = 3.0
CORRIDOR_MAX_WIDTH_M = 2.2
CORRIDOR_MIN_NEIGHBOURS = 3
# A corridor by its place: opening into this many rooms or more, with at most one carrier per this
# many square metres.
HUB_MIN_NEIGHBOURS = 4
HUB_M2_PER_CARRIER = 8.0


def room_objects(
    rooms: RoomSegmentation, carriers: CarrierMap | None, items: ItemMap | None
) -> dict[str, list[str]]:
    """Room ID -> the labels seen in it: its carriers' models, then its items' types, as found."""
    objects: dict[str, list[str]] = {room_id(r.label): [] for r in rooms.rooms}
    for room, labels in objects.items():
        if carriers is not None:
            labels += [c.label for c in carriers.in_room(room)]
        if items is not None:
            labels += [s.label for s in items.in_room(room)]
    return objects


def neighbours(rooms: RoomSegmentation, room: RoomRegion) -> int:
    """How many rooms a room touches cell to cell: through a doorway (walls lie between rooms)."""
    import numpy as np
    from scipy import ndimage

    near = ndimage.binary_dilation(rooms.labels == room.label)
    return len(set(np.unique(rooms.labels[near]).tolist()) - {0, room.label})


def corridor_shaped(rooms: RoomSegmentation, room: RoomRegion) -> bool:
    """Whether a room is a corridor by its shape: long and narrow (along its cells' principal
    axis), with doorways into ``CORRIDOR_MIN_NEIGHBOURS`` rooms or more."""
    import numpy as np

    resolution_m = rooms.grid.resolution_m
    cells = room.cells.astype(float) * resolution_m
    if len(cells) < 3:
        return False
    centred = cells - cells.mean(axis=0)
    _, vectors = np.linalg.eigh(np.cov(centred.T))
    along = centred @ vectors[:, -1]
    length = float(along.max() - along.min()) + resolution_m
    width = room.area_m2 / length
    if length < CORRIDOR_ELONGATION * width or width > CORRIDOR_MAX_WIDTH_M:
        return False
    return neighbours(rooms, room) >= CORRIDOR_MIN_NEIGHBOURS


def hub(rooms: RoomSegmentation, room: RoomRegion, carriers: int) -> bool:
    """Whether a room holding ``carriers`` carriers is a corridor by its place: the room most
    others open into, kept clear (``HUB_MIN_NEIGHBOURS`` rooms or more, at most one carrier per
    ``HUB_M2_PER_CARRIER``)."""
    return carriers * HUB_M2_PER_CARRIER <= room.area_m2 and neighbours(rooms, room) >= HUB_MIN_NEIGHBOURS


def passages(rooms: RoomSegmentation, carriers: CarrierMap | None) -> list[str]:
    """The IDs of the rooms that are corridors by their shape or their place, largest room first."""

    def passage(region: RoomRegion) -> bool:
        held = len(carriers.in_room(room_id(region.label))) if carriers is not None else 0
        return corridor_shaped(rooms, region) or hub(rooms, region, held)

    return [room_id(r.label) for r in rooms.rooms if passage(r)]


__all__ = [
    "CORRIDOR",
    "CORRIDOR_ELONGATION",
    "CORRIDOR_MAX_WIDTH_M",
    "CORRIDOR_MIN_NEIGHBOURS",
    "HUB_M2_PER_CARRIER",
    "HUB_MIN_NEIGHBOURS",
    "corridor_shaped",
    "hub",
    "neighbours",
    "passages",
    "room_objects",
]
