"""The paper's search metrics."""

from __future__ import annotations

import pytest

from godhs_bt.metrics import found_item, osr, regions_of, search_rates
from godhs_bt.sim.scene import bundled_scenes, load_scene


def test_osr_weighs_rooms_carriers_and_regions_as_the_paper_does() -> None:
    assert osr(1.0, 0.0, 0.0) == pytest.approx(0.2)
    assert osr(0.0, 1.0, 0.0) == pytest.approx(0.3)
    assert osr(0.0, 0.0, 1.0) == pytest.approx(0.5)
    assert osr(40.0, 30.0, 20.0) == pytest.approx(27.0)  # percent in, percent out


# -- R_r, R_c, R_i from an episode's search events, counted by hand on the paper's flat -------------

FLAT = load_scene(bundled_scenes()["flat"])


def mark(
    level: str, carrier: str, model: str, xy: tuple[float, float], feature: str = ""
) -> dict[str, object]:
    event: dict[str, object] = {
        "event": "search",
        "level": level,
        "carrier": carrier,
        "model": model,
        "xy": list(xy),
    }
    if feature:
        event["feature"] = feature
    return event


def test_the_flat_holds_7_rooms_38_carriers_and_94_feature_regions() -> None:
    assert (len(FLAT.rooms), len(FLAT.carriers), len(regions_of(FLAT))) == (7, 38, 94)


def test_rates_count_each_room_carrier_and_region_once_by_the_scene_s_truth() -> None:
    events = [
        {"event": "status", "node": "Explore"},  # not a search event: ignored
        mark("carrier", "fridge_1", "fridge", (-5.56, -5.58)),
        mark("region", "fridge_1", "fridge", (-5.56, -5.58), "top"),
        mark("region", "fridge_1", "fridge", (-5.56, -5.58), "top"),  # another view of it: once
        mark("region", "fridge_1", "fridge", (-5.56, -5.58), "inside"),
        # A carrier whose inspection started, none of whose views ran: it and its room count.
        mark("carrier", "shelf_3", "shelf", (8.02, -5.76)),
        # A sofa where the flat has none: a false carrier, counted nowhere.
        mark("carrier", "sofa_9", "sofa", (-2.0, -2.0)),
        mark("region", "sofa_9", "sofa", (-2.0, -2.0), "top"),
    ]
    rates = search_rates(events, FLAT)
    assert rates.rooms == ("kitchen", "study")
    assert rates.carriers == ("fridge", "study_shelf_1")
    assert rates.regions == (("fridge", "top"), ("fridge", "inside"))
    assert rates.false_carriers == ("sofa_9",)
    assert rates.r_r == pytest.approx(100 * 2 / 7)
    assert rates.r_c == pytest.approx(100 * 2 / 38)
    assert rates.r_i == pytest.approx(100 * 2 / 94)
    assert rates.osr == pytest.approx(0.2 * 200 / 7 + 0.3 * 200 / 38 + 0.5 * 200 / 94)
    assert rates.as_dict()["OSR"] == round(rates.osr, 2)


def test_two_of_the_robot_s_carriers_on_one_scene_carrier_count_it_once() -> None:
    # The nearer one is the table; the farther, 0.45 m off, matches nothing left.
    events = [
        mark("carrier", "table_1", "table", (-3.0, -2.6)),
        mark("carrier", "table_2", "table", (-3.3, -2.25)),
    ]
    rates = search_rates(events, FLAT)
    assert rates.carriers == ("kitchen_table",) and rates.false_carriers == ("table_2",)
    assert rates.matched == {"table_1": "kitchen_table"}


def test_no_search_is_no_rate() -> None:
    rates = search_rates([], FLAT)
    assert (rates.r_r, rates.r_c, rates.r_i, rates.osr) == (0.0, 0.0, 0.0, 0.0)


def test_the_item_found_is_the_target_s_on_the_carrier_nearest_where_it_was_seen() -> None:
    assert found_item("orange", [-5.3, -5.7, 0.06], FLAT) == {
        "type": "orange",
        "carrier": "fridge",
        "feature": "inside",
    }
    assert found_item("orange", None, FLAT) is None
    assert found_item("unicorn", [0.0, 0.0, 0.0], FLAT) is None


def test_a_search_s_summary_names_the_item_found_and_the_model_s_calls() -> None:
    from godhs_bt.metrics import search_summary

    events = [
        mark("carrier", "fridge_1", "fridge", (-5.56, -5.58)),
        mark("region", "fridge_1", "fridge", (-5.56, -5.58), "inside"),
        {"event": "llm", "corrected": True, "fallback": False},
        {"event": "llm", "corrected": False, "fallback": True},
        {
            "event": "write",
            "key": "/found",
            "value": {"type": "orange", "pixels": 90, "position": [-5.3, -5.7, 0.1]},
        },
    ]
    summary = search_summary(events, FLAT, "orange")
    assert summary["found"] and summary["found_item"] == {
        "type": "orange",
        "carrier": "fridge",
        "feature": "inside",
    }
    assert (summary["llm_calls"], summary["llm_corrections"], summary["llm_fallbacks"]) == (2, 1, 1)
    assert summary["rooms_searched"] == ["kitchen"]
    missed = search_summary(events[:2], FLAT, "orange")
    assert not missed["found"] and missed["found_item"] is None


def test_random_room_orders_search_as_many_rooms_as_expected() -> None:
    # Rooms in the Order behaviour's random order, each searched (one carrier marked) until the
    # kitchen, where the orange is: R_r's mean over many seeds is the analytic (n + 1) / 2n of a
    # uniformly random position, within its 99% confidence interval.
    import statistics

    from godhs_bt.testing import Harness

    rooms = [room.id for room in FLAT.rooms]
    first_carrier = {room: next(c for c in FLAT.carriers if c.room == room) for room in rooms}
    rates = []
    for seed in range(300):
        harness = Harness.behaviour("Order", {"items": rooms, "by": "random", "seed": seed})
        assert harness.run().final == "success"
        events = []
        for room in harness.get("ranking"):
            carrier = first_carrier[room]
            events.append(
                mark("carrier", f"{carrier.model.name}_{room}", carrier.model.name, carrier.pose[:2])
            )
            if room == "kitchen":
                break
        rates.append(search_rates(events, FLAT).r_r)
    expected = 100 * (len(rooms) + 1) / 2 / len(rooms)
    half_width = 2.576 * statistics.stdev(rates) / len(rates) ** 0.5
    assert abs(statistics.mean(rates) - expected) <= half_width


# -- path lengths from the runner's path events -----------------------------------------------------


def path(base: list[list[float]], ee: list[list[float]]) -> dict[str, object]:
    return {"event": "path", "base": base, "ee": ee}


def test_path_lengths_sum_the_logged_poses_over_the_episode_and_the_search_after_exploring() -> None:
    from godhs_bt.metrics import path_lengths, search_path

    events = [
        # Exploring: 3 m east, a turn in place (no length), then the exploration ends at tick 30.
        path([[1, 0.0, 0.0, 0.0], [10, 3.0, 0.0, 0.0], [20, 3.0, 0.0, 1.57]], [[1, 0.5, 0.0, 1.0]]),
        {"event": "map", "tick": 30, "grid": {}, "trajectory": [[0.0, 0.0], [3.0, 0.0]]},
        # Searching: 4 m north (the segment from the last pose of the event before counts), then
        # the hand 0.3 m up and 0.4 m ahead.
        path([[40, 3.0, 4.0, 1.57]], [[50, 0.5, 0.0, 1.3], [60, 0.9, 0.0, 1.3]]),
    ]
    assert path_lengths(events) == {
        "base_path_m": 7.0,
        "ee_path_m": 0.7,
        "search_base_path_m": 4.0,
        "search_ee_path_m": 0.7,
    }
    # The search's path starts where the exploration left the robot.
    assert search_path(events) == [[3.0, 0.0], [3.0, 4.0]]


def test_no_path_logged_is_no_path_length_and_no_exploration_no_search_phase() -> None:
    from godhs_bt.metrics import path_lengths, search_path

    assert set(path_lengths([]).values()) == {None}
    drive = [path([[1, 0.0, 0.0, 0.0], [5, 1.0, 0.0, 0.0]], [])]
    assert path_lengths(drive) == {
        "base_path_m": 1.0,
        "ee_path_m": None,
        "search_base_path_m": None,
        "search_ee_path_m": None,
    }
    assert search_path(drive) == []


def test_a_search_s_summary_holds_its_path_lengths() -> None:
    from godhs_bt.metrics import search_summary

    events = [mark("carrier", "fridge_1", "fridge", (-5.56, -5.58)), path([[1, 0, 0, 0], [2, 0, 2, 0]], [])]
    assert search_summary(events, FLAT, "orange")["base_path_m"] == 2.0


def test_the_summary_names_the_features_out_of_the_robot_s_reach_once_each() -> None:
    from godhs_bt.metrics import search_summary

    high = "no EE pose sees any of the 5 points of feature 'top' (the feature is 1.75..1.80 m up)"
    events = [
        mark("carrier", "shelf_3", "shelf", (8.02, -5.76)),
        {"event": "error", "node": "DetermineEEPoses", "message": high, "cause": "out_of_reach"},
        {"event": "error", "node": "DetermineEEPoses", "message": high, "cause": "out_of_reach"},
        {"event": "error", "node": "ToCarrier", "message": "no route", "cause": "no_route"},
    ]
    assert search_summary(events, FLAT, "orange")["out_of_reach"] == [f"shelf_3: {high}"]
