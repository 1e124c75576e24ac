"""Fault injection: a backend that makes a share of another backend's calls fail.

The pipeline's corrections, feedback retries and fallback exist for the replies a
real model gives on a bad day; this wrapper produces such days on purpose, so that
a tree or a benchmark can be run through them without a misbehaving server. Each
call faults with probability ``rate``; a faulted call does not reach the inner
backend and is, with equal chance, one of :data:`FAULTS`:

- ``timeout``: a :class:`InjectedFault` worded as a timeout (raised at once: the
  wait itself is not reproduced);
- ``server_error``: a :class:`InjectedFault` worded as an HTTP 500;
- ``malformed``: a reply cut off inside its JSON;
- ``hallucinated``: a reply whose labels are none of the candidates;
- ``empty``: an empty reply.

None of them can pass validation or correction, so a faulted reply is never
cached. Whether and how a call faults is drawn from the seed and the request
(its messages and schema), not from the order of calls: the same request under
the same seed always gets the same draw, so a rerun meets the same faults even
when queries run on other threads or the cache answers some of them (a retry
carries feedback, so it is a new request with a draw of its own). Which fault
hit a call is in
:attr:`Reply.fault <godhs_bt.reasoning.query.Reply.fault>` or
:attr:`InjectedFault.fault`, and from there in the pipeline's attempt record and
the episode log's ``llm`` events.
"""

from __future__ import annotations

import hashlib
import json
import random
from typing import Any, Literal

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.cache import reply_options
from godhs_bt.reasoning.query import Backend, BackendError, Reply, Request

Fault = Literal["timeout", "server_error", "malformed", "hallucinated", "empty"]
FAULTS: tuple[Fault, ...] = ("timeout", "server_error", "malformed", "hallucinated", "empty")
# The labels of a hallucinated reply: objects no scene has, far from any label in
# difflib's measure, so the pipeline's correction cannot map them onto a candidate.
HALLUCINATED_LABELS = ("dragon_egg", "time_machine", "unicorn")


class InjectedFault(BackendError):
    """A backend failure that :class:`FaultyBackend` made up.

    Attributes:
        fault: which of :data:`FAULTS` it is (``timeout`` or ``server_error``).
    """

    def __init__(self, problem: str, fault: Fault) -> None:
        self.fault = fault
        super().__init__(problem)


class FaultyBackend:
    """A :class:`~godhs_bt.reasoning.query.Backend` that faults a share of ``inner``'s calls.

    Args:
        inner: the backend that answers the calls that do not fault.
        rate: the probability that a call faults, in [0, 1].
        seed: the seed of the draws of which calls fault and how.

    Raises:
        GodhsError: ``rate`` is outside [0, 1].
    """

    name = "faulty"

    def __init__(self, inner: Backend, rate: float, seed: int = 0) -> None:
        if not 0.0 <= rate <= 1.0:
            raise GodhsError(f"the fault rate {rate:g} is not a probability: give a RATE from 0 to 1")
        self.inner = inner
        self.rate = rate
        self.seed = seed
        inner_spec = f"{inner.name}:{inner.model}" if inner.model else inner.name
        self.model = f"{rate:g}:{inner_spec}"

    @property
    def reply_options(self) -> dict[str, Any]:
        """The inner backend's reply options: a reply that reaches the cache is the inner's."""
        return dict(reply_options(self.inner))

    def draw(self, request: Request) -> Fault | None:
        """The fault ``request`` gets under this backend's seed, or None for none."""
        canonical = json.dumps(
            {"seed": self.seed, "messages": [dict(m) for m in request.messages], "schema": request.schema},
            sort_keys=True,
            separators=(",", ":"),
        )
        draws = random.Random(hashlib.sha256(canonical.encode("utf-8")).digest())
        return draws.choice(FAULTS) if draws.random() < self.rate else None

    def complete(self, request: Request) -> Reply:
        """The inner backend's reply, or, with probability ``rate``, a fault.

        Raises:
            InjectedFault: the call drew ``timeout`` or ``server_error``.
            BackendError: the inner backend's own failures, unchanged.
        """
        fault = self.draw(request)
        if fault is None:
            return self.inner.complete(request)
        where = f"{self.inner.name} (model {self.inner.model!r})"
        if fault == "timeout":
            raise InjectedFault(f"injected fault 'timeout': {where} did not answer in time", fault)
        if fault == "server_error":
            raise InjectedFault(f"injected fault 'server_error': {where} failed with HTTP 500", fault)
        if fault == "malformed":
            first = request.query.candidates[0] if request.query.candidates else ""
            text = '{"answer": [' + json.dumps(first)[:-1]
        elif fault == "hallucinated":
            text = json.dumps({"answer": list(HALLUCINATED_LABELS)})
        else:
            text = ""
        return Reply(text=text, model=self.inner.model, fault=fault)
