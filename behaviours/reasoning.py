"""The language-model behaviours: InferRoom, SortRooms, ClassifyCarrier, SortCarriers, ReasonFeatures.

A query to a language model takes seconds; a tick must not. Each behaviour
starts its query on a worker thread in ``initialise`` and returns RUNNING until
the answer is in, then writes the validated answer to the key it declares and
succeeds. It fails with the reason when the backend errs or no answer came
within ``timeout_s`` (wall-clock: a model answers in real time, whatever the
simulation's clock). Every attempt (prompt, raw reply, errors, corrections,
latency, tokens) goes to the episode log as an ``llm`` event, with the wall time the
behaviour waited for the answer (``wall_s``). While a query is pending the runner
paces the world's time by it (``llm_time``, see :mod:`godhs_bt.bt.runner`).

A model that cannot be reached (no ``ollama serve`` at the host, an unknown host)
does not fail the behaviour: it emits an ``error`` event with the message, writes
the pipeline's deterministic fallback (the candidates in their given order), logs
it as an ``llm`` event marked fallback, and succeeds with feedback saying so. A
search without its model is slower, not impossible: the robot still visits every
room, carrier and feature, only in the given order, whereas a failure would end
the search. The Ollama backend remembers that its server is unreachable (for
``recheck_s``), so the tree's following queries fall back at once instead of
each trying to connect.

Every query behaviour takes the answers to choose from as ``candidates``, the name
``godhs-bt ask --candidates`` uses too. The sorting behaviours also take the context
the query carries to the model: ``SortRooms`` the labels seen in each room
(``room_objects``), ``SortCarriers`` the type of their ``room``, and both the
candidates already ``searched`` in vain, for a re-ranking after a failed search.
The backend is ``services.llm`` handed down in ``setup`` (the offline ``prior`` by
default in the CLI); ``services.prompts`` and ``services.cache`` are used when present.
"""

from __future__ import annotations

import concurrent.futures
import time
from typing import Any, ClassVar

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.events import Events
from godhs_bt.params import Key, Param
from godhs_bt.reasoning.pipeline import Answer, ask, clean_query, fallback
from godhs_bt.reasoning.query import ModelUnreachable, Query, QueryKind
from godhs_bt.vocabulary import FEATURES

# One pool for every query of the process: queries are I/O bound (HTTP) or quick (the prior).
_POOL = concurrent.futures.ThreadPoolExecutor(max_workers=4, thread_name_prefix="godhs-llm")


def emit_answer(events: Events, node: str, kind: str, wall_s: float, answer: Answer, **context: Any) -> None:
    """Log an answer as one ``llm`` event: the wall time waited for it, the answer, whether it is the
    fallback or was corrected, every attempt, and the ``context`` the asker adds (a room's ID)."""
    events.emit(
        "llm",
        node=node,
        query=kind,
        wall_s=round(wall_s, 6),
        **context,
        answer=answer.answer,
        fallback=answer.fallback,
        corrected=answer.corrected,
        attempts=answer.attempts,
    )


class _Ask(Behaviour):
    """Base of the query behaviours: run the query in the background, write the answer."""

    kind: ClassVar[QueryKind]
    answer_key: ClassVar[str] = "answer"

    def query(self) -> Query:
        raise NotImplementedError

    def initialise(self) -> None:
        backend = self.services.llm
        if backend is None:
            self._future: concurrent.futures.Future[Any] | None = None
            return
        query = self.query()
        self._query = query
        self._started = time.monotonic()
        self._future = _POOL.submit(
            ask, query, backend, prompts=self.services.prompts, cache=self.services.cache
        )
        self._model = f"{getattr(backend, 'name', '?')}:{getattr(backend, 'model', '?')}"
        # The runner paces the world's time by the queries pending (llm_time).
        self.services.pending_queries.add(self._future)

    def update(self) -> Status:
        future = self._future
        if future is None:
            self.feedback_message = (
                f"{self.type_id} needs a language model: run the tree with one (services.llm)"
            )
            return Status.FAILURE
        if not future.done():
            waited = time.monotonic() - self._started
            if waited > self.p.timeout_s:
                self.feedback_message = f"no answer from {self._model} within {self.p.timeout_s:g} s"
                self.events.emit("error", node=self.name, message=self.feedback_message)
                return Status.FAILURE
            self.feedback_message = f"asking {self._model} ({waited:.1f} s)"
            return Status.RUNNING
        unreachable = False
        try:
            answer = future.result()
        except ModelUnreachable as exc:
            self.events.emit("error", node=self.name, message=str(exc))
            cleaned = clean_query(self._query)
            answer = Answer(fallback(cleaned), cleaned, fallback=True)
            unreachable = True
        except Exception as exc:  # the pipeline never raises for a bad reply; this is a real failure
            self.feedback_message = f"{self.kind} failed: {type(exc).__name__}: {exc}"
            self.events.emit("error", node=self.name, message=self.feedback_message)
            return Status.FAILURE
        emit_answer(self.events, self.name, self.kind, time.monotonic() - self._started, answer)
        self.write(self.answer_key, list(answer.answer))
        shown = ", ".join(answer.answer[:5]) + (", ..." if len(answer.answer) > 5 else "")
        if unreachable:
            label = "fallback (the model is unreachable)"
        else:
            label = "fallback" if answer.fallback else "answer"
        self.feedback_message = f"{label}: {shown or '(none)'}"
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        future = getattr(self, "_future", None)
        if future is None:
            return
        self.services.pending_queries.discard(future)
        if new_status == Status.INVALID:
            future.cancel()  # a query already running finishes on its thread; its answer is dropped


_TIMEOUT = Param("timeout_s", float, "wall-clock time to wait for the answer [s]", default=120.0, minimum=0.0)
_TARGET = Param("target", str, "the object searched for")


_SEARCHED = Param(
    "searched", list, "the candidates already searched without finding the target (a re-ranking)", default=[]
)
_ROOM = Param("room", str, "the type of the room the carriers are in ('': not known)", default="")


def _labels(value: Any) -> tuple[str, ...]:
    return tuple(str(v) for v in value)


def _room_objects_problem(value: Any) -> str | None:
    if all(isinstance(labels, list) for labels in value.values()):
        return None
    return f"must map each room to a list of the labels seen in it, got {value!r}"


class InferRoom(_Ask):
    """Ask which room type the objects seen in a room suggest; writes the room types, most likely first."""

    type_id = "InferRoom"
    kind = "infer_room"
    answer_key = "room_types"
    params = (
        Param("objects", list, "labels of the objects seen in the room"),
        Param("candidates", list, "the room types to choose from"),
        _TIMEOUT,
    )
    keys = (
        Key("room_types", "write", "the room types, most likely first", default="{room_types}", log=True),
    )

    def query(self) -> Query:
        return Query(self.kind, _labels(self.p.candidates), objects=_labels(self.p.objects))


class SortRooms(_Ask):
    """Ask in which order to search the rooms for the target; writes the rooms in that order."""

    type_id = "SortRooms"
    kind = "sort_rooms"
    answer_key = "ranking"
    params = (
        _TARGET,
        Param("candidates", list, "the rooms (their types or names) to order"),
        Param(
            "room_objects",
            dict,
            "the labels seen in each room, {room: [labels]} (the paper ranks rooms by them)",
            default={},
            check=_room_objects_problem,
        ),
        _SEARCHED,
        _TIMEOUT,
    )
    keys = (Key("ranking", "write", "the rooms in search order", default="{room_ranking}", log=True),)

    def query(self) -> Query:
        room_objects = tuple((str(room), _labels(labels)) for room, labels in self.p.room_objects.items())
        return Query(
            self.kind,
            _labels(self.p.candidates),
            target=self.p.target,
            room_objects=room_objects,
            searched=_labels(self.p.searched),
        )


class ClassifyCarrier(_Ask):
    """Ask which of the objects seen are carriers that could hold the target; writes them, likeliest first."""

    type_id = "ClassifyCarrier"
    kind = "classify_carriers"
    answer_key = "carriers"
    params = (_TARGET, Param("candidates", list, "labels of the objects seen, to classify"), _ROOM, _TIMEOUT)
    keys = (
        Key(
            "carriers",
            "write",
            "the objects that are carriers for the target",
            default="{carriers}",
            log=True,
        ),
    )

    def query(self) -> Query:
        return Query(self.kind, _labels(self.p.candidates), target=self.p.target, room=self.p.room or None)


class SortCarriers(_Ask):
    """Ask in which order to search the carriers for the target; writes the carriers in that order."""

    type_id = "SortCarriers"
    kind = "sort_carriers"
    answer_key = "ranking"
    params = (
        _TARGET,
        Param("candidates", list, "the carriers to order"),
        _ROOM,
        _SEARCHED,
        _TIMEOUT,
    )
    keys = (Key("ranking", "write", "the carriers in search order", default="{carrier_ranking}", log=True),)

    def query(self) -> Query:
        return Query(
            self.kind,
            _labels(self.p.candidates),
            target=self.p.target,
            room=self.p.room or None,
            searched=_labels(self.p.searched),
        )


class ReasonFeatures(_Ask):
    """Ask which features of a carrier to search for the target, in which order; writes them."""

    type_id = "ReasonFeatures"
    kind = "reason_features"
    answer_key = "features"
    params = (
        _TARGET,
        Param("carrier", str, "the carrier (its label)"),
        Param("candidates", list, "the carrier's features to choose from", default=list(FEATURES)),
        _ROOM,
        _TIMEOUT,
    )
    keys = (Key("features", "write", "the features to search, in order", default="{features}", log=True),)

    def query(self) -> Query:
        # The carrier is the one object this question is about.
        return Query(
            self.kind,
            _labels(self.p.candidates),
            target=self.p.target,
            objects=(self.p.carrier,),
            room=self.p.room or None,
        )
