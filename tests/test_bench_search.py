"""bench search's Table I beside the paper's, its chart, and its options."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from godhs_bt.bench.search import PAPER_TABLE_I, chart, table_i
from godhs_bt.episodes.figures import aggregate
from tests.test_episodes_figures import rates_record


def test_table_i_has_the_paper_s_rows_above_ours_and_the_chart_is_a_png(tmp_path: Path) -> None:
    aggregates = {"godhs": aggregate([rates_record(20.0, True), rates_record(24.0, True)]),
                  "coverage": aggregate([rates_record(60.0, True), rates_record(62.0, False)])}  # fmt: skip
    text = table_i(aggregates, "prior")
    lines = text.splitlines()
    assert [line.split(" | ")[0].lstrip("| ") for line in lines[2:]] == [
        *PAPER_TABLE_I,
        "godhs (prior)",
        "coverage",
    ]
    assert lines[4] == "| Coverage (paper) | 58.57 | 61.71 | 60.56 | 60.51 | – | – | 81 | – |"
    # Success over all, over the feasible searches (records that do not say count feasible),
    # the episodes and the infeasible ones.
    assert "22.00 [" in text and "| 50.0 | 50.0 | 2 | 0 |" in text
    picture = chart(aggregates, tmp_path / "search.png")
    assert picture.read_bytes().startswith(b"\x89PNG")


def test_success_over_the_feasible_searches_has_its_row_and_a_target_found_infeasible_is_flagged() -> None:
    from godhs_bt.bench.search import rows

    found, missed, infeasible = rates_record(20.0, True), rates_record(30.0, False), rates_record(40.0, False)
    found["feasible"], missed["feasible"], infeasible["feasible"] = True, True, False
    aggregates = {"godhs": aggregate([found, missed, infeasible])}
    assert "| 33.3 | 50.0 | 3 | 1 |" in table_i(aggregates, "prior")
    results = {"aggregate": aggregates, "wall_time_s": 60.0, "episodes_run_now": 3, "episodes_total": 3,
               "workers": 1, "episode_wall_s_total": 60.0, "worker_peak_rss_mb_max": 900.0,
               "explore_wall_s_total": 10.0, "explorations": []}  # fmt: skip
    named = {row[0]: row for row in rows(results, None, False)}
    value, note = named["godhs success of feasible (%)"][1:3]
    assert value == 50.0 and note == "2 feasible, 1 infeasible"
    assert "godhs found although infeasible" not in named
    infeasible["found"] = True
    named = {row[0]: row for row in rows({**results, "aggregate": {"godhs": aggregate([found, infeasible])}},
                                         None, False)}  # fmt: skip
    assert named["godhs found although infeasible"][1] == 1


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


def test_a_run_with_declared_and_catalogue_names_reports_their_osr_side_by_side() -> None:
    from godhs_bt.bench.search import names_rows

    def record(target: str, osr: float) -> dict[str, Any]:
        return {"key": {"tree": "godhs", "target": target}, "outcome": "found", "found": True, "OSR": osr}

    results = {
        "trees": ["godhs"],
        "episodes": [record("novel", 30.0), record("orange", 20.0), record("apple", 22.0)],
    }
    rows = {row[0]: row for row in names_rows(results)}
    assert rows["godhs OSR, declared names (%)"][1] == 30.0
    assert rows["godhs OSR, catalogue names (%)"][1] == 21.0
    gap = rows["godhs OSR declared - catalogue names (points)"]
    assert gap[1] == 9.0 and "5" in str(gap[3])
    # A run of catalogue names only has no such rows.
    assert names_rows({"trees": ["godhs"], "episodes": [record("orange", 20.0)]}) == []
