"""The event stream of one episode: status changes, reorders, logged writes, errors.

Behaviours and composites report what happened through an :class:`Events`
object handed to them in ``setup(events=...)``. The runner attaches the
episode log and the live status printer as listeners; the test harness keeps
the events in memory. Events carry the tree tick they happened in.

Each kind of event is one dataclass below (:class:`Error`, :class:`Search`, ...), so that
an emitter's fields are checked by the type checker and a reader finds every field a kind has in
one place. On the stream and in the episode log an event is a plain record (what JSON keeps):
``{"event": KIND, "tick": ..., "sim_time_s": ..., **fields}``; a reader of records matches
``record["event"]`` against a class's :attr:`Event.kind` (``Error.kind``), never a spelled-out
string. A user's own behaviour reports events of its own the same way: a subclass of
:class:`Event` with a ``kind`` of its own.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

from godhs_bt.vocabulary import FailureCause

Listener = Callable[[dict[str, Any]], None]


@dataclass
class Event:
    """One kind of event (see the module docstring); subclasses set :attr:`kind` and the fields.

    Fields named in :attr:`omitted_when_none` are left out of the record while they are None,
    so that a record holds only what its emitter said.
    """

    kind: ClassVar[str] = ""
    omitted_when_none: ClassVar[frozenset[str]] = frozenset()

    def fields(self) -> dict[str, Any]:
        """The event's fields as a record's entries, in their declared order."""
        # An instance's dict holds its fields in the order its __init__ set them, the declared
        # one; dataclasses.fields() would cost more than the rest of the record.
        fields = dict(self.__dict__)
        for name in self.omitted_when_none:
            if fields.get(name, False) is None:
                del fields[name]
        return fields


@dataclass
class EpisodeSpec(Event):
    """The spec an episode runs: the first line of an episode log."""

    kind: ClassVar[str] = "spec"
    spec: str | None
    tree: str
    seed: int | None
    world: str | None
    llm: str | None


@dataclass
class Target(Event):
    """What the target phrase resolved to before the search started
    (:class:`godhs_bt.reasoning.phrases.Resolution`): the phrase, the class searched for, how
    it matched, the synonym or head it went through, and the names it is like (a scene's hints)."""

    kind: ClassVar[str] = "target"
    omitted_when_none: ClassVar[frozenset[str]] = frozenset({"via"})
    phrase: str
    name: str
    how: str
    via: str | None = None
    like: list[str] | None = None


@dataclass
class EpisodeStart(Event):
    """The runner starts a run: its budgets and pacing."""

    kind: ClassVar[str] = "episode_start"
    root: str
    world: str | None
    max_ticks: int
    max_wall_s: float | None
    rate_hz: float | None
    llm_time: str


@dataclass
class EpisodeEnd(Event):
    """The run is over: its outcome and times [s]."""

    kind: ClassVar[str] = "episode_end"
    outcome: str
    reason: str
    ticks: int
    sim_time_s: float
    wall_time_s: float
    llm_wall_s: float
    llm_sim_s: float


@dataclass
class StatusChange(Event):
    """A node's status changed (``node`` is its path in the tree)."""

    kind: ClassVar[str] = "status"
    node: str
    old: str
    new: str
    feedback: str


@dataclass
class Error(Event):
    """Something failed: a node (None: the runner itself) says what; ``traceback`` for a bug;
    ``cause`` the kind of failure when the error knows it (a route, a pose, a door: the
    :data:`~godhs_bt.vocabulary.FailureCause` of the error raised)."""

    kind: ClassVar[str] = "error"
    omitted_when_none: ClassVar[frozenset[str]] = frozenset({"traceback", "cause"})
    node: str | None
    message: str
    traceback: str | None = None
    cause: FailureCause | None = None


@dataclass
class Write(Event):
    """A behaviour wrote a key declared ``log=True``."""

    kind: ClassVar[str] = "write"
    node: str
    key: str
    value: Any  # whatever the behaviour wrote: a ranking, a pose, what was found


@dataclass
class Reordering(Event):
    """A ranked expansion reordered its children (:class:`~godhs_bt.bt.ranked_expansion.Reorder`
    is the same change with its tick, as the episode's result lists it)."""

    kind: ClassVar[str] = "reorder"
    node: str
    old: list[str]
    new: list[str]
    added: list[str]
    removed: list[str]
    preempted: str | None
    reason: str


@dataclass
class Message(Event):
    """A line a tree's author asked for (the ``Log`` leaf)."""

    kind: ClassVar[str] = "message"
    node: str
    message: str


@dataclass
class PathPoses(Event):
    """Poses of the base (x, y, yaw) and the end effector (in the base's frame) since the last
    ``path`` event, as rows of the tick and the pose."""

    kind: ClassVar[str] = "path"
    omitted_when_none: ClassVar[frozenset[str]] = frozenset({"ee"})
    base: list[Any]
    ee: list[Any] | None = None


@dataclass
class Search(Event):
    """A search starts on a room, a carrier or a feature region (the metrics count these):
    ``what`` holds ``room``, ``carrier`` and ``feature`` as far as they are known, ``xy`` where."""

    kind: ClassVar[str] = "search"
    node: str
    what: dict[str, str]
    xy: list[float]

    def fields(self) -> dict[str, Any]:
        return {"node": self.node, **self.what, "xy": self.xy}


@dataclass
class Llm(Event):
    """A query answered: the wall time waited for it [s], the answer, whether it is the fallback
    or was corrected, every attempt; ``room`` when the question was about one room."""

    kind: ClassVar[str] = "llm"
    omitted_when_none: ClassVar[frozenset[str]] = frozenset({"room"})
    node: str
    query: str
    wall_s: float
    answer: list[str]
    fallback: bool
    corrected: bool
    attempts: list[Any]
    room: str | None = None

    def fields(self) -> dict[str, Any]:
        # The record keeps the asker's context before the answer, as it always has.
        fields = super().fields()
        room = {"room": fields.pop("room")} if "room" in fields else {}
        head = {name: fields.pop(name) for name in ("node", "query", "wall_s")}
        return {**head, **room, **fields}


@dataclass
class Map(Event):
    """What the robot mapped: any of the rooms segmented, the room types inferred, the carrier
    list, and, once an exploration ends, its grid and the trajectory it drove."""

    kind: ClassVar[str] = "map"
    omitted_when_none: ClassVar[frozenset[str]] = frozenset(
        {"rooms", "room_types", "grid", "trajectory", "carriers"}
    )
    node: str
    rooms: list[dict[str, Any]] | None = None
    room_types: dict[str, str] | None = None
    grid: dict[str, Any] | None = None
    trajectory: list[Any] | None = None
    carriers: list[dict[str, Any]] | None = None


@dataclass
class Recovery(Event):
    """A behaviour recovered from something that would have failed it, and how."""

    kind: ClassVar[str] = "recovery"
    node: str
    message: str


@dataclass
class NewCarrier(Event):
    """A carrier seen for the first time during the search, joined to the carrier list."""

    kind: ClassVar[str] = "new_carrier"
    node: str
    carrier: str
    model: str
    room: str | None
    xy: list[float]
    cloud: bool


KINDS: tuple[type[Event], ...] = (
    EpisodeSpec,
    Target,
    EpisodeStart,
    EpisodeEnd,
    StatusChange,
    Error,
    Write,
    Reordering,
    Message,
    PathPoses,
    Search,
    Llm,
    Map,
    Recovery,
    NewCarrier,
)
"""Every kind of event godhs-bt itself emits."""


def record(event: Event, tick: int, sim_time_s: float) -> dict[str, Any]:
    """The record of ``event`` at ``tick`` and ``sim_time_s``: what listeners get and logs keep."""
    return {"event": event.kind, "tick": tick, "sim_time_s": sim_time_s, **event.fields()}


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
        """Call ``listener(record)`` for every event emitted from now on."""
        self._listeners.append(listener)

    def emit(self, event: Event) -> None:
        """Send the record of ``event`` at the tick in progress to every listener."""
        entry = record(event, self.tick, self.sim_time_s)
        for listener in self._listeners:
            listener(entry)

    def emit_status(self, node: str, old: str, new: str, feedback: str) -> None:
        """Send the record of ``StatusChange(node, old, new, feedback)``: the same record as
        :meth:`emit` sends for it, built without the instance.

        The runner records some thirty status changes a tick; making an object for each and
        reading it back cost the tick a twentieth of its time.
        """
        entry = {
            "event": StatusChange.kind,
            "tick": self.tick,
            "sim_time_s": self.sim_time_s,
            "node": node,
            "old": old,
            "new": new,
            "feedback": feedback,
        }
        for listener in self._listeners:
            listener(entry)


class Recorder:
    """A listener that keeps every record in a list (tests, the harness)."""

    def __init__(self) -> None:
        self.events: list[dict[str, Any]] = []

    def __call__(self, event: dict[str, Any]) -> None:
        self.events.append(event)

    def of_kind(self, kind: str | type[Event]) -> list[dict[str, Any]]:
        """The recorded events of one kind (``Error`` or ``"error"``), in order."""
        name = kind if isinstance(kind, str) else kind.kind
        return [e for e in self.events if e["event"] == name]
