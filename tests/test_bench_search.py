"""bench search's figures: the rates' means and intervals, success, and Table I beside the paper's."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from godhs_bt.bench.search import PAPER_TABLE_I, aggregate, chart, mean_interval, table_i, wilson_interval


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


def _record(osr: float, found: bool, outcome: str = "succeeded", misplaced: bool = False) -> dict:
    return {"outcome": outcome, "found": found, "R_r": osr, "R_c": osr, "R_i": osr, "OSR": osr,
            "key": {"misplaced": misplaced}, "wall_time_s": 10.0, "sim_time_s": 100.0}  # fmt: skip


def test_a_crash_is_a_failed_search_and_a_dead_worker_counts_nowhere() -> None:
    records = [
        _record(10.0, True),
        _record(30.0, True, misplaced=True),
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
    assert all(math.isnan(bound) for bound in aggregate([_record(10.0, True)])["OSR_ci95"])


def test_table_i_has_the_paper_s_rows_above_ours_and_the_chart_is_a_png(tmp_path: Path) -> None:
    aggregates = {"godhs": aggregate([_record(20.0, True), _record(24.0, True)]),
                  "coverage": aggregate([_record(60.0, True), _record(62.0, False)])}  # fmt: skip
    text = table_i(aggregates, "prior")
    lines = text.splitlines()
    assert [line.split(" | ")[0].lstrip("| ") for line in lines[2:]] == [
        *PAPER_TABLE_I,
        "godhs (prior)",
        "coverage",
    ]
    assert lines[4] == "| Coverage (paper) | 58.57 | 61.71 | 60.56 | 60.51 | – | 81 |"
    assert "22.00 [" in text and "| 50.0 | 2 |" in text
    picture = chart(aggregates, tmp_path / "search.png")
    assert picture.read_bytes().startswith(b"\x89PNG")


def test_bad_options_are_usage_errors_naming_the_option(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from godhs_bt.cli import main

    assert main(["bench", "search", "--stride", "0", "--out", str(tmp_path)]) == 2
    assert "--stride must be at least 1" in capsys.readouterr().err
    assert main(["bench", "search", "--workers", "0", "--out", str(tmp_path)]) == 2
    assert "--workers must be at least 1, got 0" in capsys.readouterr().err
    assert main(["bench", "search", "--scenes", "moon", "--out", str(tmp_path)]) == 2
    assert "--scenes moon: the target file has no search there" in capsys.readouterr().err
    # Another benchmark's option is refused with the benchmark that takes it.
    assert main(["bench", "ticks", "--workers", "2", "--out", str(tmp_path)]) == 2
    assert "bench ticks has no --workers (it is for bench search)" in capsys.readouterr().err
    assert not (tmp_path / "search_episodes").exists()
