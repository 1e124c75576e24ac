"""The JSON-lines episode log: one event a line, written and flushed as it happens.

A killed run keeps every line it wrote. Values that JSON cannot hold (numpy
arrays, sets, enums, dataclasses, mapping keys other than text and numbers)
are written in a readable form rather than dropped.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import time
from pathlib import Path
from typing import IO, Any

from godhs_bt.errors import GodhsError


def to_jsonable(value: Any) -> Any:
    """A JSON-serialisable form of ``value`` (used as ``json.dumps(default=...)``)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return dataclasses.asdict(value)
    if isinstance(value, enum.Enum):
        return value.name.lower() if isinstance(value.value, str) else value.value
    if isinstance(value, (set, frozenset)):
        return sorted(value, key=str)
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return tolist()
    return str(value)


_JSON_SCALARS = (str, int, float, bool, type(None))
_MAX_DEPTH = 100


def _plain(value: Any, depth: int = 0) -> Any:
    """``value`` as nested lists, text-keyed dicts and scalars (for what ``json.dumps`` refuses).

    ``json.dumps`` hands only values to ``default``, never mapping keys: a dict keyed by
    tuples or enums would fail the whole line, so keys are turned into text here.
    """
    if depth > _MAX_DEPTH:  # a reference cycle
        return str(value)
    if isinstance(value, _JSON_SCALARS):
        return value
    if isinstance(value, dict):
        return {_key(k): _plain(v, depth + 1) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, depth + 1) for v in value]
    return _plain(to_jsonable(value), depth + 1)


def _key(key: Any) -> Any:
    if isinstance(key, _JSON_SCALARS):
        return key
    plain = _plain(key)
    return plain if isinstance(plain, str) else json.dumps(plain, ensure_ascii=False)


class EpisodeLog:
    """Writes episode events to a JSON-lines file (a listener for :class:`~godhs_bt.events.Events`).

    Args:
        path: the file; its folder is created.
        append: append to an existing file; without it an existing file is an error, so that
            two episodes never share a log by accident.

    Raises:
        GodhsError: the file exists (and ``append`` is not set) or cannot be opened.
    """

    def __init__(self, path: str | Path, append: bool = False) -> None:
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file: IO[str] | None = self.path.open("a" if append else "x", encoding="utf-8")
        except FileExistsError:
            raise GodhsError(
                f"the episode log {self.path} exists already: name another file, or append to it on purpose"
            ) from None
        except OSError as exc:
            raise GodhsError(f"cannot write the episode log {self.path}: {exc}") from None
        self._start = time.monotonic()

    def __call__(self, event: dict[str, Any]) -> None:
        if self._file is None:
            return
        line = {"wall_time_s": round(time.monotonic() - self._start, 6), **event}
        try:
            text = json.dumps(line, default=to_jsonable, ensure_ascii=False)
        except (TypeError, ValueError):  # keys JSON cannot hold, or a reference cycle
            text = json.dumps(_plain(line), ensure_ascii=False)
        self._file.write(text + "\n")
        self._file.flush()

    @property
    def closed(self) -> bool:
        """Whether the file is closed (every line written is on disk)."""
        return self._file is None

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def read_log(path: str | Path) -> list[dict[str, Any]]:
    """The events of an episode log, in order (a truncated last line is skipped)."""
    events = []
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        try:
            events.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return events
