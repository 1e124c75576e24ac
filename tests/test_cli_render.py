"""godhs-bt render: the tree as text, ASCII and DOT, with and without graphviz."""

from __future__ import annotations

from pathlib import Path

import pytest

from godhs_bt import cli

from .conftest import needs_graphviz


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@needs_graphviz
def test_render_text_ascii_and_dot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, out, _ = run_cli(capsys, "render", "demo")
    assert code == 0 and "ObjectSearch" in out and "Room[<room>]" in out
    code, out, _ = run_cli(capsys, "render", "demo", "--ascii")
    assert code == 0 and "{o} Rooms" in out and out.isascii()
    code, out, _ = run_cli(capsys, "render", "demo", "--dot", str(tmp_path / "demo.dot"))
    assert code == 0
    assert (tmp_path / "demo.dot").read_text().lstrip().startswith(("digraph", "strict digraph"))
    assert (tmp_path / "demo.png").exists() and (tmp_path / "demo.svg").exists()


def test_render_without_graphviz_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("shutil.which", lambda name: None)
    code, out, _ = run_cli(capsys, "render", "demo", "--dot", str(tmp_path / "t.dot"))
    assert code == 0 and "graphviz is not installed" in out and "apt-get install graphviz" in out
    assert (tmp_path / "t.dot").exists() and not (tmp_path / "t.png").exists()
