"""The five kinds of question GODHS asks, and what a backend is handed and returns.

Every answer is a list of candidates, in order. Two kinds rank all their
candidates (``rank``: sort_rooms, sort_carriers, and infer_room, whose first
answer is the inferred room type); the others select a subset in order
(``select``: classify_carriers keeps the observed objects that are carriers
that could hold the target, reason_features keeps the features worth
searching).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

from godhs_bt.errors import GodhsError

QueryKind = Literal["infer_room", "sort_rooms", "classify_carriers", "sort_carriers", "reason_features"]
QUERY_KINDS: tuple[QueryKind, ...] = (
    "infer_room",
    "sort_rooms",
    "classify_carriers",
    "sort_carriers",
    "reason_features",
)
# Whether an answer orders every candidate ("rank") or picks some of them in order ("select").
ANSWER_FORM: dict[QueryKind, Literal["rank", "select"]] = {
    "infer_room": "rank",
    "sort_rooms": "rank",
    "classify_carriers": "select",
    "sort_carriers": "rank",
    "reason_features": "select",
}


@dataclass(frozen=True)
class Query:
    """One question.

    Attributes:
        kind: which of the five questions.
        candidates: the allowed answers (room types, room names, object labels, features).
        target: the object searched for (all kinds but infer_room).
        objects: labels observed around (infer_room: in the room; sort_*: context).
        room: the type of the room the candidates are in (sort_carriers, classify_carriers,
            reason_features), when known.
        room_objects: for sort_rooms, the objects seen in each candidate room, as
            (room, labels) pairs: the paper ranks rooms "based on the objects in the room".
        searched: candidates already searched without finding the target (a re-ranking
            after a failed search).
        target_like: names of things the target is kept like, as the scene that declares the
            target's class says (``like: [stuffed_toy]``); for a name the answerer may not know.
        target_category: the group of the target's class (clothes, tools, ...: the catalogue's
            categories), as the perception's class list gives it; None when unknown.
    """

    kind: QueryKind
    candidates: tuple[str, ...]
    target: str | None = None
    objects: tuple[str, ...] = ()
    room: str | None = None
    room_objects: tuple[tuple[str, tuple[str, ...]], ...] = ()
    searched: tuple[str, ...] = ()
    target_like: tuple[str, ...] = ()
    target_category: str | None = None


@dataclass(frozen=True)
class Request:
    """What a backend is asked: the query, its rendered chat messages, the JSON schema and options."""

    query: Query
    messages: tuple[Mapping[str, str], ...]
    schema: Mapping[str, Any]
    options: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Reply:
    """A backend's raw answer and its cost.

    Attributes:
        text: the reply as the model wrote it (JSON, if all went well).
        model: the model that answered, as the server names it.
        prompt_tokens, completion_tokens: the server's token counts (0 when it gives none).
        latency_s: how long the caller waited, retries included.
        fault: the fault a fault-injecting backend put in place of the model's answer
            (see ``godhs_bt.reasoning.faulty``); None for a reply the model gave.
        note: what the answerer says of how it answered, for the log (the prior: the known names
            whose evidence it used for a target it has none for); None for nothing.
    """

    text: str
    model: str
    prompt_tokens: int = 0
    completion_tokens: int = 0
    latency_s: float = 0.0
    fault: str | None = None
    note: str | None = None


class BackendError(GodhsError):
    """A backend could not answer (no server, model not pulled, timeout, server error)."""


class ModelUnreachable(BackendError):
    """Nothing answers where the model should be (connection refused, unknown host).

    Unlike a timeout or a server error, this does not pass by asking again: the pipeline
    raises it instead of retrying, and a backend keeps it for later queries rather than
    connecting again for each.

    Attributes:
        host: where the model was looked for (the server's URL).
    """

    def __init__(self, problem: str, host: str) -> None:
        self.host = host
        super().__init__(problem)


class Reachability:
    """A backend's memory that its server could not be reached, so that queries fail fast.

    After a refused connection or an unknown host, every query for the next ``recheck_s``
    seconds raises the same :class:`ModelUnreachable` without connecting; then one query
    tries again, so a server started during a long run is found.

    Args:
        host: the server's URL, named in the error.
        recheck_s: how long queries fail at once before one connects again [s].
    """

    def __init__(self, host: str, recheck_s: float) -> None:
        self.host = host
        self.recheck_s = recheck_s
        # When the server was last found unreachable (time.monotonic) and the message then.
        self._last: tuple[float, str] | None = None

    def check(self) -> None:
        """Raise the remembered ModelUnreachable if the server was found unreachable lately."""
        last = self._last
        if last is not None and time.monotonic() - last[0] < self.recheck_s:
            raise ModelUnreachable(last[1], self.host)

    def failed(self, message: str) -> ModelUnreachable:
        """Remember that nothing answers at the host; returns the error to raise."""
        self._last = (time.monotonic(), message)
        return ModelUnreachable(message, self.host)


def root_cause(error: BaseException) -> BaseException:
    """The innermost exception of ``error``'s cause and context chain (the socket error, say)."""
    root = error
    while (inner := root.__cause__ or root.__context__) is not None:
        root = inner
    return root


class Backend(Protocol):
    """Something that answers requests: the Ollama client, the offline prior, a scripted test double."""

    name: str
    model: str

    def complete(self, request: Request) -> Reply:
        """Answer one request with raw text (JSON, if all goes well); BackendError when it cannot."""
        ...
