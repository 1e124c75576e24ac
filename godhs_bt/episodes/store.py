"""The episode store: finished episodes on disk, one JSON line each, so that a rerun skips them.

A record is appended and flushed to ``episodes.jsonl`` the moment its episode finishes, by the one
process that schedules the episodes (workers hand their records back, they never write). A run
killed at any point loses only the episodes still running; a line cut short by the kill is
skipped when the store is read again (and said so in the log). When one episode ID was recorded
twice (two runs on one store), the last record counts.

Records of episodes whose worker died (``outcome: worker_died``) are not finished: a rerun runs
them again. A crash inside an episode (``crashed``) is finished: it is what the episode did.
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

_log = logging.getLogger(__name__)

# Outcomes of episodes that did not finish: a rerun runs them again.
UNFINISHED = ("worker_died",)
# What a record says of where, when and how long it ran, not of what the search did: the worker
# (host, process, executor, Ray node), the target file's line it was read from (a path of the
# checkout it ran from), the attempt, the start, the wall times and where they went
# (profile_s), the memory; and the ticks and sim time, because the world's time goes on while the
# robot waits for its planner and its language model (godhs_bt.bt.runner: llm_time), as long as
# they take on that machine.
RUN_FIELDS = (
    "worker",
    "source",
    "attempt",
    "started",
    "episode_wall_s",
    "feasibility_wall_s",
    "worker_peak_rss_mb",
    "wall_time_s",
    "llm_wall_s",
    "ticks",
    "skipped_ticks",
    "sim_time_s",
    "profile_s",
)


class EpisodeStore:
    """The finished episodes of a benchmark, in ``folder/episodes.jsonl``.

    Args:
        folder: the store's folder (made when missing).
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.path = self.folder / "episodes.jsonl"
        self._records: dict[str, dict[str, Any]] = {}
        # A file a kill cut short ends inside a line: the next record starts on a line of its own.
        self._cut = False
        self.folder.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            self._read()

    @property
    def explored_dir(self) -> Path:
        """Where the homes explored once are kept (see :mod:`godhs_bt.episodes.explored`)."""
        return self.folder / "explored"

    def _read(self) -> None:
        with self.path.open("rb") as raw:
            raw.seek(0, os.SEEK_END)
            if raw.tell() > 0:
                raw.seek(-1, os.SEEK_END)
                self._cut = raw.read(1) != b"\n"
        with self.path.open(encoding="utf-8") as source:
            for number, line in enumerate(source, 1):
                if not line.strip():
                    continue
                try:
                    record = json.loads(line)
                    ident = record["id"]
                except (json.JSONDecodeError, KeyError, TypeError):
                    _log.warning(
                        "%s:%d: not a whole episode record (a run killed while writing it?); skipped",
                        self.path,
                        number,
                    )
                    continue
                self._records[ident] = record

    def finished(self, ident: str) -> bool:
        """Whether episode ``ident`` finished in an earlier run (its record is kept)."""
        record = self._records.get(ident)
        return record is not None and record.get("outcome") not in UNFINISHED

    def add(self, record: Mapping[str, Any]) -> None:
        """Append ``record`` (it has an ``id``) and flush it to disk at once."""
        line = json.dumps(record, default=str)
        with self.path.open("a", encoding="utf-8") as out:
            out.write(("\n" if self._cut else "") + line + "\n")
            out.flush()
            os.fsync(out.fileno())
        self._cut = False
        self._records[str(record["id"])] = dict(record)

    def get(self, ident: str) -> dict[str, Any] | None:
        return self._records.get(ident)

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return iter(self._records.values())

    def __len__(self) -> int:
        return len(self._records)


# The end effector's path lengths [m] of two runs of one episode can differ by a centimetre (21 of
# 200 episodes of generated homes did, by 0.01 m, every other figure equal): the hand's path is
# sampled once per tick, and where its samples fall moves with the ticks the robot stood waiting.
EE_PATHS = ("ee_path_m", "search_ee_path_m")
EE_PATH_TOLERANCE_M = 0.02


def same_result(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    """Whether two records of one episode say the same of its search: :func:`result_of` equal, but
    for the end effector's path lengths, equal within :data:`EE_PATH_TOLERANCE_M`."""
    first, second = result_of(a), result_of(b)
    for name in EE_PATHS:
        x, y = first.pop(name, None), second.pop(name, None)
        if (x is None) != (y is None) or (x is not None and abs(float(x) - float(y)) > EE_PATH_TOLERANCE_M):
            return False
    return first == second


def result_of(record: Mapping[str, Any]) -> dict[str, Any]:
    """What an episode's record says of its search: the record without :data:`RUN_FIELDS`
    (its exploration's too). The same episode gives the same result on any executor."""
    result = {name: value for name, value in record.items() if name not in RUN_FIELDS}
    if isinstance(result.get("explore"), Mapping):
        result["explore"] = {k: v for k, v in result["explore"].items() if k not in RUN_FIELDS}
    return result


__all__ = ["EE_PATHS", "RUN_FIELDS", "UNFINISHED", "EpisodeStore", "result_of", "same_result"]
