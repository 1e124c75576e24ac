"""Session: one episode assembled from a spec and closed on every exit, checked, not assumed."""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import pytest

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.episode_log import read_log
from godhs_bt.bt.registry import Registry
from godhs_bt.bt.spec import loads_spec
from godhs_bt.capabilities import Camera
from godhs_bt.errors import GodhsError, SpecError
from godhs_bt.reasoning.cache import ResponseCache
from godhs_bt.session import DEFAULT_CACHE, Session, open_services
from godhs_bt.testing import FakeWorld, Place, ScriptedLLM, fake_registry


class Boom(Behaviour):
    """Raises a bug in update."""

    type_id = "Boom"

    def update(self) -> Status:
        raise RuntimeError("a bug in a behaviour")


class CtrlC(Behaviour):
    """The user presses Ctrl-C while this node runs."""

    type_id = "CtrlC"

    def update(self) -> Status:
        raise KeyboardInterrupt


class Look(Behaviour):
    """Needs a camera."""

    type_id = "Look"
    requires = (Camera,)

    def update(self) -> Status:
        self.capability(Camera).capture()
        return Status.SUCCESS


def registry() -> Registry:
    extended = fake_registry()
    local = Registry(parent=extended)
    for klass in (Boom, CtrlC, Look):
        local.add(klass)
    return local


def spec(root: str, world: str = "world: {type: fake, places: {hall: {xy: [0, 0]}}}\n") -> Any:
    text = world + "trees:\n  main:\n    root:\n" + textwrap.indent(textwrap.dedent(root).strip(), " " * 6)
    return loads_spec(text + "\n", label="s.yaml", registry=registry())


class Parts:
    """A session over a cache file and a log file, and what each of them says after it closed."""

    def __init__(self, tmp_path: Path, root: str) -> None:
        self.log_path = tmp_path / "episode.jsonl"
        self.cache = ResponseCache(tmp_path / "replies.sqlite")
        self.session = Session(spec(root), cache=self.cache, log=self.log_path, llm=ScriptedLLM([]))
        self.world = self.session.world

    def assert_all_closed(self) -> None:
        assert self.session.closed
        assert isinstance(self.world, FakeWorld) and self.world.closed
        assert self.session.log is not None and self.session.log.closed
        with pytest.raises(Exception, match="closed"):
            self.cache.get("any key")


def test_a_session_closes_world_cache_and_log_when_the_episode_succeeds(tmp_path: Path) -> None:
    parts = Parts(tmp_path, "Success")
    with parts.session as session:
        result = session.run(max_ticks=10)
    assert result.outcome.value == "succeeded"
    parts.assert_all_closed()
    events = [e["event"] for e in read_log(parts.log_path)]
    assert events[0] == "spec" and events[-1] == "episode_end"


def test_a_session_closes_everything_when_a_behaviour_raises(tmp_path: Path) -> None:
    parts = Parts(tmp_path, "Boom")
    with parts.session as session:
        result = session.run(max_ticks=10)
    assert result.outcome.value == "error" and "a bug in a behaviour" in (result.error or "")
    parts.assert_all_closed()
    assert any(e["event"] == "error" for e in read_log(parts.log_path))


def test_a_session_closes_everything_on_ctrl_c(tmp_path: Path) -> None:
    parts = Parts(tmp_path, "sequence: {memory: true, children: [{TickCounter: {duration: 2}}, CtrlC]}")
    with pytest.raises(KeyboardInterrupt), parts.session as session:
        session.run(max_ticks=10)
    parts.assert_all_closed()
    # What was logged before the interrupt is in the file.
    assert [e["event"] for e in read_log(parts.log_path)][:2] == ["spec", "episode_start"]


def test_a_session_that_cannot_be_assembled_closes_what_it_opened(tmp_path: Path) -> None:
    cache = ResponseCache(tmp_path / "replies.sqlite")
    with pytest.raises(GodhsError, match="unknown language model"):
        Session(spec("Success"), cache=cache, llm="gpt-17")
    with pytest.raises(Exception, match="closed"):
        cache.get("any key")


def test_closing_twice_is_harmless(tmp_path: Path) -> None:
    session = Session(spec("Success"), log=tmp_path / "e.jsonl")
    session.close()
    session.close()
    assert session.closed


def test_the_spec_record_names_spec_tree_seed_world_and_model(tmp_path: Path) -> None:
    with Session(spec("Success"), log=tmp_path / "e.jsonl", seed=4) as session:
        session.run(max_ticks=3)
    record = read_log(tmp_path / "e.jsonl")[0]
    assert {k: record[k] for k in ("event", "spec", "tree", "seed", "world", "llm")} == {
        "event": "spec",
        "spec": "s.yaml",
        "tree": "main",
        "seed": 4,
        "world": "FakeWorld",
        "llm": "prior:prior-v4",
    }


def test_a_world_handed_in_is_checked_against_the_tree_with_the_nodes_line() -> None:
    text = "trees:\n  main:\n    root:\n      sequence:\n        memory: true\n        children: [Success, Look]\n"
    loaded = loads_spec(text, label="look.yaml", registry=registry())
    with pytest.raises(SpecError) as info:
        Session(loaded, world=FakeWorld({"hall": Place("hall", (0, 0))}))
    assert info.value.location is not None and info.value.location.line == 6
    assert "Look needs a world with Camera" in str(info.value)


def test_blackboard_entries_go_over_the_specs() -> None:
    loaded = loads_spec("blackboard: {target: orange}\ntrees: {main: {root: Success}}\n", registry=registry())
    with Session(loaded, blackboard={"target": "apple"}) as session:
        assert session.episode._initial["/target"] == "apple"


def test_world_settings_are_checked_by_the_world_type() -> None:
    with pytest.raises(GodhsError, match="fake world has no setting 'gui'"):
        Session(spec("Success"), world_settings={"gui": True})


@pytest.mark.parametrize(
    ("llm", "cached"), [("prior", False), ("faulty:0.5:prior", False), ("ollama:m", True)]
)
def test_the_default_cache_is_opened_only_for_a_model_that_is_not_the_prior(
    llm: str, cached: bool, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    services = open_services(llm, cache=DEFAULT_CACHE)
    try:
        assert (services.cache is not None) is cached
        assert (tmp_path / "godhs-bt" / "replies.sqlite").exists() is cached
    finally:
        services.close()


class Payload:
    """A value of an episode's blackboard (a floor map, a cloud), which the worker must let go."""


def test_an_episode_released_leaves_nothing_of_it_in_the_process() -> None:
    import gc
    import weakref

    import py_trees

    from godhs_bt.episodes.run import release_episode

    payload = Payload()
    kept = weakref.ref(payload)
    root = "sequence: {name: Steps, memory: true, children: [{SetBlackboard: {key: '{flag}', value: 1}}]}"
    session = Session(spec(root), llm=ScriptedLLM([]), blackboard={"payload": payload})
    with session:
        assert session.run(max_ticks=10).outcome.value == "succeeded"
    # What the episode's planners remember is its session's caches', not the process's.
    remembered = Payload()
    session.services.caches.approaches.put("a carrier", remembered)
    held = weakref.ref(remembered)
    del remembered
    tree = session.root
    clients = {c.id() for node in tree.iterate() for c in getattr(node, "blackboards", [])}
    assert clients and clients <= set(py_trees.blackboard.Blackboard.clients)
    release_episode(tree)
    # What is left holding the episode's values once the episode is dropped is the process's
    # global state.
    del payload, session, tree
    gc.collect()

    assert kept() is None and held() is None
    assert py_trees.blackboard.Blackboard.storage == {}
    assert not clients & set(py_trees.blackboard.Blackboard.clients)


def test_a_session_has_caches_of_its_own_unless_it_is_handed_some() -> None:
    from godhs_bt.caches import Caches

    shared = Caches()
    root = "sequence: {name: Steps, memory: true, children: [{SetBlackboard: {key: '{flag}', value: 1}}]}"
    with Session(spec(root), llm=None) as one, Session(spec(root), llm=None) as other:
        assert one.services.caches is not other.services.caches
    with Session(spec(root), llm=None, caches=shared) as first:
        assert first.services.caches is shared
        first.services.caches.pool().submit(int).result()
    # Closed, the session shut the threads down and kept what they remember for the next.
    shared.routes.put("a route", [])
    with Session(spec(root), llm=None, caches=shared) as second:
        assert second.services.caches.routes.get("a route") == []
        assert second.services.caches.pool().submit(int).result() == 0


def test_a_session_grounds_the_target_phrase_in_the_worlds_classes(tmp_path: Path) -> None:
    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.reasoning.phrases import UnknownTargetError

    spec = load_spec(resolve_spec_path("godhs"))
    with Session(spec, world_settings={"scene": "flat"}, blackboard={"target": "the Orange"}) as session:
        assert session.target is not None and session.target.name == "orange"
        # The tree's nodes read the class from the blackboard, never the phrase.
        assert session.episode._initial["/target"] == "orange"
    with pytest.raises(UnknownTargetError, match="closest: "):
        Session(spec, world_settings={"scene": "flat"}, blackboard={"target": "unicorn"})
