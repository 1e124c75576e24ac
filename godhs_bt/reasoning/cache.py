"""A persistent cache of model replies, so that a rerun or a benchmark sweep asks each question once.

With temperature 0 and a fixed seed the same prompt gets the same answer, so
a reply can be reused; the key covers everything that shapes it (backend,
model, messages, schema, and the backend's reply options: temperature, seed,
output mode). The store is one sqlite file because benchmark
workers run as separate processes against the same cache: WAL mode lets
readers proceed while one writer commits, and the busy timeout makes a
writer wait for the lock instead of failing.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

# How long a writer waits for another process's transaction before sqlite reports "database is locked".
BUSY_TIMEOUT_S = 30.0


def cache_key(
    backend: str,
    model: str,
    messages: Sequence[Mapping[str, str]],
    schema: Mapping[str, Any],
    options: Mapping[str, Any] | None = None,
) -> str:
    """The sha256 of the canonical JSON of what determines a reply.

    Keys are sorted and separators fixed, so equal inputs give equal keys
    whatever the dict order or the process.

    Args:
        backend: the backend's name.
        model: the model's name.
        messages: the chat messages sent.
        schema: the answer's JSON schema.
        options: the backend's :func:`reply_options` (temperature, seed, output mode).
    """
    payload = {
        "backend": backend,
        "model": model,
        "messages": [dict(m) for m in messages],
        "schema": schema,
        "options": dict(options or {}),
    }
    canonical = json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


def reply_options(backend: object) -> Mapping[str, Any]:
    """The options under which ``backend`` answers that change a reply, for :func:`cache_key`.

    A model backend names them in a ``reply_options`` attribute (temperature,
    seed, the output mode it currently asks in); a backend without one, such as
    the deterministic prior, has none.
    """
    options = getattr(backend, "reply_options", None)
    return options if isinstance(options, Mapping) else {}


class ResponseCache:
    """Replies stored in an sqlite file, shared safely by concurrent processes.

    Args:
        path: the sqlite file; it and its parent directories are created if missing.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        # Autocommit mode (isolation_level=None) so that transactions are exactly the ones begun below;
        # one connection may serve several threads, serialised by the lock.
        self._conn = sqlite3.connect(
            self.path, timeout=BUSY_TIMEOUT_S, isolation_level=None, check_same_thread=False
        )
        self._lock = threading.Lock()
        self._set_up()

    def _set_up(self) -> None:
        """Switch to WAL and create the table, waiting out another process doing the same.

        Switching a new file to WAL takes an exclusive lock and a second
        connection meeting it gets "database is locked" at once, without
        sqlite's busy handler waiting; so the wait is done here, bounded by
        the same busy timeout.
        """
        deadline = time.monotonic() + BUSY_TIMEOUT_S
        while True:
            try:
                with self._lock:
                    self._conn.execute("PRAGMA journal_mode = WAL")
                    self._conn.execute(
                        "CREATE TABLE IF NOT EXISTS replies (key TEXT PRIMARY KEY, text TEXT NOT NULL)"
                    )
                return
            except sqlite3.OperationalError as exc:
                if "locked" not in str(exc) or time.monotonic() > deadline:
                    raise
                time.sleep(0.01)

    def get(self, key: str) -> str | None:
        """The stored reply for ``key``, or None if there is none."""
        with self._lock:
            row = self._conn.execute("SELECT text FROM replies WHERE key = ?", (key,)).fetchone()
        return None if row is None else str(row[0])

    def put(self, key: str, text: str) -> None:
        """Store (or replace) the reply for ``key``."""
        with self._lock:
            # BEGIN IMMEDIATE takes the write lock up front, so a busy database is waited for here
            # rather than failing at commit.
            self._conn.execute("BEGIN IMMEDIATE")
            try:
                self._conn.execute("INSERT OR REPLACE INTO replies (key, text) VALUES (?, ?)", (key, text))
            except BaseException:
                self._conn.execute("ROLLBACK")
                raise
            self._conn.execute("COMMIT")

    def close(self) -> None:
        """Close the database connection."""
        with self._lock:
            self._conn.close()

    def __enter__(self) -> ResponseCache:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
