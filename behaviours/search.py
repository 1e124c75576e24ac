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
* ``MarkSearched`` logs what the search starts (a carrier, a feature region) as a ``search``
  event, from which :func:`godhs_bt.metrics.search_rates` counts R_r, R_c and R_i.
"""

from __future__ import annotations

from typing import Any

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.params import Key, Param
from godhs_bt.vocabulary import FEATURES

from .mapping import room_id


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


def named_room_carriers(node: Behaviour, room: str) -> tuple[dict[str, Any] | None, list[str]]:
    """The entry of the room named ``room`` in ``node``'s ``index`` key (NameRooms') and the IDs of
    the carriers in it of its ``carriers`` key; (None, []) with the reason in ``node``'s feedback
    when no room has that name."""
    index = node.read("index", None) or {}
    entry = index.get(room)
    if entry is None:
        node.feedback_message = f"no room {room} named (NameRooms first); named: {', '.join(index) or 'none'}"
        return None, []
    carriers = node.read("carriers", None)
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
        self.write("room_type", entry["type"] if entry["type"] != "unknown" else "")
        self.write("goal", list(entry["goal"]))
        self.write("ids", ids)
        if not ids:
            self.feedback_message = f"{self.p.room} holds no carrier: nothing to search there"
            return Status.FAILURE
        self.feedback_message = f"{self.p.room}: {', '.join(ids)}"
        return Status.SUCCESS


class CarrierFeatures(Behaviour):
    """One carrier's class and the features its model has (as the carrier list's models give them,
    a scene's own among them; all four for a class they lack): SUCCESS; FAILURE when the carrier is
    not in the list."""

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


class MarkSearched(Behaviour):
    """Log that the search starts a carrier (``level: carrier``, when its first feature inspection
    starts) or a feature region (``level: region``, when its first view pose is executed), as a
    ``search`` event with the carrier's ID, class and centre: what the metrics count. SUCCESS;
    FAILURE when the carrier is not in the list."""

    type_id = "MarkSearched"
    params = (
        Param("level", str, "what starts: a carrier or a feature region", choices=("carrier", "region")),
        Param("carrier", str, "the carrier's ID (fridge_1)"),
        Param("feature", str, "the feature, for a region", default=""),
    )
    keys = (Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),)

    def update(self) -> Status:
        carriers = self.read("carriers", None)
        instance = carriers.instances.get(self.p.carrier) if carriers is not None else None
        if instance is None:
            self.feedback_message = f"no carrier {self.p.carrier} in the carrier list"
            return Status.FAILURE
        centre = (instance.box_min[:2] + instance.box_max[:2]) / 2
        what = {"level": self.p.level, "carrier": self.p.carrier, "model": instance.label}
        if self.p.level == "region":
            what["feature"] = self.p.feature
        self.events.emit("search", node=self.name, **what, xy=[round(float(v), 3) for v in centre])
        self.feedback_message = f"searching {self.p.carrier} {self.p.feature}".rstrip()
        return Status.SUCCESS


ORDERS = ("given", "random", "exploration", "sweep", "nearest")


class Order(Behaviour):
    """Order rooms or carriers without a language model: the baselines' rankings.

    ``by`` is ``given`` (as listed), ``random`` (shuffled, from ``seed`` and the items, so that an
    episode repeats), ``exploration`` (in the order first seen: a room by its first carrier seen),
    ``sweep`` (carriers by their bearing round ``around``, counter-clockwise from +x: a spatial
    sweep of the room) or ``nearest`` (carriers by the length of the base's path from where it
    stands, on the occupancy grid; those it cannot reach last, nearest first). ``items`` empty:
    every carrier of the list; ``exclude``: items left out (those already searched). SUCCESS with
    ``ranking``; FAILURE when an order that looks items up (``exploration``, ``sweep``,
    ``nearest``) is given one that is neither a named room nor a carrier of the list.
    """

    type_id = "Order"
    params = (
        Param("items", list, "the rooms' names or carriers' IDs to order ([]: every carrier)", default=[]),
        Param("by", str, "the order", default="given", choices=ORDERS),
        Param("seed", int, "the random order's seed", default=0),
        Param("exclude", list, "items to leave out (those searched)", default=[]),
        Param("around", list, "the sweep's centre [x, y] ([]: the items' mean)", default=[]),
    )
    keys = (
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key("index", "read", "room name -> {id, type, goal} (NameRooms)", default="{room_index}"),
        Key("grid", "read", "the occupancy grid (for nearest)", default="{grid}"),
        Key("ranking", "write", "the items in order", default="{ranking}", log=True),
    )

    def update(self) -> Status:
        import math
        import random

        carriers = self.read("carriers", None)
        instances = carriers.instances if carriers is not None else {}
        index = self.read("index", None) or {}
        items = [str(i) for i in self.p.items] or list(instances)
        items = [i for i in items if i not in {str(e) for e in self.p.exclude}]
        by = self.p.by
        # Given and random orders take any items (features too); the others look them up.
        unknown = [i for i in items if i not in index and i not in instances]
        if unknown and by not in ("given", "random"):
            self.feedback_message = f"cannot order {', '.join(unknown)}: neither a named room nor a carrier"
            return Status.FAILURE
        if by == "random":
            ranked = sorted(items)
            random.Random(f"{self.p.seed}:{','.join(ranked)}").shuffle(ranked)
        elif by == "exploration":
            ranked = sorted(items, key=lambda i: self._first_seen(i, index, instances))
        elif by in ("sweep", "nearest"):
            rooms = [i for i in items if i not in instances]
            if rooms:
                self.feedback_message = f"{by} orders carriers, not rooms ({', '.join(rooms)})"
                return Status.FAILURE
            centres = {i: (instances[i].box_min[:2] + instances[i].box_max[:2]) / 2 for i in items}
            if by == "sweep":
                if self.p.around:
                    cx, cy = float(self.p.around[0]), float(self.p.around[1])
                else:
                    cx = sum(float(c[0]) for c in centres.values()) / max(len(centres), 1)
                    cy = sum(float(c[1]) for c in centres.values()) / max(len(centres), 1)
                ranked = sorted(
                    items, key=lambda i: math.atan2(centres[i][1] - cy, centres[i][0] - cx) % math.tau
                )
            else:
                ranked = self._nearest(items, centres)
        else:
            ranked = items
        self.write("ranking", ranked)
        shown = ", ".join(ranked[:6]) + (", ..." if len(ranked) > 6 else "")
        self.feedback_message = f"by {by}: {shown or '(none)'}"
        return Status.SUCCESS

    @staticmethod
    def _first_seen(item: str, index: dict[str, Any], instances: dict[str, Any]) -> float:
        if item in instances:
            return float(instances[item].first_seen_s)
        room = index[item]["id"]
        seen = [float(c.first_seen_s) for c in instances.values() if c.room == room]
        return min(seen, default=float("inf"))

    def _nearest(self, items: list[str], centres: dict[str, Any]) -> list[str]:
        import math

        import numpy as np

        from godhs_bt.capabilities import Base
        from godhs_bt.mapping.paths import PathError, PathPlanner

        x, y, _ = self.capability(Base).base_pose()
        grid = self.read("grid", None)
        costs = None
        if grid is not None:
            try:
                costs = PathPlanner(grid).costs_from((x, y))
            except PathError as exc:
                self.events.emit("error", node=self.name, message=f"nearest by straight lines: {exc}")

        def cost(item: str) -> tuple[float, float]:
            straight = math.dist((x, y), centres[item])
            if costs is None:
                return (0.0, straight)
            # The cheapest cell the base can reach within reach of the carrier.
            i, j = grid.cell_of(*centres[item])
            k = round(NEAR_CARRIER_M / grid.resolution_m)
            window = costs[max(i - k, 0) : i + k + 1, max(j - k, 0) : j + k + 1]
            best = float(window.min()) if window.size else math.inf
            return (0.0, best) if np.isfinite(best) else (1.0, straight)

        return sorted(items, key=cost)


# How near a carrier's centre the base must get for the carrier to count as reached [m].
NEAR_CARRIER_M = 1.2
