"""Declared parameters and blackboard keys of behaviour types, and their binding.

A behaviour type declares what a spec may set on it (BehaviorTree.CPP calls
these ports):

* a :class:`Param` is a value, given in the spec as a literal or as a ``{key}``
  reference into the blackboard that is resolved each time the node ticks;
* a :class:`Key` names a blackboard entry the behaviour reads or writes; the
  spec may remap it to another key, never set it to a literal.

:func:`bind` checks a set of spec values against these declarations once, when
the node is built, so that a wrong name or type fails at load and not when the
robot is half-way through a room.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from godhs_bt.errors import ParameterError

Access = Literal["read", "write", "readwrite"]

_REQUIRED: Any = object()

# A reference is a key (absolute "/a/b" or relative "a/b") with an optional attribute path ".x.y".
_KEY = r"/?[A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z_][A-Za-z0-9_]*)*"
_REF_RE = re.compile(rf"^\{{\s*({_KEY})((?:\.[A-Za-z0-9_]+)*)\s*\}}$")
_KEY_RE = re.compile(rf"^({_KEY})((?:\.[A-Za-z0-9_]+)*)$")


@dataclass(frozen=True)
class Ref:
    """A resolved reference to a blackboard entry.

    Attributes:
        key: the absolute blackboard key, e.g. ``"/rooms"``.
        path: attribute or item names to walk into the value, e.g. ``("pose", "x")``.
    """

    key: str
    path: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "{" + self.key + "".join("." + p for p in self.path) + "}"


@dataclass(frozen=True)
class Deferred:
    """A value known only at run time (a ranked expansion's loop variable while the spec loads)."""

    name: str
    path: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "<" + self.name + "".join("." + p for p in self.path) + ">"


def parse_ref(value: Any) -> tuple[str, tuple[str, ...]] | None:
    """Return (key, path) if ``value`` is written as a blackboard reference, else None.

    Both spellings are accepted: the quoted string ``"{rooms}"`` and the unquoted
    ``{rooms}``, which YAML reads as a one-entry mapping whose value is null.
    """
    if isinstance(value, str):
        match = _REF_RE.match(value)
    elif isinstance(value, Mapping) and len(value) == 1:
        ((name, inner),) = value.items()
        match = _KEY_RE.match(name) if isinstance(name, str) and inner is None else None
    else:
        return None
    if match is None:
        return None
    path = tuple(p for p in match.group(2).split(".") if p)
    return match.group(1), path


def walk_path(value: Any, path: Iterable[str], what: str) -> Any:
    """Walk ``path`` into ``value`` by mapping item, sequence index or attribute."""
    for part in path:
        if isinstance(value, Mapping):
            if part not in value:
                raise ParameterError(f"{what}: no entry '{part}'", choices=[str(k) for k in value])
            value = value[part]
        elif isinstance(value, (list, tuple)) and part.isdigit():
            # Compared as text first: int() refuses more than 4300 digits with a ValueError.
            digits = part.lstrip("0") or "0"
            if len(digits) > len(str(len(value))) or int(digits) >= len(value):
                shown = digits if len(digits) <= 20 else digits[:20] + "..."
                raise ParameterError(f"{what}: index {shown} is past the end (length {len(value)})")
            value = value[int(digits)]
        elif not part.startswith("_") and hasattr(value, part):
            # Private and dunder attributes stay out of reach of a spec.
            value = getattr(value, part)
        else:
            raise ParameterError(f"{what}: a {type(value).__name__} has no '{part}'")
    return value


_FLOAT_MAX = f"{sys.float_info.max:g}"

_TYPE_NAMES: dict[type, str] = {
    str: "a string",
    int: "an integer",
    float: "a number",
    bool: "true or false",
    list: "a list",
    dict: "a mapping",
}


@dataclass(frozen=True)
class Param:
    """One parameter of a behaviour type.

    Args:
        name: the name used in specs, with its unit where it has one (``duration_s``).
        type: the Python type of valid values (float accepts integers too), None for any.
        doc: one line saying what it does.
        default: the value when the spec leaves it out; omit it to make the parameter required.
        choices: the closed set of valid values, if there is one.
        minimum: the smallest valid number, inclusive.
        maximum: the largest valid number, inclusive.
        ref_ok: whether a ``{key}`` reference is allowed (False for types that cannot resolve one).
        check: a further check of a value of the right type, returning what is wrong with it
            ("must be [x, y, yaw] in metres, got ...") or None; for shapes a type cannot say.
    """

    name: str
    type: type | None
    doc: str
    default: Any = _REQUIRED
    choices: tuple[Any, ...] | None = None
    minimum: float | None = None
    maximum: float | None = None
    ref_ok: bool = True
    check: Callable[[Any], str | None] | None = None

    @property
    def required(self) -> bool:
        return self.default is _REQUIRED

    @property
    def type_name(self) -> str:
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.type is None:
            return "any value"
        return _TYPE_NAMES.get(self.type, self.type.__name__)

    def problem(self, value: Any) -> str | None:
        """Say what is wrong with ``value`` for this parameter, or None when it is valid."""
        if self.choices is not None:
            if value not in self.choices:
                return f"must be {self.type_name}, got {value!r}"
            return None
        if self.type is None:
            return None
        ok = isinstance(value, self.type)
        if self.type is float:
            ok = isinstance(value, (int, float))
        if self.type is list:
            # A blackboard value may be a tuple (a carrier's centre); a spec writes lists.
            ok = isinstance(value, (list, tuple))
        if self.type in (int, float) and isinstance(value, bool):
            ok = False
        if self.type is float and ok:
            if value != value:  # NaN passes every comparison below
                return f"must be {self.type_name}, got nan"
            if isinstance(value, int) and abs(value) > sys.float_info.max:  # float() would overflow
                return f"must be {self.type_name} of at most {_FLOAT_MAX} in size (or .inf), got {value!r}"
        if not ok:
            return f"must be {self.type_name}, got {value!r} ({type(value).__name__})"
        if self.minimum is not None and value < self.minimum:
            return f"must be >= {self.minimum}, got {value!r}"
        if self.maximum is not None and value > self.maximum:
            return f"must be <= {self.maximum}, got {value!r}"
        if self.check is not None:
            return self.check(value)
        return None


@dataclass(frozen=True)
class Key:
    """One blackboard entry a behaviour type reads or writes.

    Args:
        name: the name used in specs to remap it (``ranking``).
        access: "read", "write" or "readwrite".
        doc: one line saying what the entry holds.
        default: the blackboard key used when the spec does not remap it, as ``"{key}"``;
            None makes the remapping required.
        log: whether writes are worth a line in the episode log.
        written_by: for a key the behaviour cannot run without, what writes it
            (``"Explore or UpdateMap"``): the node then fails before it starts, with one
            message made from the declaration, when the blackboard has no value there.
            Empty: the key may be missing (the behaviour reads it with a default).
    """

    name: str
    access: Access
    doc: str
    default: str | None = None
    log: bool = False
    written_by: str = ""

    def __post_init__(self) -> None:
        if self.written_by and not self.reads:
            raise ValueError(f"key '{self.name}' is written by the behaviour; only a read key needs a writer")

    @property
    def required(self) -> bool:
        """Whether the behaviour fails without a value at this key (see ``written_by``)."""
        return bool(self.written_by)

    @property
    def reads(self) -> bool:
        return self.access in ("read", "readwrite")

    @property
    def writes(self) -> bool:
        return self.access in ("write", "readwrite")


@dataclass
class Bound:
    """Spec values checked against a behaviour type's declarations."""

    literals: dict[str, Any] = field(default_factory=dict)
    refs: dict[str, Ref] = field(default_factory=dict)
    keys: dict[str, str] = field(default_factory=dict)


def as_ref(value: Any, namespace: str = "/") -> Ref | None:
    """Turn a ``{key}`` value into a Ref (relative keys resolved in ``namespace``), else None."""
    if isinstance(value, (Ref, Deferred)):
        return value if isinstance(value, Ref) else None
    parsed = parse_ref(value)
    if parsed is None:
        return None
    key, path = parsed
    return Ref(absolute_key(key, namespace), path)


def absolute_key(key: str, namespace: str = "/") -> str:
    """Make a blackboard key absolute within ``namespace``."""
    if key.startswith("/"):
        return key
    return namespace.rstrip("/") + "/" + key


def bind(
    type_id: str,
    params: Iterable[Param],
    keys: Iterable[Key],
    values: Mapping[str, Any],
) -> Bound:
    """Check spec values against declared params and keys.

    Values may be literals, :class:`Ref` (already resolved by the loader), ``{key}``
    strings (resolved against the root namespace) or :class:`Deferred`.

    Raises:
        ParameterError: naming the parameter, what is wrong and the valid names.
    """
    params = tuple(params)
    keys = tuple(keys)
    by_name: dict[str, Param | Key] = {p.name: p for p in params}
    by_name.update({k.name: k for k in keys})
    bound = Bound()
    for name in values:
        if name not in by_name:
            raise ParameterError(f"{type_id} has no parameter '{name}'", choices=list(by_name))
    for param in params:
        if param.name not in values:
            if param.required:
                raise ParameterError(f"{type_id} needs the parameter '{param.name}' ({param.doc})")
            bound.literals[param.name] = param.default
            continue
        value = values[param.name]
        if isinstance(value, Deferred):
            if not param.ref_ok:
                raise ParameterError(
                    f"{type_id} parameter '{param.name}' takes a literal value; "
                    f"the loop variable {value} is known only at run time"
                )
            # Checked when the ranked expansion substitutes the element.
            bound.literals[param.name] = value
            continue
        ref = as_ref(value)
        if ref is not None:
            if not param.ref_ok:
                raise ParameterError(
                    f"{type_id} parameter '{param.name}' takes a literal value, not a reference ({ref})"
                )
            bound.refs[param.name] = ref
            continue
        problem = param.problem(value)
        if problem:
            raise ParameterError(f"{type_id} parameter '{param.name}' {problem}")
        bound.literals[param.name] = value
    for key in keys:
        value = values.get(key.name, key.default)
        if value is None:
            raise ParameterError(
                f"{type_id} needs the blackboard key '{key.name}' ({key.doc}), "
                f"e.g. {key.name}: '{{{key.name}}}'"
            )
        ref = as_ref(value)
        if ref is None:
            raise ParameterError(
                f"{type_id} key '{key.name}' must be a blackboard reference such as '{{{key.name}}}', "
                f"got {value!r}"
            )
        if ref.path:
            raise ParameterError(f"{type_id} key '{key.name}' must name a whole entry, not a path ({ref})")
        bound.keys[key.name] = ref.key
    return bound
