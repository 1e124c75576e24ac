"""Results remembered by what they were computed from: content digests and a small memo.

The planner's stages are pure functions of their inputs: the carrier's cloud, the feature map,
the floor map, the cells a route can end in and the options (IK draws its random seeds from a
fixed seed, ray casting and the greedy cover are deterministic). A search benchmark runs the
same tree in the same explored home for many targets, and a coverage or nearest-carrier search
inspects the same features from the same place on the same map until it finds its target: each
of those plans is, to the last bit, one planned before. So are the route planner's layers of
one floor map and cloud, which every feature of a carrier asks for anew (each gets a map object
of its own). :func:`digest` names such inputs by their content and :class:`Memo` keeps the
results under that name, so that a plan made once is not made again.

A digest covers numpy arrays (dtype, shape and bytes), dataclasses (their class and every
field), other objects by their class and every attribute they hold, sequences, mappings, sets,
and plain values; anything else (a function, a module, an extension's object such as an open3d
scene) raises :class:`DigestError`, so that an input the digest cannot see into is never taken
for another.
"""

from __future__ import annotations

import collections
import dataclasses
import enum
import hashlib
import threading
from collections.abc import Callable, Hashable, Mapping
from typing import Any, Generic, TypeVar

T = TypeVar("T")


class DigestError(TypeError):
    """A value whose content :func:`digest` cannot read."""


def digest(*values: Any) -> str:
    """A hex SHA-1 of ``values``' content (see the module docstring): equal for equal content,
    different, but for collisions, for any difference in a value, a type or a shape.

    Raises:
        DigestError: a value of a type it cannot read (an open3d scene, a callable).
    """
    import numpy as np  # here: the registry makes memos at import, before numpy is needed

    sha = hashlib.sha1()
    for value in values:
        _feed(sha, value, np)
    return sha.hexdigest()


def _feed(sha: Any, value: Any, np: Any) -> None:
    # Every value starts with a tag naming its kind, so that [1, 2] and (1, 2), or the bytes of
    # a float and of an int array, do not feed the same stream. A numpy scalar is its Python value
    # (np.float64 is a float, but names itself otherwise).
    if isinstance(value, np.generic):
        value = value.item()
    if value is None or isinstance(value, (bool, int, float, complex, str, bytes, enum.Enum)):
        sha.update(f"{type(value).__qualname__}:{value!r};".encode())
    elif isinstance(value, np.ndarray):
        array = np.ascontiguousarray(value)
        if array.dtype == object:
            raise DigestError("cannot digest a numpy array of Python objects")
        sha.update(f"ndarray:{array.dtype.str}:{array.shape};".encode())
        sha.update(array.data)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        sha.update(f"{type(value).__module__}.{type(value).__qualname__}(".encode())
        for field in dataclasses.fields(value):
            sha.update(f"{field.name}=".encode())
            _feed(sha, getattr(value, field.name), np)
        sha.update(b")")
    elif isinstance(value, (list, tuple)):
        sha.update(f"{type(value).__qualname__}[{len(value)}](".encode())
        for item in value:
            _feed(sha, item, np)
        sha.update(b")")
    elif isinstance(value, Mapping):
        sha.update(f"mapping[{len(value)}](".encode())
        for key in sorted(value, key=repr):
            _feed(sha, key, np)
            _feed(sha, value[key], np)
        sha.update(b")")
    elif isinstance(value, (set, frozenset)):
        sha.update(f"set[{len(value)}](".encode())
        for item in sorted(value, key=repr):
            _feed(sha, item, np)
        sha.update(b")")
    elif hasattr(value, "__dict__") and not callable(value) and not isinstance(value, type(enum)):
        # A plain object (an occupancy grid): its class and every attribute it holds.
        sha.update(f"{type(value).__module__}.{type(value).__qualname__}{{".encode())
        for name, item in sorted(vars(value).items()):
            sha.update(f"{name}=".encode())
            _feed(sha, item, np)
        sha.update(b"}")
    else:
        raise DigestError(f"cannot digest a {type(value).__module__}.{type(value).__qualname__}")


class Memo(Generic[T]):
    """The last ``capacity`` results by key, the least recently used forgotten first; safe to
    share between threads (the planner's stages run on a pool of two).

    Results are kept as given: a caller that changes what it gets copies it first.
    """

    def __init__(self, capacity: int) -> None:
        if capacity < 1:
            raise ValueError(f"a memo keeps at least one result, got capacity {capacity}")
        self.capacity = capacity
        self._results: collections.OrderedDict[Hashable, T] = collections.OrderedDict()
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0

    def get(self, key: Hashable) -> T | None:
        """The result under ``key``, None when there is none."""
        with self._lock:
            if key not in self._results:
                self.misses += 1
                return None
            self._results.move_to_end(key)
            self.hits += 1
            return self._results[key]

    def put(self, key: Hashable, result: T) -> None:
        """Keep ``result`` under ``key``, forgetting the least recently used beyond the capacity."""
        with self._lock:
            self._results[key] = result
            self._results.move_to_end(key)
            while len(self._results) > self.capacity:
                self._results.popitem(last=False)

    def get_or_make(self, key: Hashable, make: Callable[[], T]) -> T:
        """The result under ``key``, made by ``make()`` (outside the lock) and kept when there is none."""
        result = self.get(key)
        if result is None:
            result = make()
            self.put(key, result)
        return result

    def clear(self) -> None:
        """Forget every result (the counts stay)."""
        with self._lock:
            self._results.clear()

    def __len__(self) -> int:
        return len(self._results)


__all__ = ["DigestError", "Memo", "digest"]
