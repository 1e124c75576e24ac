"""Many search episodes in parallel worker processes, each record stored as it finishes.

Each episode runs in a worker process (pybullet and py_trees' blackboard are per process), at
most ``workers`` at a time. Episodes of one home wait for the first of them, which explores it
(:mod:`godhs_bt.episodes.explored`), so that no home is explored twice. A worker that dies (killed,
out of memory, a crash of the simulator) loses only its running episode, recorded as
``worker_died`` (a rerun runs it again); a new worker takes the next one.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import signal
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from godhs_bt.episodes.run import EpisodeConfig, run_episode
from godhs_bt.episodes.store import EpisodeStore

_log = logging.getLogger(__name__)


def _executor(workers: int) -> ProcessPoolExecutor:
    from godhs_bt.deps import one_blas_thread

    # A worker per core: their BLAS threads would only take turns with the other workers.
    one_blas_thread()
    # Spawned, not forked: a fork would copy whatever the scheduling process has loaded and opened.
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


def run_episodes(
    configs: Sequence[EpisodeConfig],
    store: EpisodeStore,
    workers: int = 1,
    home_of: Callable[[EpisodeConfig], str] | None = None,
    on_record: Callable[[dict[str, Any], int, int], None] | None = None,
    on_start: Callable[[EpisodeConfig], None] | None = None,
    work: Callable[[EpisodeConfig], dict[str, Any]] = run_episode,
) -> list[dict[str, Any]]:
    """Run the episodes not yet in ``store`` and store each record as it comes.

    Args:
        configs: the episodes, in the order to start them.
        store: the episode store; episodes it holds as finished are skipped.
        workers: worker processes at most.
        home_of: the home an episode starts from (episodes of one home wait for the first of them
            to have explored it); None when each episode is on its own.
        on_record: called with each new record, the number finished so far and the number to run.
        on_start: called with each episode as it is handed to a worker.
        work: what a worker does with an episode (a module-level function, so that it can be sent
            to a spawned process).

    Returns:
        The records of every episode of ``configs``, from the store, in their order.
    """
    if workers < 1:
        raise ValueError("workers must be at least 1")
    todo = [config for config in configs if not store.finished(config.id)]
    total, done = len(todo), 0
    ready: set[str] = set()
    claimed: set[str] = set()
    running: dict[Future[dict[str, Any]], EpisodeConfig] = {}
    executor = _executor(workers) if todo else None

    def startable(config: EpisodeConfig) -> bool:
        home = home_of(config) if home_of is not None else None
        return home is None or home in ready or home not in claimed

    def finish(record: dict[str, Any]) -> None:
        nonlocal done
        store.add(record)
        done += 1
        if on_record is not None:
            on_record(record, done, total)

    def lost(config: EpisodeConfig, reason: str) -> None:
        if home_of is not None:
            claimed.discard(home_of(config))
        finish(_died(config, reason))

    def renew() -> ProcessPoolExecutor:
        # Every episode of a broken pool is lost with it, but for those that finished before it
        # broke: record them, start a new pool.
        for future, config in list(running.items()):
            record = None
            if future.done():
                with contextlib.suppress(Exception):
                    record = future.result()
            if record is None:
                lost(config, "its worker pool broke when another worker died")
            else:
                if home_of is not None:
                    ready.add(home_of(config))
                finish(record)
        running.clear()
        assert executor is not None
        executor.shutdown(wait=False, cancel_futures=True)
        _log.warning("a worker process died; starting new workers for the episodes left")
        return _executor(workers)

    previous = _interrupt_on_terminate()
    try:
        while todo or running:
            assert executor is not None
            while len(running) < workers:
                chosen = next((c for c in todo if startable(c)), None)
                if chosen is None:
                    break
                todo.remove(chosen)
                if home_of is not None:
                    claimed.add(home_of(chosen))
                try:
                    future = executor.submit(work, chosen)
                except BrokenProcessPool:
                    # A worker died after the last wait: this episode never started.
                    todo.insert(0, chosen)
                    if home_of is not None:
                        claimed.discard(home_of(chosen))
                    executor = renew()
                    continue
                if on_start is not None:
                    on_start(chosen)
                running[future] = chosen
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            broken = False
            for future in finished:
                config = running.pop(future)
                try:
                    record = future.result()
                except BrokenProcessPool:
                    broken = True
                    lost(config, "its worker process died (killed, or out of memory)")
                    continue
                except Exception as exc:  # the record could not come back (it would not pickle)
                    lost(config, f"its record could not be returned: {type(exc).__name__}: {exc}")
                    continue
                if home_of is not None:
                    ready.add(home_of(config))
                finish(record)
            if broken:
                executor = renew()
    finally:
        if executor is not None:
            _stop(executor)
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    kept = (store.get(config.id) for config in configs)
    return [found for found in kept if found is not None]


def _died(config: EpisodeConfig, reason: str) -> dict[str, Any]:
    return {
        "id": config.id,
        "key": config.key(),
        "source": config.target.source,
        "outcome": "worker_died",
        "reason": f"the episode did not finish: {reason}",
        "found": False,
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
    """Shut the pool down; on an interrupt, stop its workers at once instead of letting them finish."""
    processes = list(getattr(executor, "_processes", {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)


__all__ = ["run_episodes"]
