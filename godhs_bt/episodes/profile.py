"""Where a benchmark's time went: each episode's wall time by stage, summed per tree.

A record's ``profile_s`` (:func:`godhs_bt.episodes.run.run_episode`) splits the episode's wall
time [s] into:

* ``exploring``: the home's exploration, when this episode ran it (once per home and worker
  store; 0 when it was loaded);
* ``ticks``: the search's ticks, the tree's and the world's (the runner's wall time less the time
  it waited), of which ``world`` is the world advancing;
* ``planning``: waiting for a planner's work (the runner's time with only planners pending);
* ``model``: waiting for the language model;
* ``feasibility``: the benchmark's own check of whether the target could be seen.

What no stage holds (building the world and the tree, the record's metrics) is ``other``. Summed
over a tree's episodes in worker-minutes, a regression shows in the stage that grew.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

STAGES = ("exploring", "ticks", "world", "planning", "model", "feasibility")
# The stages that make up an episode's wall time (``world`` is part of ``ticks``).
_PARTS = ("exploring", "ticks", "planning", "model", "feasibility")


def profile(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Worker-minutes per stage over ``records``, with their total and ``other``; ``unprofiled``
    counts records without a profile (a store written before records had one)."""
    minutes = dict.fromkeys(("episodes", *STAGES, "other"), 0.0)
    unprofiled = 0
    for record in records:
        total = float(record.get("episode_wall_s", 0.0))
        minutes["episodes"] += total / 60
        stages = record.get("profile_s")
        if not isinstance(stages, Mapping):
            unprofiled += 1
            continue
        for stage in STAGES:
            minutes[stage] += float(stages.get(stage, 0.0)) / 60
        minutes["other"] += (total - sum(float(stages.get(part, 0.0)) for part in _PARTS)) / 60
    return {**{stage: round(value, 2) for stage, value in minutes.items()}, "unprofiled": unprofiled}


__all__ = ["STAGES", "profile"]
