"""godhs-bt ask and eval-reasoner, with the offline prior."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from godhs_bt import cli

HOUSEKEEP = Path(__file__).resolve().parents[2] / "shared" / "data" / "housekeep" / "placements.json"


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_ask_sort_carriers_gives_a_sensible_order(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "ask", "sort_carriers", "--target", "orange", "--candidates", "fridge,oven,sink,table"
    )
    assert code == 0
    answer = out.strip().splitlines()[-1]
    assert answer.startswith("answer: ")
    order = answer.removeprefix("answer: ").split(", ")
    assert sorted(order) == ["fridge", "oven", "sink", "table"] and order[0] in ("fridge", "table")
    assert "--- reply 1" in out


def test_ask_json_and_prompt(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "ask", "reason_features", "--target", "orange", "--candidates", "top,bottom,sides,inside",
        "--objects", "fridge", "--json",
    )  # fmt: skip
    assert code == 0
    record = json.loads(out)
    assert record["answer"][0] == "inside" and record["fallback"] is False
    assert record["attempts"][0]["messages"]
    code, out, _ = run_cli(
        capsys, "ask", "sort_rooms", "--target", "orange", "--candidates", "bedroom,kitchen", "--show-prompt"
    )
    assert code == 0 and "--- prompt 1 (system)" in out and "orange" in out


def test_ask_errors_are_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "ask", "guess", "--candidates", "a,b")
    assert code == 2 and "sort_carriers" in err
    code, _, err = run_cli(capsys, "ask", "sort_rooms", "--candidates", "a,b")
    assert code == 2 and "--target" in err
    code, _, err = run_cli(
        capsys, "ask", "sort_rooms", "--target", "x", "--candidates", "a,b", "--llm", "gpt"
    )
    assert code == 2 and "ollama:MODEL" in err


@pytest.mark.skipif(not HOUSEKEEP.is_file(), reason="the Housekeep annotations are not beside the repo")
def test_eval_reasoner_reports_the_figures(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "eval-reasoner", "--annotations", str(HOUSEKEEP), "--limit", "40")
    assert code == 0
    results = json.loads(out)
    assert results["pairs"] == 40
    assert 0.0 <= results["top1"] <= results["mrr"] <= 1.0 and -1.0 <= results["kendall_tau"] <= 1.0
    code, out, _ = run_cli(capsys, "eval-reasoner", "--annotations", str(HOUSEKEEP), "--limit", "5", "--md")
    assert code == 0 and "| prior | 5 |" in out


def test_eval_reasoner_rejects_a_bad_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    bad = tmp_path / "a.json"
    bad.write_text('{"objects": []}')
    code, _, err = run_cli(capsys, "eval-reasoner", "--annotations", str(bad))
    assert code == 2 and "room_receptacles" in err
