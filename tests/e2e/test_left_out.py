"""trees/godhs.yaml searches the carriers its classification left out once every room is searched.

A kitchenette with a table and a kitchen cabinet, a bottle left on the cabinet: the offline model
keeps the table for a bottle and leaves the cabinet out (in the family house of sim/scenes, a
bottle in a kitchen cabinet went unfound so), so the ranked search of the rooms fails; the pass
over what it left out then searches the cabinet and finds the bottle. With ``search_left_out``
off, the search ends without it, and the cabinet is never searched.
"""

from __future__ import annotations

from typing import Any

import pytest

from godhs_bt.episodes import explored

from .homes import explore_home, search_from

KITCHENETTE = """\
version: 1
name: kitchenette
start: [1.0, 2.5, 0.0]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 6], y: [0, 5]}
carriers:
  - {id: table, model: table, room: kitchen, pose: [3.0, 2.6, 0.0]}
  - {id: cabinet, model: kitchen_cabinet, room: kitchen, pose: [0.3, 0.6, 0.0]}
items:
  - {type: bottle, carrier: cabinet, feature: top}
"""


@pytest.fixture(scope="module")
def home() -> Any:
    return explore_home(KITCHENETTE, "kitchenette.yaml")


def _search(home: Any, left_out: bool) -> tuple[Any, list[dict[str, Any]]]:
    scene, spec, explored_home = home
    entries = explored.fresh_blackboard(explored_home)
    entries.update({"/target": "bottle", "/search_left_out": left_out})
    return search_from(scene, spec, explored_home, entries, max_ticks=6000, max_wall_s=180)


def _searched(events: list[dict[str, Any]]) -> list[str]:
    return [e["model"] for e in events if e["event"] == "search" and e["level"] == "carrier"]


def test_the_carriers_the_model_left_out_are_searched_last_and_the_target_found(home: Any) -> None:
    result, events = _search(home, left_out=True)
    searched = _searched(events)
    assert result.outcome.value == "found", result.reason
    assert "kitchen_cabinet" in searched and searched.index("kitchen_cabinet") > searched.index("table")


def test_without_the_pass_over_what_was_left_out_the_search_ends_without_it(home: Any) -> None:
    result, events = _search(home, left_out=False)
    assert result.outcome.value != "found", _searched(events)
    assert "kitchen_cabinet" not in _searched(events)
