"""The exploration stepped without a tree, against the paper's flat (kinematic fidelity): its
phases, its goal budget, its end on coverage with the report, and its stop."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from godhs_bt.mapping.exploration import Exploration, ExplorationSettings, Phase, Step
from godhs_bt.mapping.fusion import Perception
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.mapping.perception import SemSegConfig
from godhs_bt.navigation.following import Progress
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld

FLAT = load_scene(bundled_scenes()["flat"])


@pytest.fixture
def flat() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=FLAT, fidelity="kinematic") as w:
        yield w


def started(world: DarkoWorld, settings: ExplorationSettings) -> Exploration:
    perception = Perception(world, SemSegConfig(), 6.0, 0.02, None, None)
    exploration = Exploration(
        settings, world, world, world, world, perception, None, None, world.config.base.footprint_m, 0.0
    )
    exploration.start()
    return exploration


def run(world: DarkoWorld, exploration: Exploration, max_steps: int) -> tuple[list[Step], list[Phase]]:
    """Step it (the world advancing between steps) until it ends; the steps and the phase before each."""
    steps, phases = [], []
    for _ in range(max_steps):
        phases.append(exploration.phase)
        step = exploration.step(world.sim_time_s)
        steps.append(step)
        if step.progress is not Progress.RUNNING:
            break
        world.advance()
    return steps, phases


def test_it_steps_through_its_phases_and_fails_at_its_goal_budget(flat: DarkoWorld) -> None:
    exploration = started(flat, ExplorationSettings(max_goals=2))
    assert exploration.phase is Phase.ARM and exploration.grid is None
    steps, phases = run(flat, exploration, 2000)
    last = steps[-1]
    assert last.progress is Progress.FAILED
    assert last.message.startswith("gave up after 2 frontiers (max_goals)")
    assert {Phase.ARM, Phase.SCAN, Phase.LOOKING, Phase.PLAN, Phase.DRIVE} <= set(phases)
    assert phases[0] is Phase.ARM and exploration.phase is Phase.ENDED
    # Stepped again, it says the same and does nothing more.
    assert exploration.step(flat.sim_time_s) == last and exploration.goals == 2
    assert isinstance(exploration.grid, OccupancyGrid) and exploration.scene_map is not None
    assert any(s.mapped for s in steps) and any(s.carriers_changed and s.items_changed for s in steps)
    assert exploration.perception.carriers.instances
    assert len(exploration.trajectory) >= 2 and exploration.path_m > 0
    assert exploration.final_report is None


def test_it_ends_when_the_map_covers_its_target_and_reports(flat: DarkoWorld) -> None:
    exploration = started(flat, ExplorationSettings(free_area_m2=100.0, coverage_target=0.1))
    steps, _ = run(flat, exploration, 500)
    assert steps[-1].progress is Progress.SUCCEEDED
    assert steps[-1].message.startswith("explored: the map covers ")
    report = exploration.final_report
    assert report is not None and report["why"].endswith("of the 100 m² of floor")
    assert report["look_arounds"] == 1 and report["goals"] == 0
    assert report["sim_s"] == pytest.approx(flat.sim_time_s, abs=1e-6)  # started at 0 s
    assert report["carriers"] == len(exploration.perception.carriers.instances)
    assert report["scan_update_ms"] is not None and report["capture_ms"] is not None


def test_stop_halts_the_base_and_the_arm(flat: DarkoWorld) -> None:
    exploration = started(flat, ExplorationSettings())
    for _ in range(400):
        exploration.step(flat.sim_time_s)
        if exploration.phase is Phase.DRIVE:
            break
        flat.advance()
    assert exploration.phase is Phase.DRIVE
    exploration.step(flat.sim_time_s)
    exploration.stop()
    assert flat.base.motion is not None and flat.base.motion.state == "stopped"
    assert flat.arm.motion is not None and flat.arm.motion.state.done
