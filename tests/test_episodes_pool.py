"""Episodes in worker processes: stored as they finish, a dead worker loses only its episode, a
rerun skips what finished, and the episodes of one home wait for the one exploring it."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path
from typing import Any

from godhs_bt.episodes.pool import run_episodes
from godhs_bt.episodes.run import EpisodeConfig, run_episode
from godhs_bt.episodes.store import EpisodeStore
from godhs_bt.episodes.targets import SearchTarget


def _config(target: str, scene: str = "studio") -> EpisodeConfig:
    return EpisodeConfig(tree="godhs", target=SearchTarget(scene, Path(f"{scene}.yaml"), target))


# What the workers do instead of searching (module-level: they are sent to spawned processes).
def _quick(config: EpisodeConfig) -> dict[str, Any]:
    started = time.time()
    if config.target.target == "die":
        os._exit(9)  # as a kill -9 or the out-of-memory killer would end it
    time.sleep(0.3)
    return {"id": config.id, "key": config.key(), "outcome": "succeeded", "found": True,
            "started": started, "ended": time.time(), "pid": os.getpid()}  # fmt: skip


def test_a_dead_worker_loses_only_its_episode_and_a_rerun_runs_only_that_one(tmp_path: Path) -> None:
    configs = [_config("orange"), _config("die"), _config("milk"), _config("plate")]
    store = EpisodeStore(tmp_path)
    seen: list[tuple[str, int, int]] = []
    records = run_episodes(
        configs,
        store,
        workers=2,
        work=_quick,
        on_record=lambda r, done, total: seen.append((r["id"], done, total)),
    )
    outcomes = {r["key"]["target"]: r["outcome"] for r in records}
    assert outcomes["die"] == "worker_died"
    assert [done for _, done, _ in seen] == list(range(1, len(seen) + 1)) and seen[-1][2] == 4
    # An episode beside the dead one in the broken pool may be lost with it, never a finished one.
    assert outcomes["orange"] in ("succeeded", "worker_died")
    assert sum(o == "succeeded" for o in outcomes.values()) >= 2
    finished = {c.id for c in configs if store.finished(c.id)}
    rerun: list[str] = []
    again = run_episodes(
        [c for c in configs if c.target.target != "die"], EpisodeStore(tmp_path), workers=2, work=_quick,
        on_start=lambda c: rerun.append(c.id),
    )  # fmt: skip
    assert not set(rerun) & finished  # what finished is never run again
    assert all(r["outcome"] == "succeeded" for r in again) and len(again) == 3


def _slow(config: EpisodeConfig) -> dict[str, Any]:
    # The worker says who it is in the folder the scene path names, then works for a minute.
    (config.target.scene_path / f"{os.getpid()}.pid").write_text("")
    time.sleep(60)
    return {"id": config.id, "key": config.key(), "outcome": "succeeded", "found": True}


def test_a_benchmark_stopped_with_sigterm_stops_its_workers_too(tmp_path: Path) -> None:
    import signal
    import threading

    import pytest

    configs = [
        EpisodeConfig(tree="godhs", target=SearchTarget("studio", tmp_path, target))
        for target in ("orange", "milk")
    ]
    timer = threading.Timer(5.0, os.kill, (os.getpid(), signal.SIGTERM))
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        run_episodes(configs, EpisodeStore(tmp_path / "store"), workers=2, work=_slow)
    timer.cancel()
    assert time.monotonic() - started < 30  # not the minute the episodes would have taken
    pids = [int(p.stem) for p in tmp_path.glob("*.pid")]
    assert pids
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(pid) for pid in pids):
        time.sleep(0.1)
    assert not any(_alive(pid) for pid in pids)
    # The handler it replaced is back.
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie (ended, not yet reaped) counts as ended.
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().split()[2] != "Z"
    except FileNotFoundError:
        return False


def test_the_episodes_of_a_home_wait_for_the_first_of_them(tmp_path: Path) -> None:
    configs = [_config("orange", "flat"), _config("milk", "flat"), _config("plate", "studio")]
    home = {c.id: c.target.scene for c in configs}
    started: list[str] = []
    records = run_episodes(
        configs, EpisodeStore(tmp_path), workers=2, work=_quick, home_of=lambda c: home[c.id],
        on_start=lambda c: started.append(c.target.target),
    )  # fmt: skip
    # The second worker takes the studio's episode, not the flat's second, while the flat is explored.
    assert started[:2] == ["orange", "plate"]
    by_target = {r["key"]["target"]: r for r in records}
    assert by_target["milk"]["started"] >= by_target["orange"]["ended"]


class InTurnWorkers:
    """Two workers whose episodes all take as long: they finish in the order they started. The
    scheduler's boundary, without processes, so that the order is the test's and not the machine's."""

    name = "in-turn"
    slots = 2

    def __init__(self) -> None:
        self.running: list[tuple[int, EpisodeConfig]] = []
        self.ran: list[tuple[int, str]] = []

    def free_slot(self) -> int | None:
        busy = {slot for slot, _ in self.running}
        return next((slot for slot in range(self.slots) if slot not in busy), None)

    def submit(self, config: EpisodeConfig) -> Any:
        slot = self.free_slot()
        assert slot is not None
        self.running.append((slot, config))
        self.ran.append((slot, config.target.scene))
        return self.running[-1]

    def wait(self, handles: Any) -> list[Any]:
        return [self.running[0]]

    def result(self, handle: Any) -> dict[str, Any]:
        self.running.remove(handle)
        config = handle[1]
        return {"id": config.id, "key": config.key(), "outcome": "succeeded", "found": True}

    def close(self, interrupted: bool) -> None:
        pass


def test_a_worker_keeps_to_the_home_it_ran_last(tmp_path: Path) -> None:
    flat = [_config(t, "flat") for t in ("orange", "milk", "plate")]
    studio = [_config(t, "studio") for t in ("cup", "book", "pen")]
    home = {c.id: c.target.scene for c in flat + studio}
    workers = InTurnWorkers()
    run_episodes(flat + studio, EpisodeStore(tmp_path), workers=workers, home_of=lambda c: home[c.id])
    # In list order the worker freed after the studio's first search would take the flat's third:
    # both workers would then plan the flat.
    assert workers.ran == [(0, "flat"), (1, "studio"), (0, "flat"), (1, "studio"), (0, "flat"), (1, "studio")]


def test_an_episode_that_cannot_run_is_a_record_with_its_traceback_not_an_exception() -> None:
    record = run_episode(EpisodeConfig(tree="no_such_tree", target=_config("orange").target))
    assert record["outcome"] == "crashed" and not record["found"]
    assert "no_such_tree" in record["reason"] and "Traceback" in record["traceback"]
    assert record["worker"]["pid"] == os.getpid() and record["worker_peak_rss_mb"] > 0


def kill_once_started(folder: Path, target: str, timeout_s: float = 60.0) -> threading.Thread:
    """A thread that waits for the first worker to start ``target``'s episode in ``folder`` (see
    godhs_bt.testing.episodes) and kills that process with SIGKILL, once."""

    def watch() -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            started = sorted(folder.glob(f"{target}-*.started"))
            if started:
                os.kill(int(started[0].stem.rsplit("-", 1)[1]), signal.SIGKILL)
                return
            time.sleep(0.05)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


def stand_in_configs(folder: Path, targets: tuple[str, ...]) -> list[EpisodeConfig]:
    return [EpisodeConfig(tree="godhs", target=SearchTarget("studio", folder, t)) for t in targets]


def check_killed_worker_loses_nothing(tmp_path: Path, workers: Any) -> list[dict[str, Any]]:
    """Kill the worker of a slow episode mid-episode: it is run again; every episode is stored
    once; a rerun of the sweep runs nothing."""
    from godhs_bt.testing.episodes import stand_in_episode

    targets = ("orange", "slow_victim", "milk", "plate", "cup")
    configs = stand_in_configs(tmp_path, targets)
    store = EpisodeStore(tmp_path / "store")
    killer = kill_once_started(tmp_path, "slow_victim")
    seen: list[tuple[str, int, int]] = []
    records = run_episodes(
        configs, store, workers=workers, work=stand_in_episode, on_record=lambda r, d, t: seen.append((r["id"], d, t))
    )  # fmt: skip
    killer.join()
    assert len(list(tmp_path.glob("slow_victim-*.started"))) == 2  # killed once, run again
    by_target = {r["key"]["target"]: r for r in records}
    assert all(r["outcome"] == "found" for r in records) and set(by_target) == set(targets)
    assert by_target["slow_victim"]["attempt"] == 2
    assert all(by_target[t]["attempt"] == 1 for t in targets if t != "slow_victim")
    # Each finished once: one line each in the store, one report each.
    lines = (tmp_path / "store" / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == len(targets) and [d for _, d, _ in seen] == [1, 2, 3, 4, 5]
    rerun: list[str] = []
    run_episodes(configs, EpisodeStore(tmp_path / "store"), workers=1, work=stand_in_episode,
                 on_start=lambda c: rerun.append(c.id))  # fmt: skip
    assert rerun == []
    return records


def test_a_local_worker_killed_mid_episode_loses_only_that_episode_which_runs_again(tmp_path: Path) -> None:
    records = check_killed_worker_loses_nothing(tmp_path, workers=2)
    assert {r["worker"]["executor"] for r in records} == {"local"}
    # The neighbour's episodes were not lost with the killed one: each ran once.
    assert sum(r["attempt"] for r in records) == len(records) + 1
