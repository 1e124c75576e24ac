"""godhs-bt: behaviour trees for language-guided object search with a mobile manipulator.

The public API is re-exported here and imported on first use, so that
``import godhs_bt`` (and the CLI) stay fast and pull in neither py_trees'
trees nor the heavy simulation libraries until they are needed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from godhs_bt.deps import lazy_exports

__version__ = "0.2.0"

_EXPORTS = {
    "Behaviour": "godhs_bt.bt.behaviour",
    "Status": "godhs_bt.bt.behaviour",
    "Param": "godhs_bt.params",
    "Key": "godhs_bt.params",
    "Ref": "godhs_bt.params",
    "BehaviourType": "godhs_bt.bt.registry",
    "Registry": "godhs_bt.bt.registry",
    "default_registry": "godhs_bt.bt.registry",
    "RankedExpansion": "godhs_bt.bt.ranked_expansion",
    "Reorder": "godhs_bt.bt.ranked_expansion",
    "Spec": "godhs_bt.bt.spec",
    "load_spec": "godhs_bt.bt.spec",
    "loads_spec": "godhs_bt.bt.spec",
    "Episode": "godhs_bt.bt.runner",
    "EpisodeResult": "godhs_bt.bt.runner",
    "Outcome": "godhs_bt.bt.runner",
    "EpisodeLog": "godhs_bt.bt.episode_log",
    "Events": "godhs_bt.events",
    "World": "godhs_bt.world",
    "WorldType": "godhs_bt.world",
    "Session": "godhs_bt.session",
    "Services": "godhs_bt.services",
    "MotionState": "godhs_bt.capabilities",
    "Harness": "godhs_bt.testing.harness",
    "create_world": "godhs_bt.world",
    "FakeWorld": "godhs_bt.testing.fake_world",
    "GodhsError": "godhs_bt.errors",
    "SpecError": "godhs_bt.errors",
    "ParameterError": "godhs_bt.errors",
    "RegistryError": "godhs_bt.errors",
    "WorldError": "godhs_bt.errors",
    "MissingDependencyError": "godhs_bt.errors",
}

__all__ = ["__version__", *_EXPORTS]


__getattr__ = lazy_exports(globals(), _EXPORTS)


if TYPE_CHECKING:
    from godhs_bt.bt.behaviour import Behaviour, Status
    from godhs_bt.bt.episode_log import EpisodeLog
    from godhs_bt.bt.ranked_expansion import RankedExpansion, Reorder
    from godhs_bt.bt.registry import BehaviourType, Registry, default_registry
    from godhs_bt.bt.runner import Episode, EpisodeResult, Outcome
    from godhs_bt.bt.spec import Spec, load_spec, loads_spec
    from godhs_bt.capabilities import MotionState
    from godhs_bt.errors import (
        GodhsError,
        MissingDependencyError,
        ParameterError,
        RegistryError,
        SpecError,
        WorldError,
    )
    from godhs_bt.events import Events
    from godhs_bt.params import Key, Param, Ref
    from godhs_bt.services import Services
    from godhs_bt.session import Session
    from godhs_bt.testing.fake_world import FakeWorld
    from godhs_bt.testing.harness import Harness
    from godhs_bt.world import World, WorldType, create_world
