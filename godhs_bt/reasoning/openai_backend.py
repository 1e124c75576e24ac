"""The OpenAI-compatible backend: any server speaking ``/v1/chat/completions``.

vLLM, llama.cpp's server, LM Studio, Ollama's ``/v1`` endpoint and OpenAI itself
accept the same request, so one backend on the official ``openai`` client serves
them all. The answer is constrained by ``response_format`` with the call's JSON
schema; a server that does not implement schemas rejects that with a 400, and the
backend then asks in JSON mode (``{"type": "json_object"}``) for the rest of its
life -- the prompt still spells out the answer's form, and the pipeline validates
it -- saying so once in the log. Temperature 0 and a fixed seed make answers
repeatable where the server honours them.

Failures are told apart as the Ollama backend does
(:mod:`godhs_bt.reasoning.ollama`): nothing listening, or an unknown host, raises
:class:`~godhs_bt.reasoning.query.ModelUnreachable` at once and again without
connecting for ``recheck_s``; a 5xx or a connection dropped mid-reply is retried
with doubling backoff, a 429 after the server's ``Retry-After`` (capped), a fixed
number of times; a timeout is not retried here (a model too slow stays too slow:
the pipeline's own bounded attempts decide). The client's own retries are off so
that these bounds are the only ones.

The API key comes from ``OPENAI_API_KEY``. A local server needs none, so a
placeholder is sent when it is unset. The key is never part of a message, a log
line or a cache key, and a server's error text is shown with it masked.
"""

from __future__ import annotations

import errno
import logging
import os
import socket
import time
from typing import Any, Literal

from godhs_bt.deps import require
from godhs_bt.reasoning.query import BackendError, Reachability, Reply, Request

log = logging.getLogger(__name__)

DEFAULT_BASE_URL = "https://api.openai.com/v1"
# What is sent as the key when OPENAI_API_KEY is unset: the client refuses to start without
# one, and local servers (vLLM, llama.cpp, LM Studio, Ollama) ignore it.
PLACEHOLDER_KEY = "no-key"

ResponseFormat = Literal["json_schema", "json_object"]
# Socket errors that mean nothing can be reached at the host, as opposed to a connection
# that was made and then lost.
_UNREACHABLE_ERRNOS = frozenset({errno.ECONNREFUSED, errno.EHOSTUNREACH, errno.ENETUNREACH})


class OpenAIBackend:
    """A :class:`~godhs_bt.reasoning.query.Backend` on the official ``openai`` client.

    Args:
        model: the model name the server knows, e.g. ``"Qwen/Qwen2.5-7B-Instruct"``.
        base_url: the server's API root, ``/v1`` included (``http://127.0.0.1:8000/v1``);
            else ``$OPENAI_BASE_URL``; else ``https://api.openai.com/v1``.
        timeout_s: how long one HTTP call may take (the reply is not streamed, so
            this bounds the whole generation).
        retries: how many times a 5xx, a 429 or a dropped connection is retried after
            the first attempt (so ``retries + 1`` attempts at most).
        backoff_s: the wait before the first retry of a 5xx or a dropped connection;
            it doubles on each further one [s].
        max_retry_after_s: the longest wait a 429's ``Retry-After`` may impose [s].
        recheck_s: after the server was found unreachable, how long queries fail at
            once with that error before one connects again [s].
        temperature: sampling temperature; 0 makes the answer the most likely one.
        seed: the sampler's seed, fixed so that answers repeat.
    """

    name = "openai"

    def __init__(
        self,
        model: str,
        base_url: str | None = None,
        timeout_s: float = 60.0,
        retries: int = 3,
        backoff_s: float = 0.5,
        max_retry_after_s: float = 30.0,
        recheck_s: float = 30.0,
        temperature: float = 0.0,
        seed: int = 0,
    ) -> None:
        self.model = model
        self.host = base_url or os.environ.get("OPENAI_BASE_URL") or DEFAULT_BASE_URL
        self.timeout_s = timeout_s
        self.retries = retries
        self.backoff_s = backoff_s
        self.max_retry_after_s = max_retry_after_s
        self.temperature = temperature
        self.seed = seed
        self.response_format: ResponseFormat = "json_schema"
        self._openai = require("openai")
        # Kept only to mask it in a server's error text; never shown.
        self._key = os.environ.get("OPENAI_API_KEY") or PLACEHOLDER_KEY
        self._client = self._openai.OpenAI(
            base_url=self.host, api_key=self._key, timeout=timeout_s, max_retries=0
        )
        self._reachability = Reachability(self.host, recheck_s)

    @property
    def reply_options(self) -> dict[str, Any]:
        """What besides the messages and the schema shapes a reply (part of the cache key)."""
        return {"temperature": self.temperature, "seed": self.seed, "response_format": self.response_format}

    def complete(self, request: Request) -> Reply:
        """Ask the model; the reply's text is the message content unchanged (parsing is the caller's).

        ``request.options`` are passed as further request fields (``top_p``,
        ``max_tokens``, ...) and override temperature and seed. The latency covers
        every attempt, retries and their waits included.

        Raises:
            ModelUnreachable: nothing answers at the host (connection refused, unknown
                host), now or at a query less than ``recheck_s`` ago.
            BackendError: any other failure (bad key, unknown model, timeout, server error).
        """
        self._reachability.check()
        openai = self._openai
        start = time.perf_counter()
        attempt = 0
        while True:
            try:
                response = self._client.chat.completions.create(
                    **{
                        "model": self.model,
                        "messages": [dict(m) for m in request.messages],
                        "response_format": self._format(request),
                        "temperature": self.temperature,
                        "seed": self.seed,
                        **request.options,
                    }
                )
                break
            except openai.AuthenticationError as exc:
                raise BackendError(
                    f"the server at {self.host} refused the API key (HTTP 401): "
                    + (
                        "set OPENAI_API_KEY to a key it accepts"
                        if self._key != PLACEHOLDER_KEY
                        else "OPENAI_API_KEY is unset; set it to the server's key"
                    )
                    + f" (server said: {self._said(exc)})"
                ) from exc
            except openai.NotFoundError as exc:
                raise BackendError(
                    f"model {self.model!r} is not available on {self.host}: check the name against "
                    f"the server's model list (GET {self.host.rstrip('/')}/models) "
                    f"(server said: {self._said(exc)})"
                ) from exc
            except openai.BadRequestError as exc:
                if self.response_format == "json_schema" and _rejects_schema(exc):
                    log.warning(
                        "%s (model %r) does not accept response_format json_schema; asking in JSON "
                        "mode (json_object) from now on (server said: %s)",
                        self.host,
                        self.model,
                        self._said(exc),
                    )
                    self.response_format = "json_object"
                    continue
                raise BackendError(
                    f"the server at {self.host} rejected the request for model {self.model!r} "
                    f"(HTTP 400): {self._said(exc)}"
                ) from exc
            except openai.RateLimitError as exc:
                failure: Exception = BackendError(
                    f"the server at {self.host} kept refusing model {self.model!r} for too many requests "
                    f"(HTTP 429) after {attempt + 1} attempts: {self._said(exc)}"
                )
                cause: Exception = exc
                wait_s = _retry_after_s(exc, self.backoff_s * 2**attempt)
                if wait_s > self.max_retry_after_s:
                    raise BackendError(
                        f"the server at {self.host} asks to wait {wait_s:g} s before asking model "
                        f"{self.model!r} again (HTTP 429), longer than the {self.max_retry_after_s:g} s "
                        f"allowed: {self._said(exc)}"
                    ) from exc
            except openai.APIStatusError as exc:
                if exc.status_code < 500:
                    raise BackendError(
                        f"the server at {self.host} rejected the request for model {self.model!r} "
                        f"(HTTP {exc.status_code}): {self._said(exc)}"
                    ) from exc
                failure = BackendError(
                    f"the server at {self.host} failed with HTTP {exc.status_code} for model "
                    f"{self.model!r} after {attempt + 1} attempts: {self._said(exc)}"
                )
                cause = exc
                wait_s = self.backoff_s * 2**attempt
            except openai.APITimeoutError as exc:
                # A model too slow for the timeout stays too slow: retrying would only multiply the wait.
                raise BackendError(
                    f"the server at {self.host} (model {self.model!r}) did not answer within "
                    f"{self.timeout_s:g} s"
                ) from exc
            except openai.APIConnectionError as exc:
                message = self._unreachable_message(exc)
                if message is not None:
                    raise self._reachability.failed(message) from exc
                # A connection dropped mid-reply (server restarting) may pass on retry.
                failure = BackendError(f"lost the connection to the server at {self.host}: {exc}")
                cause = exc
                wait_s = self.backoff_s * 2**attempt
            except openai.APIResponseValidationError as exc:
                raise BackendError(
                    f"the server at {self.host} sent a response that is not a chat completion: {exc}"
                ) from exc
            if attempt >= self.retries:
                raise failure from cause
            time.sleep(wait_s)
            attempt += 1
        if not isinstance(response, openai.types.chat.ChatCompletion) or not response.choices:
            # A body that is JSON but no completion (a proxy's page) parses into an empty or foreign object.
            raise BackendError(f"the server at {self.host} sent a response that is not a chat completion")
        usage = response.usage
        return Reply(
            text=response.choices[0].message.content or "",
            model=response.model or self.model,
            prompt_tokens=usage.prompt_tokens if usage is not None else 0,
            completion_tokens=usage.completion_tokens if usage is not None else 0,
            latency_s=time.perf_counter() - start,
        )

    def _format(self, request: Request) -> dict[str, Any]:
        """The ``response_format`` of a request in the backend's current mode."""
        if self.response_format == "json_object":
            return {"type": "json_object"}
        return {"type": "json_schema", "json_schema": {"name": "answer", "schema": dict(request.schema)}}

    def _said(self, error: Any) -> str:
        """A server's error text, with the API key masked should the server echo it."""
        text = str(getattr(error, "message", error))
        return text.replace(self._key, "***") if self._key != PLACEHOLDER_KEY else text

    def _unreachable_message(self, error: Exception) -> str | None:
        """What to do when nothing can be reached at the host; None for a connection lost mid-reply."""
        root: BaseException | None = error
        while root is not None:
            if isinstance(root, socket.gaierror):
                return (
                    f"no server at {self.host}: the host name is unknown ({root.strerror or root}); set "
                    "OPENAI_BASE_URL or --llm-host to the URL (up to /v1) of a running server"
                )
            if isinstance(root, OSError) and root.errno in _UNREACHABLE_ERRNOS:
                return (
                    f"no server at {self.host}: nothing answers there ({root.strerror or root}); start "
                    "the server (vllm serve, llama-server, LM Studio, ollama serve), or set "
                    "OPENAI_BASE_URL or --llm-host to the URL (up to /v1) of one that runs"
                )
            root = root.__cause__ or root.__context__
        return None


def _rejects_schema(error: Any) -> bool:
    """Whether a 400 says that the server does not take ``response_format`` with a JSON schema."""
    text = f"{getattr(error, 'message', '')} {getattr(error, 'param', '') or ''} {error.body}".lower()
    return "response_format" in text or "json_schema" in text


def _retry_after_s(error: Any, default_s: float) -> float:
    """The wait a 429 asks for in its ``Retry-After`` header (seconds), else ``default_s``."""
    value = error.response.headers.get("retry-after", "")
    try:
        return max(0.0, float(value))
    except ValueError:
        # An HTTP date, or nothing: no server here sends the date form, and guessing would be worse.
        return default_s
