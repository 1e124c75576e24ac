"""`godhs-bt run godhs`, the whole search: the paper's feasibility example in its flat.

From the corridor of an unknown home the robot explores, types the rooms, and searches in the
order the offline prior gives, until the orange is in view. The known answer is the scene's: the
orange inside the fridge. The run is checked as a user sees it: the exit code, the summary line
and the JSON summary beside the episode log.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from godhs_bt.cli import main


def test_godhs_finds_the_orange_in_the_flat_s_fridge_searching_the_kitchen_first(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "orange.jsonl"
    code = main(["run", "godhs", "--scene", "flat", "--target", "orange", "--log", str(log)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "search: found orange (orange on the inside of fridge)" in out
    summary = json.loads(log.with_suffix(".summary.json").read_text())
    assert summary["found"] and summary["found_item"] == {
        "type": "orange",
        "carrier": "fridge",
        "feature": "inside",
    }
    # The kitchen ranked first, in it the fridge, on it the inside: one of each searched.
    assert summary["rooms_searched"] == ["kitchen"]
    assert summary["carriers_searched"] == ["fridge"]
    assert summary["regions_searched"] == [["fridge", "inside"]]
    assert summary["OSR"] == pytest.approx(0.2 * 100 / 7 + 0.3 * 100 / 38 + 0.5 * 100 / 94, abs=0.01)
    assert summary["llm_calls"] >= 5 and summary["llm_fallbacks"] == 0
