"""What every language-model behaviour shares: its query asked in the background, its answer logged.

A query to a language model takes seconds; a tick must not. :class:`Ask` starts its query on the
session's query threads (:meth:`~godhs_bt.services.Services.llm_pool`) in ``initialise`` and
returns RUNNING until the answer is in, then writes the validated answer to the key it declares
and succeeds. It fails with the reason when the backend errs or no answer came within
``timeout_s`` (wall-clock: a model answers in real time, whatever the simulation's clock).
:func:`emit_answer` logs every answer as one ``llm`` event (every attempt: prompt, raw reply,
errors, corrections, latency, tokens), with the wall time the behaviour waited for it
(``wall_s``). While a query is pending the runner paces the world's time by it (``llm_time``,
see :mod:`godhs_bt.bt.runner`).

A model that cannot be reached (no ``ollama serve`` at the host, an unknown host) does not fail
the behaviour: it emits an ``error`` event with the message, writes the pipeline's deterministic
fallback (the candidates in their given order), logs it as an ``llm`` event marked fallback, and
succeeds with feedback saying so. A search without its model is slower, not impossible: the robot
still visits every room, carrier and feature, only in the given order, whereas a failure would
end the search. The Ollama backend remembers that its server is unreachable (for ``recheck_s``),
so the tree's following queries fall back at once instead of each trying to connect.
"""

from __future__ import annotations

import dataclasses
import time
from concurrent.futures import Future
from typing import ClassVar

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.events import Error, Events, Llm
from godhs_bt.params import Param
from godhs_bt.reasoning.pipeline import Answer, ask, clean_query, fallback
from godhs_bt.reasoning.query import ModelUnreachable, Query, QueryKind
from godhs_bt.services import Services

TIMEOUT = Param("timeout_s", float, "wall-clock time to wait for the answer [s]", default=120.0, minimum=0.0)


def emit_answer(
    events: Events, node: str, kind: QueryKind, wall_s: float, answer: Answer, room: str | None = None
) -> None:
    """Log an answer as one ``llm`` event: the wall time waited for it, the answer, whether it is the
    fallback or was corrected, every attempt, and the room it is about when it is about one."""
    events.emit(
        Llm(
            node=node,
            query=kind,
            wall_s=round(wall_s, 6),
            room=room,
            answer=answer.answer,
            fallback=answer.fallback,
            corrected=answer.corrected,
            attempts=answer.attempts,
        )
    )


def submit(services: Services, query: Query) -> Future[Answer]:
    """Ask ``query`` of ``services.llm`` on the session's query threads, with its prompts and
    cache; the runner paces the world's time by the answer while it is pending. A query about a
    target the scene gave hints for (``services.likes``, ``services.categories``) carries them."""
    assert services.llm is not None
    target = query.target or ""
    query = dataclasses.replace(
        query,
        target_like=query.target_like or services.likes.get(target, ()),
        target_category=query.target_category or services.categories.get(target),
    )
    future = services.llm_pool().submit(
        ask, query, services.llm, prompts=services.prompts, cache=services.cache
    )
    services.pending_queries.add(future)
    return future


def model_name(services: Services) -> str:
    """The backend and model that answer, for feedback (``prior:prior-v4``)."""
    backend = services.llm
    return f"{getattr(backend, 'name', '?')}:{getattr(backend, 'model', '?')}"


class Ask(Behaviour):
    """Base of the query behaviours: run the query in the background, write the answer.

    A subclass says which query it asks (:meth:`query`, of kind :attr:`kind`) and which of its
    keys the answer goes to (:attr:`answer_key`); it is not registered itself.
    """

    kind: ClassVar[QueryKind]
    answer_key: ClassVar[str] = "answer"

    # Until the node first runs: the query is asked in initialise, each time it starts.
    _future: Future[Answer] | None = None

    def query(self) -> Query:
        """The query to ask, from the node's parameters."""
        raise NotImplementedError

    def initialise(self) -> None:
        self._future = None
        if self.services.llm is None:
            return
        self._query = self.query()
        self._started = time.monotonic()
        self._future = submit(self.services, self._query)
        self._model = model_name(self.services)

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
                self.events.emit(Error(node=self.name, message=self.feedback_message))
                return Status.FAILURE
            self.feedback_message = f"asking {self._model} ({waited:.1f} s)"
            return Status.RUNNING
        unreachable = False
        try:
            answer = future.result()
        except ModelUnreachable as exc:
            self.events.emit(Error(node=self.name, message=str(exc)))
            cleaned = clean_query(self._query)
            answer = Answer(fallback(cleaned), cleaned, fallback=True)
            unreachable = True
        except Exception as exc:  # the pipeline never raises for a bad reply; this is a real failure
            self.feedback_message = f"{self.kind} failed: {type(exc).__name__}: {exc}"
            self.events.emit(Error(node=self.name, message=self.feedback_message))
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
        future = self._future
        if future is None:
            return
        self.services.pending_queries.discard(future)
        if new_status == Status.INVALID:
            future.cancel()  # a query already running finishes on its thread; its answer is dropped
