"""The kinds of events: one class each, records as the episode log has always kept them."""

from __future__ import annotations

from godhs_bt.events import KINDS, Error, Events, Llm, Map, PathPoses, Recorder, Search, StatusChange


def emitted(event: object) -> dict[str, object]:
    events = Events()
    events.tick, events.sim_time_s = 7, 0.7
    recorder = Recorder()
    events.listen(recorder)
    events.emit(event)  # type: ignore[arg-type]
    (entry,) = recorder.events
    return entry


def test_a_record_is_the_kind_the_tick_the_time_and_the_fields() -> None:
    assert emitted(Error(node="n", message="broken")) == {
        "event": "error", "tick": 7, "sim_time_s": 0.7, "node": "n", "message": "broken",
    }  # fmt: skip
    assert emitted(Error(node=None, message="m", traceback="t"))["traceback"] == "t"


def test_fields_left_out_while_none_and_the_asker_s_context_before_the_answer() -> None:
    assert "ee" not in emitted(PathPoses(base=[[1, 0.0, 0.0, 0.0]]))
    assert list(emitted(Map(node="m", carriers=[]))) == ["event", "tick", "sim_time_s", "node", "carriers"]
    answer = Llm(node="q", query="infer_room", wall_s=0.1, answer=["kitchen"], fallback=False, corrected=False,
                 attempts=[], room="room_1")  # fmt: skip
    assert list(emitted(answer))[3:] == ["node", "query", "wall_s", "room", "answer", "fallback", "corrected",
                                         "attempts"]  # fmt: skip
    assert emitted(Search(node="s", what={"carrier": "fridge_1"}, xy=[1.0, 2.0]))["carrier"] == "fridge_1"


def test_the_runner_s_status_records_are_those_of_the_status_change_kind() -> None:
    events = Events()
    events.tick, events.sim_time_s = 7, 0.7
    recorder = Recorder()
    events.listen(recorder)
    events.emit_status("root/a", "invalid", "running", "waiting")
    assert recorder.events == [
        emitted(StatusChange(node="root/a", old="invalid", new="running", feedback="waiting"))
    ]
    assert list(recorder.events[0]) == list(emitted(StatusChange(node="", old="", new="", feedback="")))


def test_every_kind_is_named_once() -> None:
    names = [kind.kind for kind in KINDS]
    assert len(names) == len(set(names)) and all(names)


def test_the_recorder_finds_a_kind_by_its_class_or_its_name() -> None:
    recorder = Recorder()
    events = Events()
    events.listen(recorder)
    events.emit(Error(node="n", message="m"))
    assert recorder.of_kind(Error) == recorder.of_kind("error") != []
