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


# The language-model queries' threads of one session.
LLM_THREADS = 4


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
        pending_planning: those of ``pending_queries`` that are a planner's work rather than the
            language model's: the runner counts the time waited for each apart (its profile).
        caches: what the planners remember and the threads they plan on
            (:class:`~godhs_bt.caches.Caches`; a new one by default).
        likes: per item class, the names of things it is kept like (a scene's ``like:``
            hints); a query about such a target carries them
            (:attr:`godhs_bt.reasoning.query.Query.target_like`).
        categories: per item class, its group (clothes, tools, ...), which a query about it
            carries too (:attr:`godhs_bt.reasoning.query.Query.target_category`).
    """

    llm: Backend | None = None
    prompts: dict[QueryKind, PromptTemplate] | None = None
    cache: ResponseCache | None = None
    clock: Clock | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    pending_queries: set[Future[Any]] = field(default_factory=set)
    pending_planning: set[Future[Any]] = field(default_factory=set)
    _llm_pool: futures.ThreadPoolExecutor | None = field(default=None, init=False, repr=False, compare=False)
    caches: Caches = field(default_factory=Caches)
    likes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    categories: dict[str, str] = field(default_factory=dict)

    def llm_pool(self) -> futures.ThreadPoolExecutor:
        """The threads the language-model queries run on, started on first use (a tree built
        offline starts none) and shut down by :meth:`close`: queries are I/O bound (HTTP) or
        quick (the prior), so a few threads serve a whole tree."""
        if self._llm_pool is None:
            self._llm_pool = futures.ThreadPoolExecutor(
                max_workers=LLM_THREADS, thread_name_prefix="godhs-llm"
            )
        return self._llm_pool

    def waiting_for(self) -> str | None:
        """What a pending query waits for: ``model`` while a language-model query is pending,
        else ``planning`` while a planner's work is, else None."""
        pending = [query for query in list(self.pending_queries) if not query.done()]
        if not pending:
            return None
        planning = self.pending_planning
        return "planning" if all(query in planning for query in pending) else "model"

    def wait_for_llm(self, timeout_s: float) -> None:
        """Wait until a pending query is answered or ``timeout_s`` has passed, whichever is first."""
        pending = [query for query in list(self.pending_queries) if not query.done()]
        if pending:
            futures.wait(pending, timeout=timeout_s, return_when=futures.FIRST_COMPLETED)

    def close(self) -> None:
        """Close the reply cache and the language model's connection, and shut the planner's and
        the queries' threads down (safe to call twice)."""
        for part in (self.cache, self.llm, self.caches):
            close = getattr(part, "close", None)
            if callable(close):
                close()
        # Queries not started are dropped; one under way finishes on its thread, unwaited for.
        pool, self._llm_pool = self._llm_pool, None
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
