"""Behaviour type IDs mapped to the classes (or factories) that build them.

The default registry holds the built-in leaves (:mod:`godhs_bt.bt.leaves`), the
GODHS behaviours (:mod:`godhs_bt.behaviours`) and whatever third-party packages
announce through the ``godhs_bt.behaviours`` entry-point group. The built-in
types are listed by ID in a table (``TYPES`` of each built-in module, type ID ->
``"module:attribute"``) and imported the first time a spec uses one, so a spec
pays only for the behaviours it uses and behaviour modules import what they need
at the top. An entry point names either a module (every behaviour type defined
in it is registered) or one class::

    [project.entry-points."godhs_bt.behaviours"]
    my_robot = "my_robot.behaviours"

Behaviours that act only in one world type (the fake world's) are not in the
default registry: :meth:`Registry.with_modules` adds them for a spec whose
world is of that type.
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

from godhs_bt.bt.behaviour import Behaviour
from godhs_bt.deps import import_target
from godhs_bt.errors import RegistryError
from godhs_bt.params import Key, Param

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "godhs_bt.behaviours"

# Modules whose ``TYPES`` tables every default registry holds, in this order.
BUILTIN_TABLES = ("godhs_bt.bt.leaves", "godhs_bt.behaviours")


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
        requires: the capabilities (:mod:`godhs_bt.capabilities`) it needs from the world.
    """

    type_id: str
    factory: Callable[..., py_trees.behaviour.Behaviour]
    params: tuple[Param, ...]
    keys: tuple[Key, ...]
    doc: str
    origin: str
    requires: tuple[type, ...] = ()

    @classmethod
    def of_class(cls, klass: type[Behaviour]) -> BehaviourType:
        """Describe a :class:`~godhs_bt.bt.behaviour.Behaviour` subclass that sets ``type_id``."""
        doc = inspect.getdoc(klass) or ""
        return cls(
            type_id=klass.type_id,
            factory=klass,
            params=tuple(klass.params),
            keys=tuple(klass.keys),
            doc=doc.splitlines()[0] if doc else "",
            origin=klass.__module__,
            requires=tuple(klass.requires),
        )

    @property
    def names(self) -> list[str]:
        """Every name a spec may set on this type."""
        return [p.name for p in self.params] + [k.name for k in self.keys]


class Registry:
    """Behaviour type IDs -> :class:`BehaviourType`, imported on first use.

    Args:
        parent: a registry whose types this one also holds (see :meth:`with_modules`).
    """

    def __init__(self, parent: Registry | None = None) -> None:
        self._types: dict[str, BehaviourType] = {}
        # Type ID -> "module:attribute", imported by get().
        self._lazy: dict[str, str] = {}
        self._parent = parent
        self._entry_group: str | None = None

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
        self._lazy.pop(btype.type_id, None)
        return btype

    def add_lazy(self, table: dict[str, str]) -> None:
        """Register types by ID -> ``"module:attribute"``, each imported when first asked for."""
        for type_id, target in table.items():
            if type_id not in self._types:
                self._lazy[type_id] = target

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
        """Register what installed packages announce, when a type is first looked for.

        A broken entry point is logged and skipped.
        """
        self._entry_group = group

    def with_modules(self, modules: tuple[str, ...]) -> Registry:
        """A registry holding this one's types and those defined in ``modules`` (imported now)."""
        if not modules:
            return self
        extended = Registry(parent=self)
        for name in modules:
            extended.add_module(importlib.import_module(name))
        return extended

    def get(self, type_id: str) -> BehaviourType:
        """The type registered as ``type_id``; RegistryError lists the valid IDs otherwise."""
        found = self._find(type_id)
        if found is None:
            raise RegistryError(f"unknown behaviour type '{type_id}'", choices=self.type_ids)
        return found

    def _find(self, type_id: str) -> BehaviourType | None:
        btype = self._types.get(type_id)
        if btype is not None:
            return btype
        target = self._lazy.get(type_id)
        if target is not None:
            return self._import(type_id, target)
        if self._parent is not None:
            found = self._parent._find(type_id)
            if found is not None:
                return found
        if self._load_entry_points():
            return self._types.get(type_id)
        return None

    def _import(self, type_id: str, target: str) -> BehaviourType:
        try:
            value = import_target(target)
        except (ImportError, AttributeError) as exc:
            raise RegistryError(f"behaviour type '{type_id}' ({target}) cannot be loaded: {exc}") from exc
        btype = self.add(value)
        if btype.type_id != type_id:
            raise RegistryError(f"{target} is the behaviour type '{btype.type_id}', listed as '{type_id}'")
        return btype

    def _load_entry_points(self) -> bool:
        """Load the entry points once; True if this call loaded them."""
        group, self._entry_group = self._entry_group, None
        if group is None:
            return False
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
        return True

    def __contains__(self, type_id: object) -> bool:
        return isinstance(type_id, str) and self._find(type_id) is not None

    def __iter__(self) -> Iterator[BehaviourType]:
        """Every type, imported now, sorted by ID."""
        return iter([self.get(type_id) for type_id in self.type_ids])

    def __len__(self) -> int:
        return len(self.type_ids)

    @property
    def type_ids(self) -> list[str]:
        """Every registered ID (entry points are loaded for it; lazy types are not imported)."""
        self._load_entry_points()
        ids = set(self._types) | set(self._lazy)
        if self._parent is not None:
            ids |= set(self._parent.type_ids)
        return sorted(ids)


_default: Registry | None = None


def default_registry() -> Registry:
    """The registry of the built-in types plus installed entry points, built once per process."""
    global _default
    if _default is None:
        registry = Registry()
        for name in BUILTIN_TABLES:
            registry.add_lazy(importlib.import_module(name).TYPES)
        registry.add_entry_points()
        _default = registry
    return _default
