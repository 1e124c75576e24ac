"""The Behaviour base class: parameters resolved per tick, keys, services and failures."""

from __future__ import annotations

import py_trees
import pytest

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Base
from godhs_bt.errors import DoorError, ParameterError, WorldError
from godhs_bt.events import Events, Recorder
from godhs_bt.params import Key, Param


class Echo(Behaviour):
    """Copies `value` to `out`."""

    type_id = "Echo"
    params = (Param("value", int, "a number"),)
    keys = (Key("out", "write", "the copy", default="{out}", log=True),)

    def update(self) -> Status:
        self.write("out", self.p.value)
        return Status.SUCCESS


class NeedsWorld(Behaviour):
    """Asks the world for its base."""

    type_id = "NeedsWorld"
    requires = (Base,)

    def update(self) -> Status:
        self.capability(Base).stop_base()
        return Status.SUCCESS


def test_literal_and_reference_parameters() -> None:
    assert Echo(value=3).p.value == 3
    node = Echo(value="{n}")
    py_trees.blackboard.Blackboard.set("/n", 7)
    node.tick_once()
    assert node.status == Status.SUCCESS
    assert py_trees.blackboard.Blackboard.get("/out") == 7
    py_trees.blackboard.Blackboard.set("/n", 8)
    node.tick_once()
    assert py_trees.blackboard.Blackboard.get("/out") == 8


def test_constructor_checks_like_a_spec() -> None:
    with pytest.raises(ParameterError, match="'value'"):
        Echo(value="seven")
    with pytest.raises(ParameterError, match="no parameter 'valu'"):
        Echo(valu=1)


def test_missing_or_mistyped_reference_fails_the_node_with_an_error_event() -> None:
    node = Echo(name="echo", value="{n}")
    events = Events()
    recorder = Recorder()
    events.listen(recorder)
    node.setup(events=events)
    node.tick_once()
    assert node.status == Status.FAILURE
    assert "{/n}" in node.feedback_message and "not on the blackboard" in node.feedback_message
    py_trees.blackboard.Blackboard.set("/n", "x")
    node.tick_once()
    assert node.status == Status.FAILURE and "integer" in node.feedback_message
    assert [e["node"] for e in recorder.of_kind("error")] == ["echo", "echo"]


def test_logged_writes_are_events() -> None:
    node = Echo(value=1)
    events = Events()
    recorder = Recorder()
    events.listen(recorder)
    node.setup(events=events)
    node.tick_once()
    assert recorder.of_kind("write") == [
        {"event": "write", "tick": 0, "sim_time_s": 0.0, "node": "Echo", "key": "/out", "value": 1}
    ]


def test_world_errors_fail_the_node_with_the_missing_capability() -> None:
    node = NeedsWorld()
    node.tick_once()
    assert node.status == Status.FAILURE and "needs a world" in node.feedback_message

    class Flat:
        pass

    node.setup(world=Flat())
    node.tick_once()
    assert node.status == Status.FAILURE
    assert node.feedback_message == "NeedsWorld (NeedsWorld) needs a world with Base; Flat has none"


def test_capability_raises_world_error() -> None:
    with pytest.raises(WorldError):
        NeedsWorld().capability(Base)


class Doubles(Behaviour):
    """Doubles the number a Count node left on the blackboard."""

    type_id = "Doubles"
    keys = (
        Key("count", "read", "the number counted (int)", default="{count}", written_by="Count"),
        Key("out", "write", "twice the count", default="{out}"),
    )

    def update(self) -> Status:
        self.write("out", 2 * self.read("count"))
        return Status.SUCCESS


def test_a_required_key_fails_the_node_before_it_starts_with_one_made_message() -> None:
    started = []
    node = Doubles(name="doubles", count="{/tally}")
    node.initialise = lambda: started.append(True)  # type: ignore[method-assign]
    events = Events()
    recorder = Recorder()
    events.listen(recorder)
    node.setup(events=events)
    node.tick_once()
    assert node.status == Status.FAILURE and not started
    assert node.feedback_message == "no number counted (int) at /tally (Count first)"
    assert [e["message"] for e in recorder.of_kind("error")] == [node.feedback_message]
    py_trees.blackboard.Blackboard.set("/tally", 4)
    node.tick_once()
    assert node.status == Status.SUCCESS and py_trees.blackboard.Blackboard.get("/out") == 8


def test_only_a_read_key_names_its_writer() -> None:
    with pytest.raises(ValueError, match="only a read key"):
        Key("out", "write", "a result", written_by="Count")


class OpensNothing(Behaviour):
    """Fails as a door look-up that finds no door does."""

    type_id = "OpensNothing"

    def update(self) -> Status:
        raise DoorError("the world opens no door at fridge_1 (1.00, 2.00)")


def test_an_error_s_event_carries_the_failure_cause_of_its_kind() -> None:
    events = Events()
    recorder = Recorder()
    events.listen(recorder)
    node, plain = OpensNothing(name="look"), Echo(name="echo", value="{no_such_key}")
    for behaviour in (node, plain):
        behaviour.setup(events=events)
        behaviour.tick_once()
    door, other = recorder.of_kind("error")
    assert (door["node"], door["cause"]) == ("look", "door_not_opened")
    # An error of no cause a search meets has none in its record.
    assert other["node"] == "echo" and "cause" not in other
