"""The behaviour test harness itself."""

from __future__ import annotations

import pytest

from godhs_bt import Behaviour, Key, Registry, Status
from godhs_bt.reasoning.query import Backend, BackendError, Query, Reply, Request
from godhs_bt.testing import FakeWorld, Harness, Place, ScriptedLLM


def test_harness_records_statuses_writes_and_feedback() -> None:
    world = FakeWorld({"a": Place("a", (0, 0)), "b": Place("b", (0.25, 0))}, tick_period_s=0.1)
    result = Harness.behaviour("GoToPlace", {"place": "b"}, world=world).run()
    assert result.statuses == ["running", "running", "running", "success"]
    assert result.feedback[0] == "0.2 m to b" and result.feedback[-1] == "at b"
    assert result.writes == [("/robot_place", "b")]
    assert result.writes_per_tick == [[], [], [], [("/robot_place", "b")]]
    assert result.final == "success"
    assert world.advances == 3  # between ticks only


def test_harness_ticks_a_fixed_number_and_sees_py_trees_writes() -> None:
    harness = Harness.from_yaml(
        """
        blackboard: {n: 1}
        trees:
          main:
            root:
              status_to_blackboard:
                key: "{st}"
                child: {TickCounter: {duration: 1}}
        """
    )
    result = harness.tick(3)
    # A finished node starts again on the next tick, as py_trees does.
    assert result.statuses == ["running", "success", "running"]
    assert ("/st", harness.get("st")) in result.writes
    assert harness.get("n") == 1


def test_blackboard_argument_overrides_the_spec() -> None:
    harness = Harness.behaviour(
        "CheckBlackboard", {"key": "{x}", "op": "gt", "value": 2}, blackboard={"x": 3}
    )
    assert harness.run().statuses == ["success"]
    harness = Harness.behaviour(
        "CheckBlackboard", {"key": "{x}", "op": "gt", "value": 2}, blackboard={"/x": 1}
    )
    assert harness.run().statuses == ["failure"]


def _request(target: str) -> Request:
    query = Query("sort_rooms", ("kitchen", "bathroom"), target=target)
    return Request(query, ({"role": "user", "content": f"find {target}"},), {"type": "object"})


def test_scripted_llm_replies_in_order_and_records_requests() -> None:
    llm = ScriptedLLM(["first", "second"], model="m1")
    assert llm.name == "scripted" and llm.model == "m1"
    first, second = _request("cup"), _request("pen")
    assert llm.complete(first) == Reply(text="first", model="m1")
    assert llm.complete(second).text == "second"
    assert llm.requests == [first, second]
    with pytest.raises(AssertionError, match="ran out of replies"):
        llm.complete(_request("key"))


def test_scripted_llm_raises_scripted_exceptions_and_is_a_backend() -> None:
    llm: Backend = ScriptedLLM([BackendError("server down"), "ok"])
    with pytest.raises(BackendError, match="server down"):
        llm.complete(_request("cup"))
    assert llm.complete(_request("cup")).text == "ok"


class AskOnce(Behaviour):
    """Asks the llm service once and writes the reply."""

    type_id = "AskOnce"
    keys = (Key("answer", "write", "the reply", default="{answer}"),)

    def update(self) -> Status:
        reply = self.services.llm.complete(_request(f"plan with {self.services.extra['planner']}"))
        self.write("answer", reply.text)
        return Status.SUCCESS


def test_the_llm_and_services_reach_behaviours_through_setup() -> None:
    registry = Registry()
    registry.add(AskOnce)
    llm = ScriptedLLM(["kitchen first"])
    harness = Harness.behaviour("AskOnce", registry=registry, llm=llm, services={"planner": "heuristic"})
    result = harness.run()
    assert result.statuses == ["success"]
    assert result.writes == [("/answer", "kitchen first")]
    assert llm.requests[0].query.target == "plan with heuristic"
