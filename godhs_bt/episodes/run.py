"""One search episode, run to a record: what a benchmark keeps of it.

:func:`run_episode` never raises for what goes wrong inside the episode: a bad setting, a tree
that fails to build, a behaviour that raises, an exploration that does not finish. Each ends as a
record with its outcome, and a crash's record holds the traceback, so that one episode cannot stop
a benchmark of many. The record is plain JSON.

By default the search starts from the home explored once (:mod:`godhs_bt.episodes.explored`):
the spec's ``explore`` tree runs the first time a home is needed and its result is kept in
``explored_dir``; every episode then runs the spec's ``search`` tree from it. With
``explore_each`` an episode runs the spec's ``main`` tree whole, exploring itself.

Each record also says whether its target could be seen at all (``feasible``, and
``infeasible_reason`` when not; :mod:`godhs_bt.episodes.feasibility`): the benchmark's truth,
asked after the search, outside its tree, and answered once per (scene as placed, target) for
every tree and seed. A failed search whose target could not be seen has the cause
``infeasible`` (:func:`~godhs_bt.episodes.causes.infeasible_first`).

Every episode a worker runs gets the same :class:`~godhs_bt.caches.Caches`
(:func:`worker_caches`): the plans and routes of one search are there for the next, as a search
of the same home for another target asks for many of them again; the caches' bounds keep a
worker from growing episode after episode.
"""

from __future__ import annotations

import ctypes
import functools
import gc
import hashlib
import logging
import os
import platform
import resource
import time
import traceback
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from godhs_bt.caches import Caches
from godhs_bt.episodes.causes import infeasible_first
from godhs_bt.episodes.explored import ExploredHome, key_id, scene_fingerprint
from godhs_bt.episodes.targets import SearchTarget
from godhs_bt.vocabulary import CARRIER_MAP_KEY, FOUND_KEY

logger = logging.getLogger(__name__)

# What an episode's log keeps for its record (the search's marks, the model's answers, the robot's
# path, what was found, and the errors of behaviours that failed and were passed over).
_KEPT = ("search", "llm", "error", "path")
# Errors kept word for word in a record; the rest are only counted.
_ERRORS_KEPT = 20


@dataclass(frozen=True)
class EpisodeConfig:
    """One search episode of a benchmark.

    Attributes:
        tree: the tree spec (a bundled spec's name, ``godhs``, or a file).
        target: what to search for, where.
        llm: the language model (``prior``, ``ollama:MODEL``, ``faulty:RATE:INNER``, ...).
        fidelity: the world's fidelity (``kinematic`` or ``dynamic``).
        seed: the world's seed (shared by every episode of a home, so that they start from one
            exploration); a tree's own ``seed`` entry (random search's draws) is derived from it
            and the episode (:meth:`tree_seed`).
        repeat: the how-many-th identical entry this is (0 for the first).
        max_ticks, max_wall_s: the search's budgets.
        explore_each: explore in the episode itself (the spec's ``main``), not from a home explored once.
        explored_dir: where homes explored once are kept, and in its ``feasibility/`` the
            answers of :func:`feasibility_of` (None: in memory only).
        prompts: a folder of prompt files replacing the shipped ones (None: the shipped prompts).
        prompts_name: the folder as the sweep names it, which the key holds (None: its path), so
            that the episode's ID is the same on every machine the sweep runs on.
        skip: skip the search's ticks in which its tree only waits for the world
            (:mod:`godhs_bt.bt.skipping`); not in the key, since the record is the same.
    """

    tree: str
    target: SearchTarget
    llm: str = "prior"
    fidelity: str = "kinematic"
    seed: int = 0
    repeat: int = 0
    max_ticks: int = 20_000
    max_wall_s: float = 900.0
    explore_each: bool = False
    explored_dir: Path | None = None
    prompts: str | None = None
    prompts_name: str | None = None
    skip: bool = True

    def key(self) -> dict[str, Any]:
        """What identifies the episode's result (budgets and folders do not)."""
        key = {
            "tree": self.tree,
            "llm": self.llm,
            "fidelity": self.fidelity,
            "seed": self.seed,
            "explore_each": self.explore_each,
            "repeat": self.repeat,
            **self.target.key(),
        }
        # Only when set, so that the episodes of the shipped prompts keep the IDs they had.
        if self.prompts is not None:
            key["prompts"] = self.prompts_name or self.prompts
        return key

    @property
    def id(self) -> str:
        return key_id(self.key())

    def tree_seed(self) -> int:
        """The seed a tree's draws take (``/seed``): one per episode, the same on every rerun."""
        text = f"{self.seed}/{self.target.key()}/{self.repeat}"
        return int(hashlib.sha1(text.encode("utf-8")).hexdigest()[:8], 16) % 1_000_000


# The home this process explored or loaded last, by key ID: a benchmark hands a worker the
# episodes of one home after another, and a home's map and clouds take tens of MB, so only the
# last one is kept.
_EXPLORED: dict[str, ExploredHome] = {}
# The caches of the worker, by its process ID: a process forked from one that had some makes its
# own (the planner's threads of the parent do not run in the child).
_WORKER_CACHES: dict[int, Caches] = {}


def explore_key(config: EpisodeConfig, scene: Any, spec: Any) -> dict[str, Any]:
    """What the exploration of an episode's home depends on."""
    from godhs_bt.bt.render import tree_text

    root = spec.build("explore")
    try:
        text = tree_text(root, status=False, ascii_only=True)
    finally:
        from godhs_bt.bt.spec import dispose

        dispose(root)
    return {
        "scene": scene_fingerprint(scene),
        "code": code_fingerprint(),
        "fidelity": config.fidelity,
        "llm": config.llm,
        "seed": config.seed,
        "explore_tree": hashlib.sha1(text.encode("utf-8")).hexdigest()[:16],
        **({"prompts": config.key()["prompts"]} if config.prompts is not None else {}),
    }


@functools.cache
def code_fingerprint() -> str:
    """The package's code and data as installed: a home explored by other code is explored again."""
    import importlib

    digest = hashlib.sha1()
    # Not the tree specs: the explore tree's own text is in the key (explore_tree).
    for name in ("godhs_bt", "godhs_bt.behaviours", "godhs_bt.sim", "godhs_bt.robots"):
        # Each part on its own: an editable install maps them to folders outside godhs_bt/.
        root = Path(str(importlib.import_module(name).__file__)).parent
        for path in sorted(root.rglob("*")):
            if path.suffix in (".py", ".yaml", ".json", ".urdf") and "__pycache__" not in path.parts:
                digest.update(f"{name}/{path.relative_to(root)}".encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def explored_home(config: EpisodeConfig, spec: Any, scene: Any) -> tuple[ExploredHome, bool]:
    """The home of ``config`` explored: from this process, from ``explored_dir``, or explored now;
    and whether it was explored now."""
    from godhs_bt.episodes import explored

    key = explore_key(config, scene, spec)
    ident = key_id(key)
    if ident in _EXPLORED:
        return _EXPLORED[ident], False
    path = config.explored_dir / f"{ident}.pkl" if config.explored_dir is not None else None
    home = explored.load(path, key) if path is not None else None
    explored_now = home is None
    if home is None:
        home = explored.explore(
            spec,
            _world(scene, config),
            key,
            llm=config.llm,
            seed=config.seed,
            prompts=config.prompts,
            max_ticks=config.max_ticks * 4,
            max_wall_s=config.max_wall_s * 4,
        )
        if path is not None:
            explored.save(home, path)
    _EXPLORED.clear()
    _EXPLORED[ident] = home
    return home, explored_now


def worker_caches() -> Caches:
    """The caches every episode this process runs shares, made for its first."""
    pid = os.getpid()
    if pid not in _WORKER_CACHES:
        _WORKER_CACHES.clear()
        _WORKER_CACHES[pid] = Caches()
    return _WORKER_CACHES[pid]


def _world(scene: Any, config: EpisodeConfig) -> Any:
    from godhs_bt.sim.world import DarkoWorld

    return DarkoWorld(scene=scene, fidelity=config.fidelity, seed=config.seed)


def peak_rss_mb() -> float:
    """This process's peak resident memory so far [MB]."""
    kilobytes = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return round(kilobytes / 1024, 1)


def run_episode(config: EpisodeConfig) -> dict[str, Any]:
    """Run one search episode to its record (see the module docstring); never raises an Exception."""
    started = time.time()
    clock = time.monotonic()
    record: dict[str, Any] = {
        "id": config.id,
        "key": config.key(),
        "source": config.target.source,
        "worker": {"host": platform.node(), "pid": os.getpid()},
        "started": round(started, 3),
    }
    try:
        record.update(_search(config))
    except Exception as exc:
        reason = f"{type(exc).__name__}: {exc}"
        record.update(
            outcome="crashed",
            reason=reason,
            found=False,
            traceback=traceback.format_exc(),
            cause="crashed",
            cause_message=reason,
        )
    record["episode_wall_s"] = round(time.monotonic() - clock, 2)
    record.update(feasibility_of(config))
    profile = record.setdefault("profile_s", {})
    profile["feasibility"] = record.get("feasibility_wall_s", 0.0)
    infeasible = infeasible_first(record)
    if infeasible is not None:
        record.update(cause=infeasible.cause, cause_message=infeasible.message)
    record["worker_peak_rss_mb"] = peak_rss_mb()
    return record


def feasibility_of(config: EpisodeConfig) -> dict[str, Any]:
    """Whether the episode's target can be seen at all, as its record holds it (``feasible``,
    ``infeasible_reason``, ``feasibility``, ``feasibility_wall_s``: this episode's time on it).

    The answer depends on the scene as the episode places the target, the target and the code,
    not on the tree or the seed: it is found once and kept, in this process and in
    ``explored_dir/feasibility/`` for the other workers and reruns. Never raises: an answer that
    cannot be found is ``feasible: None`` with ``feasibility_error``.
    """
    from godhs_bt.episodes import feasibility

    clock = time.monotonic()
    target = config.target
    try:
        scene = target.scene_with_target()
        key = {
            "scene": scene_fingerprint(scene),
            "target": target.target,
            "code": code_fingerprint(),
            **feasibility.SETTINGS,
        }
        folder = config.explored_dir / "feasibility" if config.explored_dir is not None else None
        found = feasibility.remembered(
            key, folder, lambda: feasibility.target_feasibility(scene, target.target, worker_caches())
        )
        out = found.record()
    except Exception as exc:
        out = {"feasible": None, "feasibility_error": f"{type(exc).__name__}: {exc}"}
    out["feasibility_wall_s"] = round(time.monotonic() - clock, 2)
    return out


def release_episode(root: Any) -> None:
    """Let go of what an episode left in the process's global state, so that a worker running
    episode after episode holds none of them: py_trees' blackboard (its values, the floor map
    and clouds among them, and the registrations of the tree's nodes). What its planners
    remember belongs to the caches it was handed (:func:`worker_caches`), bounded."""
    from godhs_bt.bt.runner import reset_blackboard
    from godhs_bt.bt.spec import dispose

    dispose(root)
    reset_blackboard()
    gc.collect()
    _trim_heap()


def _trim_heap() -> None:
    """Hand the heap's free pages back to the system (glibc's ``malloc_trim``): the large arrays
    of a search (a whole home's route lattice, a camera's images) are freed when it ends, but
    the allocator keeps their pages, and a worker's resident memory ratchets up search by search."""
    if platform.system() != "Linux":
        return
    try:
        trim = ctypes.CDLL(None).malloc_trim
    except (OSError, AttributeError):
        # Not glibc (musl, say): nothing to trim with; memory is only not handed back early.
        logger.debug("no malloc_trim in this C library; the heap is not trimmed after a search")
        return
    trim(0)


def _search(config: EpisodeConfig) -> dict[str, Any]:
    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.episodes.explored import fresh_blackboard, restore_robot
    from godhs_bt.metrics import search_summary
    from godhs_bt.params import absolute_key
    from godhs_bt.session import Session

    spec = load_spec(resolve_spec_path(config.tree))
    scene = config.target.scene_with_target()
    entries: dict[str, Any] = {}
    tree = "main"
    explore_figures = None
    explored_now_s = 0.0
    if not config.explore_each:
        if "search" not in spec.trees:
            from godhs_bt.errors import GodhsError

            raise GodhsError(
                f"{spec.source.label}: a search started from an explored home runs the spec's 'search' "
                "tree, and this spec has none (explore in each episode, or add 'explore' and 'search' "
                "trees)",
                choices=spec.trees,
            )
        before = time.monotonic()
        home, explored_now = explored_home(config, spec, scene)
        explored_now_s = round(time.monotonic() - before, 2) if explored_now else 0.0
        explore_figures = home.summary()
        if home.outcome != "succeeded":
            reason = f"the exploration did not finish: {home.reason}"
            return {
                "outcome": "explore_failed",
                "reason": reason,
                "found": False,
                "explore": explore_figures,
                "cause": "explore_failed",
                "cause_message": reason,
            }
        entries.update(fresh_blackboard(home))
        tree = "search"
    # The phrase as the target file wrote it, which the session grounds and logs.
    entries[absolute_key("target")] = config.target.phrase or config.target.target
    # A tree's own draws (random search's orders) take it; a tree that draws nothing ignores it.
    entries[absolute_key("seed")] = config.tree_seed()
    world = _world(scene, config)
    if not config.explore_each:
        restore_robot(world, home)
    kept: list[dict[str, Any]] = []

    def keep(event: dict[str, Any]) -> None:
        if event["event"] in _KEPT or (event["event"] == "write" and event.get("key") == FOUND_KEY):
            kept.append(event)

    session = Session(
        spec,
        tree=tree,
        world=world,
        blackboard=entries,
        llm=config.llm,
        seed=config.seed,
        prompts=config.prompts,
        caches=worker_caches(),
        skip=config.skip,
    )
    session.events.listen(keep)
    try:
        with session:
            result = session.run(max_ticks=config.max_ticks, max_wall_s=config.max_wall_s)
        mapped = _mapped_carriers()
    finally:
        release_episode(session.root)
    summary = search_summary(kept, scene, config.target.target)
    if not config.explore_each:
        # The episode is the search alone: its whole path is the search's.
        summary["search_base_path_m"] = summary.get("base_path_m")
        summary["search_ee_path_m"] = summary.get("ee_path_m")
    errors = [e for e in kept if e["event"] == "error"]
    record: dict[str, Any] = {
        "outcome": result.outcome.value,
        "reason": result.reason,
        **summary,
        "ticks": result.ticks,
        "skipped_ticks": result.skipped_ticks,
        "sim_time_s": round(result.sim_time_s, 2),
        "wall_time_s": round(result.wall_time_s, 2),
        "llm_wall_s": round(result.llm_wall_s, 2),
        "profile_s": {
            "exploring": explored_now_s,
            "ticks": round(result.wall_time_s - result.llm_wall_s, 2),
            "world": round(result.world_wall_s, 2),
            "planning": round(result.planning_wall_s, 2),
            "model": round(result.model_wall_s, 2),
        },
        "reorders": len(result.reorders),
        "errors": len(errors),
        "error_messages": [f"{e.get('node')}: {e.get('message')}" for e in errors[:_ERRORS_KEPT]],
        "explore": explore_figures,
    }
    if result.error is not None:
        record["error"] = result.error
        record["traceback"] = result.traceback
    if not summary["found"]:
        from godhs_bt.episodes.causes import first_cause

        why = first_cause(result.outcome.value, result.reason, kept, scene, config.target.target, mapped)
        record.update(cause=why.cause, cause_message=why.message)
    return record


def _mapped_carriers() -> list[dict[str, Any]] | None:
    """The robot's carrier list as the search left it on the blackboard ({id, model, xy} each);
    None for a tree that keeps none there."""
    import py_trees

    carriers = py_trees.blackboard.Blackboard.storage.get(CARRIER_MAP_KEY)
    instances = getattr(carriers, "instances", None)
    if not isinstance(instances, Mapping):
        return None
    return [
        {"id": ident, "model": instance.label, "xy": [float(v) for v in instance.center[:2]]}
        for ident, instance in instances.items()
    ]


__all__ = [
    "EpisodeConfig",
    "explored_home",
    "feasibility_of",
    "peak_rss_mb",
    "release_episode",
    "run_episode",
    "worker_caches",
]
