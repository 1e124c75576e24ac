"""ResponseCache: keys, persistence, and two processes sharing one file."""

from __future__ import annotations

import multiprocessing
import sqlite3
from pathlib import Path
from typing import Any

from godhs_bt.reasoning.cache import ResponseCache, cache_key, reply_options
from godhs_bt.reasoning.faulty import FaultyBackend
from godhs_bt.reasoning.ollama import OllamaBackend
from godhs_bt.reasoning.openai_backend import OpenAIBackend
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.reasoning.query import Query
from godhs_bt.testing import ScriptedLLM

MESSAGES = (
    {"role": "system", "content": "Answer in JSON."},
    {"role": "user", "content": "Where is the mug?"},
)
SCHEMA: dict[str, Any] = {"type": "object", "properties": {"answer": {"type": "array"}}}
WRITES = 150


def test_round_trip(tmp_path: Path) -> None:
    with ResponseCache(tmp_path / "cache.sqlite") as cache:
        key = cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA)
        assert cache.get(key) is None
        cache.put(key, '{"answer": ["kitchen"]}')
        assert cache.get(key) == '{"answer": ["kitchen"]}'
        cache.put(key, "")  # replaced, and an empty reply is a hit, not a miss
        assert cache.get(key) == ""


def test_key_is_canonical_and_covers_every_input() -> None:
    key = cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA)
    assert len(key) == 64 and set(key) <= set("0123456789abcdef")
    reordered = {"properties": {"answer": {"type": "array"}}, "type": "object"}
    assert cache_key("ollama", "qwen2.5:7b", list(MESSAGES), reordered) == key
    other_schema = {"type": "object", "properties": {"answer": {"type": "string"}}}
    assert cache_key("ollama", "qwen2.5:7b", MESSAGES, other_schema) != key
    assert cache_key("ollama", "llama3:8b", MESSAGES, SCHEMA) != key
    assert cache_key("prior", "qwen2.5:7b", MESSAGES, SCHEMA) != key
    assert cache_key("ollama", "qwen2.5:7b", MESSAGES[:1], SCHEMA) != key


def test_key_covers_the_reply_options() -> None:
    key = cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA, {"temperature": 0.0, "seed": 0})
    assert key == cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA, {"seed": 0, "temperature": 0.0})
    assert key != cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA, {"temperature": 0.7, "seed": 0})
    assert key != cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA, {"temperature": 0.0, "seed": 1})
    assert key != cache_key("ollama", "qwen2.5:7b", MESSAGES, SCHEMA)
    schema_mode = {"temperature": 0.0, "seed": 0, "response_format": "json_schema"}
    json_mode = {**schema_mode, "response_format": "json_object"}
    assert cache_key("openai", "m", MESSAGES, SCHEMA, schema_mode) != cache_key(
        "openai", "m", MESSAGES, SCHEMA, json_mode
    )


def test_reply_options_of_each_backend() -> None:
    assert reply_options(OllamaBackend("m", temperature=0.2, seed=5)) == {
        "temperature": 0.2,
        "seed": 5,
        "format": "json_schema",
    }
    openai = OpenAIBackend("m", base_url="http://127.0.0.1:1/v1", seed=5)
    assert reply_options(openai) == {"temperature": 0.0, "seed": 5, "response_format": "json_schema"}
    openai.response_format = "json_object"
    assert reply_options(openai)["response_format"] == "json_object"
    assert reply_options(FaultyBackend(openai, 0.5)) == reply_options(openai)
    # The prior is deterministic: nothing but the prompt shapes its answer.
    assert reply_options(PriorBackend()) == {}


class Tuned(ScriptedLLM):
    """A scripted model that answers under given reply options."""

    def __init__(self, replies: list[str], **options: Any) -> None:
        super().__init__(replies)
        self.reply_options = options


def test_two_option_sets_give_two_entries(tmp_path: Path) -> None:
    query = Query("sort_rooms", ("kitchen", "bedroom"), target="mug")
    answer = '{"answer": ["kitchen", "bedroom"]}'
    with ResponseCache(tmp_path / "cache.sqlite") as cache:
        ask(query, Tuned([answer], temperature=0.0, seed=0), cache=cache)
        ask(query, Tuned([answer], temperature=0.0, seed=1), cache=cache)
        # The first option set again: its reply comes from the cache, the model is not asked.
        again = Tuned([], temperature=0.0, seed=0)
        assert ask(query, again, cache=cache).attempts[0].cached and again.requests == []
    with sqlite3.connect(tmp_path / "cache.sqlite") as conn:
        assert conn.execute("SELECT COUNT(*) FROM replies").fetchone()[0] == 2


def test_persists_across_instances(tmp_path: Path) -> None:
    path = tmp_path / "nested" / "cache.sqlite"
    key = cache_key("ollama", "m", MESSAGES, SCHEMA)
    with ResponseCache(path) as cache:
        cache.put(key, "stored")
    with ResponseCache(path) as cache:
        assert cache.get(key) == "stored"
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def _writer(path: str, worker: int, start: Any, errors: Any) -> None:
    """Write WRITES own keys and one shared key, reading back each write and the other worker's keys."""
    start.wait(timeout=60)  # both workers pass together, so their writes overlap
    try:
        cache = ResponseCache(path)
        for i in range(WRITES):
            cache.put(f"w{worker}-{i}", f"text {worker} {i}")
            cache.put("shared", f"{worker}")
            if cache.get(f"w{worker}-{i}") != f"text {worker} {i}":
                errors.put(f"worker {worker} lost its write {i}")
            other = cache.get(f"w{1 - worker}-{i}")
            if other not in (None, f"text {1 - worker} {i}"):
                errors.put(f"worker {worker} read {other!r} for the other worker's {i}")
        cache.close()
    except Exception as exc:
        errors.put(f"worker {worker}: {exc!r}")


def test_two_processes_write_and_read_concurrently(tmp_path: Path) -> None:
    path = str(tmp_path / "cache.sqlite")
    ctx = multiprocessing.get_context("spawn")
    start, errors = ctx.Barrier(2), ctx.Queue()
    workers = [ctx.Process(target=_writer, args=(path, w, start, errors)) for w in (0, 1)]
    for process in workers:
        process.start()
    for process in workers:
        process.join(timeout=60)
        assert process.exitcode == 0

    reported = []
    while not errors.empty():
        reported.append(errors.get())
    assert reported == []
    with ResponseCache(path) as cache:
        for worker in (0, 1):
            for i in range(WRITES):
                assert cache.get(f"w{worker}-{i}") == f"text {worker} {i}"
        assert cache.get("shared") in ("0", "1")
