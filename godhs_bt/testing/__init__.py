"""Testing a behaviour or a subtree: the harness and the test doubles at its boundaries.

* :class:`Harness` ticks one node with a given blackboard, world and language model
  and records every status and blackboard write (:mod:`godhs_bt.testing.harness`);
* :class:`FakeWorld` is a world of named places with hidden items, and
  :class:`Place` one of them (:mod:`godhs_bt.testing.fake_world`, world type ``fake``);
* :class:`ScriptedLLM` answers queries from a list of replies and records them;
* :func:`fake_registry` is the default registry with the fake world's behaviours.

The names are imported on first use: the fake world's declaration is read whenever a spec
names world type ``fake``, which must not load the harness.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.deps import lazy_exports

_EXPORTS = {
    "Harness": "godhs_bt.testing.harness",
    "HarnessResult": "godhs_bt.testing.harness",
    "FakeWorld": "godhs_bt.testing.fake_world",
    "Place": "godhs_bt.testing.fake_world",
    "fake_registry": "godhs_bt.testing.fake_world",
    "ScriptedLLM": "godhs_bt.testing.scripted_llm",
}

__all__ = ["FakeWorld", "Harness", "HarnessResult", "Place", "ScriptedLLM", "fake_registry"]


__getattr__ = lazy_exports(globals(), _EXPORTS)


if TYPE_CHECKING:
    from godhs_bt.testing.fake_world import FakeWorld, Place, fake_registry
    from godhs_bt.testing.harness import Harness, HarnessResult
    from godhs_bt.testing.scripted_llm import ScriptedLLM
