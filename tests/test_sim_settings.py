"""The darko world type's declaration: its settings checked, with the defaults, without pybullet."""

from __future__ import annotations

import subprocess
import sys

import pytest

from godhs_bt.errors import SettingError
from godhs_bt.sim.settings import WORLD, check_pose, check_ranges


@pytest.mark.parametrize(
    ("settings", "setting", "words"),
    [
        (
            {"gravity": 1},
            "gravity",
            "darko world has no setting 'gravity'; valid choices: fidelity, floor_m, gui, robot",
        ),
        (
            {"fidelity": "exact"},
            "fidelity",
            "setting 'fidelity' must be one of 'dynamic', 'kinematic', got 'exact'",
        ),
        ({"gui": "yes"}, "gui", "setting 'gui' must be true or false, got 'yes'"),
        ({"start": [0, 0]}, "start", "setting 'start' must be [x, y, yaw] (m, m, rad)"),
        ({"start": "origin"}, "start", "setting 'start' must be a list"),
        (
            {"floor_m": [[0, -1], [0, 1]]},
            "floor_m",
            "setting 'floor_m' must be [[x_min, x_max], [y_min, y_max]]",
        ),
        (
            {"scene": "no_such_home"},
            "scene",
            "setting 'scene' must be a scene file or the name of a bundled scene (corridor_apartment, "
            "family_house, flat, many_carriers, studio); 'no_such_home' is neither",
        ),
    ],
)
def test_bad_settings_are_refused_naming_the_setting_and_what_is_valid(
    settings: dict[str, object], setting: str, words: str
) -> None:
    with pytest.raises(SettingError) as info:
        WORLD.check(settings)
    assert words in str(info.value)
    assert info.value.setting == setting


def test_checked_settings_have_the_defaults_filled_in() -> None:
    assert WORLD.check({"scene": "studio"}) == {
        "robot": None,
        "gui": False,
        "floor_m": [[-6.0, 12.0], [-6.0, 6.0]],
        "walls": True,
        "start": [0.0, 0.0, 0.0],
        "scene": "studio",
        "fidelity": "dynamic",
    }


def test_the_settings_import_neither_numpy_nor_pybullet() -> None:
    code = (
        "import sys\n"
        "from godhs_bt.sim.settings import WORLD\n"
        "WORLD.check({'scene': 'flat', 'start': [1, 2, 0]})\n"
        "print(sorted(m for m in ('numpy', 'pybullet') if m in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_the_shape_checks_accept_what_they_describe() -> None:
    assert check_pose([1, 2.5, -3.1]) is None
    assert "[x, y, yaw]" in (check_pose([1, 2, float("nan")]) or "")
    assert check_ranges([[0, 1], [-2, 2.5]]) is None
    assert "each min below its max" in (check_ranges([[0, 1], [2, 2]]) or "")
    assert check_ranges([[0, 1]]) is not None


def test_a_bundled_scene_and_a_scene_file_are_valid(tmp_path) -> None:
    home = tmp_path / "home.yaml"
    home.write_text("version: 1\n", encoding="utf-8")
    assert WORLD.check({"scene": "flat"})["scene"] == "flat"
    assert WORLD.check({"scene": "studio.yaml"})["scene"] == "studio.yaml"
    assert WORLD.check({"scene": str(home)})["scene"] == str(home)
