"""ResponseCache: keys, persistence, and two processes sharing one file."""

from __future__ import annotations

import multiprocessing
import sqlite3
from pathlib import Path
from typing import Any

from godhs_bt.reasoning.cache import ResponseCache, cache_key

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
