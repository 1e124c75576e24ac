"""Testing a behaviour or a subtree: the harness and the test doubles at its boundaries.

* :class:`Harness` ticks one node with a given blackboard, world and language model
  and records every status and blackboard write (:mod:`godhs_bt.bt.harness`);
* :class:`FakeWorld` is a world of named places with hidden items, and
  :class:`Place` one of them (:mod:`godhs_bt.testing.fake_world`, world type ``fake``);
* :class:`ScriptedLLM` answers queries from a list of replies and records them.
"""

from godhs_bt.bt.harness import Harness, HarnessResult
from godhs_bt.bt.registry import Registry, default_registry
from godhs_bt.testing.fake_world import WORLD, FakeWorld, Place
from godhs_bt.testing.scripted_llm import ScriptedLLM

__all__ = ["FakeWorld", "Harness", "HarnessResult", "Place", "ScriptedLLM", "fake_registry"]


def fake_registry() -> Registry:
    """The default registry with the fake world's behaviours (GoToPlace, SearchPlace, ...).

    A spec whose world is of type ``fake`` has them anyway; this is for specs without a
    world section, ticked in a FakeWorld by hand.
    """
    return default_registry().with_modules(WORLD.behaviours)
