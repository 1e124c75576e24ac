"""The spec loader: every node kind builds the py_trees node it names, and bad specs fail at load
with file, line, node path and the valid choices."""

from __future__ import annotations

import textwrap
from pathlib import Path

import py_trees
import pytest

from godhs_bt.bt.decorators import Guard
from godhs_bt.bt.ranked_expansion import RankedExpansion
from godhs_bt.bt.spec import bundled_trees, load_spec, loads_spec, resolve_spec_path
from godhs_bt.errors import SpecError
from godhs_bt.params import Ref
from godhs_bt.testing import fake_registry

# The fake world's behaviours are used in specs without a world section here.
REGISTRY = fake_registry()


def load(text: str, label: str = "t.yaml"):
    return loads_spec(textwrap.dedent(text), label=label, registry=REGISTRY)


def build(text: str) -> py_trees.behaviour.Behaviour:
    return load(text).build()


def error_of(text: str, label: str = "t.yaml") -> SpecError:
    with pytest.raises(SpecError) as info:
        load(text, label)
    return info.value


def one_node(node_yaml: str) -> py_trees.behaviour.Behaviour:
    body = textwrap.indent(textwrap.dedent(node_yaml).strip(), " " * 6)
    return build(f"trees:\n  main:\n    root:\n{body}\n")


# -- node kinds -----------------------------------------------------------------------------------


def test_sequence_selector_parallel_keep_memory_and_policy() -> None:
    root = one_node(
        """
        sequence:
          name: S
          memory: true
          children:
            - selector: {name: Sel, memory: false, children: [Failure, Success]}
            - parallel:
                name: P
                policy: success_on_selected
                synchronise: true
                selected: [W]
                children: [{Running: {name: W}}, Success]
            - parallel: {name: Q, policy: success_on_one, children: [Success]}
            - parallel: {name: R, policy: success_on_all, children: [Success]}
        """
    )
    assert isinstance(root, py_trees.composites.Sequence) and root.memory is True
    selector, selected, one, every = root.children
    assert isinstance(selector, py_trees.composites.Selector) and selector.memory is False
    assert isinstance(selected.policy, py_trees.common.ParallelPolicy.SuccessOnSelected)
    assert selected.policy.synchronise is True
    assert [c.name for c in selected.policy.children] == ["W"]
    assert isinstance(one.policy, py_trees.common.ParallelPolicy.SuccessOnOne)
    assert isinstance(every.policy, py_trees.common.ParallelPolicy.SuccessOnAll)
    assert every.policy.synchronise is False


@pytest.mark.parametrize(
    ("node", "klass"),
    [
        ("retry: {attempts: 3, child: Failure}", py_trees.decorators.Retry),
        ("timeout: {seconds: 2.5, child: Running}", py_trees.decorators.Timeout),
        ("repeat: {times: 2, child: Success}", py_trees.decorators.Repeat),
        ("repeat: {times: forever, child: Success}", py_trees.decorators.Repeat),
        ("inverter: {child: Failure}", py_trees.decorators.Inverter),
        ("one_shot: {policy: on_completion, child: Success}", py_trees.decorators.OneShot),
        ("condition: {status: failure, child: Failure}", py_trees.decorators.Condition),
        ("status_to_blackboard: {key: '{st}', child: Success}", py_trees.decorators.StatusToBlackboard),
        ("running_is_failure: {child: Running}", py_trees.decorators.RunningIsFailure),
        ("running_is_success: {child: Running}", py_trees.decorators.RunningIsSuccess),
        ("failure_is_success: {child: Failure}", py_trees.decorators.FailureIsSuccess),
        ("failure_is_running: {child: Failure}", py_trees.decorators.FailureIsRunning),
        ("success_is_failure: {child: Success}", py_trees.decorators.SuccessIsFailure),
        ("success_is_running: {child: Success}", py_trees.decorators.SuccessIsRunning),
        ("passthrough: {child: Success}", py_trees.decorators.PassThrough),
        (
            "eternal_guard: {condition: {CheckBlackboard: {key: '{ok}', value: true}}, child: Running}",
            Guard,
        ),
    ],
)
def test_each_decorator_builds_its_py_trees_class(node: str, klass: type) -> None:
    root = one_node(node)
    assert type(root) is klass
    assert len(root.children) == 1


def test_decorator_settings_reach_py_trees() -> None:
    assert one_node("retry: {attempts: 4, child: Failure}").num_failures == 4
    assert one_node("timeout: {seconds: 2.5, child: Running}").duration == 2.5
    assert one_node("repeat: {times: forever, child: Success}").num_success == -1
    assert one_node("status_to_blackboard: {key: '{st}', child: Success}").key == "/st"


def test_eternal_guard_stops_the_child_when_the_condition_fails() -> None:
    root = one_node(
        "eternal_guard: {condition: {CheckBlackboard: {key: '{ok}', value: true}}, child: Running}"
    )
    py_trees.blackboard.Blackboard.set("/ok", True)
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    tree.tick()
    assert root.status == py_trees.common.Status.RUNNING
    py_trees.blackboard.Blackboard.set("/ok", False)
    tree.tick()
    assert root.status == py_trees.common.Status.FAILURE
    assert root.children[0].status == py_trees.common.Status.INVALID


def test_bare_type_id_and_null_body_are_leaves() -> None:
    root = one_node("sequence: {memory: true, children: [Success, {Failure: }, {Running: {name: r}}]}")
    assert [type(c).__name__ for c in root.children] == ["Success", "Failure", "Running"]
    assert root.children[2].name == "r"


def test_ranked_node_wires_ranking_reason_and_preview() -> None:
    root = one_node(
        """
        ranked:
          name: Rooms
          over: "{rooms}"
          as: room
          preempt: true
          reason: "{why}"
          child: {Log: {name: Visit, message: "{room}"}}
        """
    )
    assert isinstance(root, RankedExpansion)
    assert root.ranking == Ref("/rooms") and root.reason == Ref("/why") and root.preempt is True
    assert [c.name for c in root.children] == ["Visit[<room>]"]


# -- values, subtrees and scopes ----------------------------------------------------------------


def test_references_quoted_and_unquoted_and_paths() -> None:
    root = one_node(
        """
        sequence:
          memory: true
          children:
            - SetBlackboard: {key: "{a}", value: "{b.c}"}
            - SetBlackboard: {key: {x}, value: {/y/z}}
            - Log: {message: "plain {text} stays literal"}
        """
    )
    first, second, third = root.children
    assert first._key_names == {"key": "/a"} and first._refs["value"] == Ref("/b", ("c",))
    assert second._key_names == {"key": "/x"} and second._refs["value"] == Ref("/y/z")
    assert third.p.message == "plain {text} stays literal"


SUBTREES = """
trees:
  main:
    root:
      sequence:
        memory: true
        children:
          - subtree: {ref: inner, name: A, params: {where: "{goal}", n: 2}}
          - subtree: {ref: inner, name: A, params: {where: kitchen}}
  inner:
    params: [where, {n: 1}]
    root:
      sequence:
        memory: true
        children:
          - SetBlackboard: {key: "{note}", value: "{where}"}
          - SetBlackboard: {key: "{/shared}", value: "{n}"}
"""


def test_subtree_params_remap_and_private_keys_are_per_instance() -> None:
    root = build(SUBTREES)
    first, second = root.children
    assert first.name == "A" and second.name == "A"
    set_note_1, set_shared_1 = first.children
    set_note_2, set_shared_2 = second.children
    # A parameter bound to a reference is remapped to the caller's key ...
    assert set_note_1._refs["value"] == Ref("/goal")
    # ... one bound to a literal is substituted, defaults fill the rest.
    assert set_note_2.p.value == "kitchen" and set_shared_2.p.value == 1 and set_shared_1.p.value == 2
    # Unbound names are private to each instance; {/key} is global.
    assert set_note_1._key_names["key"] != set_note_2._key_names["key"]
    assert set_note_1._key_names["key"].endswith("/note")
    assert set_shared_1._key_names["key"] == set_shared_2._key_names["key"] == "/shared"


def test_subtree_from_another_file(tmp_path: Path) -> None:
    (tmp_path / "lib.yaml").write_text(
        "trees:\n  visit:\n    params: [what]\n    root: {Log: {message: '{what}'}}\n"
        "  main:\n    root: Success\n"
    )
    (tmp_path / "top.yaml").write_text(
        "trees:\n  main:\n    root:\n      sequence:\n        memory: true\n        children:\n"
        "          - subtree: {ref: 'lib.yaml#visit', params: {what: hi}}\n"
        "          - subtree: {ref: lib.yaml}\n"
    )
    root = load_spec(tmp_path / "top.yaml", registry=REGISTRY).build()
    assert root.children[0].p.message == "hi"
    assert type(root.children[1]).__name__ == "Success"


def test_a_subtree_from_another_file_brings_that_file_s_blackboard_as_defaults(tmp_path: Path) -> None:
    # lib.yaml's tree reads global keys its own blackboard sets; a spec taking that tree need not
    # copy them, sets over them what it sets itself, and the file used first wins over one used
    # later (base.yaml, taken by lib.yaml's tree). What a file sets for keys its trees taken do
    # not refer to (a demo's settings) stays out.
    (tmp_path / "base.yaml").write_text(
        "blackboard: {flag: false, depth: 3, deep: 1, unused: 0}\ntrees:\n  main:\n    root:\n"
        "      sequence:\n        memory: true\n        children:\n"
        "          - CheckBlackboard: {key: '{/deep}', value: 1}\n"
        "          - CheckBlackboard: {key: '{/depth}', op: exists}\n"
    )
    (tmp_path / "lib.yaml").write_text(
        "blackboard: {flag: true, depth: 2, demo: x}\n"
        "trees:\n  check:\n    root:\n      sequence:\n        memory: true\n        children:\n"
        "          - CheckBlackboard: {key: '{/flag}', value: true}\n"
        "          - CheckBlackboard: {key: '{/depth}', value: 2}\n"
        "          - subtree: {ref: 'base.yaml'}\n"
        "  main:\n    root: Success\n"
    )
    (tmp_path / "top.yaml").write_text(
        "blackboard: {goal: x}\ntrees:\n  main:\n    root: {subtree: {ref: 'lib.yaml#check'}}\n"
    )
    (tmp_path / "own.yaml").write_text(
        "blackboard: {flag: false}\ntrees:\n  main:\n    root: {subtree: {ref: 'lib.yaml#check'}}\n"
    )
    top = load_spec(tmp_path / "top.yaml", registry=REGISTRY)
    assert top.initial_blackboard() == {"/goal": "x", "/flag": True, "/depth": 2, "/deep": 1}
    assert load_spec(tmp_path / "own.yaml", registry=REGISTRY).initial_blackboard()["/flag"] is False
    # A spec's own trees bring nothing of another file's but what they refer to.
    assert load_spec(tmp_path / "lib.yaml", registry=REGISTRY).initial_blackboard("check") == {
        "/flag": True, "/depth": 2, "/demo": "x", "/deep": 1,
    }  # fmt: skip
    from godhs_bt.testing.harness import Harness

    # A run starts with them: the check of the flag lib.yaml sets passes.
    text = (tmp_path / "top.yaml").read_text().replace("lib.yaml", str(tmp_path / "lib.yaml"))
    harness = Harness.from_yaml(text, registry=REGISTRY)
    try:
        assert harness.run(max_ticks=5).final == "success"
        assert harness.get("deep") == 1
    finally:
        harness.close()
    # So does one whose subtrees of another file are built as the tree runs, one per element of
    # a ranked list.
    ranked = (
        "blackboard: {rooms: [a, b]}\ntrees:\n  main:\n    root:\n      ranked:\n        over: '{rooms}'\n"
        f"        as: room\n        child: {{subtree: {{ref: '{tmp_path / 'lib.yaml'}#check'}}}}\n"
    )
    harness = Harness.from_yaml(ranked, registry=REGISTRY)
    try:
        assert harness.run(max_ticks=5).final == "success"
    finally:
        harness.close()


def test_a_spec_of_one_s_own_builds_on_the_bundled_trees_unless_a_file_beside_it_has_the_name(
    tmp_path: Path,
) -> None:
    mine = tmp_path / "mine.yaml"
    mine.write_text("trees:\n  main:\n    root: {subtree: {ref: 'godhs.yaml#explore'}}\n")
    root = load_spec(mine).build()
    assert [child.name for child in root.children][:2] == ["Explore", "SegmentRooms"]
    (tmp_path / "godhs.yaml").write_text("trees:\n  explore:\n    root: Success\n")
    assert type(load_spec(mine).build()).__name__ == "Success"
    mine.write_text("trees:\n  main:\n    root: {subtree: {ref: 'godhs_v2.yaml#explore'}}\n")
    with pytest.raises(SpecError) as info:
        load_spec(mine).build()
    assert "no spec file 'godhs_v2.yaml' next to" in str(info.value) and "godhs.yaml" in str(info.value)


def test_bundled_specs_load_and_resolve_by_name() -> None:
    assert "demo.yaml" in bundled_trees()
    for name in bundled_trees():
        assert load_spec(bundled_trees()[name]).build() is not None
    assert resolve_spec_path("demo").name == "demo.yaml"
    with pytest.raises(SpecError) as info:
        resolve_spec_path("no-such-tree")
    assert "demo" in str(info.value)


def test_spec_sections() -> None:
    spec = load(
        """
        version: 1
        description: d
        main: second
        blackboard: {target: orange, robot/pose: [0, 0]}
        world: {type: fake, places: {a: {xy: [0, 0]}}}
        trees:
          first: {root: Success}
          second: {root: Failure}
        """
    )
    assert spec.description == "d" and spec.main == "second"
    assert spec.blackboard == {"/target": "orange", "/robot/pose": [0, 0]}
    assert spec.world == {"type": "fake", "places": {"a": {"xy": [0, 0]}}}
    assert type(spec.build()).__name__ == "Failure"
    assert type(spec.build("first")).__name__ == "Success"


# -- errors ---------------------------------------------------------------------------------------


def test_unknown_type_names_file_line_path_and_choices() -> None:
    exc = error_of(
        """
        trees:
          main:
            root:
              sequence:
                name: Search
                memory: true
                children:
                  - Success
                  - GoToPlcae: {place: kitchen}
        """,
        label="mine.yaml",
    )
    assert exc.location is not None
    assert exc.location.file == "mine.yaml" and exc.location.line == 10
    assert "sequence 'Search'" in exc.location.node_path and "[1]" in exc.location.node_path
    assert "GoToPlcae" in str(exc) and "GoToPlace" in (exc.choices or [])
    assert "sequence" in (exc.choices or [])


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("trees:\n  main:\n    root:\n      sequence: {children: [Success]}\n", 4, ["memory"]),
        ("trees:\n  main:\n    root:\n      parallel: {children: [Success]}\n", 4, ["policy"]),
        (
            "trees:\n  main:\n    root:\n      parallel: {policy: all, children: [Success]}\n",
            4,
            ["policy", "success_on_all"],
        ),
        (
            "trees:\n  main:\n    root:\n      sequence: {memory: yes please, children: [Success]}\n",
            4,
            ["memory"],
        ),
        ("trees:\n  main:\n    root:\n      sequence: {memory: true, children: []}\n", 4, ["children"]),
        ("trees:\n  main:\n    root:\n      retry: {child: Failure}\n", 4, ["attempts"]),
        ("trees:\n  main:\n    root:\n      retry: {attempts: 0, child: Failure}\n", 4, ["attempts", ">= 1"]),
        ("trees:\n  main:\n    root:\n      inverter: {}\n", 4, ["child"]),
        ("trees:\n  main:\n    root:\n      inverter: {child: Failure, tries: 2}\n", 4, ["tries", "child"]),
        (
            "trees:\n  main:\n    root:\n      TickCounter:\n        duration: many\n",
            5,
            ["duration", "integer"],
        ),
        ("trees:\n  main:\n    root:\n      GoToPlace: {}\n", 4, ["place"]),
        ("trees:\n  main:\n    root:\n      GoToPlace:\n        plac: x\n", 5, ["plac", "place"]),
        (
            "trees:\n  main:\n    root:\n      GoToPlace: {place: x, arrived: here}\n",
            4,
            ["arrived", "reference"],
        ),
        ("trees:\n  main:\n    root:\n      {Success: {}, Failure: {}}\n", 4, ["exactly one key"]),
        ("trees:\n  main:\n    root: 42\n", 3, ["mapping or a behaviour type"]),
        ("trees:\n  main:\n    root: Success\n  other:\n    Success: {}\n", 5, ["root"]),
        ("trees:\n  main:\n    root: {subtree: {ref: nope}}\n", 3, ["nope", "main"]),
        ("trees:\n  main:\n    root: {subtree: {ref: main}}\n", 3, ["loop", "main -> main"]),
        (
            "trees:\n  main:\n    root: {subtree: {ref: s, params: {x: 1}}}\n"
            "  s:\n    params: [y]\n    root: Success\n",
            3,
            ["no parameter 'x'", "y"],
        ),
        (
            "trees:\n  main:\n    root: {subtree: {ref: s}}\n  s:\n    params: [y]\n    root: Success\n",
            3,
            ["needs the parameter 'y'"],
        ),
        ("trees:\n  main:\n    root: {ranked: {over: rooms, as: r, child: Success}}\n", 3, ["over"]),
        ("trees:\n  main:\n    root: {ranked: {over: '{rooms}', as: 'a b', child: Success}}\n", 3, ["as"]),
        (
            "trees:\n  main:\n    root: {ranked: {over: '{rooms}', as: r, child: {TickCounter: {duration: '{r}'}}}}\n",
            3,
            ["literal", "run time"],
        ),
        ("trees:\n  main:\n    root: Success\nextra: 1\n", 4, ["extra", "trees"]),
        ("version: 2\ntrees:\n  main:\n    root: Success\n", 1, ["version"]),
        ("trees:\n  a: {root: Success}\n  b: {root: Success}\n", 1, ["main"]),
        ("main: c\ntrees:\n  a: {root: Success}\n", 1, ["main", "a"]),
        ("trees:\n  main:\n    root: Success\nworld: {type: mars}\n", 4, ["mars", "fake"]),
        ("trees:\n  main:\n    root: Success\nblackboard: {'bad key': 1}\n", 4, ["bad key"]),
        ("trees:\n  main:\n    root: Success\n  main: {root: Failure}\n", 4, ["duplicate key"]),
        ("trees:\n  main:\n    root: [Success\n", 4, ["invalid YAML"]),
        ("[1, 2]\n", 1, ["mapping"]),
        ("trees:\n  main:\n    root: !!python/object/apply:os.system [echo]\n", 3, ["invalid YAML"]),
    ],
)
def test_bad_specs_fail_at_load_with_line_and_message(text: str, line: int, words: list[str]) -> None:
    exc = error_of(text)
    assert exc.location is not None and exc.location.file == "t.yaml"
    assert exc.location.line == line, str(exc)
    for word in words:
        assert word in str(exc), str(exc)


def test_errors_inside_subtrees_are_found_even_when_unused_and_unparameterised() -> None:
    exc = error_of("trees:\n  main:\n    root: Success\n  spare:\n    root: {Nope: {}}\n")
    assert exc.location is not None and exc.location.line == 5
    assert "tree 'spare'" in exc.location.node_path


def test_missing_file_is_a_spec_error(tmp_path: Path) -> None:
    with pytest.raises(SpecError) as info:
        load_spec(tmp_path / "none.yaml")
    assert "none.yaml" in str(info.value)


def test_loading_runs_nothing() -> None:
    # Loading builds the tree but never ticks it: no blackboard write happens.
    load("trees:\n  main:\n    root: {SetBlackboard: {key: '{x}', value: 1}}\n")
    assert "/x" not in py_trees.blackboard.Blackboard.storage


def test_values_handed_out_are_plain_dicts_and_lists() -> None:
    spec = load(
        """
        blackboard: {rooms: [a, b], pose: {x: 1}}
        world: {type: fake, places: {a: {xy: [0, 0]}}}
        trees:
          main:
            params: []
            root: {PromoteHinted: {ranking: "{rooms}", hints: {bowl: [a]}}}
        """
    )
    assert type(spec.blackboard["/rooms"]) is list and type(spec.blackboard["/pose"]) is dict
    assert spec.world is not None and type(spec.world["places"]["a"]) is dict
    assert type(spec.build().p.hints) is dict and type(spec.build().p.hints["bowl"]) is list


def test_private_namespaces_stay_distinct_for_names_that_need_escaping() -> None:
    root = build(
        """
        trees:
          main:
            root:
              sequence:
                memory: true
                children:
                  - subtree: {ref: s, name: "a-b"}
                  - subtree: {ref: s, name: "a b"}
                  - subtree: {ref: s, name: "a_b"}
          s:
            params: []
            root: {SetBlackboard: {key: "{note}", value: 1}}
        """
    )
    keys = [child._key_names["key"] for child in root.children]
    assert len(set(keys)) == 3 and keys[2] == "/a_b/note"


# -- the world section and capabilities, checked at load -------------------------------------------


def test_a_behaviour_needing_a_capability_the_world_lacks_fails_at_load_with_its_line() -> None:
    exc = error_of(
        """\
        world: {type: fake, places: {hall: {xy: [0, 0]}}}
        trees:
          main:
            root:
              sequence:
                memory: true
                children:
                  - Success
                  - Capture: {name: Look}
        """
    )
    assert exc.location is not None and exc.location.line == 9
    assert "sequence" in exc.location.node_path and "[1]" in exc.location.node_path
    assert "Capture needs a world with Camera" in exc.problem
    assert "fake" in exc.problem and "provides Clock" in exc.problem


@pytest.mark.parametrize(
    ("world", "line", "words"),
    [
        ("world:\n  type: fake\n  tick: 0.1\n", 3, ["fake world has no setting 'tick'", "tick_period_s"]),
        ("world:\n  type: fake\n  speed_mps: fast\n", 3, ["'speed_mps' must be a number"]),
        ("world:\n  type: fake\n  start: [0, 0]\n", 3, ["'start' must be a string"]),
        ("world:\n  type: moon\n", 2, ["unknown world type 'moon'", "fake"]),
        ("world: fake\n", 1, ["world must be a mapping with a 'type'"]),
    ],
)
def test_a_bad_world_setting_fails_at_load_with_its_line(world: str, line: int, words: list[str]) -> None:
    exc = error_of(world + "trees: {main: {root: Success}}\n")
    assert exc.location is not None and exc.location.line == line, str(exc)
    for word in words:
        assert word in str(exc), str(exc)


def test_a_spec_without_a_world_is_checked_against_the_world_it_is_built_for() -> None:
    spec = load("trees: {main: {root: {sequence: {memory: true, children: [Success, Capture]}}}}\n")
    assert spec.build() is not None  # no world known: nothing to check yet
    with pytest.raises(SpecError, match="Capture needs a world with Camera"):
        spec.build(provides=())
