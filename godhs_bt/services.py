"""What a tree runs with besides its world: the language model, prompts, reply cache, clock, and the
planners' caches.

One :class:`Services` object is handed to every node in ``setup(services=...)``
(the py_trees idiom), so a behaviour reads ``self.services.llm`` instead of
looking a name up in a dictionary. A :class:`~godhs_bt.session.Session`
assembles it from its options and closes what it holds; a test builds one by
hand (or lets :class:`~godhs_bt.testing.Harness` do it).
"""

from __future__ import annotations

from concurrent import futures
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from godhs_bt.caches import Caches

if TYPE_CHECKING:
    from godhs_bt.capabilities import Clock
    from godhs_bt.reasoning.cache import ResponseCache
    from godhs_bt.reasoning.prompts import PromptTemplate
    from godhs_bt.reasoning.query import Backend, QueryKind


@dataclass
class Services:
    """The services of one episode.

    Attributes:
        llm: the language model the reasoning behaviours ask (None: they fail, saying so).
        prompts: prompt templates replacing the shipped ones, by query kind (None: the shipped ones).
        cache: the reply cache (None: every query reaches the model).
        clock: the world's clock (None without a world).
        extra: services of a user's own behaviours, by name.
        pending_queries: the queries (futures) asked and not yet answered; the runner paces
            the world's time by them (``llm_time``).
        caches: what the planners remember and the threads they plan on
            (:class:`~godhs_bt.caches.Caches`; a new one by default).
    """

    llm: Backend | None = None
    prompts: dict[QueryKind, PromptTemplate] | None = None
    cache: ResponseCache | None = None
    clock: Clock | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    pending_queries: set[Future[Any]] = field(default_factory=set)
    caches: Caches = field(default_factory=Caches)

    def waiting_for_llm(self) -> bool:
        """Whether a query asked by a behaviour is still being answered."""
        return any(not query.done() for query in list(self.pending_queries))

    def wait_for_llm(self, timeout_s: float) -> None:
        """Wait until a pending query is answered or ``timeout_s`` has passed, whichever is first."""
        pending = [query for query in list(self.pending_queries) if not query.done()]
        if pending:
            futures.wait(pending, timeout=timeout_s, return_when=futures.FIRST_COMPLETED)

    def close(self) -> None:
        """Close the reply cache and the language model's connection, and shut the planner's
        threads down (safe to call twice)."""
        for part in (self.cache, self.llm, self.caches):
            close = getattr(part, "close", None)
            if callable(close):
                close()
