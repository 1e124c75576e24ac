"""A home explored once, from which many searches start.

GODHS explores before it searches (Algorithm 1, lines 2-8), and the exploration of a home is the
same whatever is searched for in it afterwards: a benchmark that explored anew for every target
would spend most of its time drawing the same map. So a search benchmark explores each home once
(per scene as the episode builds it, fidelity, language model and seed), keeps what the
exploration left, and starts every search of that home from it:

* the blackboard entries the exploration wrote (the map, the rooms and their types, the carrier
  map and clouds, the items seen, the trajectory);
* the robot's joint positions at its end (base pose and arm).

A search started from it runs the spec's ``search`` tree in a freshly built world of the same
scene and seed, with the robot put back where the exploration left it. What differs from running
``main`` whole: the world's random draws (sensor noise) restart from the seed, and the episode's
sim and wall time are the search's alone (the exploration's are kept in :class:`ExploredHome`).
The rates (R_r, R_c, R_i, OSR) count what the search searched, which exploring never adds to.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import pickle
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from godhs_bt.errors import GodhsError
from godhs_bt.events import Error

# Bumped when what an ExploredHome holds changes, so that older files are explored again.
FORMAT = 1


@dataclass(frozen=True)
class ExploredHome:
    """What exploring one home left, to start searches from.

    Attributes:
        key: what was explored (scene, its items, fidelity, model, seed, the explore tree).
        blackboard: the entries the exploration wrote (absolute key -> value).
        joints: the robot's joint positions at its end (joint name -> position).
        outcome: the exploration's outcome (``succeeded`` when the search can start from it).
        reason: why it ended.
        sim_time_s, wall_time_s, ticks: what it took.
    """

    key: Mapping[str, Any]
    blackboard: Mapping[str, Any]
    joints: Mapping[str, float]
    outcome: str
    reason: str
    sim_time_s: float
    wall_time_s: float
    ticks: int

    def summary(self) -> dict[str, Any]:
        """The figures of the exploration, for a benchmark's results."""
        return {
            "outcome": self.outcome,
            "reason": self.reason,
            "sim_time_s": round(self.sim_time_s, 2),
            "wall_time_s": round(self.wall_time_s, 2),
            "ticks": self.ticks,
        }


def key_id(key: Mapping[str, Any]) -> str:
    """A short stable name of a key (for file names)."""
    text = json.dumps(key, sort_keys=True, default=str)
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:16]


def scene_fingerprint(scene: Any) -> str:
    """What of a scene an exploration depends on: its file's text and the items as the episode placed them."""
    items = sorted((item.type, item.carrier, item.feature) for item in scene.items)
    text = json.dumps([scene.name, scene.source, items], default=str)
    with contextlib.suppress(OSError):  # a scene built in memory has no file
        text += Path(scene.source).read_text(encoding="utf-8")
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:16]


def explore(
    spec: Any,
    world: Any,
    key: Mapping[str, Any],
    llm: str,
    seed: int,
    max_ticks: int,
    max_wall_s: float | None,
    blackboard: Mapping[str, Any] | None = None,
    prompts: str | None = None,
) -> ExploredHome:
    """Run ``spec``'s ``explore`` tree in ``world`` (new; the session closes it), keep what it left."""
    import py_trees

    from godhs_bt.params import absolute_key
    from godhs_bt.session import Session

    if "explore" not in spec.trees:
        raise GodhsError(
            f"{spec.source.label}: a search started from an explored home needs an 'explore' tree in "
            "the spec (and a 'search' tree)",
            choices=spec.trees,
        )
    session = Session(
        spec, tree="explore", world=world, blackboard=blackboard, llm=llm, seed=seed, prompts=prompts
    )
    given = {
        **spec.initial_blackboard("explore"),
        **{absolute_key(k): v for k, v in (blackboard or {}).items()},
    }
    errors: list[Mapping[str, Any]] = []

    def keep_error(event: Mapping[str, Any]) -> None:
        if event["event"] == Error.kind:
            errors.append(event)

    session.events.listen(keep_error)
    with session:
        result = session.run(max_ticks=max_ticks, max_wall_s=max_wall_s)
        storage = py_trees.blackboard.Blackboard.storage
        # What the exploration wrote; the entries it was given stay the search's own (its target).
        written = {k: v for k, v in storage.items() if k not in given or not _same(v, given[k])}
        robot = world.robot
        names = list(robot.joints)
        joints = dict(zip(names, map(float, robot.joint_positions(names)), strict=True))
    return ExploredHome(
        key=dict(key),
        blackboard=written,
        joints=joints,
        outcome=result.outcome.value,
        reason=_with_first_error(result.reason, result.outcome.value, errors),
        sim_time_s=result.sim_time_s,
        wall_time_s=result.wall_time_s,
        ticks=result.ticks,
    )


def _with_first_error(reason: str, outcome: str, errors: Sequence[Mapping[str, Any]]) -> str:
    """Why an exploration that did not succeed ended, with the first error it met: the tree's
    own reason names only the node that failed last ("ExploreHome failed"), not what failed it."""
    if outcome == "succeeded" or not errors:
        return reason
    first = errors[0]
    where = f"{first['node']}: " if first.get("node") else ""
    return f"{reason}; first error: {where}{first.get('message')}"


def _same(value: Any, given: Any) -> bool:
    try:
        return bool(value == given)
    except Exception:  # values without a plain truth of equality (arrays) were not given
        return False


def fresh_blackboard(home: ExploredHome) -> dict[str, Any]:
    """A copy of the home's entries for one search: a search changes its map and its lists, and
    the next search of the home must start from the exploration's."""
    return dict(pickle.loads(pickle.dumps(dict(home.blackboard), protocol=pickle.HIGHEST_PROTOCOL)))


def restore_robot(world: Any, home: ExploredHome) -> None:
    """Put the robot of a new world of the same scene where the exploration left it."""
    robot = world.robot
    names = [name for name in home.joints if name in robot.joints]
    robot.reset_joints(names, [home.joints[name] for name in names])


def save(home: ExploredHome, path: Path) -> None:
    """Write ``home`` to ``path`` atomically (a reader never sees half a file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".part")
    try:
        with os.fdopen(handle, "wb") as out:
            pickle.dump({"format": FORMAT, "home": home}, out, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def load(path: Path, key: Mapping[str, Any]) -> ExploredHome | None:
    """The home saved at ``path`` if it is of this format and ``key``; None otherwise (explore again)."""
    try:
        with path.open("rb") as source:
            saved = pickle.load(source)
    except (OSError, EOFError, pickle.UnpicklingError, AttributeError, ImportError):
        return None
    if not isinstance(saved, dict) or saved.get("format") != FORMAT:
        return None
    home = saved.get("home")
    if not isinstance(home, ExploredHome) or dict(home.key) != dict(key):
        return None
    return home


__all__ = [
    "ExploredHome",
    "explore",
    "fresh_blackboard",
    "key_id",
    "load",
    "restore_robot",
    "save",
    "scene_fingerprint",
]
