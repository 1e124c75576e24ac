"""Search-level evaluation on a hand-made scene whose orders are known, and the baselines."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import ClassVar

import pytest

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.reasoning.query import Reply, Request
from godhs_bt.reasoning.search_eval import (
    GivenOrder,
    RandomOrder,
    SearchOrder,
    expand,
    make_baseline,
    mean_over_scenes,
    score,
    search_cost,
)
from godhs_bt.sim.scene import bundled_scenes, load_scene, loads_scene

# Two tables of one model and a fridge in the kitchen, a bed in the bedroom; 2 + 2 + 3 + 3 = 10
# regions. Two oranges (on the second table, in the fridge) and a book under the bed.
SCENE = """\
version: 1
name: two_rooms
description: a kitchen and a bedroom
rooms:
  - {id: kitchen, type: kitchen, x: [0, 4], y: [0, 4]}
  - {id: bed_room, type: bedroom, x: [4, 8], y: [0, 4]}
doors:
  - {rooms: [kitchen, bed_room], at: [4, 2], width_m: 1.0, open: true}
carriers:
  - {id: table_a, model: table, room: kitchen, pose: [1, 1, 0]}
  - {id: table_b, model: table, room: kitchen, pose: [1, 3, 0]}
  - {id: fridge, model: fridge, room: kitchen, pose: [3.4, 0.5, 0]}
  - {id: bed_1, model: bed, room: bed_room, pose: [6, 2, 0]}
items:
  - {type: orange, carrier: table_b, feature: top}
  - {type: orange, carrier: fridge, feature: inside}
  - {type: book, carrier: bed_1, feature: bottom}
"""


class Known:
    """Answers by (kind, target) for the rankings and by carrier for the features; records the queries."""

    name, model = "known", "known-1"
    ROOMS: ClassVar[Mapping[str, list[str]]] = {
        "orange": ["bedroom", "kitchen"],
        "book": ["kitchen", "bedroom"],
    }
    # The orange's tables are searched after the fridge: table_b, which holds one, comes last.
    CARRIERS: ClassVar[Mapping[str, list[str]]] = {"orange": ["fridge", "table"], "book": ["table", "fridge"]}
    # The bed's bottom, where the book is, is left out.
    FEATURES: ClassVar[Mapping[str, list[str]]] = {
        "fridge": ["inside"],
        "table": ["bottom", "top"],
        "bed": ["top", "sides"],
    }

    def __init__(self) -> None:
        self.requests: list[Request] = []

    def complete(self, request: Request) -> Reply:
        self.requests.append(request)
        query = request.query
        target = query.target or ""
        if query.kind == "sort_rooms":
            answer = self.ROOMS[target]
        elif query.kind == "sort_carriers":
            answer = self.CARRIERS[target]
        else:
            answer = self.FEATURES[query.objects[0]]
        return Reply(json.dumps({"answer": answer}), self.model)


def test_the_figures_match_the_hand_computed_ones() -> None:
    result = score(loads_scene(SCENE), Known())
    assert result["items"] == 3 and result["fallbacks"] == 0
    levels = result["levels"]
    # Ranks (room, carrier, feature): orange on table_b (2, 3, 2), orange in the fridge (2, 1, 1),
    # book under the bed (2, 1, not selected).
    assert levels["room"] == {"top1": 0.0, "mrr": pytest.approx(0.5)}
    assert levels["carrier"] == {"top1": pytest.approx(2 / 3), "mrr": pytest.approx((1 / 3 + 1 + 1) / 3)}
    assert levels["feature"] == {"top1": pytest.approx(1 / 3), "mrr": pytest.approx((0.5 + 1 + 0) / 3)}
    # orange: bed_1 top, sides; fridge inside -> found: 2 rooms, 2 carriers, 3 regions (both oranges).
    # book: table_a 2, table_b 2, fridge 1, bed_1 2 regions, not found: 2 rooms, 4 carriers, 7 regions.
    search = result["search"]
    assert search["R_r"] == pytest.approx(100.0)
    assert search["R_c"] == pytest.approx(100 * (0.5 + 0.5 + 1.0) / 3)
    assert search["R_i"] == pytest.approx(100 * (0.3 + 0.3 + 0.7) / 3)
    assert search["OSR"] == pytest.approx(0.2 * 100 + 0.3 * 200 / 3 + 0.5 * 130 / 3)
    assert result["found"] == pytest.approx(2 / 3)


def test_the_queries_carry_the_room_context() -> None:
    backend = Known()
    score(loads_scene(SCENE), backend)
    queries = [r.query for r in backend.requests]
    sort_rooms = [q for q in queries if q.kind == "sort_rooms"]
    assert [q.target for q in sort_rooms] == ["orange", "book"]
    assert sort_rooms[0].candidates == ("kitchen", "bedroom")
    assert sort_rooms[0].room_objects == (("kitchen", ("table", "fridge")), ("bedroom", ("bed",)))
    sort_carriers = [q for q in queries if q.kind == "sort_carriers"]
    # One model in the bedroom: nothing to decide, nothing asked; two tables are one candidate.
    assert [(q.candidates, q.room) for q in sort_carriers] == [(("table", "fridge"), "kitchen")] * 2
    features = {(q.objects, q.candidates, q.room) for q in queries if q.kind == "reason_features"}
    assert (("bed",), ("top", "bottom", "sides"), "bedroom") in features
    assert len(features) == 3  # asked once per (target, model, room) and target; the tables share one
    assert len(queries) == 2 * (1 + 1 + 3)


def test_carriers_of_one_model_keep_the_scenes_order() -> None:
    members = [("table_a", "table"), ("fridge", "fridge"), ("table_b", "table"), ("sink", "sink")]
    assert expand(["fridge", "table"], members) == ("fridge", "table_a", "table_b", "sink")


def test_search_cost_counts_what_is_searched_until_the_find() -> None:
    order = SearchOrder(
        rooms=("empty", "a", "b"),
        carriers={"a": ("c1", "c2"), "b": ("c3",)},
        features={"c1": (), "c2": ("top", "inside"), "c3": ("top",)},
    )
    # "empty" has no carrier and c1 no selected feature: neither counts.
    cost = search_cost(order, {("c2", "inside")})
    assert (cost.rooms, cost.carriers, cost.regions, cost.found) == (1, 1, 2, True)
    cost = search_cost(order, {("c1", "top")})
    assert (cost.rooms, cost.carriers, cost.regions, cost.found) == (2, 2, 3, False)


def test_the_given_order_baseline_searches_in_the_scenes_order() -> None:
    result = score(loads_scene(SCENE), GivenOrder())
    # orange: kitchen first, table_a (2 regions), table_b top -> 1 room, 2 carriers, 3 regions.
    # book: the kitchen's 3 carriers (7 regions), bed_1 top, bottom -> 2 rooms, 4 carriers, 9 regions.
    assert result["search"]["R_r"] == pytest.approx(100 * (0.5 + 0.5 + 1) / 3)
    assert result["search"]["R_c"] == pytest.approx(100 * (0.5 + 0.5 + 1) / 3)
    assert result["search"]["R_i"] == pytest.approx(100 * (0.3 + 0.3 + 0.9) / 3)
    assert result["found"] == 1.0


def test_the_random_baseline_is_seeded() -> None:
    scene = loads_scene(SCENE)
    assert score(scene, RandomOrder(3)) == score(scene, RandomOrder(3))
    assert make_baseline("random", 3).model == "random-3"
    with pytest.raises(GodhsError, match=r"unknown baseline 'best'.*given, random"):
        make_baseline("best")


def test_the_mean_weighs_scenes_equally() -> None:
    scene = loads_scene(SCENE)
    one, two = score(scene, Known()), score(scene, GivenOrder())
    mean = mean_over_scenes([one, two])
    assert mean["items"] == 6
    assert mean["search"]["OSR"] == pytest.approx((one["search"]["OSR"] + two["search"]["OSR"]) / 2)
    assert mean["levels"]["room"]["mrr"] == pytest.approx(
        (one["levels"]["room"]["mrr"] + two["levels"]["room"]["mrr"]) / 2
    )


def test_a_scene_without_items_is_refused() -> None:
    empty = SCENE.split("items:")[0] + "items: []\n"
    with pytest.raises(GodhsError, match="no items"):
        score(loads_scene(empty), GivenOrder())


@pytest.mark.parametrize("name", sorted(bundled_scenes()))
def test_the_prior_searches_every_bundled_scene_better_than_chance(name: str) -> None:
    # The offline prior is the default reasoner: on every home it must cut the search well below a
    # random order's (about half the home) and rank rooms and carriers better than chance.
    scene = load_scene(bundled_scenes()[name])
    prior = score(scene, PriorBackend())
    chance = score(scene, RandomOrder(seed=0))
    assert prior["search"]["OSR"] < 0.7 * chance["search"]["OSR"]
    for level in ("room", "carrier"):
        assert prior["levels"][level]["mrr"] > chance["levels"][level]["mrr"], level
