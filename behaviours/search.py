"""What the search's levels rank, from what the robot mapped: NameRooms, RoomCarriers, CarrierFeatures.

GODHS asks the language model to rank rooms, carriers and features by their names (Algorithm
1, lines 9-17). The robot's map names rooms by segmentation label (``room_3``) and carriers by
class and instance (``fridge_1``); these behaviours turn that into the lists the ranked
expansions of trees/godhs.yaml walk:

* ``NameRooms`` names each segmented room by its inferred type and a number (``kitchen_1``,
  ``bathroom_2``), as a person would, so that ``sort_rooms`` reads what each room is; a room of
  unknown type keeps its label. It writes the names, what was seen in each, and per name the
  room's ID, type and a goal to drive to.
* ``RoomCarriers`` lists the carriers of one named room, in the order found.
* ``CarrierFeatures`` gives one carrier's class and the features its model has.
"""

from __future__ import annotations

from typing import Any

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.params import Key, Param

from .mapping import room_id

FEATURES = ("top", "bottom", "sides", "inside")


class NameRooms(Behaviour):
    """Name the segmented rooms by their inferred types: ``kitchen_1``, ``bedroom_1``, ``bedroom_2``.

    Rooms of one type are numbered by size, largest first; a room of type ``unknown`` keeps its
    ID (``room_3``). SUCCESS with ``names`` (largest room first), ``objects`` (name -> the labels
    seen there, for ``sort_rooms``) and ``index`` (name -> {id, type, goal: the room's centroid
    [x, y]}); FAILURE when there are no rooms or no room types yet (SegmentRooms and
    InferRoomTypes first).
    """

    type_id = "NameRooms"
    keys = (
        Key("rooms", "read", "the rooms (RoomSegmentation)", default="{rooms}"),
        Key("room_types", "read", "room ID -> its inferred type", default="{room_types}"),
        Key("room_objects", "read", "room ID -> the labels seen in it", default="{room_objects}"),
        Key("names", "write", "the rooms' names, largest room first", default="{room_names}", log=True),
        Key("objects", "write", "room name -> the labels seen in it", default="{named_room_objects}"),
        Key("index", "write", "room name -> {id, type, goal}", default="{room_index}", log=True),
    )

    def update(self) -> Status:
        rooms = self.read("rooms", None)
        types = self.read("room_types", None)
        if rooms is None or types is None:
            self.feedback_message = (
                f"no rooms at {self.key_name('rooms')} or no room types at {self.key_name('room_types')} "
                "(SegmentRooms and InferRoomTypes first)"
            )
            return Status.FAILURE
        seen: dict[str, list[str]] = self.read("room_objects", None) or {}
        counts: dict[str, int] = {}
        index: dict[str, dict[str, Any]] = {}
        objects: dict[str, list[str]] = {}
        for region in sorted(rooms.rooms, key=lambda r: -r.area_m2):
            rid = room_id(region.label)
            kind = str(types.get(rid, "unknown"))
            if kind == "unknown":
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
        index = self.read("index", None) or {}
        entry = index.get(self.p.room)
        if entry is None:
            self.feedback_message = (
                f"no room {self.p.room} named (NameRooms first); named: {', '.join(index) or 'none'}"
            )
            return Status.FAILURE
        carriers = self.read("carriers", None)
        ids = [c.id for c in carriers.in_room(entry["id"])] if carriers is not None else []
        self.write("room_type", entry["type"] if entry["type"] != "unknown" else "")
        self.write("goal", list(entry["goal"]))
        self.write("ids", ids)
        if not ids:
            self.feedback_message = f"{self.p.room} holds no carrier: nothing to search there"
            return Status.FAILURE
        self.feedback_message = f"{self.p.room}: {', '.join(ids)}"
        return Status.SUCCESS


class CarrierFeatures(Behaviour):
    """One carrier's class and the features its model has (the catalogue's; all four for a class
    the catalogue does not know): SUCCESS; FAILURE when the carrier is not in the list."""

    type_id = "CarrierFeatures"
    params = (Param("carrier", str, "the carrier's ID (fridge_1)"),)
    keys = (
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key("label", "write", "the carrier's class (fridge)", default="{carrier_label}"),
        Key("features", "write", "the features its model has", default="{carrier_features}"),
    )

    def update(self) -> Status:
        carriers = self.read("carriers", None)
        instance = carriers.instances.get(self.p.carrier) if carriers is not None else None
        if instance is None:
            known = ", ".join(sorted(carriers.instances)) if carriers is not None else "none"
            self.feedback_message = f"no carrier {self.p.carrier} in the carrier list; it holds {known}"
            return Status.FAILURE
        model = carriers.models.get(instance.label)
        features = list(model.features) if model is not None else list(FEATURES)
        self.write("label", instance.label)
        self.write("features", features)
        self.feedback_message = f"{self.p.carrier}: a {instance.label} ({', '.join(features)})"
        return Status.SUCCESS
