"""Shared fixtures and helpers: every test starts with an empty py_trees blackboard."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import py_trees
import pytest

REPO = Path(__file__).resolve().parents[1]

# Tests of PNG and SVG renderings need graphviz's `dot`, a system tool (CI installs it).
needs_graphviz = pytest.mark.skipif(
    shutil.which("dot") is None, reason="graphviz is not installed (apt-get install graphviz)"
)


@pytest.fixture(params=("dynamic", "kinematic"))
def fidelity(request: pytest.FixtureRequest) -> str:
    """Each of the DARKO world's fidelities: a test taking it runs once in each."""
    return str(request.param)


@pytest.fixture(autouse=True)
def _clean_blackboard() -> Iterator[None]:
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()
    py_trees.blackboard.Blackboard.disable_activity_stream()


def drive(
    world: Any, target: tuple[float, float, float], path: Any = (), max_ticks: int = 600
) -> tuple[Any, int]:
    """Drive a world's base to ``target`` through ``path``, advancing it; returns (motion, ticks)."""
    motion = world.move_base(target, path)
    ticks = 0
    while not motion.done and ticks < max_ticks:
        world.advance()
        ticks += 1
    return motion, ticks
