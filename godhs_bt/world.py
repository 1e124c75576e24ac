"""Worlds: the World protocol the runner advances, and world types declared by name.

The runner ticks the tree and, between ticks, calls :meth:`World.advance` so that
time moves by one tick period; motion behaviours return RUNNING while the robot
moves. What else a world offers is a set of capabilities
(:mod:`godhs_bt.capabilities`).

A world type is declared by a :class:`WorldType`: its name in specs
(``world: {type: darko}``), the class that builds it, the capabilities it
provides and its settings (:class:`~godhs_bt.params.Param` declarations, like a
behaviour's parameters). The declaration is light to import, so a spec's world
section is checked at load (unknown setting, wrong type, a scene that does not
exist, a behaviour needing a capability the world lacks) without loading the
simulator. Packages add world types through the ``godhs_bt.worlds`` entry-point
group, each entry naming a :class:`WorldType`::

    [project.entry-points."godhs_bt.worlds"]
    my_robot = "my_robot.world:WORLD"
"""

from __future__ import annotations

import functools
import inspect
import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import metadata
from typing import Any, Protocol, runtime_checkable

from godhs_bt.capabilities import CAPABILITIES, Clock
from godhs_bt.deps import import_target
from godhs_bt.errors import SettingError, WorldError
from godhs_bt.params import Param

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "godhs_bt.worlds"

BUILTIN_WORLDS = {
    "fake": "godhs_bt.testing.fake_world:WORLD",
    "darko": "godhs_bt.sim.settings:WORLD",
}


@runtime_checkable
class World(Clock, Protocol):
    """A world the tree acts in, advanced by the runner one tick period at a time."""

    def advance(self) -> None:
        """Advance the world by one tick period (physics, robot motion, sensors)."""
        ...

    def close(self) -> None:
        """Release what the world holds (physics client, windows, connections); safe to call twice."""
        ...


def provided_by(world: Any) -> tuple[type, ...]:
    """The capabilities a world object implements (checked against the protocols' members)."""
    return tuple(c for c in CAPABILITIES if isinstance(world, c))


@dataclass(frozen=True)
class WorldType:
    """A world type as specs name it.

    Attributes:
        name: the ``type`` of a spec's world section.
        factory: ``"module:Class"`` of the world; the class has ``from_config(settings, seed)``,
            which gets the checked settings with their defaults filled in. Imported only when a
            world is created.
        provides: the capabilities its worlds implement.
        settings: the settings a spec may give it.
        doc: one line saying what it is.
        behaviours: modules of behaviour types that only make sense in this world (the fake
            world's); a spec with this world may use them.
    """

    name: str
    factory: str
    provides: tuple[type, ...]
    settings: tuple[Param, ...]
    doc: str
    behaviours: tuple[str, ...] = ()

    @property
    def setting_names(self) -> list[str]:
        return [s.name for s in self.settings]

    def check(self, settings: Mapping[str, Any]) -> dict[str, Any]:
        """The settings with defaults filled in.

        Raises:
            SettingError: naming the first unknown, missing or invalid setting.
        """
        declared = {s.name: s for s in self.settings}
        for key in settings:
            if key not in declared:
                raise _setting_error(f"{self.name} world has no setting {key!r}", key, self.setting_names)
        checked: dict[str, Any] = {}
        for setting in self.settings:
            if setting.name not in settings:
                if setting.required:
                    raise _setting_error(
                        f"{self.name} world needs the setting '{setting.name}' ({setting.doc})",
                        None,
                        self.setting_names,
                    )
                checked[setting.name] = setting.default
                continue
            value = settings[setting.name]
            problem = setting.problem(value)
            if problem:
                raise _setting_error(
                    f"{self.name} world setting '{setting.name}' {problem}", setting.name, setting.choices
                )
            checked[setting.name] = value
        return checked

    def world_class(self) -> Any:
        """The class that builds this world type's worlds (imported now)."""
        try:
            return import_target(self.factory)
        except (ImportError, AttributeError) as exc:
            raise WorldError(f"world type '{self.name}' ({self.factory}) cannot be loaded: {exc}") from exc

    def create(self, settings: Mapping[str, Any], seed: int = 0) -> World:
        """A new world of this type from a spec's settings (``type`` left out)."""
        checked = self.check(settings)
        world = self.world_class().from_config(checked, seed=seed)
        if not isinstance(world, World):
            raise WorldError(f"world type '{self.name}' does not implement the World protocol")
        return world


def _setting_error(problem: str, key: str | None, choices: Sequence[Any] | None) -> SettingError:
    return SettingError(problem, key, [str(c) for c in choices] if choices is not None else None)


def world_type_names() -> list[str]:
    """The names of every world type, built-in first, then entry points (nothing imported)."""
    return list(_world_targets())


@functools.cache
def _world_targets() -> dict[str, str]:
    # Scanning installed packages costs milliseconds; every spec with a world asks once per process.
    targets = dict(BUILTIN_WORLDS)
    for entry_point in metadata.entry_points(group=ENTRY_POINT_GROUP):
        targets.setdefault(entry_point.name, entry_point.value)
    return targets


def world_type(name: Any) -> WorldType:
    """The world type called ``name``; WorldError lists the known ones otherwise."""
    targets = _world_targets()
    if not isinstance(name, str) or name not in targets:
        raise WorldError(f"unknown world type {name!r}", choices=targets)
    return _declaration(name, targets[name])


def world_types() -> dict[str, WorldType]:
    """Every world type that can be loaded, by name; one that cannot is logged and left out."""
    types = {}
    for name, target in _world_targets().items():
        try:
            types[name] = _declaration(name, target)
        except WorldError as exc:
            log.warning("skipping world type %s: %s", name, exc)
    return types


@functools.cache
def _declaration(name: str, target: str) -> WorldType:
    try:
        declared = import_target(target)
    except (ImportError, AttributeError) as exc:
        raise WorldError(f"world type '{name}' ({target}) cannot be loaded: {exc}") from exc
    if not isinstance(declared, WorldType) or inspect.isclass(declared):
        raise WorldError(f"world type '{name}' ({target}) names a {type(declared).__name__}, not a WorldType")
    return declared


def world_type_of(world: Any) -> WorldType | None:
    """The declared type of a world object (by its class), None for a world of no declared type."""
    cls = type(world)
    factory = f"{cls.__module__}:{cls.__qualname__}"
    for kind in world_types().values():
        if kind.factory == factory:
            return kind
    return None


def create_world(config: Mapping[str, Any], seed: int = 0) -> World:
    """Create the world a spec's ``world`` section describes.

    Args:
        config: the ``world`` section: ``type`` and the type's own settings.
        seed: the random seed of the episode.

    Raises:
        WorldError: for an unknown type or settings the type rejects.
    """
    kind = world_type(config.get("type"))
    return kind.create({k: v for k, v in config.items() if k != "type"}, seed=seed)
