"""The JSON-lines episode log: appended and flushed line by line, readable after a kill."""

from __future__ import annotations

import dataclasses
import enum
import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import py_trees
import pytest

from godhs_bt.bt.episode_log import EpisodeLog, read_log, to_jsonable
from godhs_bt.bt.runner import Episode, Outcome
from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import GodhsError


def _kill_after(script: str, ready: int, log: Path) -> list[str]:
    """Run `script` in a fresh Python, SIGKILL it once it has printed `ready` lines; its stdout lines."""
    proc = subprocess.Popen(
        [sys.executable, "-c", script, str(log)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    printed: list[str] = []
    try:
        assert proc.stdout is not None
        while len(printed) < ready:
            line = proc.stdout.readline()
            if not line:
                raise AssertionError(f"the script ended early: {proc.stderr.read() if proc.stderr else ''}")
            printed.append(line.strip())
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=30)
        for stream in (proc.stdout, proc.stderr):
            if stream is not None:
                stream.close()
    assert proc.returncode == -signal.SIGKILL
    return printed


def _complete_lines(path: Path) -> list[dict[str, object]]:
    text = path.read_text(encoding="utf-8")
    lines = text.split("\n")
    complete = lines[:-1]  # everything before the last newline
    return [json.loads(line) for line in complete]  # each one must be valid JSON


@pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL")
def test_lines_logged_before_a_kill_are_all_in_the_file(tmp_path: Path) -> None:
    # The script prints each number only after the log call for it has returned.
    script = textwrap.dedent(
        """
        import sys, time
        from godhs_bt.bt.episode_log import EpisodeLog
        log = EpisodeLog(sys.argv[1])
        i = 0
        while True:
            log({"event": "message", "tick": i, "message": "x" * (i % 50)})
            print(i, flush=True)
            i += 1
            time.sleep(0.001)
        """
    )
    path = tmp_path / "runs" / "killed.jsonl"
    printed = _kill_after(script, ready=20, log=path)

    events = _complete_lines(path)
    ticks = [e["tick"] for e in events]
    assert ticks == list(range(len(ticks)))  # in order, none lost in between
    assert len(ticks) >= len(printed)  # every line reported as logged is there
    assert all(e["event"] == "message" for e in events)
    assert read_log(path) == events


@pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL")
def test_a_killed_episode_keeps_its_log_up_to_the_last_tick(tmp_path: Path) -> None:
    # A real episode of a tree that never ends, logging a message every tick.
    script = textwrap.dedent(
        """
        import sys, time
        from godhs_bt.bt.episode_log import EpisodeLog
        from godhs_bt.bt.runner import Episode
        from godhs_bt.bt.spec import loads_spec
        spec = loads_spec(
            "trees: {main: {root: {repeat: {times: forever, child: {Log: {message: again}}}}}}"
        )
        episode = Episode(spec.build())
        episode.events.listen(EpisodeLog(sys.argv[1]))

        def tick_done(ep):
            print(ep.ticks, flush=True)
            time.sleep(0.001)

        episode.run(max_ticks=10**9, on_tick=tick_done)
        """
    )
    path = tmp_path / "episode.jsonl"
    printed = _kill_after(script, ready=10, log=path)

    events = _complete_lines(path)
    assert events[0]["event"] == "episode_start"
    assert all(e["event"] != "episode_end" for e in events)
    message_ticks = [e["tick"] for e in events if e["event"] == "message"]
    assert message_ticks[: len(printed)] == [int(t) for t in printed]
    assert message_ticks == list(range(1, len(message_ticks) + 1))


def test_an_episode_log_has_one_json_object_per_event_in_order(tmp_path: Path) -> None:
    spec = loads_spec(
        "trees: {main: {root: {sequence: {name: Seq, memory: true, children: "
        "[{Log: {message: hello}}, {SetBlackboard: {key: '{flag}', value: [1, 2]}}]}}}}"
    )
    episode = Episode(spec.build())
    log = EpisodeLog(tmp_path / "deep" / "folder" / "run.jsonl")  # the folder is created
    episode.events.listen(log)
    result = episode.run(max_ticks=10)
    log.close()

    assert result.outcome is Outcome.SUCCEEDED
    events = read_log(log.path)
    kinds = [e["event"] for e in events]
    assert kinds[0] == "episode_start"
    assert kinds[-1] == "episode_end"
    assert "message" in kinds and "write" in kinds and "status" in kinds
    for event in events:
        assert {"event", "tick", "sim_time_s", "wall_time_s"} <= set(event)
    (write,) = [e for e in events if e["event"] == "write"]
    assert (write["key"], write["value"]) == ("/flag", [1, 2])
    assert events[-1]["outcome"] == "succeeded"


def test_an_existing_log_is_refused_unless_appending_is_asked_for(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    first = EpisodeLog(path)
    first({"event": "message", "message": "one"})
    first.close()
    with pytest.raises(GodhsError, match="exists already"):
        EpisodeLog(path)
    assert [e["message"] for e in read_log(path)] == ["one"]  # untouched
    second = EpisodeLog(path, append=True)
    second({"event": "message", "message": "two"})
    second.close()
    assert [e["message"] for e in read_log(path)] == ["one", "two"]


def test_a_closed_log_writes_nothing_more(tmp_path: Path) -> None:
    log = EpisodeLog(tmp_path / "run.jsonl")
    log({"event": "message", "message": "kept"})
    log.close()
    log({"event": "message", "message": "dropped"})
    log.close()  # closing twice is fine
    assert [e["message"] for e in read_log(log.path)] == ["kept"]


def test_each_line_is_written_as_it_happens(tmp_path: Path) -> None:
    log = EpisodeLog(tmp_path / "run.jsonl")
    log({"event": "message", "message": "now"})
    # Read by another file object while the log is still open.
    assert [e["message"] for e in read_log(log.path)] == ["now"]
    log.close()


def test_text_is_written_as_utf8_not_escaped(tmp_path: Path) -> None:
    log = EpisodeLog(tmp_path / "run.jsonl")
    log({"event": "message", "message": "Küche → 厨房"})
    log.close()
    assert "Küche → 厨房" in log.path.read_text(encoding="utf-8")
    assert read_log(log.path)[0]["message"] == "Küche → 厨房"


# -- values JSON cannot hold ---------------------------------------------------------------------


class Colour(enum.Enum):
    RED = "Red"
    GREEN = 2


@dataclasses.dataclass
class Pose:
    x: float
    y: float
    tags: set[str]


class Thing:
    def __str__(self) -> str:
        return "a thing"


def test_to_jsonable_of_numpy_values() -> None:
    assert to_jsonable(np.array([[1, 2], [3, 4]])) == [[1, 2], [3, 4]]
    assert to_jsonable(np.int64(7)) == 7
    assert to_jsonable(np.bool_(True)) is True


def test_to_jsonable_of_sets_enums_and_dataclasses() -> None:
    assert to_jsonable({"b", "a", "c"}) == ["a", "b", "c"]
    assert to_jsonable(frozenset({3, 1})) == [1, 3]
    assert to_jsonable(Colour.RED) == "red"
    assert to_jsonable(Colour.GREEN) == 2
    assert to_jsonable(py_trees.common.Status.SUCCESS) == "success"
    assert to_jsonable(Pose(1.0, 2.0, {"b", "a"})) == {"x": 1.0, "y": 2.0, "tags": {"a", "b"}}
    assert to_jsonable(Path("a/b")) == str(Path("a/b"))


def test_values_json_cannot_hold_are_logged_in_a_readable_form(tmp_path: Path) -> None:
    log = EpisodeLog(tmp_path / "run.jsonl")
    log(
        {
            "event": "write",
            "array": np.array([0.5, 1.5]),
            "scalar": np.float32(0.25),
            "set": {"b", "a"},
            "status": py_trees.common.Status.RUNNING,
            "pose": Pose(1.0, 2.0, {"z"}),
            "outcome": Outcome.FOUND,
            "object": Thing(),
        }
    )
    log.close()
    (event,) = read_log(log.path)
    assert event["array"] == [0.5, 1.5]
    assert event["scalar"] == 0.25
    assert event["set"] == ["a", "b"]
    assert event["status"] == "running"
    assert event["pose"] == {"x": 1.0, "y": 2.0, "tags": ["z"]}
    assert event["outcome"] == "found"
    assert event["object"] == "a thing"


def test_mappings_with_keys_json_cannot_hold_are_logged_with_text_keys(tmp_path: Path) -> None:
    log = EpisodeLog(tmp_path / "run.jsonl")
    log(
        {
            "event": "write",
            "value": {(0, 1): "cell", py_trees.common.Status.SUCCESS: 1, 2: [np.int64(3)]},
        }
    )
    log.close()
    (event,) = read_log(log.path)
    assert event["value"] == {"[0, 1]": "cell", "success": 1, "2": [3]}


def test_a_value_that_contains_itself_does_not_break_the_log(tmp_path: Path) -> None:
    loop: list[object] = [1]
    loop.append(loop)
    log = EpisodeLog(tmp_path / "run.jsonl")
    log({"event": "write", "value": loop})
    log({"event": "message", "message": "after"})
    log.close()
    events = read_log(log.path)
    assert [e["event"] for e in events] == ["write", "message"]
    assert events[0]["value"][0] == 1


# -- reading -----------------------------------------------------------------------------------


def test_read_log_skips_a_truncated_last_line(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    lines = [json.dumps({"event": "status", "tick": t}) for t in (1, 2, 3)]
    path.write_text("\n".join(lines) + "\n" + lines[0][:9], encoding="utf-8")
    assert [e["tick"] for e in read_log(path)] == [1, 2, 3]


def test_read_log_of_an_empty_file(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    path.write_text("", encoding="utf-8")
    assert read_log(path) == []
