"""One episode assembled: spec, world, services and log, closed together on every exit.

A :class:`Session` is the one place that wires an episode. It creates the world
of the spec's ``world`` section (or takes the one it is given), builds the tree
checked against that world's capabilities, makes the services (language model,
prompts, reply cache, clock), opens the episode log and writes every record of
it, and closes all of them when the episode ends: on success, on an error and
on Ctrl-C. The command line, the test harness and the benchmarks build their
episodes through it::

    from godhs_bt import Session, load_spec

    with Session(load_spec("trees/demo.yaml"), log="runs/demo.jsonl") as session:
        result = session.run(max_ticks=1000)
    print(result.outcome)
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Callable, Mapping
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any

import py_trees

from godhs_bt.bt.episode_log import EpisodeLog
from godhs_bt.bt.runner import Episode, EpisodeResult
from godhs_bt.caches import Caches
from godhs_bt.capabilities import Clock
from godhs_bt.errors import GodhsError
from godhs_bt.events import EpisodeSpec, Events, Target
from godhs_bt.services import Services
from godhs_bt.vocabulary import TARGET_KEY
from godhs_bt.world import World, create_world, provided_by

if TYPE_CHECKING:
    from godhs_bt.bt.spec import Spec
    from godhs_bt.capabilities import ItemClass
    from godhs_bt.reasoning.cache import ResponseCache
    from godhs_bt.reasoning.phrases import Resolution
    from godhs_bt.reasoning.query import Backend

Node = py_trees.behaviour.Behaviour

# ``cache=DEFAULT_CACHE``: the reply cache in the user's cache folder, for a model that is not the prior.
DEFAULT_CACHE: Any = object()


def default_cache_path() -> Path:
    """The reply cache file of a user: ``$XDG_CACHE_HOME/godhs-bt/replies.sqlite``."""
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "godhs-bt" / "replies.sqlite"


class Session:
    """One episode of a tree in a world, with its services and log (a context manager).

    Args:
        spec: the loaded spec; its main tree runs unless ``tree`` names another.
        root: a tree built by hand, instead of a spec.
        tree: the spec's tree to run.
        world: a world to run in, instead of the one of the spec's ``world`` section (the
            session closes it too).
        world_settings: settings over those of the spec's world section (``{"gui": True}``),
            checked by the world type.
        blackboard: entries over the spec's initial blackboard (absolute or root keys).
        llm: the language model: ``"prior"``, ``"ollama:MODEL"``, ``"openai:MODEL"``,
            ``"faulty:RATE:INNER"``, a backend object, or None.
        llm_host: the model server (default: OLLAMA_HOST or OPENAI_BASE_URL, else localhost
            for Ollama and OpenAI's API for openai).
        llm_timeout_s: per-call timeout of the model server [s].
        prompts: a folder of prompt files replacing the shipped ones, or loaded templates.
        cache: the reply cache: a file, an open cache, None for none, or DEFAULT_CACHE for the
            user cache folder when the model is not the prior.
        seed: the random seed of the world, and of a ``faulty`` backend's draws.
        log: the JSON-lines episode log to write, None for none; an existing file is an error
            unless ``append_log``.
        append_log: append to an existing episode log instead of refusing it.
        rate_hz: the tick rate without a world (see :class:`~godhs_bt.bt.runner.Episode`).
        llm_time: what the world's time does while a query is pending: wall, paused or free.
        skip: skip the ticks in which the tree only waits for the world (see
            :class:`~godhs_bt.bt.runner.Episode`; the records are those of a ticked run).
        services: further services of a user's own behaviours, by name.
        caches: the planners' caches and threads (:class:`~godhs_bt.caches.Caches`): what this
            session remembers of its plans and routes. None: a new one, this session's own.
            Handed in, it is shared with the sessions it is handed to (the episode runner's
            searches of one explored home); closing the session shuts its threads down, and
            what it remembers stays.
        events: the event stream (a new one by default); add listeners before running.

    The blackboard's ``target``, when it is a phrase, is grounded before the first tick
    (:func:`godhs_bt.reasoning.phrases.resolve_target`): replaced by the class it names among the
    world's item classes (:class:`~godhs_bt.capabilities.ItemClasses`), the resolution kept in
    :attr:`target` and logged as a ``target`` event.

    Attributes:
        target: what the target phrase resolved to; None when the run has no target.

    Raises:
        GodhsError: a bad world setting, a tree that needs what the world lacks, an unknown
            language model, unreadable prompts, a target no class of a closed-set perception
            matches (:class:`~godhs_bt.reasoning.phrases.UnknownTargetError`). What was opened
            before is closed again.
    """

    def __init__(
        self,
        spec: Spec | None = None,
        *,
        root: Node | None = None,
        tree: str | None = None,
        world: World | None = None,
        world_settings: Mapping[str, Any] | None = None,
        blackboard: Mapping[str, Any] | None = None,
        llm: str | Backend | None = "prior",
        llm_host: str | None = None,
        llm_timeout_s: float = 60.0,
        prompts: str | Path | Mapping[Any, Any] | None = None,
        cache: str | Path | ResponseCache | None = None,
        seed: int = 0,
        log: str | Path | None = None,
        append_log: bool = False,
        rate_hz: float | None = None,
        llm_time: str = "wall",
        skip: bool = True,
        services: Mapping[str, Any] | None = None,
        caches: Caches | None = None,
        events: Events | None = None,
    ) -> None:
        if (spec is None) == (root is None):
            raise GodhsError("a session runs either a spec or a tree built by hand (root), not both")
        self.spec = spec
        self.seed = seed
        self.world: World | None = world
        self.log: EpisodeLog | None = None
        self.events = events or Events()
        self.services = Services()
        self._closed = False
        try:
            if self.world is None and spec is not None and spec.world is not None:
                self.world = create_world({**spec.world, **(world_settings or {})}, seed=seed)
            elif world_settings:
                raise GodhsError(
                    "world settings were given, and this run has no world section to apply them to"
                )
            if root is None:
                assert spec is not None
                # A world created from the spec is checked as its type declares; a world handed
                # in (or none at all) by what it implements.
                created_from_spec = world is None and self.world is not None
                root = (
                    spec.build(tree)
                    if created_from_spec
                    else spec.build(tree, provided_by(self.world), _world_name(self.world))
                )
            self.root = root
            self.services = open_services(
                llm,
                llm_host,
                llm_timeout_s,
                prompts,
                cache,
                clock=self.world,
                extra=services,
                seed=seed,
                caches=caches,
            )
            initial = spec.initial_blackboard(tree) if spec is not None else {}
            initial.update({_absolute(k): v for k, v in (blackboard or {}).items()})
            self.target, classes = _ground_target(initial.get(TARGET_KEY), self.world)
            if self.target is not None:
                from godhs_bt.catalogue import UNGROUPED

                initial[TARGET_KEY] = self.target.name
                self.services.likes = {c: k.like for c, k in classes.items() if k.like}
                self.services.categories = {
                    c: k.category for c, k in classes.items() if k.category != UNGROUPED
                }
            self.episode = Episode(
                root,
                self.world,
                initial,
                self.services,
                self.events,
                rate_hz=rate_hz,
                llm_time=llm_time,
                skip=skip,
            )
            if log is not None:
                self.log = EpisodeLog(log, append=append_log)
                self.log(self._spec_record(tree, llm))
                self.events.listen(self.log)
            if self.target is not None:
                like = self.services.likes.get(self.target.name)
                self.events.emit(Target(**self.target.record(), like=list(like) if like else None))
        except BaseException:
            self.close()
            raise

    def _spec_record(self, tree: str | None, llm: Any) -> dict[str, Any]:
        # The log's first line, written before the first tick: a record without tick or time.
        spec = self.spec
        backend = self.services.llm
        event = EpisodeSpec(
            spec=spec.source.label if spec is not None else None,
            tree=tree or (spec.main if spec is not None else self.root.name),
            seed=self.seed,
            world=type(self.world).__name__ if self.world is not None else None,
            llm=f"{backend.name}:{backend.model}" if backend is not None else None,
        )
        return {"event": event.kind, **event.fields()}

    # -- running -----------------------------------------------------------------------------------

    def run(
        self,
        max_ticks: int = 100_000,
        max_wall_s: float | None = None,
        on_tick: Callable[[Episode], None] | None = None,
        on_end: Callable[[Episode], None] | None = None,
        handle_signals: bool = False,
    ) -> EpisodeResult:
        """Run the episode to its end (see :meth:`godhs_bt.bt.runner.Episode.run`).

        Args:
            max_ticks: the tick budget.
            max_wall_s: the wall-clock budget [s]; None for none.
            on_tick: called after every step.
            on_end: called once the run is over, before nodes still running are stopped.
            handle_signals: turn SIGINT (Ctrl-C) and SIGTERM into a clean end of the episode:
                the tick in progress finishes, running behaviours are stopped (motions too),
                ``episode_end`` says ``interrupted``. A second signal stops at once. Only in
                the main thread; the previous handlers are restored afterwards.
        """
        if not handle_signals or threading.current_thread() is not threading.main_thread():
            return self.episode.run(
                max_ticks=max_ticks, max_wall_s=max_wall_s, on_tick=on_tick, on_end=on_end
            )
        episode = self.episode

        def interrupt(signum: int, frame: Any) -> None:
            name = signal.Signals(signum).name
            if episode.interrupted is not None:
                raise KeyboardInterrupt(f"{name} again")
            episode.interrupt(f"interrupted by {name}")

        previous = {sig: signal.signal(sig, interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
        try:
            return episode.run(max_ticks=max_ticks, max_wall_s=max_wall_s, on_tick=on_tick, on_end=on_end)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)

    def step(self) -> py_trees.common.Status:
        """Tick the tree once and advance the world (see :meth:`godhs_bt.bt.runner.Episode.step`)."""
        return self.episode.step()

    # -- closing -----------------------------------------------------------------------------------

    def close(self) -> None:
        """Stop a tree still running, then close the world, the cache, the model and the log.

        Safe to call twice; each part is closed even when another fails to.
        """
        if self._closed:
            return
        self._closed = True
        episode = getattr(self, "episode", None)
        closers: list[Callable[[], Any]] = []
        if episode is not None:
            closers.append(episode.stop)
        for part in (self.world, self.services, self.log):
            close = getattr(part, "close", None)
            if callable(close):
                closers.append(close)
        failure: BaseException | None = None
        for close in closers:
            try:
                close()
            except Exception as exc:  # the other parts are still closed; the first failure is raised
                failure = failure or exc
        if failure is not None:
            raise failure

    @property
    def closed(self) -> bool:
        return self._closed

    def __enter__(self) -> Session:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


def open_services(
    llm: str | Backend | None = "prior",
    llm_host: str | None = None,
    llm_timeout_s: float = 60.0,
    prompts: str | Path | Mapping[Any, Any] | None = None,
    cache: str | Path | ResponseCache | None = None,
    clock: Any = None,
    extra: Mapping[str, Any] | None = None,
    seed: int = 0,
    caches: Caches | None = None,
) -> Services:
    """The services of an episode (or of one query) from the options of :class:`Session`.

    The caller closes them (:meth:`Services.close`); a session does so itself.
    """
    services = Services(extra=dict(extra or {}), caches=caches if caches is not None else Caches())
    # Objects handed in are the services' from the start, so that a failure below closes them too.
    if not isinstance(cache, (str, Path)) and cache is not DEFAULT_CACHE:
        services.cache = cache
    try:
        if isinstance(llm, str):
            from godhs_bt.reasoning.backends import make_backend

            services.llm = make_backend(llm, host=llm_host, timeout_s=llm_timeout_s, seed=seed)
        else:
            services.llm = llm
        if isinstance(prompts, (str, Path)):
            from godhs_bt.reasoning.prompts import load_prompts

            services.prompts = load_prompts(prompts)
        elif prompts is not None:
            services.prompts = dict(prompts)
        if cache is DEFAULT_CACHE:
            # The prior is deterministic and answers in microseconds: caching it (also behind a
            # wrapper such as faulty:RATE:prior) would only add a file.
            cache = None if _answers_from_prior(services.llm) else default_cache_path()
        if isinstance(cache, (str, Path)):
            from godhs_bt.reasoning.cache import ResponseCache

            services.cache = ResponseCache(cache)
        services.clock = clock if isinstance(clock, Clock) else None
    except BaseException:
        services.close()
        raise
    return services


def _ground_target(phrase: Any, world: World | None) -> tuple[Resolution | None, Mapping[str, ItemClass]]:
    """The target phrase resolved among the world's item classes, and the classes.

    A world whose perception names a closed set of classes grounds it strictly; any other (an
    open vocabulary, or no world) resolves it to a catalogue class where one matches, else to the
    phrase's own name.
    """
    from godhs_bt.capabilities import ItemClasses
    from godhs_bt.reasoning.phrases import resolve_target

    if not isinstance(phrase, str):
        return None, {}
    if isinstance(world, ItemClasses):
        classes = world.item_classes()
        return resolve_target(phrase, classes), classes
    from godhs_bt.catalogue import ITEMS

    return resolve_target(phrase, ITEMS, closed=False), {}


def _world_name(world: World | None) -> str:
    return f"this run's world ({type(world).__name__})" if world is not None else "a run without a world"


def _answers_from_prior(backend: Any) -> bool:
    """Whether the model that answers behind ``backend`` (and the wrappers around it) is the prior."""
    while backend is not None and hasattr(backend, "inner"):
        backend = backend.inner
    return backend is None or getattr(backend, "name", "") == "prior"


def _absolute(key: str) -> str:
    return key if key.startswith("/") else "/" + key
