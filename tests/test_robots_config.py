"""robots/darko.yaml and darko.urdf: every parameter checked, the URDF usable from anywhere."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import pytest
import yaml

from godhs_bt.robots.config import (
    PACKAGE_PREFIX,
    RobotConfigError,
    default_config_path,
    load_robot_config,
    parse_robot_config,
    pybullet_urdf,
)

RAW = yaml.safe_load(default_config_path().read_text())


def test_the_shipped_parameters_load() -> None:
    config = load_robot_config()
    assert config.base.joints == ("base_x", "base_y", "base_yaw")
    assert config.arm.joints == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert config.camera.fov == "d435_depth" and config.camera.fov_deg == (87.0, 58.0)
    assert config.camera.fovs_deg["godhs"] == (60.0, 33.75)
    assert config.sim.steps_per_tick == 12
    assert config.urdf_path.is_file()


def test_intrinsics_follow_the_field_of_view() -> None:
    camera = load_robot_config().camera
    fx, fy, cx, cy = camera.intrinsics
    assert (cx, cy) == (camera.width_px / 2, camera.height_px / 2)
    assert math.degrees(2 * math.atan(cx / fx)) == pytest.approx(87.0)
    assert math.degrees(2 * math.atan(cy / fy)) == pytest.approx(58.0)


def mutated(path: str, value: Any) -> dict[str, Any]:
    data = copy.deepcopy(RAW)
    *parents, last = path.split(".")
    node = data
    for part in parents:
        node = node[part]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return data


@pytest.mark.parametrize(
    ("path", "value", "words"),
    [
        ("base.max_speed_mps", KeyError, ["'base.max_speed_mps' is missing"]),
        ("base.max_speed_mps", "fast", ["'base.max_speed_mps'", "a number in [0.01, 5]", "'fast'"]),
        ("base.max_speed_mps", 9.0, ["a number in [0.01, 5]", "9.0"]),
        ("base.max_speed_mps", float("nan"), ["a number in"]),
        ("base.footprint_m", [0.7], ["'base.footprint_m'", "list of 2 numbers"]),
        ("arm.joints", ["panda_joint1"], ["'arm.joints'", "7 joint names"]),
        ("arm.max_joint_speed_radps", [1, 1, 1, 1, 1, 1, -1], ["item 6", "[0.01, 10]"]),
        ("camera.width_px", 320.5, ["'camera.width_px'", "whole number in [8, 4096]"]),
        ("camera.fov", "wide", ["'camera.fov'", "d435_depth, godhs", "'wide'"]),
        ("camera.far_m", 0.05, ["'camera.far_m'", "more than camera.near_m"]),
        ("lidar.beams", 0, ["'lidar.beams'", "[1, 8192]"]),
        ("lidar.max_range_m", 0.2, ["more than lidar.min_range_m"]),
        ("sim.tick_period_s", 0.1003, ["'sim.tick_period_s'", "whole number of physics steps"]),
        ("sim.warp", 3, ["'sim.warp' is not a parameter here", "physics_step_s, tick_period_s"]),
        ("base", [1], ["'base' must be a mapping"]),
    ],
)
def test_bad_parameters_are_named_with_the_valid_range(path: str, value: Any, words: list[str]) -> None:
    with pytest.raises(RobotConfigError) as info:
        parse_robot_config(mutated(path, value), "darko.yaml")
    for word in words:
        assert word in str(info.value), str(info.value)


def test_errors_from_a_file_carry_its_line(tmp_path: Path) -> None:
    text = default_config_path().read_text().replace("max_speed_mps: 1.0", "max_speed_mps: -1.0")
    bad = tmp_path / "darko.yaml"
    bad.write_text(text)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "max_speed_mps: -1.0" in t)
    with pytest.raises(RobotConfigError, match=rf"darko.yaml:{line}: 'base.max_speed_mps'"):
        load_robot_config(bad)


def test_the_pybullet_copy_of_the_urdf_has_absolute_mesh_paths(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    config = load_robot_config()
    assert PACKAGE_PREFIX in config.urdf_path.read_text()
    monkeypatch.chdir(tmp_path)
    copy_path = pybullet_urdf(config)
    text = copy_path.read_text()
    assert PACKAGE_PREFIX not in text
    meshes = [line.split('"')[1] for line in text.splitlines() if "<mesh filename=" in line]
    assert meshes and all(Path(m).is_absolute() and Path(m).is_file() for m in meshes)
    assert pybullet_urdf(config) == copy_path  # written once
