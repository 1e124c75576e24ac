"""Homes of a user's own that the end-to-end tests search, and how they explore and search them."""

from __future__ import annotations

from typing import Any

# A study of the user's own: a workbench and a stapler the catalogue does not have, beside a desk and
# a shelf it does.
WORKSHOP = """\
version: 1
name: workshop
start: [1.5, 2.5, 0.0]
rooms:
  - {id: shop, type: study, x: [0, 8], y: [0, 5]}
item_types:
  stapler: {shape: box, size_m: [0.16, 0.05, 0.07], rgba: [0.8, 0.1, 0.1], category: stationery}
carrier_models:
  workbench: {features: [top, bottom], size_m: [0.8, 1.6, 0.9], opening: none}
carriers:
  - {id: bench, model: workbench, room: shop, pose: [7.5, 2.5, 3.1416]}
  - {id: desk_1, model: desk, room: shop, pose: [4.0, 4.6, -1.5708]}
  - {id: shelf_1, model: shelf, room: shop, pose: [4.0, 0.22, 1.5708]}
items:
  - {type: stapler, carrier: bench, feature: top}
  - {type: pen, carrier: desk_1, feature: top}
"""


def explore_home(text: str, source: str, explorer: Any = None) -> tuple[Any, Any, Any]:
    """(scene, the godhs spec, the home explored by the ``explore`` tree of ``explorer``, a spec,
    or else of the godhs spec) of a scene's YAML text."""
    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.episodes import explored
    from godhs_bt.sim.scene import loads_scene
    from godhs_bt.sim.world import DarkoWorld

    scene = loads_scene(text, source=source)
    spec = load_spec(resolve_spec_path("godhs"))
    home = explored.explore(
        explorer or spec,
        DarkoWorld(scene=scene, fidelity="kinematic"),
        {},
        "prior",
        0,
        max_ticks=20_000,
        max_wall_s=120,
    )
    assert home.outcome == "succeeded", home.reason
    return scene, spec, home


def search_from(
    scene: Any, spec: Any, home: Any, entries: dict[str, Any], max_ticks: int, max_wall_s: float
) -> tuple[Any, list[dict[str, Any]]]:
    """(result, events) of the spec's ``search`` tree from ``home`` with the blackboard ``entries``."""
    from godhs_bt.episodes import explored
    from godhs_bt.session import Session
    from godhs_bt.sim.world import DarkoWorld

    world = DarkoWorld(scene=scene, fidelity="kinematic")
    explored.restore_robot(world, home)
    events: list[dict[str, Any]] = []
    session = Session(spec, tree="search", world=world, blackboard=entries, llm="prior", seed=0)
    session.events.listen(events.append)
    with session:
        result = session.run(max_ticks=max_ticks, max_wall_s=max_wall_s)
    return result, events
