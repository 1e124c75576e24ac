"""The fake world: its settings, the walking robot and simulated time, and its behaviours."""

from __future__ import annotations

from typing import Any

import pytest

from godhs_bt.errors import WorldError
from godhs_bt.testing import Harness, fake_registry
from godhs_bt.testing.fake_world import WORLD, FakeWorld, Place
from godhs_bt.world import World, create_world

PLACES = {
    "hall": {"xy": [0, 0]},
    "kitchen": {"xy": [2, 0], "items": ["orange"], "objects": ["fridge", "fruit_bowl"]},
}


def flat(**extra: Any) -> FakeWorld:
    """hall (0, 0), kitchen (2, 0) with an orange, living_room (0, 1.5) with a fruit bowl."""
    places = {
        "hall": Place("hall", (0, 0)),
        "kitchen": Place("kitchen", (2, 0), items=["orange"], objects=["fridge"]),
        "living_room": Place("living_room", (0, 1.5), objects=["sofa", "fruit_bowl"]),
    }
    extra.setdefault("tick_period_s", 0.5)
    return FakeWorld(places, **extra)


# -- settings --------------------------------------------------------------------------------


def test_from_config_builds_the_places_and_settings() -> None:
    world = WORLD.create(
        {"tick_period_s": 0.25, "speed_mps": 2, "start": "kitchen", "places": PLACES}, seed=3
    )
    assert world.tick_period_s == 0.25
    assert world.speed_mps == 2.0
    assert world.at == "kitchen"
    assert world.places["kitchen"] == Place("kitchen", (2.0, 0.0), ["orange"], ["fridge", "fruit_bowl"])
    assert world.places["hall"] == Place("hall", (0.0, 0.0), [], [])


def test_from_config_defaults() -> None:
    world = WORLD.create({"places": PLACES})
    assert (world.tick_period_s, world.speed_mps, world.sim_time_s) == (0.1, 1.0, 0.0)
    assert world.at == "hall"  # the first place


def test_a_spec_world_section_makes_a_fake_world() -> None:
    world = create_world({"type": "fake", "places": PLACES, "start": "kitchen"})
    assert isinstance(world, FakeWorld)
    assert isinstance(world, World)
    assert world.at == "kitchen"


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (
            {"places": PLACES, "tick": 0.1},
            "fake world has no setting 'tick'; valid choices: places, speed_mps, start, tick_period_s",
        ),
        ({"places": [1, 2]}, "fake world setting 'places' must be a mapping, got [1, 2] (list)"),
        (
            {"places": {"hall": [0, 0]}},
            "fake world setting 'places' is not valid: place 'hall' must be a mapping with xy, items, objects",
        ),
        (
            {"places": {"hall": {"xy": [0, 0], "colour": "red"}}},
            "fake world setting 'places' is not valid: place 'hall' has no setting 'colour'; valid choices: items, objects, xy",
        ),
        (
            {"places": {"den": {"xy": [0, 0], "items": "orange"}}},
            "fake world setting 'places' is not valid: place 'den': 'items' must be a list of labels, got 'orange'",
        ),
        (
            {"places": {"den": {"xy": [0, 0], "objects": ["sofa", 3]}}},
            "fake world setting 'places' is not valid: place 'den': 'objects' must be a list of labels, got ['sofa', 3]",
        ),
    ],
)
def test_bad_settings_are_named(config: dict[str, Any], message: str) -> None:
    with pytest.raises(WorldError) as info:
        WORLD.create(config)
    assert str(info.value) == message


@pytest.mark.parametrize("xy", [None, [1], [1, 2, 3], [0, "north"], [True, 0], "0, 0", [float("nan"), 0]])
def test_a_bad_xy_names_the_place_and_the_value(xy: Any) -> None:
    attic = {"xy": xy} if xy is not None else {}  # None: left out
    with pytest.raises(WorldError) as info:
        WORLD.create({"places": {"hall": {"xy": [0, 0]}, "attic": attic}})
    assert str(info.value) == (
        f"fake world setting 'places' is not valid: place 'attic' needs xy: [x, y] in metres, got {xy!r}"
    )


@pytest.mark.parametrize("key", ["tick_period_s", "speed_mps"])
@pytest.mark.parametrize("value", [0, -0.1, "fast", True, None, float("nan"), float("inf")])
def test_a_bad_number_names_the_setting_and_the_value(key: str, value: Any) -> None:
    with pytest.raises(WorldError) as info:
        WORLD.create({"places": PLACES, key: value})
    message = str(info.value)
    assert message.startswith(f"fake world setting '{key}' must be a")
    assert message.endswith(f"got {value!r}") or f"got {value!r} (" in message


def test_an_unknown_start_place_is_named_with_the_places() -> None:
    with pytest.raises(WorldError) as info:
        WORLD.create({"places": PLACES, "start": "attic"})
    assert str(info.value) == "start place 'attic' is not a place; valid choices: hall, kitchen"


def test_a_start_that_is_not_a_name_is_refused() -> None:
    with pytest.raises(WorldError) as info:
        WORLD.create({"places": PLACES, "start": 3})
    assert str(info.value) == "fake world setting 'start' must be a string, got 3 (int)"


@pytest.mark.parametrize(
    "kwargs", [{"tick_period_s": 0}, {"speed_mps": -1.0}, {"tick_period_s": float("nan")}]
)
def test_the_constructor_refuses_bad_numbers_too(kwargs: dict[str, float]) -> None:
    with pytest.raises(WorldError, match="must be a finite number more than 0"):
        FakeWorld(**kwargs)  # type: ignore[arg-type]


# -- time and motion -------------------------------------------------------------------------------


def test_sim_time_is_the_number_of_advances_times_the_period_without_drift() -> None:
    world = FakeWorld(tick_period_s=0.1)
    for _ in range(10):
        world.advance()
    assert world.advances == 10
    assert world.sim_time_s == 1.0  # adding 0.1 ten times would give 0.9999999999999999


def test_the_robot_walks_in_a_straight_line_at_its_speed_and_stops_exactly_there() -> None:
    world = FakeWorld(
        {"hall": Place("hall", (0, 0)), "den": Place("den", (3, 4))}, speed_mps=1.0, tick_period_s=1.0
    )
    assert world.at == "hall"
    assert world.distance_to("den") == 5.0
    world.go_to("den")
    world.advance()
    assert world.position == pytest.approx((0.6, 0.8))
    assert world.at is None
    assert world.distance_to("den") == pytest.approx(4.0)
    for _ in range(4):
        world.advance()
    assert world.position == (3.0, 4.0)
    assert world.at == "den"
    assert world.goal is None
    world.advance()  # no goal: it stays
    assert world.position == (3.0, 4.0)


def test_the_last_step_is_not_overshot() -> None:
    world = FakeWorld({"a": Place("a", (0, 0)), "b": Place("b", (1, 0))}, speed_mps=0.75, tick_period_s=1.0)
    world.go_to("b")
    world.advance()
    assert world.position == (0.75, 0.0)
    world.advance()
    assert world.position == (1.0, 0.0)


def test_the_robot_starts_at_the_start_place_or_the_origin() -> None:
    assert flat(start="kitchen").at == "kitchen"
    assert flat().at == "hall"
    empty = FakeWorld()
    assert empty.position == (0.0, 0.0)
    assert empty.at is None
    assert empty.visible_objects() == []


def test_what_the_robot_sees_and_what_a_search_finds() -> None:
    world = flat(start="living_room")
    assert world.visible_objects() == ["sofa", "fruit_bowl"]
    assert world.items_at("kitchen") == ["orange"]
    assert world.items_at("living_room") == []
    world.go_to("kitchen")
    world.advance()
    assert world.at is None
    assert world.visible_objects() == []  # nothing between places


@pytest.mark.parametrize("call", ["place", "go_to", "distance_to", "items_at"])
def test_an_unknown_place_is_refused_with_the_places(call: str) -> None:
    with pytest.raises(WorldError) as info:
        getattr(flat(), call)("attic")
    assert str(info.value) == "no place 'attic' in the fake world; valid choices: hall, kitchen, living_room"


def test_close() -> None:
    world = flat()
    world.close()
    assert world.closed


# -- behaviours ------------------------------------------------------------------------------------


def test_go_to_place_runs_while_walking_and_succeeds_on_arrival() -> None:
    world = flat()
    harness = Harness.behaviour("GoToPlace", {"place": "kitchen"}, world=world)
    result = harness.run(max_ticks=20)
    # 2 m at 1 m/s, 0.5 s a tick: four steps between ticks.
    assert result.statuses == ["running"] * 4 + ["success"]
    assert result.feedback == [f"{d} m to kitchen" for d in ("2.0", "1.5", "1.0", "0.5")] + ["at kitchen"]
    assert result.writes_per_tick == [[], [], [], [], [("/robot_place", "kitchen")]]
    assert [(e["tick"], e["key"], e["value"]) for e in result.of_kind("write")] == [
        (5, "/robot_place", "kitchen")
    ]
    assert world.at == "kitchen"


def test_go_to_place_takes_the_place_from_the_blackboard_and_writes_where_it_is_told() -> None:
    harness = Harness.behaviour(
        "GoToPlace", {"place": "{room}", "arrived": "{where}"}, world=flat(), blackboard={"room": "kitchen"}
    )
    result = harness.run(max_ticks=20)
    assert result.final == "success"
    assert result.writes == [("/where", "kitchen")]
    assert harness.get("where") == "kitchen"


def test_go_to_the_place_the_robot_is_at_succeeds_at_once() -> None:
    harness = Harness.behaviour("GoToPlace", {"place": "hall"}, world=flat())
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == [("/robot_place", "hall")]


def test_go_to_an_unknown_place_fails_with_the_places() -> None:
    harness = Harness.behaviour("GoToPlace", {"place": "attic"}, world=flat())
    result = harness.run(max_ticks=5)
    assert result.statuses == ["failure"]
    message = "no place 'attic' in the fake world; valid choices: hall, kitchen, living_room"
    assert result.feedback == [message]
    assert [(e["node"], e["message"]) for e in result.of_kind("error")] == [("GoToPlace", message)]
    assert result.writes == []


class Stub:
    """A world that advances but offers none of the fake world's methods."""

    tick_period_s = 0.1
    sim_time_s = 0.0

    def advance(self) -> None:
        pass

    def close(self) -> None:
        pass


def test_go_to_place_in_a_world_without_go_to_fails_naming_what_is_missing() -> None:
    harness = Harness.behaviour("GoToPlace", {"place": "kitchen"}, world=Stub(), registry=fake_registry())
    result = harness.run(max_ticks=5)
    assert result.statuses == ["failure"]
    assert result.feedback == ["GoToPlace (GoToPlace) acts in the fake world (world type fake), not in Stub"]


def test_search_place_runs_for_its_duration_then_finds_the_item() -> None:
    harness = Harness.behaviour(
        "SearchPlace",
        {"place": "kitchen", "target": "orange", "duration_s": 1.0},
        world=flat(start="kitchen"),
    )
    result = harness.run(max_ticks=20)
    assert result.statuses == ["running", "running", "success"]
    assert result.feedback == ["searching kitchen for orange"] * 2 + ["found orange at kitchen"]
    assert result.writes == [("/found", {"item": "orange", "place": "kitchen"})]
    assert result.writes_per_tick[2] == result.writes


def test_search_place_fails_when_the_item_is_not_there() -> None:
    harness = Harness.behaviour(
        "SearchPlace", {"place": "kitchen", "target": "sock", "duration_s": 0.5}, world=flat(start="kitchen")
    )
    result = harness.run(max_ticks=20)
    assert result.statuses == ["running", "failure"]
    assert result.feedback[-1] == "no sock at kitchen"
    assert result.writes == []


def test_search_place_fails_at_once_when_the_robot_is_elsewhere() -> None:
    harness = Harness.behaviour("SearchPlace", {"place": "kitchen", "target": "orange"}, world=flat())
    result = harness.run(max_ticks=20)
    assert result.statuses == ["failure"]
    assert result.feedback == ["the robot is not at kitchen"]
    assert harness.get("found") is None


def test_search_place_of_zero_seconds_answers_in_the_first_tick() -> None:
    harness = Harness.behaviour(
        "SearchPlace",
        {"place": "kitchen", "target": "orange", "duration_s": 0.0, "found": "{hit}"},
        world=flat(start="kitchen"),
    )
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == [("/hit", {"item": "orange", "place": "kitchen"})]


def test_go_then_search_in_a_sequence() -> None:
    text = """
trees:
  main:
    root:
      sequence:
        name: Fetch
        memory: true
        children:
          - GoToPlace: {place: kitchen}
          - SearchPlace: {place: kitchen, target: orange, duration_s: 0.5}
"""
    harness = Harness.from_yaml(text, world=flat())
    result = harness.run(max_ticks=50)
    assert result.statuses == ["running"] * 5 + ["success"]
    assert result.writes == [
        ("/robot_place", "kitchen"),
        ("/found", {"item": "orange", "place": "kitchen"}),
    ]


def test_observe_place_writes_what_is_visible_here() -> None:
    harness = Harness.behaviour("ObservePlace", {}, world=flat(start="living_room"))
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == [("/seen", ["sofa", "fruit_bowl"])]
    assert result.feedback == ["saw sofa, fruit_bowl"]
    assert [(e["key"], e["value"]) for e in result.of_kind("write")] == [("/seen", ["sofa", "fruit_bowl"])]


def test_observe_place_between_places_sees_nothing() -> None:
    world = flat()
    world.go_to("kitchen")
    world.advance()
    harness = Harness.behaviour("ObservePlace", {"seen": "{around}"}, world=world)
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == [("/around", [])]
    assert result.feedback == ["saw nothing"]


HINTS = {"fruit_bowl": "kitchen", "pillow": "bedroom", "towel": "attic"}


def promote(seen: list[str], ranking: list[str]) -> Harness:
    return Harness.behaviour(
        "PromoteHinted",
        {"ranking": "{rooms}", "hints": HINTS},
        blackboard={"rooms": ranking, "seen": seen},
    )


def test_promote_hinted_moves_the_hinted_places_to_the_front_and_says_why() -> None:
    harness = promote(["sofa", "pillow", "fruit_bowl"], ["living_room", "kitchen", "bathroom", "bedroom"])
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == [
        ("/ranking_reason", "saw pillow -> bedroom, fruit_bowl -> kitchen"),
        ("/rooms", ["bedroom", "kitchen", "living_room", "bathroom"]),
    ]
    assert result.feedback == ["promoted bedroom, kitchen"]
    logged = [(e["key"], e["value"]) for e in result.of_kind("write")]
    assert logged == [("/rooms", ["bedroom", "kitchen", "living_room", "bathroom"])]


def test_promote_hinted_without_hints_leaves_the_ranking_alone() -> None:
    harness = promote(["sofa", "towel"], ["kitchen", "bedroom"])  # towel hints at a room not ranked
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == []
    assert result.feedback == ["no hints"]
    assert harness.get("rooms") == ["kitchen", "bedroom"]


def test_promote_hinted_writes_nothing_when_the_hinted_place_is_first_already() -> None:
    harness = promote(["fruit_bowl"], ["kitchen", "bedroom"])
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == []
    assert result.feedback == ["promoted kitchen"]


def test_promote_hinted_with_nothing_seen_yet() -> None:
    harness = Harness.behaviour(
        "PromoteHinted", {"ranking": "{rooms}", "hints": HINTS}, blackboard={"rooms": ["kitchen"]}
    )
    result = harness.run(max_ticks=5)
    assert result.statuses == ["success"]
    assert result.writes == []
