"""Running a tree: tick, advance the world, log, until an outcome.

An :class:`Episode` owns one run of a tree in a world. Each :meth:`Episode.step`
ticks the tree once and then advances the world by one tick period, so motion
started in a tick happens between ticks. :meth:`Episode.run` steps until the
root succeeds (outcome ``found`` when the search wrote what it found to
``/found``, ``succeeded`` otherwise), fails (``exhausted``), a budget runs out
(``budget``: ticks or wall-clock seconds, so every run ends), it is interrupted
(``interrupted``: Ctrl-C, SIGTERM, :meth:`Episode.interrupt`) or a behaviour
raises (``error``); it advances the world only between ticks, never after the
last one, and stops a tree still running at the end, so that its behaviours
clean up in ``terminate``. Status changes, reorders, logged writes, errors and
the robot's path (:mod:`godhs_bt.bt.path_record`) go to the episode's
:class:`~godhs_bt.events.Events`, to which the JSON-lines log and the live
status view listen.

Ticks are paced, as py_trees' ``tick_tock(period_ms)`` paces them, so that a tick
budget and a wall-clock timeout mean the same thing: without a world the runner
sleeps to ``rate_hz``; with one, a tick is one tick period of the world's time,
run as fast as the world computes it. While a language-model query is pending,
``llm_time`` says what the world's time does:

* ``wall`` (the default): it advances in step with the wall clock, one tick period
  per tick period of real time, as on a robot that stands still while the model
  thinks (a 2 s answer costs 2 s of sim time, however fast the simulation runs);
* ``paused``: it stands still (the ticks go on at the world's tick period in real time);

in both, the tick after an answer comes as soon as the answer does (a planner done in
10 ms costs one tick period of sim time and 10 ms of wall time, not a period of each);
* ``free``: it runs at simulation speed.

Ticks in which the tree only waits for the world (a motion under way, and nothing pending) are
skipped: :meth:`Episode.run` advances the world tick by tick without ticking the tree until a
wait ends, counting the ticks and sampling the path as it does when ticking
(:mod:`godhs_bt.bt.skipping`; ``skip=False`` ticks every tick).

Behaviours must not block a tick: budgets and interrupts are checked between
ticks and cannot interrupt one.
"""

from __future__ import annotations

import enum
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import py_trees

from godhs_bt.bt.path_record import PathRecorder
from godhs_bt.bt.skipping import waits_of
from godhs_bt.errors import GodhsError
from godhs_bt.events import EpisodeEnd, EpisodeStart, Error, Events, Reordering
from godhs_bt.services import Services
from godhs_bt.vocabulary import FOUND_KEY
from godhs_bt.world import World

Status = py_trees.common.Status

# Status names as the episode log writes them; looked up per status change, every tick.
_STATUS_TEXT = {status: status.name.lower() for status in Status}


# What the world's time does while a language-model query is pending (see the module docstring).
LLM_TIMES = ("wall", "paused", "free")
# The blackboard entry a search writes what it found to; a tree that succeeds with it set found it.


class Outcome(str, enum.Enum):
    """How an episode ended."""

    FOUND = "found"
    SUCCEEDED = "succeeded"
    EXHAUSTED = "exhausted"
    BUDGET = "budget"
    INTERRUPTED = "interrupted"
    ERROR = "error"

    @property
    def exit_code(self) -> int:
        """The CLI's exit code: 0 success, 1 ended without success, 3 internal error, 130 interrupted."""
        return _EXIT_CODES[self]


_EXIT_CODES = {
    Outcome.FOUND: 0,
    Outcome.SUCCEEDED: 0,
    Outcome.EXHAUSTED: 1,
    Outcome.BUDGET: 1,
    Outcome.ERROR: 3,
    # 128 + SIGINT, as a shell reports a program that Ctrl-C ended.
    Outcome.INTERRUPTED: 130,
}


@dataclass
class EpisodeResult:
    """The outcome of a run and its counts."""

    outcome: Outcome
    ticks: int
    sim_time_s: float
    wall_time_s: float
    reason: str
    error: str | None = None
    traceback: str | None = None
    reorders: list[dict[str, Any]] = field(default_factory=list)
    # The error was a GodhsError (a bad setting, a missing world), not a bug in a behaviour.
    user_error: bool = False
    # Time spent with a language-model query pending: wall-clock and the world's [s].
    llm_wall_s: float = 0.0
    llm_sim_s: float = 0.0
    # The wall-clock time of llm_wall_s by what was pending: the model or only a planner
    # (Services.waiting_for), and the wall-clock time the world took to advance [s].
    model_wall_s: float = 0.0
    planning_wall_s: float = 0.0
    world_wall_s: float = 0.0
    # Ticks in which the tree only waited for the world, advanced without ticking it (skipping).
    skipped_ticks: int = 0


def reset_blackboard(entries: Mapping[str, Any] | None = None) -> None:
    """Empty py_trees' (process-wide) blackboard and write ``entries`` (absolute key -> value).

    Only the values go: the clients of trees already built keep their registrations.
    """
    py_trees.blackboard.Blackboard.storage.clear()
    for key, value in (entries or {}).items():
        py_trees.blackboard.Blackboard.set(key, value)


def tree_keys(root: py_trees.behaviour.Behaviour) -> set[str]:
    """The absolute blackboard keys the nodes of a tree read or write (as they registered them)."""
    keys: set[str] = set()
    for node in root.iterate():
        for client in getattr(node, "blackboards", []):
            keys |= set(client.read) | set(client.write) | set(client.exclusive)
    return keys


class Episode:
    """One run of a tree in a world.

    Args:
        root: the tree's root node (built from a spec or by hand).
        world: the world advanced between ticks, or None for a tree that needs none.
        blackboard: initial blackboard entries (absolute key -> value); the blackboard is
            cleared first, since py_trees keeps one per process.
        services: what the nodes get besides the world (the language model, ...), handed to
            every node's ``setup`` as ``services``.
        events: the event stream; a new one by default. Add listeners before :meth:`setup`.
        rate_hz: the tick rate of :meth:`run` without a world (None: as fast as it goes).
        llm_time: what the world's time does while a query is pending: wall, paused or free.
        skip: let :meth:`run` skip the ticks in which the tree only waits for the world
            (:mod:`godhs_bt.bt.skipping`); False ticks the tree at every tick period.

    Raises:
        GodhsError: a rate that is not a positive number, an unknown ``llm_time``.
    """

    def __init__(
        self,
        root: py_trees.behaviour.Behaviour,
        world: World | None = None,
        blackboard: Mapping[str, Any] | None = None,
        services: Services | None = None,
        events: Events | None = None,
        rate_hz: float | None = None,
        llm_time: str = "wall",
        skip: bool = True,
    ) -> None:
        if rate_hz is not None and not (isinstance(rate_hz, (int, float)) and 0 < rate_hz < float("inf")):
            raise GodhsError(
                f"the tick rate must be a number of ticks per second more than 0, got {rate_hz!r}"
            )
        if llm_time not in LLM_TIMES:
            raise GodhsError(f"unknown llm_time {llm_time!r}", choices=LLM_TIMES)
        self.rate_hz = rate_hz
        self.llm_time = llm_time
        self.skip = skip
        # The ticks run() skipped, and the nodes the last tick reached.
        self.skipped_ticks = 0
        self._ticked: set[py_trees.behaviour.Behaviour] = set()
        self._interrupted: str | None = None
        self.root = root
        self.world = world
        self.events = events or Events()
        self.tree = py_trees.trees.BehaviourTree(root)
        self.ticks = 0
        self._initial = dict(blackboard or {})
        self.services = services or Services()
        # Each node's status after the last tick, with the parent path and name its path was built from.
        self._statuses: dict[py_trees.behaviour.Behaviour, tuple[Status, str | None, str, str]] = {}
        self._is_setup = False
        self._advance_due = False
        # The wall-clock time spent advancing the world [s] (the run's profile).
        self.world_wall_s = 0.0
        # From the events, not from the nodes: the children of a ranked expansion (and the
        # expansions nested in them) are dropped and rebuilt while the tree runs.
        self._reorders: list[dict[str, Any]] = []
        self.events.listen(self._keep_reorder)
        self._path = PathRecorder(world, self.events)

    def setup(self) -> None:
        """Reset the blackboard and hand the world, events and services to every node."""
        reset_blackboard(self._initial)
        self.tree.setup(world=self.world, events=self.events, services=self.services)
        self._is_setup = True

    def step(self, advance: bool = True) -> Status:
        """Tick the tree once, record what changed, then advance the world by one tick period.

        The world advances only while the tree is RUNNING. With ``advance=False`` the
        advance is left due and made at the start of the next step, so that a run's
        last tick is not followed by one.
        """
        if not self._is_setup:
            self.setup()
        self._advance_world()
        self.ticks += 1
        self.events.tick = self.ticks
        self.events.sim_time_s = self.world.sim_time_s if self.world is not None else 0.0
        # The root's tick, not py_trees' BehaviourTree.tick: that walks the whole tree once more
        # after every tick for visitors, and no visitor is used here; as the ranked expansions
        # grow the tree with every room, carrier, feature and view searched, that walk was most
        # of a long search's wall time. The nodes the tick yields are those it ticked.
        ticked = set(self.root.tick())
        self._ticked = ticked
        self.tree.count += 1
        self._record_status_changes(ticked)
        self._path.sample(self.ticks)
        if self.root.status != Status.RUNNING:
            # The tree is done: its path is complete, also for a caller that steps it itself.
            self._path.flush()
        self._advance_due = self.root.status == Status.RUNNING and self.world is not None
        if advance:
            self._advance_world()
        return self.root.status

    @property
    def advance_due(self) -> bool:
        """Whether the world advances at the start of the next step (the tree still runs)."""
        return self._advance_due

    def hold_world(self) -> None:
        """Leave the world where it is at the next step (its time does not pass for that tick)."""
        self._advance_due = False

    @property
    def interrupted(self) -> str | None:
        """Why :meth:`interrupt` was called, None if it was not."""
        return self._interrupted

    def interrupt(self, reason: str = "interrupted") -> None:
        """End :meth:`run` after the tick in progress, with outcome ``interrupted``.

        Safe to call from a signal handler or another thread: it only sets a flag.
        """
        self._interrupted = reason

    def _keep_reorder(self, event: dict[str, Any]) -> None:
        if event["event"] == Reordering.kind:
            self._reorders.append({k: v for k, v in event.items() if k not in ("event", "sim_time_s")})

    def stop(self) -> None:
        """Stop the tree if it is still running, so that its behaviours clean up (motions stop).

        An exception while stopping is sent as an ``error`` event and raised.
        """
        stopped = self._stop_running()
        if stopped is not None:
            raise stopped[0]

    def _stop_running(self) -> tuple[Exception, str] | None:
        """Stop a tree left RUNNING (a budget or an error), so that its behaviours clean up.

        py_trees' ``BehaviourTree.interrupt()`` only ends a ``tick_tock`` loop; stopping the
        root with INVALID is what calls ``terminate`` down the running branch. Returns the
        exception and traceback if stopping raised (also sent as an ``error`` event).
        """
        if self.root.status != Status.RUNNING:
            return None
        try:
            self.root.stop(Status.INVALID)
        except Exception as exc:
            trace = traceback.format_exc()
            message = f"while stopping the tree: {type(exc).__name__}: {exc}"
            self.events.emit(Error(node=None, message=message, traceback=trace))
            return exc, trace
        return None

    def _advance_world(self) -> None:
        if self._advance_due and self.world is not None:
            self._advance_due = False
            started = time.perf_counter()
            self.world.advance()
            self.world_wall_s += time.perf_counter() - started

    def _skip(
        self,
        waits: list[Callable[[], bool]],
        max_ticks: int,
        deadline: float | None,
        on_tick: Callable[[Episode], None] | None,
    ) -> None:
        """Advance the world tick by tick without ticking the tree until a wait ends (module
        :mod:`godhs_bt.bt.skipping`), a budget is used up or the run is interrupted.

        Each skipped tick is counted and its path sampled, as a ticked run does. The world has
        advanced for the tick at which a wait ends: the next :meth:`step` ticks the tree there
        without advancing it again.
        """
        while self.ticks < max_ticks and self._interrupted is None:
            if deadline is not None and time.monotonic() > deadline:
                return
            self._advance_world()
            if any(wait() for wait in waits):
                return
            self.ticks += 1
            self.skipped_ticks += 1
            self.events.tick = self.ticks
            self.events.sim_time_s = self.world.sim_time_s if self.world is not None else 0.0
            self._path.sample(self.ticks)
            self._advance_due = True
            if on_tick is not None:
                on_tick(self)

    def _record_status_changes(self, ticked: set[py_trees.behaviour.Behaviour] | None = None) -> None:
        # This walks the nodes after every tick, depth first in child order: a node's path is
        # kept from the last tick and formatted again only when the node is new, renamed or moved.
        # Nodes are the keys (a node has one parent, so one path) since UUIDs hash in Python.
        # A node changes only when it is ticked or stopped, each through its parent's tick or
        # stop, so a subtree whose root this tick did not tick (``ticked``; None walks every
        # node) and whose root's status is unchanged is not walked: its records stand. The
        # search's finished rooms, carriers, features and views are then not walked again at
        # every tick. The records are kept across ticks for that; a node that left the tree
        # keeps its record.
        records = self._statuses
        emit = self.events.emit_status
        stack: list[tuple[str | None, py_trees.behaviour.Behaviour]] = [(None, self.root)]
        while stack:
            parent, node = stack.pop()
            name, status = node.name, node.status
            last = records.get(node)
            if last is None:
                old, path = Status.INVALID, name if parent is None else f"{parent}/{name}"
            elif last[1] == parent and last[2] == name:
                old, path = last[0], last[3]
                if ticked is not None and old == status and node not in ticked:
                    continue
            else:
                old, path = last[0], name if parent is None else f"{parent}/{name}"
            records[node] = (status, parent, name, path)
            if status != old:
                emit(path, _STATUS_TEXT[old], _STATUS_TEXT[status], node.feedback_message)
            if node.children:
                stack.extend([(path, child) for child in reversed(node.children)])

    def run(
        self,
        max_ticks: int = 100_000,
        max_wall_s: float | None = None,
        on_tick: Callable[[Episode], None] | None = None,
        on_end: Callable[[Episode], None] | None = None,
    ) -> EpisodeResult:
        """Step until success, failure, a budget, an interrupt or an error; never raises for those.

        Args:
            max_ticks: the tick budget.
            max_wall_s: the wall-clock budget [s], checked between ticks; None for none.
            on_tick: called after every step (the live status view uses it).
            on_end: called once the run is over, before nodes still running are stopped, so
                that the final statuses can be shown.
        """
        start = time.monotonic()
        first_reorder = len(self._reorders)
        world_before, skipped_before = self.world_wall_s, self.skipped_ticks
        self.events.emit(
            EpisodeStart(
                root=self.root.name,
                world=type(self.world).__name__ if self.world is not None else None,
                max_ticks=max_ticks,
                max_wall_s=max_wall_s,
                rate_hz=self.rate_hz,
                llm_time=self.llm_time,
            )
        )
        outcome, reason, error, trace = (
            Outcome.BUDGET,
            f"tick budget of {max_ticks} ticks used up",
            None,
            None,
        )
        user_error = False
        pacer = _Pacer(self)
        try:
            if not self._is_setup:
                self.setup()
            while self.ticks < max_ticks:
                if self._interrupted is not None:
                    outcome, reason = Outcome.INTERRUPTED, self._interrupted
                    break
                pacer.wait()
                status = self.step(advance=False)
                if on_tick is not None:
                    on_tick(self)
                if status == Status.SUCCESS:
                    found = py_trees.blackboard.Blackboard.storage.get(FOUND_KEY) is not None
                    outcome = Outcome.FOUND if found else Outcome.SUCCEEDED
                    reason = f"{self.root.name} succeeded" + (f", {FOUND_KEY} is set" if found else "")
                    break
                if status == Status.FAILURE:
                    outcome = Outcome.EXHAUSTED
                    reason = f"{self.root.name} failed" + (
                        f": {self.root.feedback_message}" if self.root.feedback_message else ""
                    )
                    break
                if max_wall_s is not None and time.monotonic() - start > max_wall_s:
                    outcome, reason = Outcome.BUDGET, f"wall-clock budget of {max_wall_s} s used up"
                    break
                pacer.after_tick()
                if self.skip and self.world is not None and pacer.idle():
                    waits = waits_of(self._ticked)
                    if waits is not None:
                        deadline = start + max_wall_s if max_wall_s is not None else None
                        self._skip(waits, max_ticks, deadline, on_tick)
        except Exception as exc:
            during = f"tick {self.ticks}" if self._is_setup else "setup"
            outcome, reason = Outcome.ERROR, f"{type(exc).__name__} during {during}"
            error, trace = f"{type(exc).__name__}: {exc}", traceback.format_exc()
            user_error = isinstance(exc, GodhsError)
            self.events.emit(Error(node=None, message=error, traceback=trace))
        finally:
            if on_end is not None:
                on_end(self)
            stop_error = self._stop_running()
            # The nodes stopped show as invalid in the log: what was still running, and ended.
            self._record_status_changes()
            self._path.flush()
        if stop_error is not None and error is None:
            exc_stop, trace = stop_error
            outcome, reason = Outcome.ERROR, f"{type(exc_stop).__name__} while stopping the tree"
            error = f"{type(exc_stop).__name__}: {exc_stop}"
        result = EpisodeResult(
            outcome=outcome,
            ticks=self.ticks,
            sim_time_s=self.world.sim_time_s if self.world is not None else 0.0,
            wall_time_s=time.monotonic() - start,
            reason=reason,
            error=error,
            traceback=trace,
            reorders=self._reorders[first_reorder:],
            user_error=user_error,
            llm_wall_s=pacer.llm_wall_s,
            llm_sim_s=pacer.llm_sim_s,
            model_wall_s=pacer.waited_s["model"],
            planning_wall_s=pacer.waited_s["planning"],
            world_wall_s=self.world_wall_s - world_before,
            skipped_ticks=self.skipped_ticks - skipped_before,
        )
        self.events.emit(
            EpisodeEnd(
                outcome=outcome.value,
                reason=reason,
                ticks=result.ticks,
                sim_time_s=result.sim_time_s,
                wall_time_s=round(result.wall_time_s, 6),
                llm_wall_s=round(result.llm_wall_s, 6),
                llm_sim_s=round(result.llm_sim_s, 6),
            )
        )
        return result


class _Pacer:
    """Paces the ticks of :meth:`Episode.run` and counts the time spent waiting for the model.

    Called around each step: :meth:`wait` before it (sleeping to the tick rate, or to the
    wall clock while a query is pending, until it is answered), :meth:`after_tick` after it
    (holding the world's time while a query is pending in ``llm_time: paused``).
    """

    def __init__(self, episode: Episode) -> None:
        self.episode = episode
        self.llm_wall_s = 0.0
        self.llm_sim_s = 0.0
        # llm_wall_s by what was waited for (Services.waiting_for).
        self.waited_s = {"model": 0.0, "planning": 0.0}
        # When the last tick started; the first tick starts at once, as in py_trees' tick_tock.
        self._last: float | None = None
        self._waiting: str | None = None

    def wait(self) -> None:
        episode = self.episode
        period = self._period()
        if period is not None and self._last is not None:
            remaining = self._last + period - time.monotonic()
            if remaining > 0 and self._waiting:
                # The next tick comes when the answer does, not a full period later: a world
                # waiting for a quick planner or model loses no more than the wait.
                episode.services.wait_for_llm(remaining)
            elif remaining > 0:
                time.sleep(remaining)
        now = time.monotonic()
        if self._waiting and self._last is not None:
            self.llm_wall_s += now - self._last
            self.waited_s[self._waiting] += now - self._last
            if episode.world is not None and episode.advance_due:
                self.llm_sim_s += episode.world.tick_period_s
        self._last = now

    def idle(self) -> bool:
        """Whether nothing is pending that the world's time is paced by (a query, a planner)."""
        return self._waiting is None

    def after_tick(self) -> None:
        episode = self.episode
        self._waiting = episode.services.waiting_for()
        if self._waiting and episode.llm_time == "paused":
            episode.hold_world()

    def _period(self) -> float | None:
        episode = self.episode
        if episode.world is None:
            return 1.0 / episode.rate_hz if episode.rate_hz is not None else None
        if self._waiting and episode.llm_time in ("wall", "paused"):
            return episode.world.tick_period_s
        return None
