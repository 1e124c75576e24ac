"""Scan and Capture against a real pybullet world, with the harness."""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np
import pytest

from godhs_bt.bt.registry import default_registry
from godhs_bt.errors import SpecError
from godhs_bt.sensing import CameraImages, LidarScan, PointCloud
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import FakeWorld, Harness


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld() as w:
        yield w


def test_scan_writes_a_scan_and_succeeds(world: DarkoWorld) -> None:
    wall = world.add_box("a wall", (2.5, 0.0, 0.5), (0.2, 1.0, 0.5))
    result = Harness.behaviour("Scan", {}, world=world).run()
    assert result.statuses == ["success"]
    ((key, scan),) = result.writes
    assert key == "/scan" and isinstance(scan, LidarScan)
    assert wall in scan.bodies
    assert scan.ranges_m.shape == (1, world.config.lidar.beams)
    match = re.fullmatch(r"720 rays, 720 hits, nearest (\d+\.\d\d) m", result.feedback[-1])
    assert match and float(match[1]) == pytest.approx(2.0, abs=0.05)
    assert result.of_kind("write") == []  # too big for the episode log


def test_scan_writes_where_the_spec_says(world: DarkoWorld) -> None:
    harness = Harness.behaviour("Scan", {"scan": "{front_scan}"}, world=world)
    assert harness.run().final == "success"
    assert isinstance(harness.get("front_scan"), LidarScan)


def test_capture_writes_the_images_and_the_cloud(world: DarkoWorld) -> None:
    result = Harness.behaviour("Capture", {}, world=world).run()
    assert result.statuses == ["success"]
    writes = dict(result.writes)
    assert list(writes) == ["/images", "/cloud"]
    images, cloud = writes["/images"], writes["/cloud"]
    assert isinstance(images, CameraImages) and isinstance(cloud, PointCloud)
    assert images.rgb.shape == (world.config.camera.height_px, world.config.camera.width_px, 3)
    assert len(cloud.points) == np.count_nonzero(images.segmentation >= 0)
    assert world.physics.floor in cloud.labels
    assert result.feedback[-1] == f"320x240 images, {len(cloud.points)} points"
    assert result.of_kind("write") == []


def test_capture_with_a_stride_or_without_the_cloud(world: DarkoWorld) -> None:
    result = Harness.behaviour("Capture", {"stride": 4, "cloud": "{points}"}, world=world).run()
    images, cloud = dict(result.writes)["/images"], dict(result.writes)["/points"]
    assert len(cloud.points) < np.count_nonzero(images.segmentation >= 0) / 10
    result = Harness.behaviour("Capture", {"with_cloud": False, "images": "{view}"}, world=world).run()
    assert result.final == "success"
    assert [key for key, _ in result.writes] == ["/view"]


def test_a_bad_stride_is_refused_with_the_range() -> None:
    with pytest.raises(Exception, match="stride"):
        Harness.behaviour("Capture", {"stride": 0})


@pytest.mark.parametrize(("type_id", "capability"), [("Scan", "Lidar"), ("Capture", "Camera")])
def test_a_world_without_the_sensor_fails_with_the_reason(type_id: str, capability: str) -> None:
    with pytest.raises(SpecError, match=f"{type_id} needs a world with {capability}"):
        Harness.behaviour(type_id, {}, world=FakeWorld())
    # A node built by hand is not checked at load: it fails when it ticks, saying why.
    result = Harness(default_registry().get(type_id).factory(name=type_id), world=FakeWorld()).run()
    assert result.statuses == ["failure"]
    assert result.feedback[-1] == f"{type_id} ({type_id}) needs a world with {capability}; FakeWorld has none"
    assert [e["message"] for e in result.of_kind("error")] == [result.feedback[-1]]
    assert result.writes == []
