"""Many search episodes in parallel workers, each record stored as it finishes.

One scheduler (:func:`run_episodes`) for every executor: it hands episodes to :class:`Workers`,
local processes (:class:`LocalWorkers`, the default) or a Ray cluster
(:class:`~godhs_bt.episodes.ray_pool.RayWorkers`), at most as many at once as they have slots,
and stores each record the moment it comes back. What it decides is the same for both, so the
same episodes give the same records wherever they run:

* Episodes of one home wait for the first of them, which explores it
  (:mod:`godhs_bt.episodes.explored`), so that no home is explored twice.
* A worker that frees up takes the next episode of the home it ran last, when one can start,
  before the first episode of the list: a worker keeps what it learnt of a home (its explored
  maps, the plans of its features, :class:`~godhs_bt.caches.Caches`), which a worker new to the
  home would make again. Which worker runs an episode never changes its record.
* A worker that dies (``kill -9``, out of memory, a crash of the simulator, a Ray node lost) loses
  only the episode it was running, which is run again (``retries`` times; then it is recorded as
  ``worker_died``, which a rerun of the sweep runs again). A finished episode is stored once and
  never run again.
* Each record says where and how long it ran: ``worker`` (host, process, executor), ``attempt``,
  ``started`` and ``episode_wall_s``.

Local workers are one single-process pool each, not one pool of many: Python's process pool
fails every running task when one of its processes dies, and a kill would cost the episodes of
its neighbours too.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import signal
import threading
from collections.abc import Callable, Collection, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from godhs_bt.episodes.run import EpisodeConfig, run_episode
from godhs_bt.episodes.store import EpisodeStore

_log = logging.getLogger(__name__)

# How many times an episode whose worker died is run again within one sweep.
RETRIES = 2


class WorkerLost(Exception):
    """An episode's worker ended before the episode did; ``again``: whether a rerun may finish it."""

    def __init__(self, reason: str, again: bool = True) -> None:
        super().__init__(reason)
        self.reason = reason
        self.again = again


class Workers(Protocol):
    """Where episodes run. ``name`` goes into each record; ``slots`` episodes run at once.

    A pool that knows which worker its next :meth:`submit` runs on says so with a method
    ``free_slot()`` (that worker, any hashable, or None), as :class:`LocalWorkers` does: the
    scheduler then gives that worker the home it ran last. Without one, episodes go in order.
    """

    name: str
    slots: int

    def submit(self, config: EpisodeConfig) -> Any:
        """Start ``config`` on a free slot; a handle to wait for."""

    def wait(self, handles: Collection[Any]) -> list[Any]:
        """Block until at least one of ``handles`` has finished; the finished ones."""

    def result(self, handle: Any) -> dict[str, Any]:
        """The record of a finished handle; :class:`WorkerLost` when its worker died."""

    def close(self, interrupted: bool) -> None:
        """Let go of the workers (at once, stopping what runs, when ``interrupted``)."""


class LocalWorkers:
    """``workers`` local processes, spawned (not forked: a fork would copy whatever the scheduling
    process has loaded and opened), each running ``work`` on one episode at a time."""

    name = "local"

    def __init__(self, workers: int, work: Callable[[EpisodeConfig], dict[str, Any]] = run_episode) -> None:
        from godhs_bt.deps import one_blas_thread

        if workers < 1:
            raise ValueError("workers must be at least 1")
        # A worker per core: their BLAS threads would only take turns with the other workers.
        one_blas_thread()
        self.slots = workers
        self._work = work
        self._pools: list[ProcessPoolExecutor | None] = [None] * workers
        self._busy: dict[Future[dict[str, Any]], int] = {}

    def _pool(self, index: int) -> ProcessPoolExecutor:
        pool = self._pools[index]
        if pool is None:
            context = multiprocessing.get_context("spawn")
            pool = self._pools[index] = ProcessPoolExecutor(max_workers=1, mp_context=context)
        return pool

    def free_slot(self) -> int | None:
        """The worker the next :meth:`submit` runs on: the first one idle (None when all are busy)."""
        busy = set(self._busy.values())
        return next((i for i in range(self.slots) if i not in busy), None)

    def submit(self, config: EpisodeConfig) -> Future[dict[str, Any]]:
        index = self.free_slot()
        if index is None:
            raise RuntimeError("every local worker is busy")
        try:
            future = self._pool(index).submit(self._work, config)
        except BrokenProcessPool:
            # Its process died after its last episode: a new one takes this episode.
            self._renew(index)
            future = self._pool(index).submit(self._work, config)
        self._busy[future] = index
        return future

    def _renew(self, index: int) -> None:
        pool = self._pools[index]
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
        self._pools[index] = None

    def wait(self, handles: Collection[Any]) -> list[Any]:
        finished, _ = wait(handles, return_when=FIRST_COMPLETED)
        return list(finished)

    def result(self, handle: Any) -> dict[str, Any]:
        index = self._busy.pop(handle)
        try:
            record: dict[str, Any] = handle.result()
        except BrokenProcessPool:
            self._renew(index)
            raise WorkerLost("its worker process died (killed, or out of memory)") from None
        except Exception as exc:  # the record could not come back (it would not pickle): so again
            raise WorkerLost(
                f"its record could not be returned: {type(exc).__name__}: {exc}", again=False
            ) from None
        return record

    def close(self, interrupted: bool) -> None:
        for index, pool in enumerate(self._pools):
            if pool is None:
                continue
            if interrupted:
                _stop(pool)
            else:
                pool.shutdown(wait=True)
            self._pools[index] = None


def run_episodes(
    configs: Sequence[EpisodeConfig],
    store: EpisodeStore,
    workers: int | Workers = 1,
    home_of: Callable[[EpisodeConfig], str] | None = None,
    on_record: Callable[[dict[str, Any], int, int], None] | None = None,
    on_start: Callable[[EpisodeConfig], None] | None = None,
    work: Callable[[EpisodeConfig], dict[str, Any]] = run_episode,
    retries: int = RETRIES,
) -> list[dict[str, Any]]:
    """Run the episodes not yet in ``store`` and store each record as it comes.

    Args:
        configs: the episodes, in the order to start them.
        store: the episode store; episodes it holds as finished are skipped.
        workers: a number of local worker processes, or the :class:`Workers` to run on (they are
            closed at the end).
        home_of: the home an episode starts from (episodes of one home wait for the first of them
            to have explored it); None when each episode is on its own.
        on_record: called with each new record, the number finished so far and the number to run.
        on_start: called with each episode as it is handed to a worker.
        work: what a local worker does with an episode (a module-level function, so that it can
            be sent to a spawned process); with :class:`Workers` given, theirs.
        retries: how many times an episode whose worker died is run again.

    Returns:
        The records of every episode of ``configs``, from the store, in their order.
    """
    todo = [config for config in configs if not store.finished(config.id)]
    total, done = len(todo), 0
    if isinstance(workers, int):
        if workers < 1:
            raise ValueError("workers must be at least 1")
        pool: Workers | None = LocalWorkers(workers, work) if todo else None
    else:
        pool = workers
    ready: set[str] = set()
    claimed: set[str] = set()
    attempts: dict[str, int] = {}
    running: dict[Any, EpisodeConfig] = {}

    # The home each worker ran last (see the module docstring).
    slot_home: dict[Any, str] = {}

    def startable(config: EpisodeConfig) -> bool:
        home = home_of(config) if home_of is not None else None
        return home is None or home in ready or home not in claimed

    def choose(slot: Any) -> EpisodeConfig | None:
        last = slot_home.get(slot) if slot is not None else None
        if last is not None and home_of is not None:
            same = next((c for c in todo if home_of(c) == last and startable(c)), None)
            if same is not None:
                return same
        return next((c for c in todo if startable(c)), None)

    def finish(record: dict[str, Any], config: EpisodeConfig) -> None:
        nonlocal done
        record["attempt"] = attempts.get(config.id, 1)
        store.add(record)
        done += 1
        if on_record is not None:
            on_record(record, done, total)

    previous = _interrupt_on_terminate()
    interrupted = True
    free_slot = getattr(pool, "free_slot", None)
    try:
        while todo or running:
            assert pool is not None
            while len(running) < pool.slots:
                slot = free_slot() if free_slot is not None else None
                chosen = choose(slot)
                if chosen is None:
                    break
                todo.remove(chosen)
                if home_of is not None:
                    claimed.add(home_of(chosen))
                    if slot is not None:
                        slot_home[slot] = home_of(chosen)
                attempts[chosen.id] = attempts.get(chosen.id, 0) + 1
                running[pool.submit(chosen)] = chosen
                if on_start is not None:
                    on_start(chosen)
            for handle in pool.wait(list(running)):
                config = running.pop(handle)
                try:
                    record = pool.result(handle)
                except WorkerLost as lost:
                    if home_of is not None:
                        # Its exploration may not have been kept: the next of the home explores.
                        claimed.discard(home_of(config))
                    if lost.again and attempts[config.id] <= retries:
                        _log.warning(
                            "episode %s (%s): %s; running it again",
                            config.id,
                            config.target.source,
                            lost.reason,
                        )
                        todo.insert(0, config)
                    else:
                        finish(_died(config, lost.reason, pool.name), config)
                    continue
                if home_of is not None:
                    ready.add(home_of(config))
                record.setdefault("worker", {})["executor"] = pool.name
                finish(record, config)
        interrupted = False
    finally:
        if pool is not None:
            pool.close(interrupted)
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    kept = (store.get(config.id) for config in configs)
    return [found for found in kept if found is not None]


def _died(config: EpisodeConfig, reason: str, executor: str) -> dict[str, Any]:
    return {
        "id": config.id,
        "key": config.key(),
        "source": config.target.source,
        "outcome": "worker_died",
        "reason": f"the episode did not finish: {reason}",
        "found": False,
        "worker": {"executor": executor},
    }


def _interrupt_on_terminate() -> Any:
    """Make SIGTERM (``kill``, a job scheduler's stop) an interrupt while the pool runs, so that its
    workers are stopped with it rather than left running on their own; the handler it replaced,
    None off the main thread (where no handler can be set)."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def interrupt(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt(f"stopped by signal {signum}")

    return signal.signal(signal.SIGTERM, interrupt)


def _stop(executor: ProcessPoolExecutor) -> None:
    """Shut a pool down at once, stopping its worker instead of letting it finish."""
    processes = list(getattr(executor, "_processes", {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        with contextlib.suppress(Exception):
            process.join(timeout=5)


__all__ = ["RETRIES", "LocalWorkers", "WorkerLost", "Workers", "run_episodes"]
