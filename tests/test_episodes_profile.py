"""Where a benchmark's time went: the stages of an episode's wall time, and what the runner waited for."""

from __future__ import annotations

from concurrent.futures import Future

import pytest

from godhs_bt.episodes.profile import profile
from godhs_bt.services import Services


def test_stages_sum_per_tree_in_worker_minutes_with_the_rest_as_other() -> None:
    records = [
        {
            "episode_wall_s": 120.0,
            "profile_s": {
                "exploring": 60.0,
                "ticks": 30.0,
                "world": 12.0,
                "planning": 12.0,
                "model": 6.0,
                "feasibility": 6.0,
            },
        },
        {"episode_wall_s": 60.0, "profile_s": {"ticks": 54.0, "world": 30.0, "feasibility": 3.0}},
        {"episode_wall_s": 30.0},  # a record written before records had a profile
    ]
    minutes = profile(records)
    assert minutes["episodes"] == pytest.approx(3.5)
    assert minutes["exploring"] == 1.0 and minutes["ticks"] == 1.4 and minutes["world"] == 0.7
    assert minutes["planning"] == 0.2 and minutes["model"] == 0.1 and minutes["feasibility"] == 0.15
    # 6 s of the first and 3 s of the second are in no stage; the world is part of the ticks.
    assert minutes["other"] == 0.15
    assert minutes["unprofiled"] == 1


def test_the_runner_tells_a_planners_wait_from_the_models() -> None:
    services = Services()
    planning, query = Future(), Future()
    assert services.waiting_for() is None
    services.pending_queries.add(planning)
    services.pending_planning.add(planning)
    assert services.waiting_for() == "planning"
    services.pending_queries.add(query)
    assert services.waiting_for() == "model"
    query.set_result(None)
    assert services.waiting_for() == "planning"
    planning.set_result(None)
    assert services.waiting_for() is None
