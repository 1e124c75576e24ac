"""A timeout on the world's simulated clock."""

from __future__ import annotations

import pytest

from godhs_bt.bt.decorators import SimTimeout
from godhs_bt.bt.spec import loads_spec
from godhs_bt.errors import WorldError
from godhs_bt.testing import FakeWorld, Harness

SPEC = "trees:\n  main:\n    root: {timeout: {seconds: 0.5, clock: sim, child: %s}}\n"


def test_times_out_after_simulated_seconds_however_fast_the_ticks() -> None:
    harness = Harness.from_yaml(SPEC % "Running", world=FakeWorld(tick_period_s=0.1))
    result = harness.run(max_ticks=100)
    assert isinstance(harness.root, SimTimeout)
    # RUNNING while sim time <= 0.5 s (ticks at 0.0 .. 0.5), then FAILURE at 0.6 s.
    assert result.statuses == ["running"] * 6 + ["failure"]
    assert "timed out after 0.5 s of sim time" in result.feedback[-1]
    assert harness.root.children[0].status.name == "INVALID"


def test_a_child_finishing_in_time_passes_its_status() -> None:
    harness = Harness.from_yaml(SPEC % "{TickCounter: {duration: 2}}", world=FakeWorld(tick_period_s=0.1))
    assert harness.run().statuses == ["running", "running", "success"]


def test_the_slower_the_sim_clock_the_more_ticks() -> None:
    harness = Harness.from_yaml(SPEC % "Running", world=FakeWorld(tick_period_s=0.25))
    assert harness.run(max_ticks=100).statuses == ["running"] * 3 + ["failure"]


def test_wall_clock_is_the_default_and_clock_is_checked() -> None:
    root = loads_spec("trees:\n  main:\n    root: {timeout: {seconds: 1, child: Running}}\n").build()
    assert type(root).__name__ == "Timeout"
    with pytest.raises(Exception, match="clock"):
        loads_spec("trees:\n  main:\n    root: {timeout: {seconds: 1, clock: moon, child: Running}}\n")


def test_setup_without_a_world_says_what_to_do() -> None:
    root = loads_spec(SPEC % "Running").build()
    with pytest.raises(WorldError, match="world"):
        root.setup()
