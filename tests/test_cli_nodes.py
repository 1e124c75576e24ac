"""godhs-bt nodes: the behaviour types with their parameters, keys and capabilities."""

from __future__ import annotations

import pytest

from godhs_bt import cli


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_nodes_lists_types_with_params_and_keys(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "nodes")
    assert code == 0
    assert "GoToPlace" in out and "param place: a string (required)" in out
    assert "key   arrived: write (default {robot_place}, logged)" in out
    assert "node kinds: sequence, selector, parallel" in out
    code, out, _ = run_cli(capsys, "nodes", "PromoteHinted")
    assert code == 0 and "stand-in for re-ranking" in out and "key   ranking: readwrite" in out
    code, _, err = run_cli(capsys, "nodes", "Nope")
    assert code == 2 and "GoToPlace" in err


def test_nodes_lists_the_capabilities_each_behaviour_requires(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["nodes"]) == 0
    out = capsys.readouterr().out
    blocks = {block.split()[0]: block for block in out.split("\n\n") if block.strip()}
    assert "requires Base" in blocks["MoveBase"]
    assert "requires Camera" in blocks["Capture"]
    assert "requires" not in blocks["SortCarriers"]
    assert "only in worlds of type fake" in blocks["GoToPlace"]
    assert "darko:" in out and "provides Clock, Base, Arm, Lidar, Camera, Articulation" in out
    assert cli.main(["nodes", "MoveArm"]) == 0
    assert "requires Arm" in capsys.readouterr().out
