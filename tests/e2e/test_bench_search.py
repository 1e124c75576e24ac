"""`godhs-bt bench search` end to end on a home of a user's own: two strategies, a target file
beside the scene, episodes in two workers, the results and the rerun that skips what finished."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from godhs_bt.cli import main

from .homes import WORKSHOP

TARGETS = """\
- {scene: homes/workshop.yaml, target: stapler}
- {scene: homes/workshop.yaml, target: pen, carrier: bench, feature: top, misplaced: true}
"""


def test_bench_search_runs_two_trees_in_two_workers_and_a_rerun_skips_what_finished(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "homes").mkdir()
    (tmp_path / "homes" / "workshop.yaml").write_text(WORKSHOP, encoding="utf-8")
    targets = tmp_path / "targets.yaml"
    targets.write_text(TARGETS, encoding="utf-8")
    out = tmp_path / "results"
    args = ["bench", "search", "--trees", "godhs,nearest", "--targets", str(targets), "--workers", "2"]
    assert main([*args, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "4 episodes (2 trees x 2 searches), 0 already" in printed
    results = json.loads((out / "search.json").read_text())
    assert {r["key"]["tree"] for r in results["episodes"]} == {"godhs", "nearest"}
    assert len(results["episodes"]) == 4
    for record in results["episodes"]:
        assert record["outcome"] != "crashed", record.get("traceback")
        assert record["found"], record
        # Each search's target could be seen, found once for both trees and kept in the store.
        assert record["feasible"] is True, record.get("feasibility_error")
        assert record["worker_peak_rss_mb"] > 0 and record["worker"]["pid"] > 0
        assert record["search_base_path_m"] > 0 and record["search_ee_path_m"] > 0
    # One home per placement, each explored once: the stapler's as the scene has it, the moved pen's.
    assert len(results["explorations"]) == 2
    godhs = results["aggregate"]["godhs"]
    assert godhs["episodes"] == 2 and godhs["success"] == 100.0 and godhs["episodes_misplaced"] == 1
    assert godhs["success_feasible"] == 100.0 and godhs["infeasible"] == 0
    assert len(list((out / "search_episodes" / "explored" / "feasibility").glob("*.json"))) == 2
    assert set(results["paper"]) >= {"Coverage (paper)", "Random (paper)"}
    markdown = (out / "search.md").read_text()
    assert "| Coverage (paper) | 58.57 | 61.71 | 60.56 | 60.51 |" in markdown and "godhs (prior)" in markdown
    assert (out / "search.png").read_bytes().startswith(b"\x89PNG")
    # The rerun runs nothing and reports the same episodes.
    assert main([*args, "--out", str(out)]) == 0
    assert "4 episodes (2 trees x 2 searches), 4 already" in capsys.readouterr().out
    again = json.loads((out / "search.json").read_text())
    assert again["episodes"] == results["episodes"]
