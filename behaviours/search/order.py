"""Order: the baselines' rankings of rooms and carriers, without a language model.

The paper compares GODHS with searches that rank by no knowledge (Table I): the order things were
listed or first seen in, a random order, a sweep round the room, the nearest first. ``Order``
gives each of these rankings from the robot's map, in the place of SortRooms and SortCarriers in
the baselines' trees (trees/coverage.yaml, random.yaml, nearest.yaml).
"""

from __future__ import annotations

import math
import random
from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Base
from godhs_bt.events import Error
from godhs_bt.params import Key, Param

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from godhs_bt.mapping.instances import CarrierInstance

    from .rooms import RoomEntry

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
    def _first_seen(item: str, index: dict[str, RoomEntry], instances: dict[str, CarrierInstance]) -> float:
        if item in instances:
            return float(instances[item].first_seen_s)
        room = index[item]["id"]
        seen = [float(c.first_seen_s) for c in instances.values() if c.room == room]
        return min(seen, default=float("inf"))

    def _nearest(self, items: list[str], centres: dict[str, NDArray[np.float64]]) -> list[str]:
        import numpy as np

        from godhs_bt.mapping.paths import PathError, PathPlanner

        x, y, _ = self.capability(Base).base_pose()
        grid = self.read("grid", None)
        costs = None
        if grid is not None:
            try:
                costs = PathPlanner(grid).costs_from((x, y))
            except PathError as exc:
                self.events.emit(Error(node=self.name, message=f"nearest by straight lines: {exc}"))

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
