"""The episode store keeps every finished record on disk at once and survives a run cut short."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pytest

from godhs_bt.episodes.store import EpisodeStore


def test_records_are_on_disk_as_soon_as_added_and_read_back(tmp_path: Path) -> None:
    store = EpisodeStore(tmp_path / "store")
    store.add({"id": "a", "outcome": "succeeded", "found": True})
    lines = (tmp_path / "store" / "episodes.jsonl").read_text().splitlines()
    assert [json.loads(line)["id"] for line in lines] == ["a"]
    again = EpisodeStore(tmp_path / "store")
    assert again.finished("a") and not again.finished("b") and len(again) == 1


def test_a_died_episode_is_not_finished_and_the_last_record_of_an_id_counts(tmp_path: Path) -> None:
    store = EpisodeStore(tmp_path)
    store.add({"id": "a", "outcome": "worker_died"})
    store.add({"id": "b", "outcome": "crashed", "traceback": "..."})
    assert not store.finished("a") and store.finished("b")  # a crash is what the episode did
    store.add({"id": "a", "outcome": "succeeded"})
    assert EpisodeStore(tmp_path).finished("a")


def test_a_line_cut_short_by_a_kill_is_skipped_with_a_log_line(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    store = EpisodeStore(tmp_path)
    store.add({"id": "a", "outcome": "succeeded"})
    with (tmp_path / "episodes.jsonl").open("a") as out:
        out.write('{"id": "b", "outc')
    with caplog.at_level(logging.WARNING):
        again = EpisodeStore(tmp_path)
    assert again.finished("a") and not again.finished("b")
    assert "episodes.jsonl:2: not a whole episode record" in caplog.text
    # The next record is whole, on a line of its own.
    again.add({"id": "b", "outcome": "succeeded"})
    assert EpisodeStore(tmp_path).finished("b")


def test_two_records_of_one_episode_say_the_same_but_where_and_how_long_it_ran() -> None:
    from godhs_bt.episodes.store import result_of, same_result

    record = {"id": "e1", "OSR": 12.5, "found": True, "ee_path_m": 10.23, "search_ee_path_m": 4.0,
              "worker": {"executor": "local", "pid": 7}, "attempt": 1, "wall_time_s": 3.1, "ticks": 900,
              "sim_time_s": 90.0, "explore": {"outcome": "succeeded", "wall_time_s": 9.0}}  # fmt: skip
    record["source"] = "/home/a/godhs-bt/sim/targets.yaml:4"
    elsewhere = {**record, "worker": {"executor": "ray", "pid": 8, "ray_node": "n"}, "attempt": 2,
                 "source": "/srv/checkout/sim/targets.yaml:4",
                 "wall_time_s": 5.0, "ticks": 930, "sim_time_s": 93.0, "explore": {"outcome": "succeeded"}}  # fmt: skip
    assert result_of(record) == result_of(elsewhere) and same_result(record, elsewhere)
    assert same_result(record, {**elsewhere, "ee_path_m": 10.24})  # a centimetre of the hand's path
    assert result_of(record) != result_of({**elsewhere, "ee_path_m": 10.24})
    assert not same_result(record, {**elsewhere, "ee_path_m": 10.26})
    assert not same_result(record, {**elsewhere, "OSR": 12.6})
    assert not same_result(record, {**elsewhere, "search_ee_path_m": None})
