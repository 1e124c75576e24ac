"""The figures of a set of episodes: the rates' means and Student's t intervals, success with
Wilson's interval, crashes as failed searches, dead workers counted nowhere."""

from __future__ import annotations

import math

import pytest

from godhs_bt.episodes.figures import aggregate, mean_interval, wilson_interval


def test_the_mean_interval_is_student_s_t() -> None:
    mean, low, high = mean_interval([10.0, 20.0, 30.0])
    # t(0.975, 2) = 4.303, sd = 10, n = 3.
    assert mean == 20.0 and high - mean == pytest.approx(4.3027 * 10 / math.sqrt(3), rel=1e-4)
    assert low == pytest.approx(2 * mean - high)
    assert math.isnan(mean_interval([5.0])[1]) and math.isnan(mean_interval([])[0])


def test_the_wilson_interval_stays_within_0_and_1_at_the_ends() -> None:
    low, high = wilson_interval(81, 81)
    assert 0.95 < low < 1.0 and high == pytest.approx(1.0)
    low, high = wilson_interval(0, 10)
    assert low == pytest.approx(0.0, abs=1e-12) and 0.2 < high < 0.35


def rates_record(osr: float, found: bool, outcome: str = "succeeded", misplaced: bool = False) -> dict:
    return {"outcome": outcome, "found": found, "R_r": osr, "R_c": osr, "R_i": osr, "OSR": osr,
            "key": {"misplaced": misplaced}, "wall_time_s": 10.0, "sim_time_s": 100.0}  # fmt: skip


def test_a_crash_is_a_failed_search_and_a_dead_worker_counts_nowhere() -> None:
    records = [
        rates_record(10.0, True),
        rates_record(30.0, True, misplaced=True),
        {"outcome": "crashed", "found": False, "key": {}},
        {"outcome": "worker_died", "found": False, "key": {}},
    ]
    figures = aggregate(records)
    assert figures["episodes"] == 3 and figures["unfinished"] == 1 and figures["crashed"] == 1
    assert figures["OSR"] == pytest.approx(40 / 3, abs=0.01)  # the crash searched nothing it recorded
    assert figures["success"] == pytest.approx(200 / 3, abs=0.01)
    assert figures["OSR_kept"] == 5.0 and figures["OSR_misplaced"] == 30.0
    low, high = figures["OSR_ci95"]
    assert low == 0.0 and high <= 100.0  # clipped to what a rate can be
    # One episode has no interval, not one from 0 to 100.
    assert all(math.isnan(bound) for bound in aggregate([rates_record(10.0, True)])["OSR_ci95"])


def test_success_is_given_over_all_and_over_the_feasible_searches_the_infeasible_apart() -> None:
    def record(found: bool, feasible: bool | None) -> dict:
        out = rates_record(20.0, found)
        if feasible is not None:
            out["feasible"] = feasible
        return out

    records = [
        record(True, True),
        record(True, True),
        record(False, True),
        record(False, False),
        record(False, False),
        record(True, None),  # not known: counted feasible
        record(False, None),
        {"outcome": "worker_died", "found": False, "feasible": False, "key": {}},
    ]
    figures = aggregate(records)
    assert figures["episodes"] == 7 and figures["success"] == pytest.approx(300 / 7, abs=0.01)
    assert figures["episodes_feasible"] == 5 and figures["infeasible"] == 2
    assert figures["success_feasible"] == 60.0 and figures["feasibility_unknown"] == 2
    low, high = figures["success_feasible_ci95"]
    assert 0.0 < low < 60.0 < high < 100.0
    assert figures["found_infeasible"] == 0
    # Found although judged infeasible: the sampling missed a pose; counted, not hidden.
    assert aggregate([record(True, False)])["found_infeasible"] == 1
    assert math.isnan(aggregate([record(False, False)])["success_feasible"])
