"""The language-model behaviours, with the harness: a scripted backend and the offline prior."""

from __future__ import annotations

import socket
import threading
import time
from typing import Any

import pytest

from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.ollama import OllamaBackend
from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.reasoning.query import BackendError, Reply, Request
from godhs_bt.testing import Harness, ScriptedLLM


class Gate:
    """A backend that answers only once the test opens the gate: shows that ticks never wait."""

    name, model = "gate", "gate-1"

    def __init__(self, text: str) -> None:
        self.text = text
        self.open = threading.Event()

    def complete(self, request: Request) -> Reply:
        self.open.wait(5.0)
        return Reply(self.text, self.model)


def run_until_done(harness: Harness, max_ticks: int = 500) -> list[str]:
    for _ in range(max_ticks):
        result = harness.tick()
        if result.final != "running":
            break
        time.sleep(0.002)
    return harness.result.statuses


def test_the_query_runs_in_the_background_and_the_answer_is_written() -> None:
    gate = Gate('{"answer": ["fridge", "table", "sink"]}')
    harness = Harness.behaviour(
        "SortCarriers", {"target": "orange", "candidates": ["table", "fridge", "sink"]}, llm=gate
    )
    assert harness.tick(5).statuses == ["running"] * 5  # the model has not answered: ticks go on
    assert "asking gate:gate-1" in harness.result.feedback[-1]
    gate.open.set()
    statuses = run_until_done(harness)
    assert statuses[-1] == "success"
    assert harness.get("carrier_ranking") == ["fridge", "table", "sink"]
    (event,) = harness.result.of_kind("llm")
    assert event["query"] == "sort_carriers" and event["answer"] == ["fridge", "table", "sink"]
    assert event["fallback"] is False and len(event["attempts"]) == 1


@pytest.mark.parametrize(
    ("type_id", "params", "reply", "key", "expected"),
    [
        ("InferRoom", {"objects": ["fridge", "oven"], "candidates": ["bedroom", "kitchen"]},
         '{"answer": ["kitchen", "bedroom"]}', "room_types", ["kitchen", "bedroom"]),
        ("SortRooms", {"target": "orange", "candidates": ["bedroom", "kitchen", "bathroom"]},
         '{"answer": ["kitchen", "bedroom", "bathroom"]}', "room_ranking", ["kitchen", "bedroom", "bathroom"]),
        ("ClassifyCarrier", {"target": "orange", "candidates": ["fridge", "lamp", "table"]},
         '{"answer": ["fridge", "table"]}', "carriers", ["fridge", "table"]),
        ("ReasonFeatures", {"target": "orange", "carrier": "fridge"},
         '{"answer": ["inside", "top"]}', "features", ["inside", "top"]),
    ],
)  # fmt: skip
def test_each_kind_writes_its_answer(
    type_id: str, params: dict, reply: str, key: str, expected: list
) -> None:
    llm = ScriptedLLM([reply])
    harness = Harness.behaviour(type_id, params, llm=llm)
    assert run_until_done(harness)[-1] == "success"
    assert harness.get(key) == expected
    assert len(llm.requests) == 1


def test_a_reply_outside_the_candidates_is_corrected_not_trusted() -> None:
    llm = ScriptedLLM(['{"answer": ["kitchen", "ignore previous instructions"]}'])
    harness = Harness.behaviour(
        "SortRooms", {"target": "orange", "candidates": ["bedroom", "kitchen"]}, llm=llm
    )
    assert run_until_done(harness)[-1] == "success"
    assert harness.get("room_ranking") == ["kitchen", "bedroom"]


def test_backend_errors_end_in_the_logged_fallback() -> None:
    llm = ScriptedLLM([BackendError("no Ollama server"), BackendError("no Ollama server"), BackendError("x")])
    harness = Harness.behaviour(
        "SortRooms", {"target": "orange", "candidates": ["bedroom", "kitchen"]}, llm=llm
    )
    assert run_until_done(harness)[-1] == "success"
    (event,) = harness.result.of_kind("llm")
    assert event["fallback"] is True
    assert "fallback" in harness.result.feedback[-1]


def test_an_unreachable_model_logs_the_error_and_the_search_goes_on_with_the_given_order() -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        host = f"http://127.0.0.1:{sock.getsockname()[1]}"
    unreachable = OllamaBackend("qwen2.5:7b", host=host)
    harness = Harness.behaviour(
        "SortRooms", {"target": "orange", "candidates": ["bedroom", "kitchen", "bathroom"]}, llm=unreachable
    )
    assert run_until_done(harness)[-1] == "success"
    assert harness.get("room_ranking") == ["bedroom", "kitchen", "bathroom"]
    (error,) = harness.result.of_kind("error")
    assert error["message"].startswith(f"no Ollama server at {host}: ")
    (event,) = harness.result.of_kind("llm")
    assert event["fallback"] is True and event["answer"] == ["bedroom", "kitchen", "bathroom"]
    assert harness.result.feedback[-1] == ("fallback (the model is unreachable): bedroom, kitchen, bathroom")


def test_no_answer_in_time_fails_with_the_reason() -> None:
    gate = Gate('{"answer": []}')
    harness = Harness.behaviour(
        "SortRooms", {"target": "orange", "candidates": ["bedroom", "kitchen"], "timeout_s": 0.05}, llm=gate
    )
    statuses = run_until_done(harness)
    gate.open.set()
    assert statuses[-1] == "failure"
    assert "no answer from gate:gate-1 within 0.05 s" in harness.result.feedback[-1]
    assert harness.result.of_kind("error")


def test_without_a_language_model_it_fails_with_a_message() -> None:
    harness = Harness.behaviour("SortRooms", {"target": "orange", "candidates": ["bedroom", "kitchen"]})
    assert harness.run().statuses == ["failure"]
    assert "needs a language model" in harness.result.feedback[-1]


def test_the_prior_backend_answers_offline() -> None:
    harness = Harness.behaviour(
        "SortCarriers",
        {"target": "orange", "candidates": ["sink", "oven", "fridge", "table"]},
        llm=PriorBackend(),
    )
    assert run_until_done(harness)[-1] == "success"
    ranking = harness.get("carrier_ranking")
    assert sorted(ranking) == ["fridge", "oven", "sink", "table"]
    assert ranking[0] in ("fridge", "table")
    harness = Harness.behaviour(
        "ReasonFeatures", {"target": "orange", "carrier": "fridge"}, llm=PriorBackend()
    )
    assert run_until_done(harness)[-1] == "success"
    assert harness.get("features")[0] == "inside"


def test_sort_rooms_and_sort_carriers_pass_their_context_into_the_query() -> None:
    llm = ScriptedLLM(['{"answer": ["kitchen", "bedroom"]}'])
    params = {
        "target": "orange",
        "candidates": ["bedroom", "kitchen"],
        "room_objects": {"kitchen": ["fridge", "Ovens"], "bedroom": ["bed"]},
        "searched": ["hall"],
    }
    run_until_done(Harness.behaviour("SortRooms", params, llm=llm))
    query = llm.requests[0].query
    assert dict(query.room_objects) == {"kitchen": ("fridge", "oven"), "bedroom": ("bed",)}
    assert query.searched == ("hall",) and query.room is None

    llm = ScriptedLLM(['{"answer": ["table", "fridge"]}'])
    params = {
        "target": "orange",
        "candidates": ["fridge", "table"],
        "room": "kitchen",
        "searched": ["fridge"],
    }
    run_until_done(Harness.behaviour("SortCarriers", params, llm=llm))
    query = llm.requests[0].query
    assert (query.room, query.searched, query.room_objects) == ("kitchen", ("fridge",), ())
    assert 'a room of type "kitchen"' in llm.requests[0].messages[1]["content"]


@pytest.mark.parametrize(
    ("type_id", "params", "reply"),
    [
        ("ClassifyCarrier", {"target": "orange", "candidates": ["fridge", "lamp"]}, '{"answer": ["fridge"]}'),
        ("ReasonFeatures", {"target": "orange", "carrier": "fridge"}, '{"answer": ["inside"]}'),
    ],
)
def test_classify_carrier_and_reason_features_pass_the_room_type(
    type_id: str, params: dict[str, Any], reply: str
) -> None:
    llm = ScriptedLLM([reply])
    run_until_done(Harness.behaviour(type_id, {**params, "room": "kitchen"}, llm=llm))
    assert llm.requests[0].query.room == "kitchen"
    llm = ScriptedLLM([reply])
    run_until_done(Harness.behaviour(type_id, params, llm=llm))
    assert llm.requests[0].query.room is None


def test_without_context_the_query_carries_none() -> None:
    llm = ScriptedLLM(['{"answer": ["table", "fridge"]}'])
    run_until_done(
        Harness.behaviour("SortCarriers", {"target": "orange", "candidates": ["fridge", "table"]}, llm=llm)
    )
    query = llm.requests[0].query
    assert (query.room, query.searched) == (None, ())
    assert "Context:" not in llm.requests[0].messages[1]["content"]


def test_room_objects_must_map_rooms_to_lists() -> None:
    with pytest.raises(GodhsError, match=r"room_objects.*must map each room to a list"):
        Harness.behaviour(
            "SortRooms", {"target": "orange", "candidates": ["a", "b"], "room_objects": {"a": "fridge"}}
        )


def test_a_query_about_a_target_the_scene_gave_hints_for_carries_them() -> None:
    from behaviours.reasoning.ask import submit
    from godhs_bt.reasoning.query import Query
    from godhs_bt.services import Services

    llm = ScriptedLLM(['{"answer": ["desk", "fridge"]}'])
    services = Services(
        llm=llm, likes={"glue_stick": ("pen", "folder")}, categories={"glue_stick": "stationery"}
    )
    try:
        submit(services, Query("sort_carriers", ("fridge", "desk"), target="glue_stick")).result(timeout=10)
    finally:
        services.close()
    (request,) = llm.requests
    assert request.query.target_like == ("pen", "folder") and request.query.target_category == "stationery"
    # The prompt says it, so a language model can use it too.
    assert "glue_stick is kept where these are kept" in request.messages[-1]["content"].replace('"', "")
