"""OllamaBackend against a real local HTTP peer speaking Ollama's /api/chat wire format.

The official client is not mocked: pytest-httpserver listens on 127.0.0.1, so
the request checked here is the one the client actually sends, and every
failure goes through the real httpx transport.
"""

from __future__ import annotations

import json
import socket
import time
from typing import Any

import pytest
from pytest_httpserver import HTTPServer
from werkzeug import Request as WRequest
from werkzeug import Response as WResponse

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.backends import parse_llm_spec
from godhs_bt.reasoning.ollama import DEFAULT_HOST, OllamaBackend
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.query import BackendError, ModelUnreachable, Query, Request

MODEL = "qwen2.5:7b"
SCHEMA = {
    "type": "object",
    "properties": {"answer": {"type": "array", "items": {"enum": ["kitchen", "bedroom"]}}},
    "required": ["answer"],
}
REQUEST = Request(
    query=Query(kind="infer_room", candidates=("kitchen", "bedroom"), objects=("fridge",)),
    messages=(
        {"role": "system", "content": "You answer in JSON."},
        {"role": "user", "content": "Which room holds a fridge?"},
    ),
    schema=SCHEMA,
)


def chat_body(content: str, prompt_eval_count: int = 31, eval_count: int = 9) -> dict[str, object]:
    """A non-streamed /api/chat response as Ollama sends it."""
    return {
        "model": MODEL,
        "created_at": "2026-01-01T00:00:00Z",
        "message": {"role": "assistant", "content": content},
        "done": True,
        "done_reason": "stop",
        "total_duration": 1000,
        "prompt_eval_count": prompt_eval_count,
        "eval_count": eval_count,
    }


def backend(server: HTTPServer, **kwargs: Any) -> OllamaBackend:
    """A backend on the test server, with a short backoff to keep retries fast."""
    return OllamaBackend(MODEL, host=server.url_for("").rstrip("/"), backoff_s=0.01, **kwargs)


def test_sends_schema_temperature_seed_and_returns_content(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat", method="POST").respond_with_json(
        chat_body('{"answer": ["kitchen"]}')
    )

    reply = backend(httpserver).complete(REQUEST)

    assert reply.text == '{"answer": ["kitchen"]}'
    assert reply.model == MODEL
    assert (reply.prompt_tokens, reply.completion_tokens) == (31, 9)
    assert reply.latency_s > 0
    (sent, _response), *_ = httpserver.log
    assert sent.path == "/api/chat"
    body = json.loads(sent.data)
    assert body["model"] == MODEL
    assert body["messages"] == [dict(m) for m in REQUEST.messages]
    assert body["format"] == SCHEMA
    assert body["options"] == {"temperature": 0.0, "seed": 0}
    assert body["stream"] is False


def test_request_options_override_the_defaults(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_json(chat_body("{}"))
    request = Request(REQUEST.query, REQUEST.messages, SCHEMA, options={"seed": 7, "num_ctx": 4096})

    OllamaBackend(MODEL, host=httpserver.url_for(""), seed=3, temperature=0.2).complete(request)

    body = json.loads(httpserver.log[0][0].data)
    assert body["options"] == {"temperature": 0.2, "seed": 7, "num_ctx": 4096}


def test_host_comes_from_ollama_host_then_the_default(
    httpserver: HTTPServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    httpserver.expect_request("/api/chat").respond_with_json(chat_body("{}"))
    monkeypatch.setenv("OLLAMA_HOST", httpserver.url_for("").rstrip("/"))
    assert OllamaBackend(MODEL).complete(REQUEST).text == "{}"
    assert len(httpserver.log) == 1

    monkeypatch.delenv("OLLAMA_HOST")
    assert OllamaBackend(MODEL).host == DEFAULT_HOST == "http://127.0.0.1:11434"


def test_malformed_json_content_is_returned_unchanged(httpserver: HTTPServer) -> None:
    text = '{"answer": ["kitchen"'  # cut off: the pipeline, not the backend, rejects it
    httpserver.expect_request("/api/chat").respond_with_json(chat_body(text))

    assert backend(httpserver).complete(REQUEST).text == text


def test_empty_reply_gives_empty_text(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_json(chat_body("", eval_count=0))

    reply = backend(httpserver).complete(REQUEST)

    assert reply.text == ""
    assert reply.completion_tokens == 0


def test_missing_token_counts_are_zero(httpserver: HTTPServer) -> None:
    body = chat_body("{}")
    del body["prompt_eval_count"], body["eval_count"]
    httpserver.expect_request("/api/chat").respond_with_json(body)

    reply = backend(httpserver).complete(REQUEST)

    assert (reply.prompt_tokens, reply.completion_tokens) == (0, 0)


def test_model_not_pulled_says_ollama_pull_and_is_not_retried(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_json(
        {"error": f"model '{MODEL}' not found, try pulling it first"}, status=404
    )
    host = httpserver.url_for("").rstrip("/")

    with pytest.raises(BackendError) as info:
        backend(httpserver, retries=3).complete(REQUEST)

    assert f"model '{MODEL}' is not available on {host}: run `ollama pull {MODEL}`" in str(info.value)
    assert len(httpserver.log) == 1


def test_other_4xx_is_not_retried(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_json({"error": "invalid format schema"}, status=400)

    with pytest.raises(BackendError, match=r"rejected the request .*HTTP 400.*invalid format schema"):
        backend(httpserver, retries=3).complete(REQUEST)
    assert len(httpserver.log) == 1


def test_500_is_retried_then_fails(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_json({"error": "llama runner crashed"}, status=500)

    with pytest.raises(BackendError, match=r"HTTP 500 .* after 3 attempts: llama runner crashed"):
        backend(httpserver, retries=2).complete(REQUEST)
    assert len(httpserver.log) == 3


def test_500_then_success_is_retried_with_backoff(httpserver: HTTPServer) -> None:
    httpserver.expect_ordered_request("/api/chat").respond_with_json({"error": "busy"}, status=503)
    httpserver.expect_ordered_request("/api/chat").respond_with_json(chat_body('{"answer": []}'))

    reply = OllamaBackend(MODEL, host=httpserver.url_for(""), backoff_s=0.1).complete(REQUEST)

    assert reply.text == '{"answer": []}'
    assert len(httpserver.log) == 2
    assert reply.latency_s >= 0.1  # the wait before the retry is part of what the caller waited


def test_slower_than_timeout_says_so(httpserver: HTTPServer) -> None:
    def slow(_request: WRequest) -> WResponse:
        time.sleep(0.6)
        return WResponse(json.dumps(chat_body("{}")), content_type="application/json")

    httpserver.expect_request("/api/chat").respond_with_handler(slow)

    start = time.perf_counter()
    with pytest.raises(BackendError, match=r"did not answer within 0\.3 s"):
        backend(httpserver, timeout_s=0.3).complete(REQUEST)
    assert time.perf_counter() - start < 0.6  # no retry: it would only wait again


def test_non_chat_body_is_a_backend_error(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_data("<html>proxy</html>", content_type="text/html")

    with pytest.raises(BackendError, match="not a chat reply"):
        backend(httpserver).complete(REQUEST)


def closed_port() -> int:
    """A local port nothing listens on (bound, then released)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@pytest.fixture
def connects(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The host names the process looked up: one per connection the client tried."""
    looked_up: list[str] = []
    getaddrinfo = socket.getaddrinfo

    def counting(host: Any, *args: Any, **kwargs: Any) -> Any:
        looked_up.append(str(host))
        return getaddrinfo(host, *args, **kwargs)

    monkeypatch.setattr(socket, "getaddrinfo", counting)
    return looked_up


def test_connection_refused_fails_at_once_naming_host_and_remedy(connects: list[str]) -> None:
    host = f"http://127.0.0.1:{closed_port()}"
    # A retry would wait at least backoff_s: one second more than the bound below allows.
    unreachable = OllamaBackend(MODEL, host=host, retries=3, backoff_s=2.0)

    start = time.perf_counter()
    with pytest.raises(ModelUnreachable) as info:
        unreachable.complete(REQUEST)

    assert time.perf_counter() - start < 2.0
    assert connects == ["127.0.0.1"]
    assert isinstance(info.value, BackendError) and info.value.host == host
    assert str(info.value) == (
        f"no Ollama server at {host}: `ollama serve` is not running there (Connection refused); "
        "start it with `ollama serve`, or set OLLAMA_HOST or --llm-host to a server that runs"
    )


def test_unknown_host_fails_at_once_naming_host_and_remedy(connects: list[str]) -> None:
    host = "http://ollama.godhs-bt.invalid:11434"

    with pytest.raises(ModelUnreachable) as info:
        OllamaBackend(MODEL, host=host, retries=3, backoff_s=2.0).complete(REQUEST)

    assert connects == ["ollama.godhs-bt.invalid"]
    message = str(info.value)
    assert message.startswith(f"no Ollama server at {host}: the host name is unknown (")
    assert "OLLAMA_HOST or --llm-host" in message and "`ollama serve`" in message


def test_an_unreachable_server_is_not_connected_again_until_the_recheck(connects: list[str]) -> None:
    port = closed_port()
    unreachable = OllamaBackend(MODEL, host=f"http://127.0.0.1:{port}", recheck_s=0.5)
    with pytest.raises(ModelUnreachable) as first:
        unreachable.complete(REQUEST)
    server = HTTPServer(host="127.0.0.1", port=port)
    server.expect_request("/api/chat").respond_with_json(chat_body('{"answer": ["kitchen"]}'))
    server.start()
    looked_up = len(connects)
    try:
        # The server is up now, but within recheck_s the backend does not look.
        with pytest.raises(ModelUnreachable) as second:
            unreachable.complete(REQUEST)
        assert str(second.value) == str(first.value)
        assert len(server.log) == 0 and len(connects) == looked_up

        time.sleep(0.5)
        assert unreachable.complete(REQUEST).text == '{"answer": ["kitchen"]}'
        assert len(server.log) == 1
    finally:
        server.stop()


def test_a_timeout_is_asked_again_by_the_pipeline_a_bounded_number_of_times(httpserver: HTTPServer) -> None:
    def slow(_request: WRequest) -> WResponse:
        time.sleep(0.3)
        return WResponse(json.dumps(chat_body("{}")), content_type="application/json")

    httpserver.expect_request("/api/chat").respond_with_handler(slow)

    answer = ask(REQUEST.query, backend(httpserver, timeout_s=0.1), max_retries=2)

    assert answer.fallback and len(answer.attempts) == 3
    assert all("did not answer within 0.1 s" in a.errors[0] for a in answer.attempts)
    # The server logs a request once its slow handler is done; wait, so none spills into another test.
    deadline = time.monotonic() + 5.0
    while len(httpserver.log) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert len(httpserver.log) == 3


def test_a_5xx_is_retried_by_the_backend_within_each_bounded_attempt(httpserver: HTTPServer) -> None:
    httpserver.expect_request("/api/chat").respond_with_json({"error": "busy"}, status=503)

    answer = ask(REQUEST.query, backend(httpserver, retries=1), max_retries=1)

    assert answer.fallback and len(answer.attempts) == 2
    assert len(httpserver.log) == 4  # (1 + retries) requests in each of the (1 + max_retries) attempts


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("ollama:qwen2.5:7b", ("ollama", "qwen2.5:7b")),
        ("prior", ("prior", "")),
        (" ollama:llama3 ", ("ollama", "llama3")),
    ],
)
def test_parse_llm_spec(text: str, expected: tuple[str, str]) -> None:
    assert parse_llm_spec(text) == expected


@pytest.mark.parametrize("text", ["ollama", "ollama:", "gpt4", "prior:x", ""])
def test_parse_llm_spec_lists_valid_forms(text: str) -> None:
    with pytest.raises(
        GodhsError, match=r"valid choices: faulty:RATE:INNER .*, ollama:MODEL .*, openai:MODEL .*, prior"
    ):
        parse_llm_spec(text)
