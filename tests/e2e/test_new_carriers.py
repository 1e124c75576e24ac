"""trees/godhs.yaml re-ranks a room's carriers when the search sees one the exploration missed.

A kitchenette with a table and a desk, the orange on the desk. The home is explored from the
start, looking around there only (no lookouts), then the desk is taken out of the carrier list (as
if the exploration had not seen it), and the search starts: the table is the only carrier left to
rank. Its views show the desk, which joins the list, is
ranked with the table's room and searched, and the orange is found on it. With
``rerank_on_new_carriers`` off, the desk joins the list but not the room's ranking.
"""

from __future__ import annotations

from typing import Any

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
  - {id: desk, model: desk, room: kitchen, pose: [3.2, 4.6, -1.5708]}
items:
  - {type: orange, carrier: desk, feature: top}
"""


# The exploration of trees/godhs.yaml without its lookouts: the search starts where the home
# starts, west of the table, from where the table's views show the desk behind it.
EXPLORE_FROM_THE_START = """\
version: 1
trees:
  explore:
    root:
      sequence:
        name: ExploreHome
        memory: true
        children:
          - Explore: {name: Explore, look_range_m: 0}
          - SegmentRooms: {name: SegmentRooms}
          - InferRoomTypes: {name: InferRoomTypes}
          - ListCarriers: {name: ListCarriers}
          - GetCarrierPCL: {name: GetCarrierPCL}
          - NameRooms: {name: NameRooms}
"""


def search_without_the_desk(rerank: bool) -> tuple[Any, list[dict[str, Any]], Any]:
    from godhs_bt.bt.spec import loads_spec

    explorer = loads_spec(EXPLORE_FROM_THE_START, "explore_from_the_start.yaml")
    scene, spec, home = explore_home(KITCHENETTE, "kitchenette.yaml", explorer)
    entries = explored.fresh_blackboard(home)
    carriers = entries["/carrier_map"]
    (desk,) = [i for i, c in carriers.instances.items() if c.label == "desk"]
    del carriers.instances[desk]
    del entries["/carrier_clouds"][desk]
    entries.update({"/target": "orange", "/rerank_on_new_carriers": rerank})
    result, events = search_from(scene, spec, home, entries, max_ticks=3000, max_wall_s=120)
    return result, events, carriers


def test_a_carrier_seen_on_the_way_is_ranked_with_its_room_and_searched() -> None:
    result, events, carriers = search_without_the_desk(rerank=True)
    (seen,) = [e for e in events if e["event"] == "new_carrier"]
    new = seen["carrier"]
    assert seen["model"] == "desk" and carriers.instances[new].room == carriers.instances["table_1"].room
    reorders = [e for e in events if e["event"] == "reorder" and e["node"] == "Carriers"]
    assert any(new in e["added"] and f"new carrier seen: {new}" in e["reason"] for e in reorders), reorders
    searched = [e["carrier"] for e in events if e["event"] == "search" and e["level"] == "carrier"]
    assert "table_1" in searched and new in searched
    assert result.outcome.value == "found", result.reason
    found = [e for e in events if e["event"] == "write" and e["key"] == "/found"]
    assert found and found[-1]["value"]["type"] == "orange"


def test_without_rerank_on_new_carriers_the_room_s_ranking_keeps_to_its_carriers() -> None:
    _, events, carriers = search_without_the_desk(rerank=False)
    (seen,) = [e for e in events if e["event"] == "new_carrier"]
    assert seen["carrier"] in carriers.instances
    assert not any(e["event"] == "reorder" and seen["carrier"] in e["added"] for e in events)
    searched = [e["carrier"] for e in events if e["event"] == "search" and e["level"] == "carrier"]
    # The room's ranking never takes it: it is searched only in the last pass, over the carriers
    # the first left out, after every one of the first.
    first = searched.index(seen["carrier"]) if seen["carrier"] in searched else len(searched)
    assert set(searched[:first]) == {"table_1"}
