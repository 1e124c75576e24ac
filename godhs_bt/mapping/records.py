"""The robot's map as plain data: room IDs, and the rooms and carriers as records.

The search ranks rooms and carriers by what the robot mapped, a person reads in the episode log
what it found, and ``godhs-bt map show`` draws it: all three read these records, never the
mapping's objects. A room is named by its segmentation label (``room_3``) wherever it appears.
Coordinates are rounded to the millimetre, so that a record reads (and compares) the same on
every machine.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from godhs_bt.mapping.instances import CarrierMap
    from godhs_bt.mapping.rooms import RoomSegmentation


def room_id(label: int) -> str:
    """The ID of the room with segmentation label ``label``."""
    return f"room_{label}"


def carrier_records(carriers: CarrierMap) -> list[dict[str, Any]]:
    """The carrier list as plain data: ID, model, room, centre and box size [m], footprint [m]."""
    return [
        {
            "id": c.id,
            "model": c.label,
            "room": c.room,
            "xy": [round(float(c.center[0]), 3), round(float(c.center[1]), 3)],
            "size_m": [round(float(v), 3) for v in (c.box_max - c.box_min)],
            "footprint": [[round(float(x), 3), round(float(y), 3)] for x, y in c.footprint()],
        }
        for c in carriers.instances.values()
    ]


def room_records(rooms: RoomSegmentation) -> list[dict[str, Any]]:
    """The rooms as plain data: ID, area [m²], centroid [m] and outline [m]."""
    return [
        {
            "id": room_id(r.label),
            "area_m2": round(r.area_m2, 2),
            "centroid": [round(r.centroid_m[0], 3), round(r.centroid_m[1], 3)],
            "polygon": [[round(x, 3), round(y, 3)] for x, y in r.polygon_m],
        }
        for r in rooms.rooms
    ]


__all__ = ["carrier_records", "room_id", "room_records"]
