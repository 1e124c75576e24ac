"""A scripted language model: the test double at the reasoning layer's backend boundary."""

from __future__ import annotations

from collections.abc import Iterable

from godhs_bt.reasoning.query import Reply, Request


class ScriptedLLM:
    """A language model that answers from a list of replies, in order, and records each request.

    Implements the reasoning layer's :class:`~godhs_bt.reasoning.query.Backend` protocol and is
    handed to behaviours as the ``llm`` service. A scripted item that is an exception (such as
    :class:`~godhs_bt.reasoning.query.BackendError`) is raised instead of answered, to test how
    failures are handled. When the replies run out it raises AssertionError, so a test notices
    a behaviour asking more often than expected.

    Args:
        replies: the raw reply texts (or exceptions to raise), in the order they are given.
        model: the model name reported in each reply.
    """

    name = "scripted"

    def __init__(self, replies: Iterable[str | BaseException], model: str = "scripted") -> None:
        self.model = model
        self.replies = list(replies)
        self.requests: list[Request] = []

    def complete(self, request: Request) -> Reply:
        """The next scripted reply to ``request`` (or the next scripted exception, raised)."""
        self.requests.append(request)
        if len(self.requests) > len(self.replies):
            raise AssertionError(
                f"ScriptedLLM ran out of replies: request {len(self.requests)} but only "
                f"{len(self.replies)} scripted"
            )
        item = self.replies[len(self.requests) - 1]
        if isinstance(item, BaseException):
            raise item
        return Reply(text=item, model=self.model)
