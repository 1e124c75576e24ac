"""godhs-bt: behaviour trees for language-guided object search with a mobile manipulator.

The public API is re-exported here and imported on first use, so that
``import godhs_bt`` (and the CLI) stay fast and pull in neither py_trees'
trees nor the heavy simulation libraries until they are needed.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_EXPORTS = {
    "Behaviour": "godhs_bt.behaviour",
    "Status": "godhs_bt.behaviour",
    "Param": "godhs_bt.params",
    "Key": "godhs_bt.params",
    "Ref": "godhs_bt.params",
    "BehaviourType": "godhs_bt.registry",
    "Registry": "godhs_bt.registry",
    "default_registry": "godhs_bt.registry",
    "RankedExpansion": "godhs_bt.ranked_expansion",
    "Reorder": "godhs_bt.ranked_expansion",
    "Spec": "godhs_bt.spec",
    "load_spec": "godhs_bt.spec",
    "loads_spec": "godhs_bt.spec",
    "Episode": "godhs_bt.runner",
    "EpisodeResult": "godhs_bt.runner",
    "Outcome": "godhs_bt.runner",
    "EpisodeLog": "godhs_bt.episode_log",
    "Events": "godhs_bt.events",
    "World": "godhs_bt.world",
    "create_world": "godhs_bt.world",
    "FakeWorld": "godhs_bt.fake_world",
    "GodhsError": "godhs_bt.errors",
    "SpecError": "godhs_bt.errors",
    "ParameterError": "godhs_bt.errors",
    "RegistryError": "godhs_bt.errors",
    "WorldError": "godhs_bt.errors",
    "MissingDependencyError": "godhs_bt.errors",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'godhs_bt' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


if TYPE_CHECKING:
    from godhs_bt.behaviour import Behaviour, Status
    from godhs_bt.episode_log import EpisodeLog
    from godhs_bt.errors import (
        GodhsError,
        MissingDependencyError,
        ParameterError,
        RegistryError,
        SpecError,
        WorldError,
    )
    from godhs_bt.events import Events
    from godhs_bt.fake_world import FakeWorld
    from godhs_bt.params import Key, Param, Ref
    from godhs_bt.ranked_expansion import RankedExpansion, Reorder
    from godhs_bt.registry import BehaviourType, Registry, default_registry
    from godhs_bt.runner import Episode, EpisodeResult, Outcome
    from godhs_bt.spec import Spec, load_spec, loads_spec
    from godhs_bt.world import World, create_world
