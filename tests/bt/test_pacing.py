"""Paced ticks and the world's time while a language model answers (runner + query behaviours)."""

from __future__ import annotations

import threading
import time

import pytest

from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import GodhsError
from godhs_bt.reasoning.query import Reply, Request
from godhs_bt.session import Session
from godhs_bt.testing import FakeWorld

QUERY_TREE = """
trees:
  main:
    root:
      SortCarriers: {target: orange, candidates: [sink, fridge, table]}
"""


class SlowModel:
    """Answers after ``delay_s`` of wall time, as a model thinking would."""

    name = "slow"
    model = "m"

    def __init__(self, delay_s: float) -> None:
        self.delay_s = delay_s

    def complete(self, request: Request) -> Reply:
        time.sleep(self.delay_s)
        return Reply(text='{"answer": ["fridge", "table", "sink"]}', model=self.model)


def run(
    llm_time: str = "wall", world: FakeWorld | None = None, rate_hz: float | None = None, delay_s: float = 0.3
):
    spec = loads_spec(QUERY_TREE)
    with Session(spec, world=world, llm=SlowModel(delay_s), llm_time=llm_time, rate_hz=rate_hz) as session:
        return session.run(max_ticks=100_000, max_wall_s=30)


def test_without_a_world_ticks_are_paced_to_the_rate() -> None:
    result = run(rate_hz=20, delay_s=0.15)
    assert result.outcome.value == "succeeded"
    # 0.15 s at 20 Hz is about 3 ticks; unpaced it would be thousands.
    assert result.ticks <= 8


def test_wall_llm_time_advances_the_world_with_the_wall_clock() -> None:
    result = run("wall", FakeWorld(tick_period_s=0.1))
    assert result.llm_wall_s >= 0.25
    # In step with the wall clock: about as much sim time as wall time went by waiting.
    assert 0.5 * result.llm_wall_s <= result.llm_sim_s <= 1.5 * result.llm_wall_s + 0.2
    assert result.sim_time_s == pytest.approx(result.llm_sim_s, abs=0.2)


@pytest.mark.parametrize("llm_time", ["wall", "paused"])
def test_an_answer_within_a_tick_ends_the_wait_at_once(llm_time: str) -> None:
    # Ticks of 5 s: an answer in 10 ms must not hold the run for the rest of the period.
    result = run(llm_time, FakeWorld(tick_period_s=5.0), delay_s=0.01)
    assert result.outcome.value == "succeeded"
    assert result.wall_time_s < 2.5


def test_paused_llm_time_freezes_the_world() -> None:
    result = run("paused", FakeWorld(tick_period_s=0.1))
    assert result.outcome.value == "succeeded"
    assert result.sim_time_s == 0.0 and result.llm_sim_s == 0.0
    assert result.llm_wall_s >= 0.25


def test_free_llm_time_lets_the_world_run_at_simulation_speed() -> None:
    result = run("free", FakeWorld(tick_period_s=0.1))
    # Unpaced, many ticks of 0.1 s go by while the model answers in 0.3 s of wall time.
    assert result.sim_time_s > 2.0


def test_the_llm_event_comes_before_the_write_of_its_answer_and_the_end_says_the_times() -> None:
    spec = loads_spec(QUERY_TREE)
    events: list[dict] = []
    with Session(spec, world=FakeWorld(), llm=SlowModel(0.05)) as session:
        session.events.listen(events.append)
        session.run(max_ticks=1000)
    kinds = [e["event"] for e in events]
    assert kinds.index("llm") < kinds.index("write")
    llm = events[kinds.index("llm")]
    assert llm["wall_s"] >= 0.05 and llm["answer"] == ["fridge", "table", "sink"]
    start, end = events[kinds.index("episode_start")], events[-1]
    assert start["llm_time"] == "wall" and end["event"] == "episode_end" and end["llm_wall_s"] > 0


def test_an_interrupt_ends_the_run_cleanly_with_outcome_interrupted() -> None:
    spec = loads_spec("trees: {main: {root: {TickCounter: {duration: 1000000}}}}")
    with Session(spec, rate_hz=100) as session:
        threading.Timer(0.2, session.episode.interrupt, args=("interrupted by SIGINT",)).start()
        result = session.run(max_ticks=10_000_000)
    assert result.outcome.value == "interrupted" and result.reason == "interrupted by SIGINT"
    assert result.outcome.exit_code == 130
    assert session.root.status.name == "INVALID"  # stopped, so its behaviours cleaned up


@pytest.mark.parametrize(
    ("rate", "llm_time"), [(0, "wall"), (-1, "wall"), (float("inf"), "wall"), (10, "slow")]
)
def test_bad_rates_and_llm_times_are_refused(rate: float, llm_time: str) -> None:
    with pytest.raises(GodhsError, match=r"tick rate|llm_time"):
        Session(loads_spec("trees: {main: {root: Success}}"), rate_hz=rate, llm_time=llm_time)


def test_the_first_tick_is_not_delayed_by_the_rate() -> None:
    # At 1 tick per second, a tree that succeeds at its first tick ends long before a period.
    with Session(loads_spec("trees: {main: {root: Success}}"), rate_hz=1) as session:
        result = session.run(max_ticks=10)
    assert result.ticks == 1 and result.wall_time_s < 0.5


def test_the_wait_is_counted_as_the_models() -> None:
    result = run("wall", FakeWorld(tick_period_s=0.1))
    assert result.model_wall_s == pytest.approx(result.llm_wall_s) and result.planning_wall_s == 0.0
    assert 0.0 <= result.world_wall_s < result.wall_time_s
