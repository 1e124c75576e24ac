"""A fake world of named places, for tests and the demo tree.

It stands in for a simulator where a test needs one at its boundary, and lets
the demo run before any robot exists: a point robot walks between places at a
fixed speed, each place holds hidden items (found by searching it) and visible
objects (seen on arrival, hints for re-ranking). Time advances one tick period
per :meth:`FakeWorld.advance`, as in every :class:`~godhs_bt.world.World`.

Settings in a spec's ``world`` section::

    world:
      type: fake
      tick_period_s: 0.1
      speed_mps: 1.0
      start: hall
      places:
        hall: {xy: [0, 0]}
        kitchen: {xy: [6, 0], items: [orange], objects: [fridge, fruit_bowl]}
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.registry import Registry, default_registry
from godhs_bt.capabilities import Clock
from godhs_bt.errors import WorldError
from godhs_bt.params import Key, Param
from godhs_bt.world import WorldType


@dataclass
class Place:
    """A named place: its position [m], hidden items and visible objects."""

    name: str
    xy: tuple[float, float]
    items: list[str] = field(default_factory=list)
    objects: list[str] = field(default_factory=list)


class FakeWorld:
    """Places, hidden items and a point robot that walks between them (see the module docstring).

    Args:
        places: the places by name.
        start: where the robot starts (the first place by default).
        speed_mps: walking speed [m/s].
        tick_period_s: simulated time per :meth:`advance` [s].
    """

    def __init__(
        self,
        places: Mapping[str, Place] | None = None,
        start: str | None = None,
        speed_mps: float = 1.0,
        tick_period_s: float = 0.1,
    ) -> None:
        for name, value in (("tick_period_s", tick_period_s), ("speed_mps", speed_mps)):
            problem = _positive(value)
            if problem:
                raise WorldError(f"fake world: '{name}' {problem}")
        self.places = dict(places or {})
        self.speed_mps = speed_mps
        self._tick_period_s = tick_period_s
        self._sim_time_s = 0.0
        self.advances = 0
        self.closed = False
        if start is None:
            start = next(iter(self.places), None)
        elif start not in self.places:
            raise WorldError(f"start place '{start}' is not a place", choices=self.places)
        self.position = self.places[start].xy if start is not None else (0.0, 0.0)
        self.goal: str | None = None

    @classmethod
    def from_config(cls, settings: Mapping[str, Any], seed: int = 0) -> FakeWorld:
        """Build from a spec's checked ``world`` settings (see :data:`WORLD`)."""
        del seed  # nothing in this world is random
        places = {str(name): _place(str(name), raw) for name, raw in settings["places"].items()}
        return cls(places, settings["start"], float(settings["speed_mps"]), float(settings["tick_period_s"]))

    # -- World protocol ------------------------------------------------------------------------

    @property
    def tick_period_s(self) -> float:
        return self._tick_period_s

    @property
    def sim_time_s(self) -> float:
        return self._sim_time_s

    def advance(self) -> None:
        self.advances += 1
        # From the count, not a running sum, so that time does not drift by rounding.
        self._sim_time_s = self.advances * self._tick_period_s
        if self.goal is None:
            return
        gx, gy = self.places[self.goal].xy
        x, y = self.position
        distance = math.hypot(gx - x, gy - y)
        step = self.speed_mps * self._tick_period_s
        if distance <= step:
            self.position = (gx, gy)
            self.goal = None
        else:
            self.position = (x + (gx - x) * step / distance, y + (gy - y) * step / distance)

    def close(self) -> None:
        self.closed = True

    # -- what the fake world's behaviours ask ---------------------------------------------------

    def place(self, name: str) -> Place:
        """The place called ``name``; WorldError lists the places otherwise."""
        try:
            return self.places[name]
        except KeyError:
            raise WorldError(f"no place '{name}' in the fake world", choices=self.places) from None

    def go_to(self, name: str) -> None:
        """Start walking to a place; :meth:`advance` moves the robot."""
        self.place(name)
        self.goal = name

    def distance_to(self, name: str) -> float:
        """Straight-line distance from the robot to a place [m]."""
        gx, gy = self.place(name).xy
        return math.hypot(gx - self.position[0], gy - self.position[1])

    @property
    def at(self) -> str | None:
        """The place the robot stands at, if any."""
        for name, place in self.places.items():
            if place.xy == self.position:
                return name
        return None

    def visible_objects(self) -> list[str]:
        """The objects at the robot's place (nothing between places)."""
        here = self.at
        return list(self.places[here].objects) if here is not None else []

    def items_at(self, name: str) -> list[str]:
        """The hidden items of a place (what a search of it finds)."""
        return list(self.place(name).items)


_PLACE_SETTINGS = ("xy", "items", "objects")


def _finite(value: Any) -> bool:
    """A real number, not true/false, NaN or infinite (NaN passes every comparison)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:  # an integer too large for a float
        return False


def _positive(value: Any) -> str | None:
    if _finite(value) and value > 0:
        return None
    return f"must be a finite number more than 0, got {value!r}"


def _places_problem(value: Any) -> str | None:
    try:
        for name, raw in value.items():
            _place(str(name), raw)
    except WorldError as exc:
        return f"is not valid: {exc}"
    return None


def _place(name: str, raw: Any) -> Place:
    if not isinstance(raw, Mapping):
        raise WorldError(f"place '{name}' must be a mapping with xy, items, objects")
    for key in raw:
        if key not in _PLACE_SETTINGS:
            raise WorldError(f"place '{name}' has no setting {key!r}", choices=_PLACE_SETTINGS)
    xy = raw.get("xy")
    if not isinstance(xy, (list, tuple)) or len(xy) != 2 or not all(_finite(v) for v in xy):
        raise WorldError(f"place '{name}' needs xy: [x, y] in metres, got {xy!r}")
    lists = {}
    for key in ("items", "objects"):
        value = raw.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise WorldError(f"place '{name}': '{key}' must be a list of labels, got {value!r}")
        lists[key] = value
    return Place(name, (float(xy[0]), float(xy[1])), lists["items"], lists["objects"])


WORLD = WorldType(
    name="fake",
    factory="godhs_bt.testing.fake_world:FakeWorld",
    provides=(Clock,),
    settings=(
        Param(
            "places",
            dict,
            "place name -> {xy: [x, y], items: [...], objects: [...]}",
            default={},
            check=_places_problem,
        ),
        Param("start", str, "the place the robot starts at (the first place by default)", default=None),
        Param("speed_mps", float, "walking speed [m/s]", default=1.0, check=_positive),
        Param("tick_period_s", float, "simulated time per tick [s]", default=0.1, check=_positive),
    ),
    doc="named places with hidden items and a point robot walking between them (tests, the demo)",
    behaviours=("godhs_bt.testing.fake_world",),
)


# ---------------------------------------------------------------------------------------------
# Behaviours that act in the fake world
# ---------------------------------------------------------------------------------------------


class _InFakeWorld(Behaviour):
    """Base of the fake world's behaviours, which ask it what no capability offers (not registered)."""

    @property
    def fake(self) -> FakeWorld:
        """The world, which must be a FakeWorld; WorldError otherwise."""
        if not isinstance(self.world, FakeWorld):
            raise WorldError(
                f"{self.name} ({self.type_id}) acts in the fake world (world type fake), "
                f"not in {type(self.world).__name__ if self.world is not None else 'no world'}"
            )
        return self.world


class GoToPlace(_InFakeWorld):
    """Walk to a place of the fake world: RUNNING on the way, SUCCESS on arrival."""

    type_id = "GoToPlace"
    params = (Param("place", str, "the place to walk to"),)
    keys = (Key("arrived", "write", "the place the robot reached", default="{robot_place}", log=True),)

    def initialise(self) -> None:
        self.fake.go_to(self.p.place)

    def update(self) -> Status:
        world = self.fake
        if world.at == self.p.place:
            self.write("arrived", self.p.place)
            self.feedback_message = f"at {self.p.place}"
            return Status.SUCCESS
        if world.goal != self.p.place:
            world.go_to(self.p.place)
        self.feedback_message = f"{world.distance_to(self.p.place):.1f} m to {self.p.place}"
        return Status.RUNNING


class SearchPlace(_InFakeWorld):
    """Search the place the robot is at for a target: RUNNING for `duration_s`, then SUCCESS if found."""

    type_id = "SearchPlace"
    params = (
        Param("place", str, "the place searched; the robot must be there"),
        Param("target", str, "the item looked for"),
        Param("duration_s", float, "simulated time a search takes [s]", default=1.0, minimum=0.0),
    )
    keys = (Key("found", "write", "where the target was found: {item, place}", default="{found}", log=True),)

    def initialise(self) -> None:
        self._start_s = self.fake.sim_time_s

    def update(self) -> Status:
        world = self.fake
        if world.at != self.p.place:
            self.feedback_message = f"the robot is not at {self.p.place}"
            return Status.FAILURE
        elapsed = world.sim_time_s - self._start_s
        if elapsed < self.p.duration_s:
            self.feedback_message = f"searching {self.p.place} for {self.p.target}"
            return Status.RUNNING
        if self.p.target in world.items_at(self.p.place):
            self.write("found", {"item": self.p.target, "place": self.p.place})
            self.feedback_message = f"found {self.p.target} at {self.p.place}"
            return Status.SUCCESS
        self.feedback_message = f"no {self.p.target} at {self.p.place}"
        return Status.FAILURE


class ObservePlace(_InFakeWorld):
    """Write the objects visible at the robot's place to a list on the blackboard, then SUCCESS."""

    type_id = "ObservePlace"
    keys = (Key("seen", "write", "labels of the objects seen here", default="{seen}", log=True),)

    def update(self) -> Status:
        seen = self.fake.visible_objects()
        self.write("seen", seen)
        self.feedback_message = "saw " + (", ".join(seen) if seen else "nothing")
        return Status.SUCCESS


class PromoteHinted(Behaviour):
    """Move the places that seen objects hint at to the front of a ranking, then SUCCESS.

    A stand-in for re-ranking by a language model: ``hints`` maps an object label to
    the place it suggests (a fruit bowl suggests the kitchen for an orange).
    """

    type_id = "PromoteHinted"
    params = (Param("hints", dict, "object label -> the place it suggests"),)
    keys = (
        Key("ranking", "readwrite", "the ranked list of places to reorder", log=True),
        Key("seen", "read", "labels of the objects just seen", default="{seen}"),
        Key("why", "write", "why the ranking changed", default="{ranking_reason}"),
    )

    def update(self) -> Status:
        ranking = list(self.read("ranking", default=[]))
        seen = self.read("seen", default=[]) or []
        promoted = [
            (label, self.p.hints[label])
            for label in seen
            if label in self.p.hints and self.p.hints[label] in ranking
        ]
        if not promoted:
            self.feedback_message = "no hints"
            return Status.SUCCESS
        front = list(dict.fromkeys(place for _, place in promoted))
        new_ranking = front + [place for place in ranking if place not in front]
        if new_ranking != ranking:
            self.write("why", "saw " + ", ".join(f"{label} -> {place}" for label, place in promoted))
            self.write("ranking", new_ranking)
        self.feedback_message = "promoted " + ", ".join(front)
        return Status.SUCCESS


def fake_registry() -> Registry:
    """The default registry with the fake world's behaviours (GoToPlace, SearchPlace, ...).

    A spec whose world is of type ``fake`` has them anyway; this is for specs without a
    world section, ticked in a FakeWorld by hand.
    """
    return default_registry().with_modules(WORLD.behaviours)
