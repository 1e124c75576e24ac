"""What a tree runs with besides its world: the language model, prompts, reply cache, clock.

One :class:`Services` object is handed to every node in ``setup(services=...)``
(the py_trees idiom), so a behaviour reads ``self.services.llm`` instead of
looking a name up in a dictionary. A :class:`~godhs_bt.session.Session`
assembles it from its options and closes what it holds; a test builds one by
hand (or lets :class:`~godhs_bt.testing.Harness` do it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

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
    """

    llm: Backend | None = None
    prompts: dict[QueryKind, PromptTemplate] | None = None
    cache: ResponseCache | None = None
    clock: Clock | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def close(self) -> None:
        """Close the reply cache and the language model's connection (safe to call twice)."""
        for part in (self.cache, self.llm):
            close = getattr(part, "close", None)
            if callable(close):
                close()
