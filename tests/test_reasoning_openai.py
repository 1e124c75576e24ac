"""OpenAIBackend against a real local HTTP peer speaking /v1/chat/completions.

The official client is not mocked: pytest-httpserver listens on 127.0.0.1, so
the request checked here is the one the client actually sends, and every
failure goes through the real HTTP transport.
"""

from __future__ import annotations

import json
import logging
import socket
import time
from typing import Any

import pytest
from pytest_httpserver import HTTPServer
from werkzeug import Request as WRequest
from werkzeug import Response as WResponse

from godhs_bt.reasoning.backends import make_backend, parse_llm_spec
from godhs_bt.reasoning.openai_backend import DEFAULT_BASE_URL, PLACEHOLDER_KEY, OpenAIBackend
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.query import BackendError, ModelUnreachable, Query, Request

MODEL = "Qwen/Qwen2.5-7B-Instruct"
PATH = "/v1/chat/completions"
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
SECRET = "sk-test-0123456789abcdef"


def completion(content: str | None, prompt_tokens: int = 31, completion_tokens: int = 9) -> dict[str, Any]:
    """A non-streamed chat completion as an OpenAI-compatible server sends it."""
    return {
        "id": "chatcmpl-1",
        "object": "chat.completion",
        "created": 1767225600,
        "model": MODEL,
        "choices": [
            {
                "index": 0,
                "message": {"role": "assistant", "content": content},
                "finish_reason": "stop",
            }
        ],
        "usage": {
            "prompt_tokens": prompt_tokens,
            "completion_tokens": completion_tokens,
            "total_tokens": prompt_tokens + completion_tokens,
        },
    }


def error(message: str, param: str | None = None, kind: str = "invalid_request_error") -> dict[str, Any]:
    """An error body in OpenAI's form."""
    return {"error": {"message": message, "type": kind, "param": param, "code": None}}


def base_url(server: HTTPServer) -> str:
    return server.url_for("/v1")


def backend(server: HTTPServer, **kwargs: Any) -> OpenAIBackend:
    """A backend on the test server, with a short backoff to keep retries fast."""
    return OpenAIBackend(MODEL, base_url=base_url(server), backoff_s=0.01, **kwargs)


@pytest.fixture(autouse=True)
def _no_ambient_openai_settings(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)


def test_sends_schema_temperature_seed_and_returns_content(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH, method="POST").respond_with_json(completion('{"answer": ["kitchen"]}'))

    reply = backend(httpserver).complete(REQUEST)

    assert reply.text == '{"answer": ["kitchen"]}'
    assert reply.model == MODEL
    assert (reply.prompt_tokens, reply.completion_tokens) == (31, 9)
    assert reply.latency_s > 0
    assert reply.fault is None
    (sent, _response), *_ = httpserver.log
    body = json.loads(sent.data)
    assert body == {
        "model": MODEL,
        "messages": [dict(m) for m in REQUEST.messages],
        "response_format": {"type": "json_schema", "json_schema": {"name": "answer", "schema": SCHEMA}},
        "temperature": 0.0,
        "seed": 0,
    }
    # No key set: a placeholder goes out, for local servers that want none.
    assert sent.headers["Authorization"] == f"Bearer {PLACEHOLDER_KEY}"


def test_key_and_base_url_come_from_the_environment(
    httpserver: HTTPServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    httpserver.expect_request(PATH).respond_with_json(completion("{}"))
    monkeypatch.setenv("OPENAI_API_KEY", SECRET)
    monkeypatch.setenv("OPENAI_BASE_URL", base_url(httpserver))

    assert OpenAIBackend(MODEL).complete(REQUEST).text == "{}"

    assert httpserver.log[0][0].headers["Authorization"] == f"Bearer {SECRET}"
    monkeypatch.delenv("OPENAI_BASE_URL")
    assert OpenAIBackend(MODEL).host == DEFAULT_BASE_URL == "https://api.openai.com/v1"


def test_request_options_override_the_defaults(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(completion("{}"))
    request = Request(REQUEST.query, REQUEST.messages, SCHEMA, options={"seed": 7, "max_tokens": 64})

    OpenAIBackend(MODEL, base_url=base_url(httpserver), seed=3, temperature=0.2).complete(request)

    body = json.loads(httpserver.log[0][0].data)
    assert (body["temperature"], body["seed"], body["max_tokens"]) == (0.2, 7, 64)


@pytest.mark.parametrize(
    "text",
    [
        '{"answer": ["kitchen"',  # cut off: the pipeline, not the backend, rejects it
        '{"answer": ["garage", "attic"]}',  # labels that are no candidate
        "",
    ],
)
def test_malformed_hallucinated_and_empty_content_is_returned_unchanged(
    httpserver: HTTPServer, text: str
) -> None:
    httpserver.expect_request(PATH).respond_with_json(completion(text))

    assert backend(httpserver).complete(REQUEST).text == text


def test_refusal_gives_empty_text_and_the_pipeline_falls_back(httpserver: HTTPServer) -> None:
    body = completion(None, completion_tokens=4)
    body["choices"][0]["message"]["refusal"] = "I can't help with that."
    httpserver.expect_request(PATH).respond_with_json(body)

    assert backend(httpserver).complete(REQUEST).text == ""
    answer = ask(REQUEST.query, backend(httpserver), max_retries=1)
    assert answer.fallback and answer.answer == ["kitchen", "bedroom"]
    assert all(a.errors == ["the reply is empty"] for a in answer.attempts)


def test_missing_usage_gives_zero_tokens(httpserver: HTTPServer) -> None:
    body = completion("{}")
    del body["usage"]
    httpserver.expect_request(PATH).respond_with_json(body)

    reply = backend(httpserver).complete(REQUEST)

    assert (reply.prompt_tokens, reply.completion_tokens) == (0, 0)


def test_a_schema_rejection_switches_to_json_mode_for_good_and_says_so_once(
    httpserver: HTTPServer, caplog: pytest.LogCaptureFixture
) -> None:
    def server(request: WRequest) -> WResponse:
        if json.loads(request.data)["response_format"]["type"] == "json_schema":
            body = error("response_format type json_schema is not supported", param="response_format")
            return WResponse(json.dumps(body), status=400, content_type="application/json")
        return WResponse(json.dumps(completion('{"answer": ["kitchen"]}')), content_type="application/json")

    httpserver.expect_request(PATH).respond_with_handler(server)
    model = backend(httpserver)
    assert model.reply_options["response_format"] == "json_schema"

    with caplog.at_level(logging.WARNING, logger="godhs_bt.reasoning.openai_backend"):
        first = model.complete(REQUEST)
        second = model.complete(REQUEST)

    assert first.text == second.text == '{"answer": ["kitchen"]}'
    formats = [json.loads(sent.data)["response_format"] for sent, _ in httpserver.log]
    assert formats == [
        {"type": "json_schema", "json_schema": {"name": "answer", "schema": SCHEMA}},
        {"type": "json_object"},
        {"type": "json_object"},
    ]
    assert model.reply_options["response_format"] == "json_object"
    warnings = [r for r in caplog.records if "JSON mode" in r.getMessage()]
    assert len(warnings) == 1


def test_another_400_is_not_retried_and_keeps_the_schema(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(error("messages must not be empty"), status=400)
    model = backend(httpserver, retries=3)

    with pytest.raises(BackendError, match=r"rejected the request .*HTTP 400.*messages must not be empty"):
        model.complete(REQUEST)
    assert len(httpserver.log) == 1
    assert model.response_format == "json_schema"


def test_401_names_openai_api_key_and_never_shows_the_key(
    httpserver: HTTPServer, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    monkeypatch.setenv("OPENAI_API_KEY", SECRET)
    httpserver.expect_request(PATH).respond_with_json(
        error(f"Incorrect API key provided: {SECRET}", kind="invalid_api_key"), status=401
    )

    with caplog.at_level(logging.DEBUG), pytest.raises(BackendError) as info:
        backend(httpserver, retries=3).complete(REQUEST)

    message = str(info.value)
    assert "refused the API key (HTTP 401)" in message and "OPENAI_API_KEY" in message
    assert SECRET not in message and SECRET not in caplog.text
    assert len(httpserver.log) == 1


def test_401_without_a_key_says_it_is_unset(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(error("missing key"), status=401)

    with pytest.raises(BackendError, match="OPENAI_API_KEY is unset"):
        backend(httpserver).complete(REQUEST)


def test_unknown_model_is_named_and_not_retried(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(
        error(f"The model `{MODEL}` does not exist.", kind="NotFoundError"), status=404
    )

    with pytest.raises(BackendError) as info:
        backend(httpserver, retries=3).complete(REQUEST)

    assert f"model {MODEL!r} is not available on {base_url(httpserver)}" in str(info.value)
    assert len(httpserver.log) == 1


def test_429_waits_for_retry_after_then_succeeds(httpserver: HTTPServer) -> None:
    httpserver.expect_ordered_request(PATH).respond_with_json(
        error("slow down", kind="rate_limit"), status=429, headers={"Retry-After": "0.3"}
    )
    httpserver.expect_ordered_request(PATH).respond_with_json(completion('{"answer": []}'))

    reply = backend(httpserver).complete(REQUEST)

    assert reply.text == '{"answer": []}'
    assert len(httpserver.log) == 2
    assert reply.latency_s >= 0.3  # waited what the server asked, not the 0.01 s backoff


def test_429_is_retried_a_bounded_number_of_times(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(
        error("slow down"), status=429, headers={"Retry-After": "0"}
    )

    with pytest.raises(BackendError, match=r"HTTP 429\) after 3 attempts"):
        backend(httpserver, retries=2).complete(REQUEST)
    assert len(httpserver.log) == 3


def test_429_asking_for_too_long_a_wait_fails_at_once(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(
        error("slow down"), status=429, headers={"Retry-After": "3600"}
    )

    start = time.perf_counter()
    with pytest.raises(BackendError, match=r"wait 3600 s .*longer than the 30 s allowed"):
        backend(httpserver).complete(REQUEST)
    assert time.perf_counter() - start < 5.0
    assert len(httpserver.log) == 1


def test_500_is_retried_then_fails(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(
        error("engine crashed", kind="server_error"), status=500
    )

    with pytest.raises(BackendError, match=r"HTTP 500 .* after 3 attempts: .*engine crashed"):
        backend(httpserver, retries=2).complete(REQUEST)
    assert len(httpserver.log) == 3


def test_503_then_success_is_retried_with_backoff(httpserver: HTTPServer) -> None:
    httpserver.expect_ordered_request(PATH).respond_with_json(error("busy"), status=503)
    httpserver.expect_ordered_request(PATH).respond_with_json(completion('{"answer": []}'))

    reply = OpenAIBackend(MODEL, base_url=base_url(httpserver), backoff_s=0.1).complete(REQUEST)

    assert reply.text == '{"answer": []}'
    assert len(httpserver.log) == 2
    assert reply.latency_s >= 0.1


def test_slower_than_timeout_says_so_without_retrying(httpserver: HTTPServer) -> None:
    def slow(_request: WRequest) -> WResponse:
        time.sleep(0.6)
        return WResponse(json.dumps(completion("{}")), content_type="application/json")

    httpserver.expect_request(PATH).respond_with_handler(slow)

    start = time.perf_counter()
    with pytest.raises(BackendError, match=r"did not answer within 0\.3 s"):
        backend(httpserver, timeout_s=0.3).complete(REQUEST)
    assert time.perf_counter() - start < 0.6  # no retry: it would only wait again
    # The server logs a request once its slow handler is done; wait, so none spills into another test.
    deadline = time.monotonic() + 5.0
    while not httpserver.log and time.monotonic() < deadline:
        time.sleep(0.05)


@pytest.mark.parametrize(
    ("body", "content_type"),
    [('{"status": "ok"}', "application/json"), ("<html>proxy</html>", "text/html")],
)
def test_non_completion_body_is_a_backend_error(httpserver: HTTPServer, body: str, content_type: str) -> None:
    httpserver.expect_request(PATH).respond_with_data(body, content_type=content_type)

    with pytest.raises(BackendError, match="not a chat completion"):
        backend(httpserver).complete(REQUEST)


def closed_port() -> int:
    """A local port nothing listens on (bound, then released)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def test_connection_refused_fails_at_once_and_is_remembered() -> None:
    port = closed_port()
    host = f"http://127.0.0.1:{port}/v1"
    unreachable = OpenAIBackend(MODEL, base_url=host, retries=3, backoff_s=2.0, recheck_s=0.5)

    start = time.perf_counter()
    with pytest.raises(ModelUnreachable) as first:
        unreachable.complete(REQUEST)
    assert time.perf_counter() - start < 2.0
    assert first.value.host == host
    assert str(first.value).startswith(f"no server at {host}: nothing answers there (")
    assert "OPENAI_BASE_URL or --llm-host" in str(first.value)

    server = HTTPServer(host="127.0.0.1", port=port)
    server.expect_request(PATH).respond_with_json(completion('{"answer": ["kitchen"]}'))
    server.start()
    try:
        with pytest.raises(ModelUnreachable) as second:
            unreachable.complete(REQUEST)  # within recheck_s: not connected again
        assert str(second.value) == str(first.value)
        assert len(server.log) == 0
        time.sleep(0.5)
        assert unreachable.complete(REQUEST).text == '{"answer": ["kitchen"]}'
    finally:
        server.stop()


def test_unknown_host_fails_at_once_naming_it() -> None:
    host = "http://llm.godhs-bt.invalid:8000/v1"

    start = time.perf_counter()
    with pytest.raises(ModelUnreachable) as info:
        OpenAIBackend(MODEL, base_url=host, retries=3, backoff_s=2.0).complete(REQUEST)

    assert time.perf_counter() - start < 2.0
    assert str(info.value).startswith(f"no server at {host}: the host name is unknown (")


def test_the_pipeline_answers_through_it(httpserver: HTTPServer) -> None:
    httpserver.expect_request(PATH).respond_with_json(completion('{"answer": ["bedroom", "kitchn"]}'))

    answer = ask(REQUEST.query, backend(httpserver))

    assert answer.answer == ["bedroom", "kitchen"] and answer.corrected
    assert (answer.attempts[0].prompt_tokens, answer.attempts[0].completion_tokens) == (31, 9)


def test_spec_form_and_make_backend(httpserver: HTTPServer) -> None:
    assert parse_llm_spec("openai:llama3.1:8b") == ("openai", "llama3.1:8b")
    made = make_backend(f"openai:{MODEL}", host=base_url(httpserver), timeout_s=5.0)
    assert isinstance(made, OpenAIBackend)
    assert (made.model, made.host, made.timeout_s) == (MODEL, base_url(httpserver), 5.0)
