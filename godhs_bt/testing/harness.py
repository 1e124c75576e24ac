"""A harness for unit-testing one behaviour or one subtree.

Tick a node with a given blackboard, a fake world and a scripted language
model, then assert on the status of every tick and on every blackboard write::

    from godhs_bt.testing import Harness, FakeWorld, Place

    def test_go_to_place_arrives():
        world = FakeWorld({"hall": Place("hall", (0, 0)), "kitchen": Place("kitchen", (1, 0))})
        harness = Harness.behaviour("GoToPlace", {"place": "kitchen"}, world=world)
        result = harness.run(max_ticks=50)
        assert result.statuses[-1] == "success"
        assert ("/robot_place", "kitchen") in result.writes

The node is built through the same spec loader as a tree file, so its
parameters are checked exactly as they would be in a spec, and it is ticked by
the same :class:`~godhs_bt.bt.runner.Episode` as a real run: the world advances
one tick period between ticks.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import py_trees
import yaml

from godhs_bt.bt.registry import Registry, default_registry
from godhs_bt.bt.spec import loads_spec
from godhs_bt.events import Event, Recorder
from godhs_bt.params import absolute_key
from godhs_bt.session import Session
from godhs_bt.world import provided_by, world_type_of

__all__ = ["Harness", "HarnessResult"]

# Activity types of py_trees' stream that set a value (the first write of a key is INITIALISED).
_WRITES = (py_trees.blackboard.ActivityType.WRITE.value, py_trees.blackboard.ActivityType.INITIALISED.value)


@dataclass
class HarnessResult:
    """What happened over the ticks run.

    Attributes:
        statuses: the node's status after each tick ("running", "success", ...).
        feedback: its feedback message after each tick.
        writes: every blackboard write, as (absolute key, value), in order.
        writes_per_tick: the writes of each tick.
        events: the episode events (status changes, reorders, logged writes, errors).
    """

    statuses: list[str] = field(default_factory=list)
    feedback: list[str] = field(default_factory=list)
    writes: list[tuple[str, Any]] = field(default_factory=list)
    writes_per_tick: list[list[tuple[str, Any]]] = field(default_factory=list)
    events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def final(self) -> str:
        """The status after the last tick."""
        return self.statuses[-1] if self.statuses else "invalid"

    def of_kind(self, kind: str | type[Event]) -> list[dict[str, Any]]:
        """The events of one kind (``Error`` or ``"error"``, see :mod:`godhs_bt.events`), in order."""
        name = kind if isinstance(kind, str) else kind.kind
        return [e for e in self.events if e["event"] == name]


class Harness:
    """Ticks one node (a behaviour or a subtree) in isolation.

    Args:
        root: the node to tick.
        blackboard: initial entries; keys may be relative (``target``) or absolute.
        world: the world advanced between ticks (a :class:`FakeWorld` by default).
        llm: the language model handed to behaviours as the ``llm`` service.
        services: further services handed to ``setup``.
    """

    def __init__(
        self,
        root: py_trees.behaviour.Behaviour,
        blackboard: Mapping[str, Any] | None = None,
        world: Any = None,
        llm: Any = None,
        services: Mapping[str, Any] | None = None,
    ) -> None:
        self.root = root
        self.recorder = Recorder()
        entries = {absolute_key(k): v for k, v in (blackboard or {}).items()}
        self.session = Session(
            root=root, world=_world_or_fake(world), blackboard=entries, llm=llm, services=services
        )
        self.world = self.session.world
        self.llm = llm
        self.episode = self.session.episode
        self.episode.events.listen(self.recorder)
        self.result = HarnessResult(events=self.recorder.events)

    @classmethod
    def behaviour(
        cls,
        type_id: str,
        params: Mapping[str, Any] | None = None,
        registry: Registry | None = None,
        **kwargs: Any,
    ) -> Harness:
        """A harness around one registered behaviour type, built as a spec would build it.

        Args:
            type_id: the behaviour type.
            params: its parameters and keys, as in a spec (``{"place": "{room}"}``).
            registry: where to find the type (the default registry otherwise).
            **kwargs: blackboard, world, llm, services (see :class:`Harness`).
        """
        document = {"trees": {"main": {"root": {type_id: dict(params or {})}}}}
        return cls.from_yaml(yaml.safe_dump(document), registry=registry, **kwargs)

    @classmethod
    def from_yaml(
        cls, text: str, tree: str | None = None, registry: Registry | None = None, **kwargs: Any
    ) -> Harness:
        """A harness around a tree of a spec given as YAML text (its main tree by default).

        The spec's initial blackboard (:meth:`~godhs_bt.bt.spec.Spec.initial_blackboard`) is used unless
        ``blackboard`` is given.
        """
        world = kwargs["world"] = _world_or_fake(kwargs.get("world"))
        # The world's own behaviours (the fake world's GoToPlace, ...) are known to its specs.
        kind = world_type_of(world)
        registry = (registry or default_registry()).with_modules(kind.behaviours if kind else ())
        spec = loads_spec(text, label="<harness>", registry=registry)
        root = spec.build(tree, provided_by(world), f"this run's world ({type(world).__name__})")
        kwargs.setdefault("blackboard", spec.initial_blackboard(tree))
        return cls(root, **kwargs)

    def tick(self, count: int = 1) -> HarnessResult:
        """Tick ``count`` times (the world advances after each tick), whatever the status."""
        for _ in range(count):
            self._tick_once()
        return self.result

    def run(self, max_ticks: int = 1000) -> HarnessResult:
        """Tick until the node is no longer RUNNING, at most ``max_ticks`` times."""
        for _ in range(max_ticks):
            if self._tick_once() != py_trees.common.Status.RUNNING:
                break
        return self.result

    def close(self) -> None:
        """Stop the node if it still runs and close the world (the session's parts)."""
        self.session.close()

    def get(self, key: str, default: Any = None) -> Any:
        """A blackboard entry (relative keys are taken from the root namespace)."""
        storage = py_trees.blackboard.Blackboard.storage
        return storage.get(absolute_key(key), default)

    def _tick_once(self) -> py_trees.common.Status:
        if not self.episode.ticks:
            self.episode.setup()
        # py_trees' activity stream sees every write, also those of py_trees' own behaviours.
        blackboard = py_trees.blackboard.Blackboard
        blackboard.enable_activity_stream()
        try:
            status = self.episode.step()
            stream = blackboard.activity_stream
            items = stream.data if stream is not None else []
            writes = [(item.key, item.current_value) for item in items if item.activity_type in _WRITES]
        finally:
            blackboard.disable_activity_stream()
        self.result.statuses.append(status.name.lower())
        self.result.feedback.append(self.root.feedback_message)
        self.result.writes.extend(writes)
        self.result.writes_per_tick.append(writes)
        return status


def _world_or_fake(world: Any) -> Any:
    if world is not None:
        return world
    # Imported here: the fake world is a test double of godhs_bt.testing, which re-exports this module.
    from godhs_bt.testing.fake_world import FakeWorld

    return FakeWorld()
