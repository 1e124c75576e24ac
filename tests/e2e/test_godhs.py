"""`godhs-bt run godhs`, the whole search: the paper's feasibility example in its flat.

From the corridor of an unknown home the robot explores, types the rooms, and searches in the
order the offline prior gives, until the orange is in view. The known answer is the scene's: the
orange inside the fridge. The run is checked as a user sees it: the exit code, the summary line
and the JSON summary beside the episode log. A scene's own item type on its own carrier model is
searched for the same way.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from godhs_bt.cli import main

from ..conftest import REPO
from .homes import WORKSHOP

README = (REPO / "README.md").read_text(encoding="utf-8")


def test_godhs_finds_the_orange_in_the_flat_s_fridge_searching_the_kitchen_first(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "orange.jsonl"
    code = main(["run", "godhs", "--scene", "flat", "--target", "orange", "--log", str(log)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "search: found orange (orange on the inside of fridge)" in out
    summary = json.loads(log.with_suffix(".summary.json").read_text())
    assert log.with_suffix(".png").read_bytes().startswith(b"\x89PNG")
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
    # The robot drove through the flat and on to the fridge, and moved its arm to look inside.
    assert summary["base_path_m"] > summary["search_base_path_m"] > 1.0
    assert summary["ee_path_m"] >= summary["search_ee_path_m"] > 0.1
    # The README's tour shows this line: the same but for its figures.
    line = next(line for line in out.splitlines() if line.startswith("search: "))
    shown = next(line for line in README.splitlines() if line.startswith("search: "))
    assert re.sub(r"\d+(\.\d+)?", "N", line) == re.sub(r"\d+(\.\d+)?", "N", shown)


def test_godhs_finds_a_scene_s_own_stapler_on_its_own_workbench(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scene, log = tmp_path / "workshop.yaml", tmp_path / "stapler.jsonl"
    scene.write_text(WORKSHOP, encoding="utf-8")
    args = ["run", "godhs", "--scene", str(scene), "--target", "stapler", "--fidelity", "kinematic"]
    code = main([*args, "--log", str(log)])
    out = capsys.readouterr().out
    assert code == 0, out
    summary = json.loads(log.with_suffix(".summary.json").read_text())
    assert log.with_suffix(".png").read_bytes().startswith(b"\x89PNG")
    assert "search: found stapler" in out
    assert summary["found_item"] == {"type": "stapler", "carrier": "bench", "feature": "top"}
