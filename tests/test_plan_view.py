"""``godhs-bt plan show``: a feature's plan drawn as PNG; bad input ends with a message and exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from godhs_bt.cli import main


def test_plan_show_writes_the_png_of_a_table_top(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "plan.png"
    argv = ["plan", "show", "--scene", "flat", "--carrier", "kitchen_table", "--feature", "top", "--png"]
    assert main([*argv, str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
    assert f"wrote {out}" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("carrier", "feature", "message"),
    [
        ("fridgee", "top", "the scene has no carrier 'fridgee'; valid choices: "),
        ("kitchen_table", "inside", "this carrier has no inside"),
        ("kitchen_table", "topp", "unknown feature 'topp'; valid choices: bottom, inside, sides, top"),
    ],
)
def test_plan_show_names_what_is_wrong_with_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], carrier: str, feature: str, message: str
) -> None:
    out = tmp_path / "plan.png"
    argv = ["plan", "show", "--scene", "flat", "--carrier", carrier, "--feature", feature, "--png", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not out.exists()
