"""The base class of godhs-bt behaviours: declared parameters, keys and services.

A behaviour type is a py_trees behaviour that declares, as class attributes,

* ``type_id``: the ID that tree specs use (``GoToPlace``);
* ``params``: the :class:`~godhs_bt.params.Param` values it takes;
* ``keys``: the :class:`~godhs_bt.params.Key` blackboard entries it reads or writes.

The spec loader checks every node against these declarations before anything
runs. Parameters given as ``{key}`` references are resolved from the blackboard
each time the node ticks, just before py_trees calls ``initialise``/``update``,
and are then available as ``self.p.<name>`` like the literal ones; a missing or
ill-typed value fails the node with a message instead of raising mid-episode.

What a behaviour needs from outside the tree arrives through ``setup(**kwargs)``,
the py_trees idiom: the runner calls ``setup(world=..., events=..., services=...)``
on every node. A behaviour declares the capabilities of the world it uses
(``requires = (Base,)``, see :mod:`godhs_bt.capabilities`), which loading a spec
checks against the world, and reaches them with :meth:`Behaviour.capability`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from types import SimpleNamespace
from typing import Any, ClassVar, TypeVar

import py_trees

from godhs_bt.errors import GodhsError, ParameterError, WorldError
from godhs_bt.events import Error, Events, Write
from godhs_bt.params import Key, Param, Ref, bind, walk_path
from godhs_bt.services import Services
from godhs_bt.vocabulary import FailureCause

Status = py_trees.common.Status


def _bare(doc: str) -> str:
    """A key's doc line without its leading article: "the floor map (FloorMap)" -> "floor map (FloorMap)"."""
    for article in ("the ", "a ", "an "):
        if doc.startswith(article):
            return doc[len(article) :]
    return doc


_MISSING: Any = object()
C = TypeVar("C")


class Behaviour(py_trees.behaviour.Behaviour):
    """Base class of registered behaviour types (see the module docstring)."""

    type_id: ClassVar[str] = ""
    params: ClassVar[tuple[Param, ...]] = ()
    keys: ClassVar[tuple[Key, ...]] = ()
    # The capabilities (godhs_bt.capabilities) it uses; a spec's world must provide them all.
    requires: ClassVar[tuple[type, ...]] = ()

    def __init__(self, name: str = "", **values: Any) -> None:
        type_id = self.type_id or type(self).__name__
        super().__init__(name or type_id)
        bound = bind(type_id, self.params, self.keys, values)
        self.p = SimpleNamespace(**bound.literals)
        self._refs: dict[str, Ref] = bound.refs
        self._key_names: dict[str, str] = bound.keys
        self._declared = {p.name: p for p in self.params}
        self._logged_keys = {k.name for k in self.keys if k.log}
        self._required = [(k, self._key_names[k.name]) for k in self.keys if k.required]
        self.world: Any = None
        self.events = Events()
        self._services: Services | None = None
        if self._refs or self._key_names:
            self.bb = self.attach_blackboard_client(name=self.name)
            for ref in self._refs.values():
                self.bb.register_key(ref.key, access=py_trees.common.Access.READ)
            for key in self.keys:
                absolute = self._key_names[key.name]
                if key.reads:
                    self.bb.register_key(absolute, access=py_trees.common.Access.READ)
                if key.writes:
                    self.bb.register_key(absolute, access=py_trees.common.Access.WRITE)

    @property
    def services(self) -> Services:
        """The episode's services, handed down by :meth:`setup`. A node used without them (a unit
        test's) gets services of its own when it first asks: made then, not in the constructor,
        because their caches cost more to make than the node, and a search builds thousands of
        nodes that are handed the episode's."""
        if self._services is None:
            self._services = Services()
        return self._services

    @services.setter
    def services(self, services: Services) -> None:
        self._services = services

    # -- py_trees life cycle -------------------------------------------------------------------

    def setup(self, **kwargs: Any) -> None:
        """Take the world, the event stream and the services handed down the tree."""
        self.world = kwargs.get("world", self.world)
        events = kwargs.get("events")
        if events is not None:
            self.events = events
        services = kwargs.get("services")
        if services is not None:
            self.services = services

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        """Resolve ``{key}`` parameters, then tick as py_trees does.

        A :class:`~godhs_bt.errors.GodhsError` raised by ``initialise`` or ``update``
        (a missing world, a refused request) fails this node with the message;
        any other exception is a bug and propagates to the runner.
        """
        try:
            if self._required and self.status != Status.RUNNING:
                self._check_required()
            if self._refs:
                self._resolve_refs()
            yield from super().tick()
        except GodhsError as exc:
            self.fail(str(exc), exc.cause)
            yield self

    def awaits(self) -> Callable[[], bool] | None:
        """While RUNNING, what this behaviour waits for: a test of the world, true once its next
        ``update`` may do more than return RUNNING (a motion ended), or None while it must be
        ticked every tick (the default). The runner skips the ticks in between
        (:mod:`godhs_bt.bt.skipping`)."""
        return None

    # -- for subclasses ------------------------------------------------------------------------

    def read(self, key: str, default: Any = _MISSING) -> Any:
        """The value of the declared key ``key`` (its spec name), or ``default`` when unset."""
        absolute = self._key_names[key]
        try:
            return self.bb.get(absolute)
        except KeyError:
            if default is _MISSING:
                raise ParameterError(f"{self.name}: the blackboard has no '{absolute}' yet") from None
            return default

    def write(self, key: str, value: Any) -> None:
        """Set the declared key ``key`` (its spec name); logged if the key is declared ``log=True``."""
        absolute = self._key_names[key]
        self.bb.set(absolute, value, overwrite=True)
        if key in self._logged_keys:
            self.events.emit(Write(node=self.name, key=absolute, value=value))

    def key_name(self, key: str) -> str:
        """The absolute blackboard key that the declared key ``key`` is mapped to."""
        return self._key_names[key]

    def capability(self, capability: type[C]) -> C:
        """The world as ``capability`` (one of :data:`requires`); WorldError says when it lacks it.

        Loading a spec checks the capabilities against its world; this check is for trees
        set up by hand (a test, a notebook) with a world that lacks one.
        """
        if self.world is None:
            raise WorldError(
                f"{self.name} ({self.type_id}) needs a world with {capability.__name__}, "
                "and this tree was set up without one"
            )
        if not isinstance(self.world, capability):
            raise WorldError(
                f"{self.name} ({self.type_id}) needs a world with {capability.__name__}; "
                f"{type(self.world).__name__} has none"
            )
        return self.world

    def fail(self, message: str, cause: FailureCause | None = None) -> None:
        """End this node with FAILURE now, log ``message`` as an error event (of ``cause``, when
        known) and show it as feedback."""
        self.feedback_message = message
        self.events.emit(Error(node=self.name, message=message, cause=cause))
        self.stop(Status.FAILURE)

    def _check_required(self) -> None:
        """Raise ParameterError, before the node starts, for a required key with no value."""
        for key, absolute in self._required:
            if not self.bb.exists(absolute):
                raise ParameterError(f"no {_bare(key.doc)} at {absolute} ({key.written_by} first)")

    def _resolve_refs(self) -> None:
        for name, ref in self._refs.items():
            try:
                value = self.bb.get(ref.key)
            except KeyError:
                raise ParameterError(
                    f"{self.name}: parameter '{name}' refers to {ref}, which is not on the blackboard"
                ) from None
            if ref.path:
                # Without a path there is nothing to walk, and no need to format its error message.
                value = walk_path(value, ref.path, f"{self.name}: parameter '{name}' ({ref})")
            problem = self._declared[name].problem(value)
            if problem:
                raise ParameterError(f"{self.name}: parameter '{name}' ({ref}) {problem}")
            setattr(self.p, name, value)
