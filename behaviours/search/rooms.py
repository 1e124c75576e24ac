"""The rooms the search ranks, from what the robot mapped: NameRooms and RoomCarriers.

GODHS asks the language model to rank rooms by their names (Algorithm 1, line 9). The robot's map
names rooms by segmentation label (``room_3``); ``NameRooms`` names each by its inferred type and a
number (``kitchen_1``, ``bathroom_2``), as a person would, so that ``sort_rooms`` reads what each
room is, and indexes the names; ``RoomCarriers`` lists the carriers of one named room, in the
order found.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, TypedDict

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.mapping.records import room_id
from godhs_bt.params import Key, Param

if TYPE_CHECKING:
    from godhs_bt.mapping.instances import CarrierMap
    from godhs_bt.mapping.rooms import RoomSegmentation

UNKNOWN = "unknown"


class RoomEntry(TypedDict):
    """A named room in NameRooms' index: its ID on the map, its type and a goal to drive to [x, y] [m]."""

    id: str
    type: str
    goal: list[float]


class NameRooms(Behaviour):
    """Name the segmented rooms by their inferred types: ``kitchen_1``, ``bedroom_1``, ``bedroom_2``.

    Rooms of one type are numbered by size, largest first; a room of type ``unknown`` keeps its
    ID (``room_3``). SUCCESS with ``names`` (largest room first), ``objects`` (name -> the labels
    seen there, for ``sort_rooms``) and ``index`` (name -> {id, type, goal: the room's centroid
    [x, y]}); FAILURE before it starts when there are no rooms or no room types yet.
    """

    type_id = "NameRooms"
    keys = (
        Key("rooms", "read", "the rooms (RoomSegmentation)", default="{rooms}", written_by="SegmentRooms"),
        Key(
            "room_types",
            "read",
            "the room types (room ID -> its inferred type)",
            default="{room_types}",
            written_by="InferRoomTypes",
        ),
        Key("room_objects", "read", "room ID -> the labels seen in it", default="{room_objects}"),
        Key("names", "write", "the rooms' names, largest room first", default="{room_names}", log=True),
        Key("objects", "write", "room name -> the labels seen in it", default="{named_room_objects}"),
        Key("index", "write", "room name -> {id, type, goal}", default="{room_index}", log=True),
    )

    def update(self) -> Status:
        rooms: RoomSegmentation = self.read("rooms")
        types: dict[str, str] = self.read("room_types")
        seen: dict[str, list[str]] = self.read("room_objects", None) or {}
        counts: dict[str, int] = {}
        index: dict[str, RoomEntry] = {}
        objects: dict[str, list[str]] = {}
        for region in sorted(rooms.rooms, key=lambda r: -r.area_m2):
            rid = room_id(region.label)
            kind = str(types.get(rid, UNKNOWN))
            if kind == UNKNOWN:
                name = rid
            else:
                counts[kind] = counts.get(kind, 0) + 1
                name = f"{kind}_{counts[kind]}"
            index[name] = {
                "id": rid,
                "type": kind,
                "goal": [round(float(region.centroid_m[0]), 3), round(float(region.centroid_m[1]), 3)],
            }
            objects[name] = list(seen.get(rid, []))
        self.write("names", list(index))
        self.write("objects", objects)
        self.write("index", index)
        self.feedback_message = ", ".join(f"{name} ({entry['id']})" for name, entry in index.items())
        return Status.SUCCESS


def named_room_carriers(node: Behaviour, room: str) -> tuple[RoomEntry | None, list[str]]:
    """The entry of the room named ``room`` in ``node``'s ``index`` key (NameRooms') and the IDs of
    the carriers in it of its ``carriers`` key; (None, []) with the reason in ``node``'s feedback
    when no room has that name."""
    index: dict[str, RoomEntry] = node.read("index", None) or {}
    entry = index.get(room)
    if entry is None:
        node.feedback_message = f"no room {room} named (NameRooms first); named: {', '.join(index) or 'none'}"
        return None, []
    carriers: CarrierMap | None = node.read("carriers", None)
    return entry, [c.id for c in carriers.in_room(entry["id"])] if carriers is not None else []


class RoomCarriers(Behaviour):
    """The carriers of one named room, from the carrier list: SUCCESS with their IDs in the order
    found, the room's type and its goal; FAILURE when the room is not named (NameRooms first) or
    holds no carrier (nothing to search there)."""

    type_id = "RoomCarriers"
    params = (Param("room", str, "the room's name (kitchen_1)"),)
    keys = (
        Key("index", "read", "room name -> {id, type, goal}", default="{room_index}"),
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key("ids", "write", "the room's carrier IDs", default="{room_carriers}", log=True),
        Key("room_type", "write", "the room's type", default="{room_type}"),
        Key("goal", "write", "where to drive to reach the room [x, y]", default="{room_goal}"),
    )

    def update(self) -> Status:
        entry, ids = named_room_carriers(self, self.p.room)
        if entry is None:
            return Status.FAILURE
        self.write("room_type", entry["type"] if entry["type"] != UNKNOWN else "")
        self.write("goal", list(entry["goal"]))
        self.write("ids", ids)
        if not ids:
            self.feedback_message = f"{self.p.room} holds no carrier: nothing to search there"
            return Status.FAILURE
        self.feedback_message = f"{self.p.room}: {', '.join(ids)}"
        return Status.SUCCESS
