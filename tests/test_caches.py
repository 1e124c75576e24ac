"""Caches with an owner: what the planners remember belongs to a session's Caches, never to a
module, so that two sessions in one process share nothing."""

from __future__ import annotations

import concurrent.futures
import dataclasses
import importlib
import pkgutil
import threading
from types import ModuleType

import numpy as np
import pytest

from godhs_bt.caches import Caches
from godhs_bt.capabilities import FloorMap
from godhs_bt.planning.memo import Memo
from godhs_bt.session import Session
from godhs_bt.testing import ScriptedLLM

ROOT = "sequence: {name: Steps, memory: true, children: [{SetBlackboard: {key: '{flag}', value: 1}}]}"


def _spec() -> object:
    from godhs_bt.bt.spec import loads_spec

    return loads_spec(f"trees:\n  main:\n    root:\n      {ROOT}\n", label="<test>")


def _corridor() -> FloorMap:
    """A 4 m x 1 m corridor of free floor, walled round."""
    r = 0.05
    x, y = np.meshgrid((np.arange(100) + 0.5) * r, (np.arange(40) + 0.5) * r, indexing="ij")
    free = (x > 0.2) & (x < 4.8) & (y > 0.2) & (y < 1.8)
    return FloorMap(~free, free, (0, 0), r)


def test_two_sessions_share_no_route_no_plan_and_close_on_their_own() -> None:
    from godhs_bt.navigation.routes import ch_route
    from godhs_bt.planning.plan_memo import PlanMemo

    one = Session(_spec(), llm=ScriptedLLM([]))
    other = Session(_spec(), llm=ScriptedLLM([]))
    try:
        mine, theirs = one.services.caches, other.services.caches
        assert mine is not theirs
        floor = _corridor()
        legs = ch_route(floor, None, (1.0, 1.0, 0.0), (4.0, 1.0, 0.0), caches=mine)
        assert legs[-1][1] == (4.0, 1.0, 0.0)
        assert len(mine.routes) == 1 and len(theirs.routes) == 0
        assert len(mine.robot_models) == 1 and len(theirs.robot_models) == 0
        assert isinstance(mine.plans, PlanMemo)
        made = mine.plans.ee_plan("a feature", lambda: _Plan(pool=object()))
        mine.plans.ch_plan(made, "its inputs", lambda ee: (ee, {"ch": [1]}))
        assert mine.plans.pairs.get("a feature") is not None and theirs.plans.pairs.get("a feature") is None
        mine.pool().submit(int).result()
        one.close()
        # Closing one leaves the other working: its threads, its caches.
        assert theirs.pool().submit(lambda: 2 + 2).result() == 4
        assert other.run(max_ticks=10).outcome.value == "succeeded"
        assert ch_route(floor, None, (1.0, 1.0, 0.0), (4.0, 1.0, 0.0), caches=theirs) == legs
    finally:
        one.close()
        other.close()


@dataclasses.dataclass
class _Plan:
    """Stands in for an EE plan in the plan memo."""

    pool: object | None = None

    def copy(self) -> _Plan:
        return dataclasses.replace(self)


def _modules() -> list[ModuleType]:
    """Every module of godhs_bt, godhs_bt.behaviours and godhs_bt.sim that imports here: those that
    need an optional dependency this machine lacks are left out."""
    import godhs_bt

    found: list[ModuleType] = []
    for package in ("godhs_bt", "godhs_bt.behaviours", "godhs_bt.sim"):
        root = importlib.import_module(package)
        found.append(root)
        for info in pkgutil.walk_packages(root.__path__, prefix=f"{package}."):
            if info.name.endswith("__main__"):
                continue
            try:
                found.append(importlib.import_module(info.name))
            except ModuleNotFoundError as exc:
                if exc.name is None or exc.name.split(".")[0] == godhs_bt.__name__:
                    raise
    return found


def test_no_module_holds_a_memo_a_thread_pool_or_thread_local_state() -> None:
    # A module-level cache is shared by every session of a process, and lives as long as the
    # process: each cache belongs to a Caches (or a session's services) instead.
    local = type(threading.local())
    held = [
        f"{module.__name__}.{name}"
        for module in _modules()
        for name, value in vars(module).items()
        if isinstance(value, (Memo, concurrent.futures.ThreadPoolExecutor, local))
    ]
    assert held == []


def test_caches_are_built_light_and_start_their_threads_on_first_use() -> None:
    caches = Caches()
    assert caches._pool is None
    pool = caches.pool()
    assert caches.pool() is pool
    caches.close()
    assert caches._pool is None
    with pytest.raises(RuntimeError):
        pool.submit(int)
    assert caches.pool() is not pool
    caches.close()
