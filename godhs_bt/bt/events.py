"""The event stream of one episode: status changes, reorders, logged writes, errors.

Behaviours and composites report what happened through an :class:`Events`
object handed to them in ``setup(events=...)``. The runner attaches the
episode log and the live status printer as listeners; the test harness keeps
the events in memory. Events carry the tree tick they happened in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

Listener = Callable[[dict[str, Any]], None]


class Events:
    """Fan-out of episode events to listeners.

    Attributes:
        tick: the number of the tree tick in progress, set by whoever ticks the tree.
        sim_time_s: the world's simulated time at that tick [s].
    """

    def __init__(self) -> None:
        self.tick = 0
        self.sim_time_s = 0.0
        self._listeners: list[Listener] = []

    def listen(self, listener: Listener) -> None:
        """Call ``listener(event)`` for every event emitted from now on."""
        self._listeners.append(listener)

    def emit(self, kind: str, **fields: Any) -> None:
        """Send one event ``{"event": kind, "tick": ..., **fields}`` to every listener."""
        event: dict[str, Any] = {"event": kind, "tick": self.tick, "sim_time_s": self.sim_time_s, **fields}
        for listener in self._listeners:
            listener(event)


class Recorder:
    """A listener that keeps every event in a list (tests, the harness)."""

    def __init__(self) -> None:
        self.events: list[dict[str, Any]] = []

    def __call__(self, event: dict[str, Any]) -> None:
        self.events.append(event)

    def of_kind(self, kind: str) -> list[dict[str, Any]]:
        """The recorded events of one kind, in order."""
        return [e for e in self.events if e["event"] == kind]
