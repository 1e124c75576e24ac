"""Scoring a backend by the searches its answers would make in a scene.

For every item of a scene the backend is asked, as a robot that knows the scene's
rooms and carriers would ask it:

* ``sort_rooms`` for the item's type, with the scene's room *types* as candidates
  (what a robot's ``infer_room`` names a room; a scene's room ids are its author's
  names) and, in ``room_objects``, each room type described by the models of its
  carriers, in the scene's order, as a perception would list them;
* ``sort_carriers`` in each room, with the models of its carriers as candidates and
  ``room`` the room's type;
* ``reason_features`` for each carrier, with its model's features (from the
  catalogue) as candidates, the model as the one object and ``room`` the room's type.

The room and carrier queries carry the item type's category (``target_category``), as a
run's queries carry their class's (a reasoner uses it for a name it knows nothing else of).

Rooms of one type, and carriers of one model in a room, are told apart by keeping
the scene's order among them: a ranking of types (models) is expanded into one of
room (carrier) ids, the ids of each type (model) in the order the scene lists them.

Two kinds of figure come out (see :func:`score`):

* ``levels``: the rank of the item's room among all rooms, of its carrier among its
  room's carriers and of its feature among the features the backend selected for
  its carrier, as ``top1`` (the rank is 1) and ``mrr`` (mean of 1/rank; a feature
  left out counts 0);
* ``search``: the expected rates of DESIGN.md's Metrics, in percent, of a robot that
  searches the rooms, their carriers and the selected features in these orders and
  stops at the first region holding an item of the target's type -- so when a scene
  has several items of a type, each of them is the target once and the search stops
  at whichever the order reaches first. ``R_r``, ``R_c`` and ``R_i`` are the rooms,
  carriers and feature regions searched over those in the scene: a carrier counts once
  one of its selected features is searched, a room once one of its carriers is, and
  the room, carrier and region of the find count. A search that never reaches the
  target (its feature was left out) counts everything it searched; ``found`` is the
  fraction of searches that reached it.

The figures are mean over a scene's items; :func:`mean_over_scenes` averages scenes
with equal weight. The search itself (:func:`search_cost`) is a pure function on the
orders, testable without a backend.
"""

from __future__ import annotations

import json
import random
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from godhs_bt.catalogue import UNGROUPED
from godhs_bt.errors import GodhsError
from godhs_bt.metrics import osr
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.query import Backend, Query, Reply, Request
from godhs_bt.sim.scene import Carrier, Scene

LEVELS = ("room", "carrier", "feature")
RATES = ("R_r", "R_c", "R_i", "OSR")


@dataclass(frozen=True)
class SearchOrder:
    """Where a robot searches for one target type, in order.

    Attributes:
        rooms: room ids in search order.
        carriers: room id -> its carrier ids in search order.
        features: carrier id -> the features to search on it, in order (the others are not searched).
    """

    rooms: tuple[str, ...]
    carriers: Mapping[str, tuple[str, ...]]
    features: Mapping[str, tuple[str, ...]]


@dataclass(frozen=True)
class SearchCost:
    """What one search counted: rooms, carriers and regions searched, and whether it found the target."""

    rooms: int
    carriers: int
    regions: int
    found: bool


def search_cost(order: SearchOrder, targets: set[tuple[str, str]]) -> SearchCost:
    """Search in ``order`` until a (carrier id, feature) region in ``targets`` is searched.

    A carrier counts as searched once its first feature is, a room once its first carrier
    is; the region, carrier and room of the find count. Without a find, everything in the
    order counts.
    """
    rooms = carriers = regions = 0
    for room in order.rooms:
        room_counted = False
        for carrier in order.carriers.get(room, ()):
            features = order.features.get(carrier, ())
            if not features:
                continue
            carriers += 1
            if not room_counted:
                rooms += 1
                room_counted = True
            for feature in features:
                regions += 1
                if (carrier, feature) in targets:
                    return SearchCost(rooms, carriers, regions, True)
    return SearchCost(rooms, carriers, regions, False)


def expand(ranked: Sequence[str], members: Sequence[tuple[str, str]]) -> tuple[str, ...]:
    """Ids ordered by the rank of their label, ids of one label in their given order.

    Args:
        ranked: labels (room types, carrier models) in ranked order.
        members: (id, label) pairs in the scene's order; a label missing from ``ranked``
            goes last.
    """
    position = {label: index for index, label in enumerate(ranked)}
    indexed = sorted(enumerate(members), key=lambda m: (position.get(m[1][1], len(ranked)), m[0]))
    return tuple(member_id for _, (member_id, _) in indexed)


class _Asker:
    """Asks the backend each distinct query once and counts the fallbacks."""

    def __init__(self, backend: Backend, ask_options: Mapping[str, Any]) -> None:
        self.backend = backend
        self.ask_options = ask_options
        self.answers: dict[Query, list[str]] = {}
        self.fallbacks = 0

    def __call__(self, query: Query) -> list[str]:
        if query not in self.answers:
            answer = ask(query, self.backend, **self.ask_options)
            self.fallbacks += answer.fallback
            self.answers[query] = list(answer.answer)
        return self.answers[query]


def _unique(labels: Sequence[str]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(labels))


def search_order(
    scene: Scene, target: str, asker: Callable[[Query], list[str]], item_type: str | None = None
) -> SearchOrder:
    """The order in which the answers of ``asker`` search ``scene`` for ``target``.

    ``asker`` answers one query (see the module docstring for the queries asked). The queries carry
    the group of the scene's item type ``item_type`` (default: ``target``; another when the target
    is asked for under another name), as a session's queries carry their class's.
    """
    room_types = _unique([room.type for room in scene.rooms])
    described = {
        room_type: _unique(
            [c.model.name for r in scene.rooms if r.type == room_type for c in _in(scene, r.id)]
        )
        for room_type in room_types
    }
    room_objects = tuple((room_type, labels) for room_type, labels in described.items() if labels)
    # The target's group, as a robot's perception lists its class (a session's queries carry it).
    category = _category(scene, item_type or target)
    ranked_types = asker(
        Query("sort_rooms", room_types, target=target, room_objects=room_objects, target_category=category)
    )
    rooms = expand(ranked_types, [(room.id, room.type) for room in scene.rooms])
    carriers: dict[str, tuple[str, ...]] = {}
    features: dict[str, tuple[str, ...]] = {}
    for room in scene.rooms:
        members = [(c.id, c.model.name) for c in _in(scene, room.id)]
        models = _unique([model for _, model in members])
        query = Query("sort_carriers", models, target=target, room=room.type, target_category=category)
        ranked = asker(query) if models else []
        carriers[room.id] = expand(ranked, members)
        for carrier in _in(scene, room.id):
            model = carrier.model
            query = Query(
                "reason_features", model.features, target=target, objects=(model.name,), room=room.type
            )
            features[carrier.id] = tuple(asker(query))
    return SearchOrder(rooms, carriers, features)


def _category(scene: Scene, target: str) -> str | None:
    """The group of the item type ``target`` in ``scene`` (None when ungrouped or a type it lacks)."""
    try:
        category = scene.item_type(target).category
    except GodhsError:
        return None
    return None if category == UNGROUPED else category


def _in(scene: Scene, room_id: str) -> list[Carrier]:
    return [carrier for carrier in scene.carriers if carrier.room == room_id]


def score(scene: Scene, backend: Backend, **ask_options: Any) -> dict[str, Any]:
    """The level and search figures of ``backend`` on ``scene`` (see the module docstring).

    Returns:
        ``items``, ``queries`` (distinct queries asked), ``fallbacks`` (answers that were
        the pipeline's fallback), ``found`` (fraction of searches that reached their
        target), ``levels.{room,carrier,feature}.{top1,mrr}`` (fractions) and
        ``search.{R_r,R_c,R_i,OSR}`` (percent).

    Raises:
        GodhsError: the scene has no items to search for.
        ModelUnreachable: the backend cannot reach its model.
    """
    if not scene.items:
        raise GodhsError(f"{scene.source}: the scene has no items, so there is nothing to search for")
    asker = _Asker(backend, ask_options)
    orders = {target: search_order(scene, target, asker) for target in _unique([i.type for i in scene.items])}
    regions_in_scene = sum(len(c.model.features) for c in scene.carriers)
    top1 = dict.fromkeys(LEVELS, 0.0)
    reciprocal = dict.fromkeys(LEVELS, 0.0)
    totals = {"R_r": 0.0, "R_c": 0.0, "R_i": 0.0}
    found = 0
    for item in scene.items:
        order = orders[item.type]
        room = scene.carrier(item.carrier).room
        ranks = {
            "room": _rank(order.rooms, room),
            "carrier": _rank(order.carriers[room], item.carrier),
            "feature": _rank(order.features[item.carrier], item.feature),
        }
        for level, rank in ranks.items():
            top1[level] += rank == 1
            reciprocal[level] += 1.0 / rank if rank else 0.0
        cost = search_cost(order, {(i.carrier, i.feature) for i in scene.items if i.type == item.type})
        found += cost.found
        totals["R_r"] += cost.rooms / len(scene.rooms)
        totals["R_c"] += cost.carriers / len(scene.carriers)
        totals["R_i"] += cost.regions / regions_in_scene
    count = len(scene.items)
    search = {rate: 100.0 * total / count for rate, total in totals.items()}
    search["OSR"] = osr(search["R_r"], search["R_c"], search["R_i"])
    return {
        "items": count,
        "queries": len(asker.answers),
        "fallbacks": asker.fallbacks,
        "found": found / count,
        "levels": {
            level: {"top1": top1[level] / count, "mrr": reciprocal[level] / count} for level in LEVELS
        },
        "search": search,
    }


def _rank(order: Sequence[str], wanted: str) -> int:
    """1-based position of ``wanted`` in ``order``; 0 when it is not there."""
    return order.index(wanted) + 1 if wanted in order else 0


def mean_over_scenes(results: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Each figure of :func:`score` averaged over scenes with equal weight (counts summed)."""
    count = len(results)
    return {
        "items": sum(r["items"] for r in results),
        "queries": sum(r["queries"] for r in results),
        "fallbacks": sum(r["fallbacks"] for r in results),
        "found": sum(r["found"] for r in results) / count,
        "levels": {
            level: {m: sum(r["levels"][level][m] for r in results) / count for m in ("top1", "mrr")}
            for level in LEVELS
        },
        "search": {rate: sum(r["search"][rate] for r in results) / count for rate in RATES},
    }


# ---------------------------------------------------------------- baselines


class GivenOrder:
    """A baseline backend that answers every query with its candidates in the given order.

    Through :func:`score`, this searches the scene in the order the scene file lists its
    rooms, carriers and the catalogue its features: what a robot without a reasoner does.
    """

    name = "given"
    model = "given"

    def complete(self, request: Request) -> Reply:
        """The candidates as given, as JSON text."""
        return Reply(_answer(list(request.query.candidates)), self.model)


class RandomOrder:
    """A baseline backend that answers every query with all its candidates in a seeded random order.

    Args:
        seed: the seed; each query's order depends only on it and on the query, so a
            rerun, or the same query asked twice, gives the same order.
    """

    name = "random"

    def __init__(self, seed: int = 0) -> None:
        self.seed = seed
        self.model = f"random-{seed}"

    def complete(self, request: Request) -> Reply:
        """The candidates shuffled, as JSON text."""
        candidates = list(request.query.candidates)
        random.Random(f"{self.seed}:{request.query!r}").shuffle(candidates)
        return Reply(_answer(candidates), self.model)


BASELINES = ("given", "random")


def make_baseline(name: str, seed: int = 0) -> Backend:
    """The baseline called ``name`` (one of :data:`BASELINES`).

    Raises:
        GodhsError: for another name, listing the baselines.
    """
    if name == "given":
        return GivenOrder()
    if name == "random":
        return RandomOrder(seed)
    raise GodhsError(f"unknown baseline '{name}'", choices=BASELINES)


def _answer(labels: list[str]) -> str:
    return json.dumps({"answer": labels})


def markdown(results: Mapping[str, Mapping[str, Any]]) -> str:
    """A Markdown table: one row per backend and scene (``mean`` last), figures of :func:`score`.

    Args:
        results: backend label -> {"scenes": {scene name: figures}, "mean": figures}.
    """
    lines = [
        "| backend | scene | items | room top1 | room mrr | carrier top1 | carrier mrr | feature top1 "
        "| feature mrr | R_r % | R_c % | R_i % | OSR % | found | fallbacks |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, result in results.items():
        rows = [*result["scenes"].items(), ("mean", result["mean"])]
        for scene, figures in rows:
            levels = " | ".join(
                f"{figures['levels'][level][m]:.3f}" for level in LEVELS for m in ("top1", "mrr")
            )
            rates = " | ".join(f"{figures['search'][rate]:.2f}" for rate in RATES)
            lines.append(
                f"| {label} | {scene} | {figures['items']} | {levels} | {rates} | {figures['found']:.3f} "
                f"| {figures['fallbacks']} |"
            )
    return "\n".join(lines)
