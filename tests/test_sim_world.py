"""The pybullet DARKO world: stepping, determinism, clean shutdown, settings and capabilities."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pybullet
import pytest

from godhs_bt.errors import WorldError
from godhs_bt.sim.settings import WORLD
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.world import World, provided_by

from .conftest import REPO, drive


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld() as w:
        yield w


def test_it_is_a_world_with_the_rates_of_darko_yaml(world: DarkoWorld) -> None:
    assert isinstance(world, World)
    assert world.tick_period_s == pytest.approx(0.1)
    world.advance()
    world.advance()
    assert world.sim_time_s == pytest.approx(0.2)
    assert world.base_pose() == pytest.approx((0.0, 0.0, 0.0), abs=1e-6)
    assert world.arm_joints()["panda_joint4"] == pytest.approx(-2.356, abs=1e-3)


def test_same_seed_same_run() -> None:
    poses = []
    for _ in range(2):
        with DarkoWorld(seed=3) as w:
            w.add_box("a box", (2.0, 1.0, 0.3), (0.2, 0.2, 0.3))
            drive(w, (3.0, 2.0, 0.5), path=[(1.0, 2.0)])
            poses.append((w.base_pose(), w.sim_time_s))
    assert poses[0] == poses[1]


def test_closing_releases_the_physics_client() -> None:
    clients = []
    for _ in range(20):
        w = DarkoWorld(walls=False)
        clients.append(w.physics.client)
        w.close()
        w.close()
    assert all(not pybullet.getConnectionInfo(c)["isConnected"] for c in clients)
    with pytest.raises(WorldError, match="closed"):
        w.advance()


def test_the_world_type_creates_a_world_from_checked_settings() -> None:
    world = WORLD.create({"start": [1.0, -1.0, 0.5], "walls": False})
    try:
        assert world.base_pose() == pytest.approx((1.0, -1.0, 0.5), abs=1e-6)  # type: ignore[attr-defined]
    finally:
        world.close()
    with pytest.raises(Exception, match="cannot read robot parameters"):
        WORLD.create({"robot": "/no/such/darko.yaml"})


def test_it_provides_what_its_world_type_declares(world: DarkoWorld) -> None:
    assert provided_by(world) == WORLD.provides


@pytest.mark.parametrize("module", ["arm", "base", "carriers", "models", "sensors"])
def test_the_robots_parts_do_not_import_the_world(module: str) -> None:
    tree = ast.parse(Path(REPO, "sim", f"{module}.py").read_text(encoding="utf-8"))
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            imported.add(("." * node.level) + (node.module or ""))
            imported.update(("." * node.level) + alias.name for alias in node.names if not node.module)
        elif isinstance(node, ast.Import):
            imported.update(alias.name for alias in node.names)
    assert not imported & {".world", "godhs_bt.sim.world", "sim.world"}


def test_gui_without_a_display_is_refused_with_a_message(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(WorldError, match="needs a display"):
        DarkoWorld(gui=True)
