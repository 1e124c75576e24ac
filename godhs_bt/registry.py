"""Behaviour type IDs mapped to the classes (or factories) that build them.

The default registry holds the built-in leaves, the fake world's behaviours,
the GODHS behaviours (``godhs_bt.behaviours``) and whatever third-party
packages announce through the ``godhs_bt.behaviours`` entry-point group. An
entry point names either a module (every behaviour type defined in it is
registered) or one class::

    [project.entry-points."godhs_bt.behaviours"]
    my_robot = "my_robot.behaviours"
"""

from __future__ import annotations

import importlib
import inspect
import logging
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from importlib import metadata
from types import ModuleType

import py_trees

from godhs_bt.behaviour import Behaviour
from godhs_bt.errors import RegistryError
from godhs_bt.params import Key, Param

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "godhs_bt.behaviours"

# Modules whose behaviour types every default registry holds, in this order.
BUILTIN_MODULES = ("godhs_bt.leaves", "godhs_bt.fake_world", "godhs_bt.behaviours")


@dataclass(frozen=True)
class BehaviourType:
    """A registered behaviour type.

    Attributes:
        type_id: the ID used in specs.
        factory: builds a behaviour from ``(name, **values)``; values are checked literals,
            :class:`~godhs_bt.params.Ref` or :class:`~godhs_bt.params.Deferred`.
        params: the parameters it takes.
        keys: the blackboard keys it reads and writes.
        doc: its one-line description.
        origin: the module that defines it.
    """

    type_id: str
    factory: Callable[..., py_trees.behaviour.Behaviour]
    params: tuple[Param, ...]
    keys: tuple[Key, ...]
    doc: str
    origin: str

    @classmethod
    def of_class(cls, klass: type[Behaviour]) -> BehaviourType:
        """Describe a :class:`~godhs_bt.behaviour.Behaviour` subclass that sets ``type_id``."""
        doc = inspect.getdoc(klass) or ""
        return cls(
            type_id=klass.type_id,
            factory=klass,
            params=tuple(klass.params),
            keys=tuple(klass.keys),
            doc=doc.splitlines()[0] if doc else "",
            origin=klass.__module__,
        )

    @property
    def names(self) -> list[str]:
        """Every name a spec may set on this type."""
        return [p.name for p in self.params] + [k.name for k in self.keys]


class Registry:
    """Behaviour type IDs -> :class:`BehaviourType`."""

    def __init__(self) -> None:
        self._types: dict[str, BehaviourType] = {}

    def add(self, item: BehaviourType | type[Behaviour]) -> BehaviourType:
        """Register one type; an ID registered twice by different origins is an error."""
        btype = item if isinstance(item, BehaviourType) else BehaviourType.of_class(item)
        if not btype.type_id or not btype.type_id[0].isupper() or not btype.type_id.isidentifier():
            raise RegistryError(
                f"{btype.origin}: behaviour type ID {btype.type_id!r} must be a CamelCase identifier"
            )
        previous = self._types.get(btype.type_id)
        if previous is not None and previous.factory is not btype.factory:
            raise RegistryError(
                f"behaviour type '{btype.type_id}' is registered twice: "
                f"by {previous.origin} and {btype.origin}"
            )
        self._types[btype.type_id] = btype
        return btype

    def add_module(self, module: ModuleType) -> list[BehaviourType]:
        """Register every behaviour type defined in ``module`` or re-exported in its ``__all__``."""
        added = []
        exported = set(getattr(module, "__all__", ()))
        for attribute, value in vars(module).items():
            if isinstance(value, BehaviourType) or (
                inspect.isclass(value)
                and issubclass(value, Behaviour)
                and value.type_id
                and (value.__module__ == module.__name__ or attribute in exported)
            ):
                added.append(self.add(value))
        return added

    def add_entry_points(self, group: str = ENTRY_POINT_GROUP) -> None:
        """Register what installed packages announce; a broken one is logged and skipped."""
        for entry_point in metadata.entry_points(group=group):
            try:
                target = entry_point.load()
                if isinstance(target, ModuleType):
                    self.add_module(target)
                elif isinstance(target, BehaviourType) or (
                    inspect.isclass(target) and issubclass(target, Behaviour)
                ):
                    self.add(target)
                else:
                    raise RegistryError(
                        f"it names a {type(target).__name__}; expected a module or a Behaviour subclass"
                    )
            except Exception as exc:  # a third-party package must not take the CLI down
                log.warning(
                    "skipping entry point '%s = %s' of group %s: %s",
                    entry_point.name,
                    entry_point.value,
                    group,
                    exc,
                )

    def get(self, type_id: str) -> BehaviourType:
        """The type registered as ``type_id``; RegistryError lists the valid IDs otherwise."""
        try:
            return self._types[type_id]
        except KeyError:
            raise RegistryError(f"unknown behaviour type '{type_id}'", choices=self._types) from None

    def __contains__(self, type_id: object) -> bool:
        return type_id in self._types

    def __iter__(self) -> Iterator[BehaviourType]:
        return iter(sorted(self._types.values(), key=lambda t: t.type_id))

    def __len__(self) -> int:
        return len(self._types)

    @property
    def type_ids(self) -> list[str]:
        return sorted(self._types)


_default: Registry | None = None


def default_registry() -> Registry:
    """The registry of the built-in types plus installed entry points, built once per process."""
    global _default
    if _default is None:
        registry = Registry()
        for name in BUILTIN_MODULES:
            registry.add_module(importlib.import_module(name))
        registry.add_entry_points()
        _default = registry
    return _default
