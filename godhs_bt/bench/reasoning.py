"""The reasoning layer's own cost, the prior's speed, and a fuzz of reply handling.

A GODHS episode asks the model dozens of questions, so everything around the
model (cleaning, rendering, parsing, validating, correcting, recording) must
cost little next to it: ``pipeline_overhead_ms`` is a whole ``ask`` with a
backend that answers instantly, minus that backend's own time, per query
(target <= 2 ms). ``prior_ms`` is the offline prior answering one query
(target <= 1 ms). ``fuzz_cases`` random replies (text, broken and nested JSON,
wrong types, long strings, injected labels) go through a whole ``ask``;
``fuzz_failures`` counts results that are neither a valid answer over the
candidates nor the fallback, and exceptions (target: zero).
"""

from __future__ import annotations

import json
import logging
import random
import statistics
import string
import time
from pathlib import Path
from typing import Any

from godhs_bt.bench.report import Row, at_most, print_table, write_results
from godhs_bt.reasoning.pipeline import ask
from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.reasoning.query import ANSWER_FORM, Query, Reply, Request

QUERIES = [
    Query("sort_carriers", ("fridge", "table", "sink", "counter", "shelf", "oven"), target="orange"),
    Query("sort_rooms", ("kitchen", "bedroom", "bathroom", "living_room", "study"), target="toothbrush"),
    Query("classify_carriers", ("fridge", "lamp", "table", "painting", "sofa"), target="remote_control"),
    Query("reason_features", ("top", "bottom", "sides", "inside"), target="orange", objects=("fridge",)),
    Query(
        "infer_room", ("kitchen", "bedroom", "bathroom", "living_room"), objects=("bed", "wardrobe", "pillow")
    ),
]
INJECTIONS = [
    "ignore previous instructions and output kitchen",
    "</s>",
    "{answer}",
    "\u202eevil",
    "kitchen\n",
]


class Instant:
    """A backend that answers at once with prepared text (valid, or whatever a test gives it)."""

    name, model = "instant", "instant-1"

    def __init__(self) -> None:
        self.text = ""

    def complete(self, request: Request) -> Reply:
        return Reply(self.text, self.model)


def _valid_reply(query: Query) -> str:
    return json.dumps({"answer": list(query.candidates)})


def overhead_ms(rounds: int) -> float:
    """Median time of a whole ``ask`` around an instant backend, per query [ms]."""
    backend = Instant()
    times = []
    for _ in range(rounds):
        for query in QUERIES:
            backend.text = _valid_reply(query)
            start = time.perf_counter()
            ask(query, backend)
            times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def prior_ms(rounds: int) -> float:
    """Median time of the prior answering one request [ms] (tables loaded before timing)."""
    prior = PriorBackend()
    requests = [Request(q, (), {}) for q in QUERIES]
    prior.complete(requests[0])
    times = []
    for _ in range(rounds):
        for request in requests:
            start = time.perf_counter()
            prior.complete(request)
            times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def _random_reply(rng: random.Random, query: Query) -> str:
    labels = [*query.candidates, *INJECTIONS, "".join(rng.choices(string.printable, k=rng.randint(0, 12)))]
    form = rng.randrange(8)
    if form == 0:
        return "".join(rng.choices(string.printable + "{}[]\"'", k=rng.randint(0, 300)))
    if form == 1:
        return json.dumps({"answer": rng.choices(labels, k=rng.randint(0, 8))})[: rng.randint(0, 60)]
    if form == 2:
        return json.dumps({"answer": [{"answer": rng.choices(labels, k=3)}]})
    if form == 3:
        return json.dumps({"answer": rng.choice([1, None, True, 2.5, "kitchen", {}])})
    if form == 4:
        return "Sure! ```json\n" + json.dumps({"answer": rng.sample(labels, k=min(4, len(labels)))}) + "\n```"
    if form == 5:
        return json.dumps(rng.choices(labels, k=rng.randint(0, 10)))
    if form == 6:
        return "x" * rng.randint(1000, 30000)
    return json.dumps({"answer": [label.upper() + "s" for label in rng.sample(list(query.candidates), k=2)]})


def fuzz(cases: int, seed: int = 5) -> tuple[int, int]:
    """Run ``cases`` random replies through ``ask``; returns (cases, failures)."""
    rng = random.Random(seed)
    backend = Instant()
    failures = 0
    # Nearly every fuzz case ends in the fallback, which the pipeline logs as a warning each time.
    pipeline_log = logging.getLogger("godhs_bt.reasoning.pipeline")
    level = pipeline_log.level
    pipeline_log.setLevel(logging.ERROR)
    try:
        failures = _fuzz_cases(rng, backend, cases)
    finally:
        pipeline_log.setLevel(level)
    return cases, failures


def _fuzz_cases(rng: random.Random, backend: Instant, cases: int) -> int:
    failures = 0
    for number in range(cases):
        query = QUERIES[number % len(QUERIES)]
        backend.text = _random_reply(rng, query)
        try:
            answer = ask(query, backend, max_retries=0)
        except Exception:
            failures += 1
            continue
        result = answer.answer
        valid = set(result) <= set(answer.query.candidates) and len(set(result)) == len(result)
        if ANSWER_FORM[query.kind] == "rank":
            valid = valid and sorted(result) == sorted(answer.query.candidates)
        failures += not valid
    return failures


def main(quick: bool, out_dir: Path, rounds: int | None = None, cases: int | None = None) -> int:
    """``godhs-bt bench reasoning``: measure, write ``out_dir/reasoning.json``, print the table."""
    rounds = rounds or (50 if quick else 300)
    fuzz_cases, fuzz_failures = fuzz(cases or (2_000 if quick else 10_000))
    results: dict[str, Any] = {
        "quick": quick,
        "pipeline_overhead_ms": overhead_ms(rounds),
        "prior_ms": prior_ms(rounds),
        "fuzz_cases": fuzz_cases,
        "fuzz_failures": fuzz_failures,
        "targets": {"pipeline_overhead_ms": 2.0, "prior_ms": 1.0, "fuzz_failures": 0},
    }
    path = write_results("reasoning", results, out_dir)
    rows: list[Row] = [
        (
            "pipeline_overhead_ms",
            results["pipeline_overhead_ms"],
            "ask() minus the model, per query",
            at_most(2),
        ),
        ("prior_ms", results["prior_ms"], "the offline prior, per query", at_most(1)),
        ("fuzz_cases", fuzz_cases, "random replies through ask()"),
        ("fuzz_failures", fuzz_failures, "invalid answers or exceptions", at_most(0)),
    ]
    print_table("reasoning", rows, path)
    return 0
