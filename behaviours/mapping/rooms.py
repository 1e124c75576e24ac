"""The rooms R of Algorithm 1 and their types: SegmentRooms and InferRoomTypes.

``SegmentRooms`` cuts the robot's own grid into rooms (:func:`godhs_bt.mapping.rooms.segment_rooms`)
and gives every carrier and item its room. ``InferRoomTypes`` asks one ``infer_room`` query per
room with the labels seen in it (:func:`godhs_bt.mapping.room_types.room_objects`), on the
session's query threads, and types a room shaped or placed like a corridor by that rule
(:func:`godhs_bt.mapping.room_types.passages`). Both log what ``godhs-bt map show`` draws as a
``map`` event: the rooms, then their types.
"""

from __future__ import annotations

import time
from concurrent.futures import Future
from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.events import Error, Map
from godhs_bt.mapping.records import room_id, room_records
from godhs_bt.params import Key, Param

from ..reasoning.ask import emit_answer, model_name, submit
from .common import CARRIERS, ITEMS

if TYPE_CHECKING:
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.instances import CarrierMap, ItemMap
    from godhs_bt.mapping.rooms import RoomSegmentation
    from godhs_bt.reasoning.pipeline import Answer

_ROOMS = Key("rooms", "read", "the rooms (RoomSegmentation)", default="{rooms}", written_by="SegmentRooms")


class SegmentRooms(Behaviour):
    """Cut the grid's free space into rooms, and give each carrier and item its room; SUCCESS at once.

    The rooms R of Algorithm 1 come from the robot's own map (:func:`~godhs_bt.mapping.rooms.segment_rooms`),
    the detected carriers' footprints taken as obstacles (the LiDAR passes over beds and bathtubs);
    a room's ID is ``room_<label>``. A carrier's centre lies in its own footprint, an obstacle, so it
    gets the room whose floor lies nearest, within ``carrier_room_m``. FAILURE with the reason when
    there is no grid (before it starts) or it holds no room.
    """

    type_id = "SegmentRooms"
    params = (
        Param(
            "max_door_width_m",
            float,
            "the widest gap in a wall that is a doorway [m]",
            default=2.5,
            minimum=0.1,
        ),
        Param(
            "min_room_area_m2", float, "a smaller part is no room of its own [m²]", default=2.0, minimum=0.1
        ),
        Param(
            "carrier_room_m",
            float,
            "a carrier's centre lies at most this far from its room's floor [m]",
            default=1.0,
            minimum=0.0,
        ),
    )
    keys = (
        Key(
            "grid",
            "read",
            "the occupancy grid (OccupancyGrid)",
            default="{grid}",
            written_by="Explore or UpdateMap",
        ),
        Key("rooms", "write", "the rooms (RoomSegmentation)", default="{rooms}"),
        Key("room_ids", "write", "the rooms' IDs, largest room first", default="{room_ids}", log=True),
        CARRIERS,
        ITEMS,
    )

    def update(self) -> Status:
        from godhs_bt.mapping.rooms import segment_rooms

        grid: OccupancyGrid = self.read("grid")
        carriers: CarrierMap | None = self.read("carriers", None)
        items: ItemMap | None = self.read("items", None)
        rooms = segment_rooms(
            grid,
            max_door_width_m=self.p.max_door_width_m,
            min_room_area_m2=self.p.min_room_area_m2,
            furniture_m=[c.footprint() for c in carriers.instances.values()] if carriers is not None else (),
        )
        if not rooms.rooms:
            self.feedback_message = "the map holds no room: no free area is enclosed (explore first)"
            return Status.FAILURE
        self.write("rooms", rooms)
        self.write("room_ids", [room_id(r.label) for r in rooms.rooms])

        def room_of(x: float, y: float) -> str | None:
            region = rooms.nearest_room(x, y, self.p.carrier_room_m)
            return room_id(region.label) if region is not None else None

        if carriers is not None:
            carriers.assign_rooms(room_of)
            self.write("carriers", carriers)
        if items is not None:
            items.assign_rooms(room_of)
            self.write("items", items)
        self.events.emit(Map(node=self.name, rooms=room_records(rooms)))
        shown = ", ".join(f"{room_id(r.label)} {r.area_m2:.0f} m²" for r in rooms.rooms[:8])
        self.feedback_message = f"{len(rooms.rooms)} rooms: {shown}" + (
            ", ..." if len(rooms.rooms) > 8 else ""
        )
        return Status.SUCCESS


class InferRoomTypes(Behaviour):
    """InferRoom for every segmented room: the room's type from the carriers and items seen in it.

    One ``infer_room`` query per room (the labels seen in it as ``objects``, ``candidates`` the
    room types), asked together on the session's query threads: RUNNING until all are answered,
    then SUCCESS with room ID -> type written. A room where nothing was detected is not asked
    about (a model would only guess): its type is the explicit ``unknown``. A room shaped or placed
    like a corridor (:mod:`godhs_bt.mapping.room_types`) is a corridor by that rule, when
    ``corridor`` is a candidate, and not asked about: the objects in a corridor (a shelf, a coat
    rack) say little, and a model told only them names the room they suggest, but a corridor is
    what its shape and place make it. FAILURE with the reason when a query fails or no answer came
    within ``timeout_s``; a model that cannot be reached gives each room the first candidate (the
    pipeline's fallback), logged as an error.
    """

    type_id = "InferRoomTypes"
    params = (
        Param(
            "candidates",
            list,
            "the room types to choose from ([]: every room type of the catalogue)",
            default=[],
        ),
        Param("timeout_s", float, "wall-clock time to wait for all answers [s]", default=120.0, minimum=0.0),
    )
    keys = (
        _ROOMS,
        Key("carriers", "read", "the carrier list (CarrierMap), rooms assigned", default="{carrier_map}"),
        Key("items", "read", "the item sightings (ItemMap), rooms assigned", default="{items_seen}"),
        Key("room_types", "write", "room ID -> its inferred type", default="{room_types}", log=True),
        Key("room_objects", "write", "room ID -> the labels seen in it", default="{room_objects}", log=True),
    )

    UNKNOWN = "unknown"

    # Until the node first runs: the queries are asked in initialise, each time it starts.
    _futures: dict[str, Future[Answer]] | None = None

    def initialise(self) -> None:
        from godhs_bt.mapping.room_types import CORRIDOR, passages, room_objects
        from godhs_bt.reasoning.query import Query

        self._futures = {}
        self._started = time.monotonic()
        rooms: RoomSegmentation = self.read("rooms")
        carriers: CarrierMap | None = self.read("carriers", None)
        self._objects = room_objects(rooms, carriers, self.read("items", None))
        self._shaped: dict[str, str] = {}
        if self.services.llm is None:
            return
        candidates = tuple(str(c) for c in self.p.candidates)
        if not candidates:
            from godhs_bt.catalogue import ROOM_TYPES

            candidates = ROOM_TYPES
        self._model = model_name(self.services)
        if CORRIDOR in candidates:
            self._shaped = dict.fromkeys(passages(rooms, carriers), CORRIDOR)
        for room, labels in self._objects.items():
            if not labels or room in self._shaped:
                continue
            query = Query("infer_room", candidates, objects=tuple(labels))
            self._futures[room] = submit(self.services, query)

    def update(self) -> Status:
        from godhs_bt.reasoning.query import ModelUnreachable

        futures = self._futures
        assert futures is not None
        if self.services.llm is None:
            self.feedback_message = (
                "InferRoomTypes needs a language model: run the tree with one (services.llm)"
            )
            return Status.FAILURE
        pending = [room for room, future in futures.items() if not future.done()]
        waited = time.monotonic() - self._started
        if pending:
            if waited > self.p.timeout_s:
                self.feedback_message = (
                    f"no answer from {self._model} for {', '.join(pending)} within {self.p.timeout_s:g} s"
                )
                self.events.emit(Error(node=self.name, message=self.feedback_message))
                return Status.FAILURE
            self.feedback_message = (
                f"asking {self._model} about {len(pending)} of {len(futures)} rooms ({waited:.1f} s)"
            )
            return Status.RUNNING
        types: dict[str, str] = {}
        for room in self._objects:
            future = futures.get(room)
            if future is None:
                types[room] = self._shaped.get(room, self.UNKNOWN)
                continue
            try:
                answer = future.result()
            except ModelUnreachable as exc:
                self.events.emit(Error(node=self.name, message=str(exc)))
                types[room] = str(self.p.candidates[0]) if self.p.candidates else self.UNKNOWN
                continue
            except Exception as exc:  # the pipeline never raises for a bad reply; this is a real failure
                self.feedback_message = f"infer_room for {room} failed: {type(exc).__name__}: {exc}"
                self.events.emit(Error(node=self.name, message=self.feedback_message))
                return Status.FAILURE
            emit_answer(self.events, self.name, "infer_room", waited, answer, room=room)
            types[room] = answer.answer[0] if answer.answer else self.UNKNOWN
        self.write("room_objects", self._objects)
        self.write("room_types", types)
        self.events.emit(Map(node=self.name, room_types=types))
        self.feedback_message = ", ".join(f"{room} {kind}" for room, kind in types.items())
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        for future in (self._futures or {}).values():
            self.services.pending_queries.discard(future)
            if new_status == Status.INVALID:
                future.cancel()
