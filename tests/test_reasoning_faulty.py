"""FaultyBackend: injected faults are absorbed by the pipeline and recorded for the episode log."""

from __future__ import annotations

import collections
import json
from dataclasses import replace
from pathlib import Path

import pytest

from godhs_bt.bt.episode_log import read_log
from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.backends import make_backend, parse_llm_spec
from godhs_bt.reasoning.faulty import FAULTS, FaultyBackend, InjectedFault
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.reasoning.query import ANSWER_FORM, Query, Request
from godhs_bt.session import Session
from godhs_bt.testing import ScriptedLLM, fake_registry

QUERIES = (
    Query("infer_room", ("kitchen", "bedroom", "bathroom"), objects=("fridge", "oven")),
    Query("sort_rooms", ("living_room", "kitchen", "bathroom"), target="orange"),
    Query("classify_carriers", ("table", "fridge", "lamp", "sofa"), target="mug", room="kitchen"),
    Query("sort_carriers", ("table", "fridge", "sink"), target="orange", room="kitchen"),
    Query("reason_features", ("top", "bottom", "sides", "inside"), target="orange", objects=("fridge",)),
)
TARGETS = ("orange", "mug", "book", "phone", "towel", "remote", "apple", "pillow", "soap", "keys")


def many_queries() -> list[Query]:
    """Each of the five kinds asked for each of TARGETS: 50 different requests."""
    return [replace(q, target=t, objects=(*q.objects, t)) for t in TARGETS for q in QUERIES]


def test_at_rate_one_every_answer_is_the_logged_fallback_and_every_call_is_marked() -> None:
    faulty = FaultyBackend(PriorBackend(), 1.0, seed=11)
    hits: collections.Counter[str] = collections.Counter()

    for _ in range(2):  # asked again, the same requests meet the same faults
        for query in many_queries():
            answer = ask(query, faulty, max_retries=2)

            assert answer.fallback and answer.answer == list(answer.query.candidates)
            assert len(answer.attempts) == 3
            for attempt in answer.attempts:
                assert attempt.fault in FAULTS and not attempt.valid
                hits[str(attempt.fault)] += 1
                if attempt.fault in ("timeout", "server_error"):
                    assert attempt.reply is None
                    assert attempt.errors[0].startswith(f"backend error: injected fault {attempt.fault!r}")
                else:
                    assert attempt.reply is not None and attempt.errors

    assert set(hits) == set(FAULTS)  # 300 calls: every kind of fault came up
    assert min(hits.values()) > 20 and all(count % 2 == 0 for count in hits.values())


def test_at_a_partial_rate_answers_stay_valid_and_only_faulted_calls_are_marked() -> None:
    faulty = FaultyBackend(PriorBackend(), 0.5, seed=3)
    marked = clean = 0

    for query in many_queries():
        answer = ask(query, faulty, max_retries=2)

        candidates = set(answer.query.candidates)
        assert set(answer.answer) <= candidates and len(set(answer.answer)) == len(answer.answer)
        if ANSWER_FORM[query.kind] == "rank":
            assert sorted(answer.answer) == sorted(candidates)
        for attempt in answer.attempts:
            marked += attempt.fault is not None
            clean += attempt.fault is None
            assert attempt.valid == (attempt is answer.attempts[-1] and not answer.fallback)

    assert marked > 20 and clean > 20


def test_rate_zero_passes_every_call_through() -> None:
    inner = ScriptedLLM(['{"answer": ["kitchen", "bedroom"]}'] * 5, model="m")
    faulty = FaultyBackend(inner, 0.0)
    request = Request(QUERIES[0], ({"role": "user", "content": "?"},), {})

    replies = [faulty.complete(request) for _ in range(5)]

    assert len(inner.requests) == 5
    assert all(r.text == '{"answer": ["kitchen", "bedroom"]}' and r.fault is None for r in replies)


def draws(seed: int) -> list[str | None]:
    """Which fault each of the many queries' first request got, at rate 0.5."""
    faulty = FaultyBackend(PriorBackend(), 0.5, seed=seed)
    out: list[str | None] = []
    for query in many_queries():
        try:
            out.append(faulty.complete(Request(query, ({"role": "user", "content": str(query)},), {})).fault)
        except InjectedFault as exc:
            out.append(exc.fault)
    return out


def test_the_faults_are_drawn_from_the_seed_and_the_request_not_the_call_order() -> None:
    assert draws(5) == draws(5)
    assert draws(5) != draws(6)
    faulty = FaultyBackend(PriorBackend(), 0.5, seed=5)
    requests = [Request(q, ({"role": "user", "content": str(q)},), {}) for q in many_queries()]
    assert [faulty.draw(r) for r in reversed(requests)] == list(reversed(draws(5)))


def test_the_faulted_replies_are_malformed_hallucinated_and_empty() -> None:
    faulty = FaultyBackend(PriorBackend(), 1.0)
    request = Request(QUERIES[1], ({"role": "user", "content": "?"},), {})
    texts: dict[str, str] = {}
    for number in range(100):
        if len(texts) == 3:
            break
        try:
            reply = faulty.complete(replace(request, messages=({"role": "user", "content": str(number)},)))
        except InjectedFault:
            continue
        assert reply.fault is not None
        texts[reply.fault] = reply.text

    assert texts["empty"] == ""
    assert json.loads(texts["hallucinated"])["answer"][0] not in QUERIES[1].candidates
    with pytest.raises(ValueError):
        json.loads(texts["malformed"])


def test_a_faulted_reply_is_never_cached() -> None:
    store: dict[str, str] = {}

    class Cache:
        def get(self, key: str) -> str | None:
            return store.get(key)

        def put(self, key: str, text: str) -> None:
            store[key] = text

    for query in QUERIES:
        ask(query, FaultyBackend(PriorBackend(), 1.0), cache=Cache())
    assert store == {}


@pytest.mark.parametrize(
    ("spec", "rate", "inner"),
    [
        ("faulty:0.2:prior", 0.2, "prior"),
        ("faulty:1.0:ollama:qwen2.5:7b", 1.0, "ollama:qwen2.5:7b"),
        ("faulty:0:openai:Qwen/Qwen2.5-7B-Instruct", 0.0, "openai:Qwen/Qwen2.5-7B-Instruct"),
    ],
)
def test_spec_forms(spec: str, rate: float, inner: str) -> None:
    assert parse_llm_spec(spec) == ("faulty", spec.partition(":")[2])
    made = make_backend(spec, timeout_s=5.0, seed=9)
    assert isinstance(made, FaultyBackend)
    assert (made.rate, made.seed) == (rate, 9)
    assert f"{made.inner.name}:{made.inner.model}".startswith(inner)
    assert f"{made.name}:{made.model}" == f"faulty:{rate:g}:{inner if inner != 'prior' else 'prior:prior-v4'}"


@pytest.mark.parametrize(
    ("spec", "problem"),
    [
        ("faulty:1.5:prior", "the fault rate '1.5' is not a number from 0 to 1"),
        ("faulty:-0.1:prior", "the fault rate '-0.1' is not a number from 0 to 1"),
        ("faulty:often:prior", "the fault rate 'often' is not a number from 0 to 1"),
        ("faulty:nan:prior", "the fault rate 'nan' is not a number from 0 to 1"),
        ("faulty:0.2:gpt-17", "the backend behind the faults, 'gpt-17', is not a valid --llm value"),
        ("faulty:0.2", "the backend behind the faults, '', is not a valid --llm value"),
        ("faulty", "unknown language model 'faulty'"),
    ],
)
def test_bad_specs_name_the_problem_and_the_valid_forms(spec: str, problem: str) -> None:
    with pytest.raises(GodhsError) as info:
        parse_llm_spec(spec)
    assert problem in str(info.value)
    assert "valid choices: faulty:RATE:INNER" in str(info.value) and "openai:MODEL" in str(info.value)


def test_rate_outside_zero_to_one_is_refused_by_the_backend_too() -> None:
    with pytest.raises(GodhsError, match="not a probability"):
        FaultyBackend(PriorBackend(), 2.0)


def test_the_episode_log_says_which_fault_hit_which_call(tmp_path: Path) -> None:
    text = (
        "world: {type: fake, places: {hall: {xy: [0, 0]}}}\n"
        "trees:\n  main:\n    root:\n"
        "      SortRooms: {target: orange, candidates: [bedroom, kitchen, bathroom]}\n"
    )
    logged = []
    for run in range(2):
        log = tmp_path / f"episode{run}.jsonl"
        spec = loads_spec(text, label="s.yaml", registry=fake_registry())
        with Session(spec, llm="faulty:1.0:prior", cache=None, log=log, seed=7) as session:
            session.run(max_ticks=200, max_wall_s=10.0)
        records = read_log(log)
        assert records[0]["llm"] == "faulty:1:prior:prior-v4"
        (event,) = [r for r in records if r["event"] == "llm"]
        assert event["fallback"] is True
        logged.append([a["fault"] for a in event["attempts"]])

    assert all(fault in FAULTS for fault in logged[0])
    assert logged[0] == logged[1]  # the episode's seed draws the same faults
