"""What the spec loader's fuzz tests share: the check every example goes through, the words and
valid bodies the loader knows, a valid skeleton with slots for generated values, and the
hypothesis strategies.

The tests themselves are by the kind of input: random text (test_spec_fuzz_text), random
structures (test_spec_fuzz_structures), mutations of the bundled demo tree
(test_spec_fuzz_demo) and YAML's edge cases (test_spec_fuzz_yaml, which also checks, last, that
the examples run add up). Whatever the document, only a SpecError may come out of the loader.
For every generated input, ``loads_spec`` (or ``load_spec``) either returns a Spec, whose
trees then build or raise SpecError, or raises SpecError; any other exception, a
RecursionError included, is a bug in the loader. Every SpecError has a message, and its
location names the file that was loaded.

Examples per test (upper bounds given to hypothesis; ``test_fuzz_total`` checks the sum):

    test_random_text                    2000
    test_random_text_in_skeleton        1000
    test_random_structures               800
    test_random_structures_in_skeleton   800
    test_demo_structural_mutations       600
    test_demo_text_mutations             500
    test_demo_file_mutations             200
    test_yaml_edge_cases                 400
    total                               6300

GODHS_FUZZ_SCALE=N multiplies every count by N, for a longer search than CI's.
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Callable
from typing import Any

import py_trees
import yaml
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from godhs_bt.bt.spec import KINDS, NODE_KINDS, Spec, bundled_trees, dispose, loads_spec
from godhs_bt.bt.spec.document import TOP_LEVEL_KEYS, TREE_KEYS
from godhs_bt.errors import SpecError
from godhs_bt.testing import fake_registry

DECORATORS = tuple(name for name, kind in KINDS.items() if kind.group == "decorator")
REGISTRY = fake_registry()
TYPE_IDS = REGISTRY.type_ids
KINDS = [*NODE_KINDS, *TYPE_IDS]
LABEL = "fuzz.yaml"
DEMO_TEXT = bundled_trees()["demo.yaml"].read_text(encoding="utf-8")


# Examples run per test, counted by `load`; the last test checks that they add up.
EXAMPLES = {
    "test_random_text": 2000,
    "test_random_text_in_skeleton": 1000,
    "test_random_structures": 800,
    "test_random_structures_in_skeleton": 800,
    "test_demo_structural_mutations": 600,
    "test_demo_text_mutations": 500,
    "test_demo_file_mutations": 200,
    "test_yaml_edge_cases": 400,
}
MIN_TOTAL = 5_000
RUNS: dict[str, int] = dict.fromkeys(EXAMPLES, 0)


SCALE = max(1, int(os.environ.get("GODHS_FUZZ_SCALE", "1")))


def fuzz_settings(test: str) -> Any:
    return settings(
        max_examples=EXAMPLES[test] * SCALE,
        deadline=None,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.data_too_large,
            HealthCheck.large_base_example,
        ],
    )


# ---------------------------------------------------------------------------------------------
# The check every example goes through
# ---------------------------------------------------------------------------------------------


def check_error(exc: SpecError, labels: set[str]) -> None:
    assert str(exc).strip(), "a SpecError without a message"
    assert exc.problem.strip(), f"a SpecError without a problem: {exc}"
    if exc.location is not None:
        assert exc.location.file in labels, f"error located in {exc.location.file!r}, not in {labels}: {exc}"
        assert exc.location.line >= 0


def build_all(spec: Spec, labels: set[str]) -> None:
    # The main tree, and the trees that need parameters (which the loader did not build, and
    # which must refuse to build alone); the loader built the other trees already.
    for name in [None, *(name for name, tree in spec.trees.items() if tree.required_params)]:
        try:
            root = spec.build(name)
        except SpecError as exc:
            check_error(exc, labels)
        else:
            dispose(root)


def load(test: str, text: str, label: str = LABEL) -> Spec | None:
    """Load ``text``: a Spec whose trees build or raise SpecError, or SpecError; nothing else."""
    RUNS[test] = RUNS.get(test, 0) + 1
    py_trees.blackboard.Blackboard.clear()
    try:
        spec = loads_spec(text, label=label, registry=REGISTRY)
    except SpecError as exc:
        check_error(exc, {label})
        return None
    assert isinstance(spec, Spec)
    build_all(spec, {label})
    return spec


def dump(document: Any, flow: bool | None = None) -> str:
    return yaml.safe_dump(document, default_flow_style=flow, sort_keys=False, allow_unicode=True)


# ---------------------------------------------------------------------------------------------
# Building blocks: words the loader knows, valid node bodies and a valid skeleton
# ---------------------------------------------------------------------------------------------

SETTING_WORDS = [
    "name",
    "memory",
    "policy",
    "synchronise",
    "selected",
    "children",
    "child",
    "attempts",
    "retries",
    "recoveries",
    "seconds",
    "times",
    "condition",
    "status",
    "key",
    "ref",
    "params",
    "over",
    "as",
    "preempt",
    "reason",
    "root",
    "description",
    "version",
    "main",
    "blackboard",
    "world",
    "trees",
    "type",
    "places",
    "xy",
    "items",
    "objects",
]
PARAM_WORDS = sorted({name for btype in REGISTRY for name in btype.names})
WORDS = [*KINDS, *SETTING_WORDS, *PARAM_WORDS, "search_room", "helper", "room", "forever", "<<"]

VALID_BODIES: dict[str, dict[str, Any]] = {
    "sequence": {"memory": True, "children": ["Success", "Success"]},
    "selector": {"memory": False, "children": ["Failure", "Success"]},
    "parallel": {
        "policy": "success_on_selected",
        "synchronise": True,
        "selected": ["Watch"],
        "children": [{"Running": {"name": "Watch"}}, "Success"],
    },
    "retry": {"attempts": 3, "child": "Success"},
    "recovery": {
        "retries": 2,
        "seconds": 30.0,
        "clock": "wall",
        "condition": {"CheckBlackboard": {"key": "{door_open}", "value": True}},
        "child": "Failure",
        "recoveries": ["Failure", "Success"],
    },
    "timeout": {"seconds": 5.0, "child": "Running"},
    "repeat": {"times": 3, "child": "Success"},
    "inverter": {"child": "Failure"},
    "one_shot": {"policy": "on_successful_completion", "child": "Success"},
    "eternal_guard": {
        "condition": {"CheckBlackboard": {"key": "{door_open}", "value": True}},
        "child": "Running",
    },
    "condition": {"status": "success", "child": "Periodic"},
    "status_to_blackboard": {"key": "{last_status}", "child": "Success"},
    **{kind: {"child": "Failure"} for kind in DECORATORS if kind.endswith(("_is_failure", "_is_success"))},
    **{
        kind: {"child": "Success"}
        for kind in DECORATORS
        if kind.endswith("_is_running") or kind == "passthrough"
    },
    "subtree": {"ref": "helper", "name": "Helper", "params": {"room": "kitchen", "duration_s": 1.0}},
    "ranked": {
        "over": "{rooms}",
        "as": "room",
        "preempt": False,
        "reason": "{ranking_reason}",
        "child": {"subtree": {"ref": "helper", "params": {"room": "{room}"}}},
    },
    "Capture": {"with_cloud": True, "stride": 2, "images": "{images}", "cloud": "{cloud}"},
    "CheckBlackboard": {"key": "{target}", "op": "eq", "value": "orange"},
    "CloseCarrier": {"carrier": "fridge", "state": "{carrier_state}"},
    "Failure": {},
    "GoToPlace": {"place": "kitchen", "arrived": "{robot_place}"},
    "Log": {"message": "hello"},
    "InferRoom": {"objects": ["fridge"], "candidates": ["kitchen", "bedroom"]},
    "SortRooms": {"target": "orange", "candidates": ["kitchen", "bedroom"]},
    "ClassifyCarrier": {"target": "orange", "candidates": ["fridge", "lamp"]},
    "SortCarriers": {"target": "orange", "candidates": ["fridge", "table"]},
    "ReasonFeatures": {"target": "orange", "carrier": "fridge"},
    "MoveArm": {"target": {"panda_joint4": -2.0}, "joints": "{arm_joints}"},
    "MoveBase": {"target": [1.0, 0.0, 0.0], "path": [[0.5, 0.0]], "pose": "{base_pose}"},
    "ObservePlace": {"seen": "{seen}"},
    "OpenCarrier": {"carrier": "{which_carrier}", "state": "{carrier_state}"},
    "Periodic": {"n": 2},
    "PromoteHinted": {"ranking": "{rooms}", "hints": {"fruit_bowl": "kitchen"}},
    "Running": {},
    "Scan": {"scan": "{scan}"},
    "SearchPlace": {"place": "kitchen", "target": "{target}", "duration_s": 1.5},
    "SetBlackboard": {"key": "{note}", "value": [1, 2]},
    "AppendBlackboard": {"key": "{notes}", "value": 3},
    "Success": {},
    "SuccessEveryN": {"n": 3},
    "TickCounter": {"duration": 2, "completion_status": "failure"},
    "Wait": {"seconds": 1.0},
    "GetCarrierCloud": {"carrier": "fridge", "spacing_m": 0.02, "swept": False},
    "GetMappedCarrier": {"carrier": "fridge_1", "swept": False},
    "NameRooms": {},
    "RoomCarriers": {"room": "kitchen_1"},
    "CarrierFeatures": {"carrier": "fridge_1"},
    "MarkSearched": {"level": "region", "carrier": "fridge_1", "feature": "inside"},
    "Order": {"items": ["kitchen_1"], "by": "random", "seed": 3},
    "PredictFeatureMap": {"feature": "top", "feature_map": "{feature_map}"},
    "DetermineEEPoses": {"occlusion": False, "max_depth_m": 1.2, "fov_deg": [60, 40]},
    "DetermineCHPoses": {"ch_plan": "{ch_plan}"},
    "SortPoses": {"order": "optimal", "plan": "{plan}"},
    "NavigateToCHPose": {"pose": [1.0, 0.5, 0.0], "depart_m": 0.3},
    "NavigateToEEPose": {"joints": {"panda_joint4": -2.0}},
    "Retrace": {"distance_m": 0.8},
    "DoorPoses": {"most": 2, "approach": [1.0, 0.5, 0.0]},
    "OpeningFailed": {"carrier": "fridge_1", "poses": [[1.0, 0.5, 0.0]]},
    "MoveSideways": {"distance_m": 0.2},
    "ClearContacts": {},
    "TargetVisible": {"target": "orange", "min_pixels": 10},
    "UpdateMap": {"fuse_cloud": True},
    "DetectCarriers": {"min_pixels": 30, "seed": 2},
    "SegmentRooms": {},
    "InferRoomTypes": {"timeout_s": 5.0},
    "ListCarriers": {},
    "NavigateTo": {"goal": [1.0, 2.0], "max_replans": 2},
    "Explore": {"max_goals": 5, "scan_every": 3},
    "GetCarrierPCL": {"ring_views": 2, "min_points": 100},
    "DetectNewCarriers": {"known_margin_m": 0.2, "min_points": 100},
    "WatchRoomCarriers": {"room": "kitchen_1"},
}


WORLD = {"type": "fake", "places": {"hall": {"xy": [0, 0]}, "kitchen": {"xy": [3, 0]}}}


def skeleton(root: Any = "Success", world: bool = False) -> dict[str, Any]:
    # The world section only where a slot needs it: looking up world types takes a while.
    return {
        "version": 1,
        "description": "fuzz",
        "main": "main",
        "blackboard": {"target": "orange", "candidates": ["kitchen", "hall"]},
        **({"world": copy.deepcopy(WORLD)} if world else {}),
        "trees": {
            "main": {"root": root},
            "helper": {
                "description": "one room",
                "params": ["room", {"duration_s": 2.0}],
                "root": {"GoToPlace": {"place": "{room}"}},
            },
        },
    }


# Slots of the skeleton where a generated value goes: each takes the value and gives a document.
def _slot_node(value: Any) -> Any:
    return skeleton(value)


def _slot_child(value: Any) -> Any:
    return skeleton({"sequence": {"memory": True, "children": ["Success", value]}})


def _slot_body(kind: str) -> Callable[[Any], Any]:
    return lambda value: skeleton({kind: value})


def _slot_setting(kind: str, key: str) -> Callable[[Any], Any]:
    def place(value: Any) -> Any:
        body = copy.deepcopy(VALID_BODIES[kind])
        body[key] = value
        return skeleton({kind: body})

    return place


def _slot_top(key: str) -> Callable[[Any], Any]:
    def place(value: Any) -> Any:
        document = skeleton()
        document[key] = value
        return document

    return place


def _slot_tree(key: str) -> Callable[[Any], Any]:
    def place(value: Any) -> Any:
        document = skeleton({"subtree": {"ref": "helper", "params": {"room": "hall"}}})
        document["trees"]["helper"][key] = value
        return document

    return place


def _slot_tree_named(value: Any) -> Any:
    document = skeleton()
    document["trees"]["other"] = value
    return document


def _slot_world_setting(value: Any) -> Any:
    document = skeleton(world=True)
    document["world"]["places"] = value
    return document


def _slot_blackboard_entry(value: Any) -> Any:
    document = skeleton()
    document["blackboard"]["entry"] = value
    return document


# By name, so that a falsifying example says where the value went.
SLOTS: dict[str, Callable[[Any], Any]] = {
    "node": _slot_node,
    "child": _slot_child,
    **{f"body of {kind}": _slot_body(kind) for kind in KINDS},
    **{
        f"{kind}.{key}": _slot_setting(kind, key)
        for kind, body in VALID_BODIES.items()
        for key in [*body, "name", "extra"]
    },
    **{f"top-level {key}": _slot_top(key) for key in (*TOP_LEVEL_KEYS, "other")},
    **{f"tree {key}": _slot_tree(key) for key in (*TREE_KEYS, "extra")},
    "a tree": _slot_tree_named,
    "world places": _slot_world_setting,
    "a blackboard entry": _slot_blackboard_entry,
}

# ---------------------------------------------------------------------------------------------
# Strategies
# ---------------------------------------------------------------------------------------------

YAML_FRAGMENTS = [
    "{",
    "}",
    "[",
    "]",
    ":",
    ": ",
    ", ",
    "- ",
    "-",
    "\n",
    "\n  ",
    "  ",
    "\t",
    "\r\n",
    "#",
    "&a ",
    "*a",
    "&b ",
    "*b",
    "!!",
    "!",
    "!!str ",
    "!!int ",
    "!!float ",
    "!!bool ",
    "!!map ",
    "!!seq ",
    "!!set ",
    "!!omap ",
    "!!binary ",
    "!!timestamp ",
    "!!python/object/apply:os.system ",
    "|",
    "|-\n",
    ">",
    "'",
    '"',
    "\\",
    "?",
    "? ",
    "%",
    "@",
    "`",
    "---\n",
    "...\n",
    "%YAML 1.1\n",
    "%TAG ! tag:x,2000:\n",
    "<<: ",
    "~",
    "null",
    "true",
    "no",
    ".nan",
    ".inf",
    "-.inf",
    "0x1F",
    "0o7",
    "1_000",
    "1:30",
    "2020-13-45",
    "2001-12-14t21:59:43.10-05:00",
    "1e999",
    "-0",
    "{x}",
    "{/x}",
    "{x.y.0}",
    '"{room}"',
    "\x00",
    "\x07",
    "\x1b",
    "\x85",
    "\ufeff",
    "\u2028",
    "\ud7ff",
    "\U0001f600",
    *WORDS,
]

text_strategy = st.one_of(
    st.text(max_size=200),
    st.text(alphabet=st.characters(codec="utf-8"), max_size=200),
    st.lists(st.one_of(st.sampled_from(YAML_FRAGMENTS), st.text(max_size=4)), max_size=60).map("".join),
)

numbers = st.one_of(
    st.integers(),
    st.integers(min_value=-(10**40), max_value=10**40),
    st.sampled_from([0, -1, 1, 2**63, -(2**63), 10**999, -(10**999), 10**1000]),
    st.floats(allow_nan=True, allow_infinity=True),
)
scalars = st.one_of(
    st.none(),
    st.booleans(),
    numbers,
    st.text(max_size=20),
    st.sampled_from(WORDS),
    st.sampled_from(
        ["{target}", "{/rooms}", "{room}", "{room.id}", "{seen.0}", "{ x }", "text {x}", "forever"]
    ),
)


def _containers(children: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    return st.one_of(
        st.lists(children, max_size=5),
        st.dictionaries(st.one_of(st.sampled_from(WORDS), st.text(max_size=10)), children, max_size=5),
        st.builds(lambda kind, body: {kind: body}, st.sampled_from(KINDS), children),
    )


yamlable = st.recursive(scalars, _containers, max_leaves=25)

flows = st.sampled_from([None, False, True])

# Values that hit the loader's checks: wrong types, odd numbers, kinds, references, big things.
INTERESTING: list[Any] = [
    None,
    True,
    False,
    0,
    -1,
    1,
    -(10**30),
    10**30,
    10**400,
    -(2**1024),
    10**999,
    -(10**999),
    1e308,
    -1e308,
    math.inf,
    -math.inf,
    math.nan,
    0.5,
    -0.0,
    "",
    " ",
    "forever",
    "{x}",
    "{/x}",
    "{x.y.0}",
    "{room.99999999999999999999999999}",
    "{",
    "}",
    "x" * 10_000,
    "search_room",
    "main",
    "helper",
    "#",
    "#main",
    "nothing.yaml",
    "nothing.yaml#main",
    [],
    {},
    [None],
    {"x": None},
    {"": None},
    ["Success"],
    {"Success": None},
    *KINDS,
]
values = st.one_of(st.sampled_from(INTERESTING), yamlable)

# Texts the random text goes into: spec skeletons with a hole.
TEXT_TEMPLATES = [
    "{}",
    "trees: {{main: {{root: {}}}}}",
    "trees:\n  main:\n    root: {}\n",
    "trees:\n  main:\n    root:\n      sequence:\n        memory: true\n        children:\n          - {}\n",
    "trees: {{main: {{root: {{Log: {{message: {}}}}}}}}}",
    "trees: {{main: {{root: {{retry: {{attempts: {}, child: Success}}}}}}}}",
    "main: {}\ntrees: {{main: {{root: Success}}}}",
    "blackboard: {{k: {}}}\ntrees: {{main: {{root: Success}}}}",
    "world: {}\ntrees: {{main: {{root: Success}}}}",
    "trees: {{main: {{params: {}, root: Success}}}}",
    "trees: {{main: {{root: {{subtree: {{ref: t, params: {}}}}}}}, t: {{params: [a], root: Success}}}}",
    "version: {}\ntrees: {{main: {{root: Success}}}}",
    "trees: {}",
]
