"""The search metrics of the paper (Sec. IV-B), shared by every evaluation of a search.

Rates are fractions of what a home holds that a search went through (lower is better):
R_r of its rooms, R_c of its carriers, R_i of its feature regions (one feature of one
carrier). The overall search rate weighs them as the paper does.

They are counted from an episode's log and the scene's ground truth, the only place besides
the perception adapter that reads it. The search tree marks what it starts (``search`` events,
see :class:`~godhs_bt.behaviours.search.carriers.MarkSearched`): a carrier when its first feature
inspection starts, a region when its first view pose is executed. The robot names carriers as
it found them (``fridge_1``); each is matched to the scene's carrier of the same model whose
centre is nearest its own, within half the scene carrier's larger side (at least
``MATCH_MIN_M``), each used once. A room counts once one of its carriers does (passing through
does not), and the carrier and region of a search's view count as searched whether or not the
target is there. A carrier the robot searched that matches none of the scene's (a false
carrier) counts nowhere in the rates and is reported apart.

Path lengths come from the poses the runner logs as the robot moves (``path`` events, see
:mod:`godhs_bt.bt.path_record`): the base's path in the plane and the end effector's relative to
the base, over the episode and over the search that follows the exploration.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from godhs_bt.events import Error, Llm, Map, PathPoses, Search, Write
from godhs_bt.vocabulary import FOUND_KEY

# OSR's weights of R_r, R_c and R_i.
OSR_WEIGHTS = (0.2, 0.3, 0.5)
# A detected carrier matches a scene carrier of its model within this distance at least [m].
MATCH_MIN_M = 0.5


def osr(r_r: float, r_c: float, r_i: float) -> float:
    """OSR = 0.2 R_r + 0.3 R_c + 0.5 R_i, in the unit of its arguments (fractions or percent)."""
    w_r, w_c, w_i = OSR_WEIGHTS
    return w_r * r_r + w_c * r_c + w_i * r_i


def match_carriers(
    scene: Any, detected: Sequence[Mapping[str, Any]]
) -> tuple[dict[str, tuple[str, float]], list[str]]:
    """Scene carrier ID -> (detected ID, distance [m]) of the matched ones, and the unmatched detected IDs.

    ``detected``: one mapping per carrier the robot found, with ``id``, ``model`` and ``xy`` (its
    centre [m]). Pairs are taken nearest first, each carrier on either side used once.
    """
    pairs = []
    for carrier in scene.carriers:
        tolerance = max(MATCH_MIN_M, max(carrier.size_m[0], carrier.size_m[1]) / 2)
        for found in detected:
            if found["model"] != carrier.model.name:
                continue
            distance = math.dist(found["xy"], carrier.pose[:2])
            if distance <= tolerance:
                pairs.append((distance, carrier.id, found["id"]))
    matched: dict[str, tuple[str, float]] = {}
    used: set[str] = set()
    for distance, carrier_id, found_id in sorted(pairs):
        if carrier_id in matched or found_id in used:
            continue
        matched[carrier_id] = (found_id, distance)
        used.add(found_id)
    return matched, [f["id"] for f in detected if f["id"] not in used]


@dataclass(frozen=True)
class SearchRates:
    """What one episode searched of its home, in the paper's rates (percent).

    Attributes:
        rooms: the scene's rooms searched, in the order first searched.
        carriers: the scene's carriers searched, in order.
        regions: the scene's (carrier, feature) regions searched, in order.
        false_carriers: the robot's carriers searched that match no scene carrier.
        rooms_total, carriers_total, regions_total: what the scene holds.
        matched: the robot's carrier ID -> the scene carrier it was matched to.
    """

    rooms: tuple[str, ...]
    carriers: tuple[str, ...]
    regions: tuple[tuple[str, str], ...]
    false_carriers: tuple[str, ...]
    rooms_total: int
    carriers_total: int
    regions_total: int
    matched: Mapping[str, str] = field(default_factory=dict)

    @property
    def r_r(self) -> float:
        return 100.0 * len(self.rooms) / self.rooms_total if self.rooms_total else 0.0

    @property
    def r_c(self) -> float:
        return 100.0 * len(self.carriers) / self.carriers_total if self.carriers_total else 0.0

    @property
    def r_i(self) -> float:
        return 100.0 * len(self.regions) / self.regions_total if self.regions_total else 0.0

    @property
    def osr(self) -> float:
        return osr(self.r_r, self.r_c, self.r_i)

    def as_dict(self) -> dict[str, Any]:
        """The rates rounded to 0.01 and what they count, for the JSON summary."""
        return {
            "R_r": round(self.r_r, 2),
            "R_c": round(self.r_c, 2),
            "R_i": round(self.r_i, 2),
            "OSR": round(self.osr, 2),
            "rooms_searched": list(self.rooms),
            "carriers_searched": list(self.carriers),
            "regions_searched": [list(r) for r in self.regions],
            "false_carriers_searched": list(self.false_carriers),
            "rooms_total": self.rooms_total,
            "carriers_total": self.carriers_total,
            "regions_total": self.regions_total,
        }


def regions_of(scene: Any) -> list[tuple[str, str]]:
    """Every feature region of the scene: (carrier ID, feature) for each feature of each carrier's model."""
    return [(carrier.id, feature) for carrier in scene.carriers for feature in carrier.model.features]


def marked_carriers(events: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The robot's carriers its ``search`` marks name ({id, model, xy} each, as
    :func:`match_carriers` takes them), each once, from its first mark."""
    detected: dict[str, dict[str, Any]] = {}
    for mark in events:
        if mark.get("event") == Search.kind and mark.get("carrier") is not None:
            detected.setdefault(
                mark["carrier"], {"id": mark["carrier"], "model": mark["model"], "xy": mark["xy"]}
            )
    return list(detected.values())


def search_rates(events: Iterable[Mapping[str, Any]], scene: Any) -> SearchRates:
    """R_r, R_c and R_i of an episode from its ``search`` events (see the module docstring)."""
    marks = [e for e in events if e.get("event") == Search.kind]
    matched, false = match_carriers(scene, marked_carriers(marks))
    truth_of = {found: carrier for carrier, (found, _) in matched.items()}
    regions_in_scene = set(regions_of(scene))
    rooms: dict[str, None] = {}
    carriers: dict[str, None] = {}
    regions: dict[tuple[str, str], None] = {}
    for mark in marks:
        carrier_id = truth_of.get(mark["carrier"])
        if carrier_id is None:
            continue
        carrier = scene.carrier(carrier_id)
        rooms.setdefault(carrier.room, None)
        carriers.setdefault(carrier_id, None)
        if mark.get("level") == "region":
            region = (carrier_id, str(mark.get("feature")))
            if region in regions_in_scene:
                regions.setdefault(region, None)
    return SearchRates(
        rooms=tuple(rooms),
        carriers=tuple(carriers),
        regions=tuple(regions),
        false_carriers=tuple(false),
        rooms_total=len(scene.rooms),
        carriers_total=len(scene.carriers),
        regions_total=len(regions_in_scene),
        matched=truth_of,
    )


def found_item(target: str, position: Sequence[float] | None, scene: Any) -> dict[str, str] | None:
    """Which of the scene's items of type ``target`` the robot saw at ``position``: the one on the
    carrier whose centre is nearest (any item of the type counts as the target found)."""
    if position is None:
        return None
    items = [item for item in scene.items if item.type == target]
    if not items:
        return None

    def distance(item: Any) -> float:
        return math.dist(scene.carrier(item.carrier).pose[:2], position[:2])

    best = min(items, key=distance)
    return {"type": best.type, "carrier": best.carrier, "feature": best.feature}


def exploration_end_tick(events: Iterable[Mapping[str, Any]]) -> int | None:
    """The tick the exploration ended: that of its ``map`` event with the base's ``trajectory``
    (Explore logs it once, when it is done); None when no exploration ended."""
    ends = [e["tick"] for e in events if e.get("event") == Map.kind and "trajectory" in e]
    return ends[-1] if ends else None


def path_rows(events: Iterable[Mapping[str, Any]], series: str) -> list[list[float]]:
    """Every row of one series of the ``path`` events, in order: ``"base"`` rows are
    ``[tick, x, y, yaw]`` in the world, ``"ee"`` rows ``[tick, x, y, z]`` relative to the base
    (see :mod:`godhs_bt.bt.path_record`)."""
    return [list(row) for e in events if e.get("event") == PathPoses.kind for row in e.get(series, ())]


def path_length_m(rows: Sequence[Sequence[float]], dims: int, after_tick: int | None = None) -> float:
    """The length of the polyline through ``rows`` ([tick, coordinates...]) in its first ``dims``
    coordinates [m]; with ``after_tick``, only the segments that end after that tick."""
    total = 0.0
    for previous, row in itertools.pairwise(rows):
        if after_tick is None or row[0] > after_tick:
            total += math.dist(previous[1 : 1 + dims], row[1 : 1 + dims])
    return total


def search_path(events: Sequence[Mapping[str, Any]]) -> list[list[float]]:
    """The base's (x, y) during the search, from where the exploration ended; empty when no
    exploration ended or the base did not move after it."""
    rows = path_rows(events, "base")
    end = exploration_end_tick(events) if rows else None
    if end is None:
        return []
    before = [row for row in rows if row[0] <= end]
    after = [row for row in rows if row[0] > end]
    if not after:
        return []
    return [row[1:3] for row in before[-1:] + after]


def path_lengths(events: Sequence[Mapping[str, Any]]) -> dict[str, float | None]:
    """The base's path (in the plane) and the end effector's (relative to the base, the arm's own
    motion) over the episode and over the search after the exploration [m], from its ``path``
    events; None for what the log does not hold (no path recorded, no exploration ended)."""
    base, ee = path_rows(events, "base"), path_rows(events, "ee")
    end = exploration_end_tick(events) if base or ee else None

    def length(rows: list[list[float]], dims: int, after: int | None) -> float | None:
        return round(path_length_m(rows, dims, after), 2) if rows else None

    return {
        "base_path_m": length(base, 2, None),
        "ee_path_m": length(ee, 3, None),
        "search_base_path_m": length(base, 2, end) if end is not None else None,
        "search_ee_path_m": length(ee, 3, end) if end is not None else None,
    }


def by_carrier(events: Iterable[Mapping[str, Any]]) -> Iterator[tuple[str | None, Mapping[str, Any]]]:
    """Each event with the carrier the search was on when it came: the carrier of the last
    ``search`` mark before it (its own, for a mark), None before the first. Each carrier's
    features start with a mark (MarkSearched), so an error belongs to the carrier so named."""
    carrier: str | None = None
    for event in events:
        if event.get("event") == Search.kind and event.get("carrier") is not None:
            carrier = str(event["carrier"])
        yield carrier, event


def out_of_reach(events: Sequence[Mapping[str, Any]]) -> list[str]:
    """The features the robot wanted to inspect and no camera pose of it sees (errors of cause
    ``out_of_reach``), each once, named by the carrier whose inspection met it: the robot's own
    account of what it could not have found, from nothing but its own planning."""
    named: dict[str, None] = {}
    for carrier, event in by_carrier(events):
        if event.get("event") == Error.kind and event.get("cause") == "out_of_reach":
            named.setdefault(
                f"{carrier}: {event.get('message')}" if carrier else str(event.get("message")), None
            )
    return list(named)


def search_summary(events: Sequence[Mapping[str, Any]], scene: Any, target: str | None) -> dict[str, Any]:
    """What one search episode did, for its JSON summary: whether and where the target was found
    (any item of its type counts; which one is named), the rates, the paths of the base and the
    end effector (:func:`path_lengths`), the language model's calls, corrections and fallbacks,
    and the features out of the robot's reach (:func:`out_of_reach`)."""
    found = [e for e in events if e.get("event") == Write.kind and e.get("key") == FOUND_KEY]
    seen = found[-1]["value"] if found else None
    llm = [e for e in events if e.get("event") == Llm.kind]
    where = found_item(target, seen.get("position"), scene) if (seen and target) else None
    return {
        "target": target,
        "found": seen is not None,
        "found_item": where,
        **search_rates(events, scene).as_dict(),
        **path_lengths(events),
        "llm_calls": len(llm),
        "llm_corrections": sum(bool(e.get("corrected")) for e in llm),
        "llm_fallbacks": sum(bool(e.get("fallback")) for e in llm),
        "out_of_reach": out_of_reach(events),
    }


__all__ = [
    "MATCH_MIN_M",
    "OSR_WEIGHTS",
    "SearchRates",
    "by_carrier",
    "exploration_end_tick",
    "found_item",
    "marked_carriers",
    "match_carriers",
    "osr",
    "out_of_reach",
    "path_length_m",
    "path_lengths",
    "path_rows",
    "regions_of",
    "search_path",
    "search_rates",
    "search_summary",
]
