"""``godhs-bt scene``: generate, check and show, with their exit codes."""

from __future__ import annotations

from pathlib import Path

import pytest

from godhs_bt import cli
from godhs_bt.sim.scene import load_scene


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_generate_check_show(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    scene_file = tmp_path / "s.yaml"
    code, out, _ = run_cli(capsys, "scene", "generate", "--seed", "5", "--rooms", "4", "-o", str(scene_file))
    assert code == 0
    assert str(scene_file) in out and "4 rooms" in out
    assert len(load_scene(scene_file).rooms) == 4

    code, out, _ = run_cli(capsys, "scene", "check", str(scene_file))
    assert code == 0 and "ok, 4 rooms" in out and "carriers" in out and "items" in out

    png = tmp_path / "s.png"
    code, out, _ = run_cli(capsys, "scene", "show", str(scene_file), "--png", str(png))
    assert code == 0 and str(png) in out
    data = png.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 20_000


def test_show_and_check_a_bundled_scene(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, out, _ = run_cli(capsys, "scene", "check", "studio")
    assert code == 0 and "ok" in out
    code, _, _ = run_cli(capsys, "scene", "show", "studio", "--png", str(tmp_path / "studio.png"))
    assert code == 0 and (tmp_path / "studio.png").is_file()


def test_a_bad_scene_exits_2_with_the_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    good = tmp_path / "good.yaml"
    assert run_cli(capsys, "scene", "generate", "--seed", "1", "--rooms", "3", "-o", str(good))[0] == 0
    lines = good.read_text().splitlines()
    index = next(i for i, line in enumerate(lines) if "model: " in line)
    model = lines[index].split("model: ")[1].split(",")[0]
    lines[index] = lines[index].replace(f"model: {model}", "model: sofaa")
    bad = tmp_path / "bad.yaml"
    bad.write_text("\n".join(lines) + "\n")
    for argv in (("scene", "check", str(bad)), ("scene", "show", str(bad), "--png", str(tmp_path / "x.png"))):
        code, _, err = run_cli(capsys, *argv)
        assert code == 2
        assert f"bad.yaml:{index + 1}: unknown carrier model 'sofaa'" in err
        assert "Traceback" not in err
    assert not (tmp_path / "x.png").exists()


def test_a_missing_scene_exits_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = run_cli(capsys, "scene", "check", str(tmp_path / "nope.yaml"))
    assert code == 2 and "no scene file" in err


def test_generate_with_a_bad_placements_file_exits_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    table = tmp_path / "table.yaml"
    table.write_text("orange:\n  - {room_type: kitchen, model: fridg, feature: top, weight: 3}\n")
    out_file = tmp_path / "s.yaml"
    code, _, err = run_cli(capsys, "scene", "generate", "--placements", str(table), "-o", str(out_file))
    assert code == 2
    assert "table.yaml:2: 'orange' entry 1 (kitchen/fridg/top): unknown carrier model 'fridg'" in err
    assert not out_file.exists()


def test_generate_with_a_users_placements_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    table = tmp_path / "table.yaml"
    table.write_text("milk:\n  - {room_type: kitchen, model: fridge, feature: inside, weight: 1}\n")
    out_file = tmp_path / "s.yaml"
    code, _, _ = run_cli(
        capsys, "scene", "generate", "--rooms", "3", "--placements", str(table), "-o", str(out_file)
    )
    assert code == 0
    assert {item.type for item in load_scene(out_file).items} == {"milk"}


def test_generate_rejects_a_bad_room_count(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = run_cli(capsys, "scene", "generate", "--rooms", "1", "-o", str(tmp_path / "s.yaml"))
    assert code == 2 and "2 to 30 rooms" in err
