"""The World protocol: what the runner and the behaviours may ask of a world.

The runner ticks the tree and, between ticks, calls :meth:`World.advance` so
that simulated time moves by one tick period; motion behaviours return RUNNING
while the robot moves. The fake world (tests and the demo) implements this
protocol now; the pybullet DARKO world and a real robot implement it too, with
the robot's capabilities (base, arm, LiDAR, camera, articulated carriers) as
further methods that behaviours look for with
:meth:`godhs_bt.behaviour.Behaviour.require_world`.

World types are found by name: the built-in ones below and those that
packages announce in the ``godhs_bt.worlds`` entry-point group. A world type is
a class with ``from_config(config: dict, seed: int) -> World``.
"""

from __future__ import annotations

import functools
import importlib
import logging
from importlib import metadata
from typing import Any, Protocol, runtime_checkable

from godhs_bt.errors import WorldError

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "godhs_bt.worlds"

BUILTIN_WORLDS = {
    "fake": "godhs_bt.fake_world:FakeWorld",
    "darko": "godhs_bt.sim.world:DarkoWorld",
}


@runtime_checkable
class World(Protocol):
    """A world the tree acts in, advanced by the runner one tick period at a time."""

    @property
    def tick_period_s(self) -> float:
        """Simulated time between two ticks of the tree [s]."""
        ...

    @property
    def sim_time_s(self) -> float:
        """Simulated time since the world was created [s]."""
        ...

    def advance(self) -> None:
        """Advance the world by one tick period (physics, robot motion, sensors)."""
        ...

    def close(self) -> None:
        """Release what the world holds (physics client, windows, connections)."""
        ...


def world_types() -> dict[str, str]:
    """World type names -> 'module:Class', built-in first, then entry points."""
    return dict(_world_types())


@functools.cache
def _world_types() -> dict[str, str]:
    # Scanning installed packages costs milliseconds; every spec with a world asks once per process.
    types = dict(BUILTIN_WORLDS)
    for entry_point in metadata.entry_points(group=ENTRY_POINT_GROUP):
        types.setdefault(entry_point.name, entry_point.value)
    return types


def create_world(config: dict[str, Any], seed: int = 0) -> World:
    """Create the world a spec's ``world`` section describes.

    Args:
        config: the ``world`` section: ``type`` and the type's own settings.
        seed: the random seed of the episode.

    Raises:
        WorldError: for an unknown type or settings the type rejects.
    """
    types = world_types()
    type_name = config.get("type")
    if type_name not in types:
        raise WorldError(f"unknown world type {type_name!r}", choices=types)
    module_name, _, class_name = types[type_name].partition(":")
    try:
        world_class = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError) as exc:
        raise WorldError(f"world type '{type_name}' ({types[type_name]}) cannot be loaded: {exc}") from exc
    settings = {k: v for k, v in config.items() if k != "type"}
    world = world_class.from_config(settings, seed=seed)
    if not isinstance(world, World):
        raise WorldError(f"world type '{type_name}' does not implement the World protocol")
    return world
