"""The Ollama backend: a local language model answering requests under a JSON schema.

Ollama's ``format=`` constrains decoding to the request's schema, and
temperature 0 with a fixed seed makes an answer repeatable, so a run can be
replayed and cached. The official client reports failures as bare
``ConnectionError``, ``ResponseError`` or httpx timeouts; this module turns
them into :class:`~godhs_bt.reasoning.query.BackendError` messages that say
what to do (start the server, pull the model), and retries only the failures
that can pass by themselves (a 5xx, a connection dropped mid-reply).

A server that cannot be reached at all (connection refused, unknown host) is
not one of them: it stays away for as long as nobody starts it, and retrying
made every query of a run wait seconds before its fallback. The backend raises
:class:`~godhs_bt.reasoning.query.ModelUnreachable` at once and raises it again,
without connecting, for every query of the next ``recheck_s`` seconds; then one
query tries again, so that a server started during a long run is found.
"""

from __future__ import annotations

import os
import socket
import time
from typing import Any

from godhs_bt.deps import require
from godhs_bt.reasoning.query import BackendError, Reachability, Reply, Request, root_cause

DEFAULT_HOST = "http://127.0.0.1:11434"


class OllamaBackend:
    """A :class:`~godhs_bt.reasoning.query.Backend` on the official ``ollama`` client.

    Args:
        model: the Ollama model tag, e.g. ``"qwen2.5:7b"``.
        host: the server's URL; else ``$OLLAMA_HOST``; else ``http://127.0.0.1:11434``.
        timeout_s: how long one HTTP call may take (the reply is not streamed, so
            this bounds the whole generation).
        retries: how many times a 5xx or a dropped connection is retried after the
            first attempt (so ``retries + 1`` attempts at most).
        backoff_s: the wait before the first retry; it doubles on each further one.
        recheck_s: after the server was found unreachable, how long queries fail at
            once with that error before one connects again [s].
        temperature: sampling temperature; 0 makes the answer the most likely one.
        seed: the sampler's seed, fixed so that answers repeat.
    """

    name = "ollama"

    def __init__(
        self,
        model: str,
        host: str | None = None,
        timeout_s: float = 60.0,
        retries: int = 3,
        backoff_s: float = 0.5,
        recheck_s: float = 30.0,
        temperature: float = 0.0,
        seed: int = 0,
    ) -> None:
        self.model = model
        self.host = host or os.environ.get("OLLAMA_HOST") or DEFAULT_HOST
        self.timeout_s = timeout_s
        self.retries = retries
        self.backoff_s = backoff_s
        self.temperature = temperature
        self.seed = seed
        self._ollama = require("ollama")
        # The client lets httpx's timeouts and dropped connections through untranslated.
        self._httpx = require("httpx")
        self._client = self._ollama.Client(host=self.host, timeout=timeout_s)
        self._reachability = Reachability(self.host, recheck_s)

    @property
    def reply_options(self) -> dict[str, Any]:
        """What besides the messages and the schema shapes a reply (part of the cache key)."""
        return {"temperature": self.temperature, "seed": self.seed, "format": "json_schema"}

    def complete(self, request: Request) -> Reply:
        """Ask the model; the reply's text is the message content unchanged (parsing is the caller's).

        The latency covers every attempt, retries and their waits included,
        since that is what the caller waited.

        Raises:
            ModelUnreachable: nothing answers at the host (connection refused, unknown
                host), now or at a query less than ``recheck_s`` ago.
            BackendError: any other failure (model not pulled, timeout, server error).
        """
        self._reachability.check()
        options: dict[str, Any] = {"temperature": self.temperature, "seed": self.seed, **request.options}
        start = time.perf_counter()
        attempt = 0
        while True:
            try:
                response = self._client.chat(
                    model=self.model,
                    messages=[dict(m) for m in request.messages],
                    format=dict(request.schema),
                    options=options,
                    stream=False,
                )
                break
            except self._ollama.ResponseError as exc:
                if exc.status_code == 404:
                    raise BackendError(
                        f"model {self.model!r} is not available on {self.host}: "
                        f"run `ollama pull {self.model}` (server said: {exc.error})"
                    ) from exc
                if exc.status_code < 500:
                    raise BackendError(
                        f"Ollama at {self.host} rejected the request for model {self.model!r} "
                        f"(HTTP {exc.status_code}): {exc.error}"
                    ) from exc
                failure: Exception = BackendError(
                    f"Ollama at {self.host} failed with HTTP {exc.status_code} for model {self.model!r} "
                    f"after {attempt + 1} attempts: {exc.error}"
                )
                cause: Exception = exc
            except self._httpx.TimeoutException as exc:
                # A model too slow for the timeout stays too slow: retrying would only multiply the wait.
                raise BackendError(
                    f"Ollama at {self.host} (model {self.model!r}) did not answer within {self.timeout_s:g} s"
                ) from exc
            except ConnectionError as exc:
                # The client turns httpx.ConnectError into a bare ConnectionError: no server there.
                raise self._reachability.failed(self._unreachable_message(exc)) from exc
            except self._httpx.TransportError as exc:
                # A connection dropped mid-reply (server restarting, crashed runner) may pass on retry.
                failure = BackendError(f"lost the connection to Ollama at {self.host}: {exc}")
                cause = exc
            except ValueError as exc:
                # pydantic's ValidationError and json's JSONDecodeError: the body is not a chat response.
                raise BackendError(
                    f"Ollama at {self.host} sent a response that is not a chat reply: {exc}"
                ) from exc
            if attempt >= self.retries:
                raise failure from cause
            time.sleep(self.backoff_s * 2**attempt)
            attempt += 1
        return Reply(
            text=response.message.content or "",
            model=response.model or self.model,
            prompt_tokens=response.prompt_eval_count or 0,
            completion_tokens=response.eval_count or 0,
            latency_s=time.perf_counter() - start,
        )

    def _unreachable_message(self, error: ConnectionError) -> str:
        """What to do about a connection that failed, told apart by the socket error underneath."""
        # The client raises its ConnectionError "from None", so the socket error is in the context chain.
        root = root_cause(error)
        detail = root.strerror if isinstance(root, OSError) and root.strerror else str(root)
        if isinstance(root, socket.gaierror):
            return (
                f"no Ollama server at {self.host}: the host name is unknown ({detail}); set "
                "OLLAMA_HOST or --llm-host to the machine where `ollama serve` runs, or start it here "
                "with `ollama serve`"
            )
        return (
            f"no Ollama server at {self.host}: `ollama serve` is not running there ({detail}); start it "
            "with `ollama serve`, or set OLLAMA_HOST or --llm-host to a server that runs"
        )
