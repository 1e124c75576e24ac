"""Fuzzing the spec loader: whatever the document, only a SpecError may come out of it.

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
import tempfile
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

import py_trees
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from godhs_bt.bt.spec import KINDS, NODE_KINDS, Spec, bundled_trees, dispose, load_spec, loads_spec
from godhs_bt.bt.spec.document import TOP_LEVEL_KEYS, TREE_KEYS
from godhs_bt.errors import SpecError
from godhs_bt.testing import fake_registry

DECORATORS = tuple(name for name, kind in KINDS.items() if kind.group == "decorator")
REGISTRY = fake_registry()
TYPE_IDS = REGISTRY.type_ids
KINDS = [*NODE_KINDS, *TYPE_IDS]
LABEL = "fuzz.yaml"
DEMO_TEXT = bundled_trees()["demo.yaml"].read_text(encoding="utf-8")
DEMO = yaml.safe_load(DEMO_TEXT)

# Examples run per test, counted by `_load`; the last test checks that they add up.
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
_runs: dict[str, int] = dict.fromkeys(EXAMPLES, 0)


SCALE = max(1, int(os.environ.get("GODHS_FUZZ_SCALE", "1")))


def _settings(test: str) -> Any:
    return settings(
        max_examples=EXAMPLES[test] * SCALE,
        deadline=None,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.data_too_large,
            HealthCheck.large_base_example,
        ],
    )


# What a tag must never do: some snippets below would create MARKER if anything constructed them.
MARKER = Path(tempfile.gettempdir()) / f"godhs-fuzz-{uuid.uuid4().hex}.marker"


# ---------------------------------------------------------------------------------------------
# The check every example goes through
# ---------------------------------------------------------------------------------------------


def _check_error(exc: SpecError, labels: set[str]) -> None:
    assert str(exc).strip(), "a SpecError without a message"
    assert exc.problem.strip(), f"a SpecError without a problem: {exc}"
    if exc.location is not None:
        assert exc.location.file in labels, f"error located in {exc.location.file!r}, not in {labels}: {exc}"
        assert exc.location.line >= 0


def _build_all(spec: Spec, labels: set[str]) -> None:
    # The main tree, and the trees that need parameters (which the loader did not build, and
    # which must refuse to build alone); the loader built the other trees already.
    for name in [None, *(name for name, tree in spec.trees.items() if tree.required_params)]:
        try:
            root = spec.build(name)
        except SpecError as exc:
            _check_error(exc, labels)
        else:
            dispose(root)


def _load(test: str, text: str, label: str = LABEL) -> Spec | None:
    """Load ``text``: a Spec whose trees build or raise SpecError, or SpecError; nothing else."""
    _runs[test] = _runs.get(test, 0) + 1
    py_trees.blackboard.Blackboard.clear()
    try:
        spec = loads_spec(text, label=label, registry=REGISTRY)
    except SpecError as exc:
        _check_error(exc, {label})
        return None
    assert isinstance(spec, Spec)
    _build_all(spec, {label})
    return spec


def _dump(document: Any, flow: bool | None = None) -> str:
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


def _skeleton(root: Any = "Success", world: bool = False) -> dict[str, Any]:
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


def test_the_skeleton_and_every_valid_body_load() -> None:
    assert set(VALID_BODIES) == set(KINDS), "a node kind or type ID is missing from VALID_BODIES"
    for kind, body in VALID_BODIES.items():
        spec = loads_spec(_dump(_skeleton({kind: body}, world=False)), label=LABEL, registry=REGISTRY)
        dispose(spec.build())
    dispose(loads_spec(DEMO_TEXT, label=LABEL, registry=REGISTRY).build())


# Slots of the skeleton where a generated value goes: each takes the value and gives a document.
def _slot_node(value: Any) -> Any:
    return _skeleton(value)


def _slot_child(value: Any) -> Any:
    return _skeleton({"sequence": {"memory": True, "children": ["Success", value]}})


def _slot_body(kind: str) -> Callable[[Any], Any]:
    return lambda value: _skeleton({kind: value})


def _slot_setting(kind: str, key: str) -> Callable[[Any], Any]:
    def place(value: Any) -> Any:
        body = copy.deepcopy(VALID_BODIES[kind])
        body[key] = value
        return _skeleton({kind: body})

    return place


def _slot_top(key: str) -> Callable[[Any], Any]:
    def place(value: Any) -> Any:
        document = _skeleton()
        document[key] = value
        return document

    return place


def _slot_tree(key: str) -> Callable[[Any], Any]:
    def place(value: Any) -> Any:
        document = _skeleton({"subtree": {"ref": "helper", "params": {"room": "hall"}}})
        document["trees"]["helper"][key] = value
        return document

    return place


def _slot_tree_named(value: Any) -> Any:
    document = _skeleton()
    document["trees"]["other"] = value
    return document


def _slot_world_setting(value: Any) -> Any:
    document = _skeleton(world=True)
    document["world"]["places"] = value
    return document


def _slot_blackboard_entry(value: Any) -> Any:
    document = _skeleton()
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

# ---------------------------------------------------------------------------------------------
# 1. Random text
# ---------------------------------------------------------------------------------------------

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


@_settings("test_random_text")
@given(text=text_strategy, label=st.one_of(st.just(LABEL), st.text(min_size=1, max_size=30)))
def test_random_text(text: str, label: str) -> None:
    _load("test_random_text", text, label)


@_settings("test_random_text_in_skeleton")
@given(template=st.sampled_from(TEXT_TEMPLATES), text=text_strategy)
def test_random_text_in_skeleton(template: str, text: str) -> None:
    _load("test_random_text_in_skeleton", template.format(text))


# ---------------------------------------------------------------------------------------------
# 2. Random YAML-able structures, whole and in a valid skeleton
# ---------------------------------------------------------------------------------------------


@_settings("test_random_structures")
@given(document=yamlable, flow=flows)
def test_random_structures(document: Any, flow: bool | None) -> None:
    _load("test_random_structures", _dump(document, flow))


@_settings("test_random_structures_in_skeleton")
@given(slot=st.sampled_from(sorted(SLOTS)), value=values, flow=flows)
def test_random_structures_in_skeleton(slot: str, value: Any, flow: bool | None) -> None:
    _load("test_random_structures_in_skeleton", _dump(SLOTS[slot](value), flow))


# ---------------------------------------------------------------------------------------------
# 3. Mutations of the bundled demo tree
# ---------------------------------------------------------------------------------------------

DocPath = tuple[Any, ...]


def _paths(value: Any, path: DocPath = (), above: frozenset[int] = frozenset()) -> list[DocPath]:
    # Every path into the document, not following a graft back into one of its own containers.
    found = [path]
    if id(value) in above:
        return found
    inside = above | {id(value)}
    if isinstance(value, dict):
        for key, item in value.items():
            found += _paths(item, (*path, key), inside)
    elif isinstance(value, list):
        for index, item in enumerate(value):
            found += _paths(item, (*path, index), inside)
    return found


def _get(document: Any, path: DocPath) -> Any:
    for part in path:
        document = document[part]
    return document


def _is_node_position(path: DocPath) -> bool:
    if not path:
        return False
    return path[-1] in ("root", "child", "condition") or (
        len(path) >= 2 and path[-2] == "children" and isinstance(path[-1], int)
    )


def _tree_of(path: DocPath) -> str:
    return str(path[1]) if len(path) >= 2 and path[0] == "trees" else "main"


class _Mutator:
    """Applies structural mutations, drawn from hypothesis, to a document (a Python value)."""

    def __init__(self, draw: Callable[..., Any]) -> None:
        self.draw = draw
        self.operations: dict[str, Callable[[Any], Any]] = {
            "delete": self.delete,
            "replace": lambda document: self.replace_with(document, values),
            "interesting": lambda document: self.replace_with(document, st.sampled_from(INTERESTING)),
            "duplicate": self.duplicate,
            "remove_item": self.remove_item,
            "rename": self.rename,
            "swap_kind": self.swap_kind,
            "wrong_setting": self.wrong_setting,
            "self_ref": self.self_ref,
            "wrap": self.wrap,
            "graft": self.graft,
        }

    def apply(self, document: Any) -> Any:
        return self.operations[self.draw(st.sampled_from(sorted(self.operations)))](document)

    def pick(self, document: Any, accept: Callable[[DocPath, Any], bool]) -> DocPath | None:
        candidates = [p for p in _paths(document) if accept(p, _get(document, p))]
        return self.draw(st.sampled_from(candidates)) if candidates else None

    @staticmethod
    def put(document: Any, path: DocPath, value: Any) -> Any:
        if not path:
            return value
        _get(document, path[:-1])[path[-1]] = value
        return document

    def replace_with(self, document: Any, strategy: st.SearchStrategy[Any]) -> Any:
        path = self.pick(document, lambda p, _: True)
        # A copy: INTERESTING holds lists and dicts that later mutations of this document would
        # otherwise change for every later example, which hypothesis reports as flaky generation.
        return self.put(document, path or (), copy.deepcopy(self.draw(strategy)))

    def delete(self, document: Any) -> Any:
        path = self.pick(document, lambda p, _: bool(p))
        if path is not None:
            del _get(document, path[:-1])[path[-1]]
        return document

    def duplicate(self, document: Any) -> Any:
        path = self.pick(document, lambda _, v: isinstance(v, list) and bool(v))
        if path is not None:
            items = _get(document, path)
            item = self.draw(st.sampled_from(items))
            # The same object twice: yaml.safe_dump writes it as an anchor and an alias.
            shared = self.draw(st.booleans())
            items.insert(self.draw(st.integers(0, len(items))), item if shared else copy.deepcopy(item))
        return document

    def remove_item(self, document: Any) -> Any:
        path = self.pick(document, lambda _, v: isinstance(v, list) and bool(v))
        if path is not None:
            items = _get(document, path)
            del items[self.draw(st.integers(0, len(items) - 1))]
        return document

    def rename(self, document: Any) -> Any:
        path = self.pick(document, lambda _, v: isinstance(v, dict) and bool(v))
        if path is not None:
            mapping = _get(document, path)
            old = self.draw(st.sampled_from(list(mapping)))
            new = self.draw(st.one_of(st.sampled_from(WORDS), st.text(max_size=12), scalars))
            mapping[new] = mapping.pop(old)
        return document

    def swap_kind(self, document: Any) -> Any:
        path = self.pick(document, lambda p, v: _is_node_position(p) and isinstance(v, (dict, str)))
        if path is not None:
            node = _get(document, path)
            kind = self.draw(st.sampled_from(KINDS))
            if isinstance(node, dict) and len(node) == 1:
                ((_, body),) = node.items()
                document = self.put(document, path, {kind: body})
            else:
                document = self.put(document, path, kind)
        return document

    def wrong_setting(self, document: Any) -> Any:
        path = self.pick(document, lambda _, v: isinstance(v, dict))
        if path is not None:
            key = self.draw(st.sampled_from(SETTING_WORDS + PARAM_WORDS))
            _get(document, path)[key] = self.draw(values)
        return document

    def self_ref(self, document: Any) -> Any:
        # A subtree referencing the tree it is in (a loop), or another tree, with random params.
        path = self.pick(document, lambda p, _: _is_node_position(p))
        if path is not None:
            trees = ["main"]
            if isinstance(document, dict) and isinstance(document.get("trees"), dict):
                trees = [str(name) for name in document["trees"]]
            ref = self.draw(st.one_of(st.just(_tree_of(path)), st.sampled_from(trees)))
            params = self.draw(st.one_of(st.just({}), st.dictionaries(st.sampled_from(PARAM_WORDS), values)))
            document = self.put(document, path, {"subtree": {"ref": ref, "params": params}})
        return document

    def wrap(self, document: Any) -> Any:
        path = self.pick(document, lambda p, _: _is_node_position(p))
        if path is not None:
            node = _get(document, path)
            kind = self.draw(st.sampled_from([k for k in VALID_BODIES if "child" in VALID_BODIES[k]]))
            document = self.put(document, path, {kind: {**copy.deepcopy(VALID_BODIES[kind]), "child": node}})
        return document

    def graft(self, document: Any) -> Any:
        # One part of the document put in another place by reference: an alias, maybe a cycle.
        target = self.pick(document, lambda p, _: bool(p))
        source = self.pick(document, lambda _, v: isinstance(v, (dict, list)))
        if target is not None and source is not None:
            document = self.put(document, target, _get(document, source))
        return document


def _demo_document(kinds: list[str]) -> dict[str, Any]:
    document = copy.deepcopy(DEMO)
    # A few node kinds the demo does not use, so that mutations reach them too.
    if kinds:
        children = [{kind: copy.deepcopy(VALID_BODIES[kind])} for kind in kinds]
        document["trees"]["kinds"] = {"root": {"sequence": {"memory": False, "children": children}}}
        document["trees"]["helper"] = _skeleton()["trees"]["helper"]
    return document


def test_the_demo_with_every_kind_loads() -> None:
    document = _demo_document(KINDS)
    # Without its fake world: the robot's behaviours need capabilities that world lacks.
    del document["world"]
    dispose(loads_spec(_dump(document), label=LABEL, registry=REGISTRY).build())


@st.composite
def mutated_demo(draw: Callable[..., Any]) -> str:
    document: Any = _demo_document(draw(st.lists(st.sampled_from(KINDS), max_size=3, unique=True)))
    mutator = _Mutator(draw)
    for _ in range(draw(st.integers(1, 4))):
        document = mutator.apply(document)
    return _dump(document, draw(flows))


@_settings("test_demo_structural_mutations")
@given(text=mutated_demo())
def test_demo_structural_mutations(text: str) -> None:
    _load("test_demo_structural_mutations", text)


@st.composite
def text_mutations(draw: Callable[..., Any], text: str) -> str:
    chars = list(text)
    for _ in range(draw(st.integers(1, 8))):
        operation = draw(
            st.sampled_from(["delete", "insert", "replace", "delete_span", "copy_span", "copy_line"])
        )
        position = draw(st.integers(0, max(len(chars) - 1, 0)))
        if operation == "delete" and chars:
            del chars[position]
        elif operation == "insert":
            chars[position:position] = list(
                draw(st.one_of(st.sampled_from(YAML_FRAGMENTS), st.text(max_size=3)))
            )
        elif operation == "replace" and chars:
            chars[position] = draw(
                st.one_of(
                    st.sampled_from(list("{}[]:,-#&*!|>'\"\n\t ?%@`~0aZ")), st.characters(codec="utf-8")
                )
            )
        elif operation == "delete_span":
            del chars[position : position + draw(st.integers(1, 200))]
        elif operation == "copy_span":
            span = chars[position : position + draw(st.integers(1, 200))]
            chars[draw(st.integers(0, len(chars))) : 0] = span
        elif operation == "copy_line":  # at the same indentation, usually a duplicate key
            start = "".join(chars).rfind("\n", 0, position) + 1
            end = "".join(chars).find("\n", position)
            line = chars[start : end + 1] if end >= 0 else [*chars[start:], "\n"]
            chars[start:start] = line
    return "".join(chars)


@_settings("test_demo_text_mutations")
@given(text=text_mutations(DEMO_TEXT))
def test_demo_text_mutations(text: str) -> None:
    _load("test_demo_text_mutations", text)


@pytest.fixture(scope="module")
def spec_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # A folder with a valid second file, so that mutated references to other files resolve.
    folder = tmp_path_factory.mktemp("specs")
    (folder / "common.yaml").write_text(_dump(_skeleton()), encoding="utf-8")
    return folder


@_settings("test_demo_file_mutations")
@given(
    data=st.one_of(
        mutated_demo().map(lambda text: text.encode("utf-8")),
        text_mutations(DEMO_TEXT).map(lambda text: text.encode("utf-8")),
        st.binary(max_size=300),
        text_mutations(DEMO_TEXT).map(lambda text: text.encode("utf-8") + b"\xff\xfe"),
    ),
    ref=st.sampled_from(
        ["common.yaml", "common.yaml#helper", "common.yaml#nothing", "./common.yaml#main", "search_room"]
    ),
)
def test_demo_file_mutations(spec_folder: Path, data: bytes, ref: str) -> None:
    data = data.replace(b"ref: search_room", b"ref: " + ref.encode())
    path = spec_folder / "mutated.yaml"
    path.write_bytes(data)
    labels = {str(path), str(spec_folder / "common.yaml"), str(spec_folder / "./common.yaml")}
    _runs["test_demo_file_mutations"] += 1
    py_trees.blackboard.Blackboard.clear()
    try:
        spec = load_spec(path, registry=REGISTRY)
    except SpecError as exc:
        _check_error(exc, labels)
    else:
        _build_all(spec, labels)


@pytest.mark.parametrize("name", ["missing.yaml", "", "a\0b.yaml", "x" * 5000 + ".yaml", "latin1.yaml"])
def test_load_spec_of_a_bad_path_is_a_spec_error(spec_folder: Path, name: str) -> None:
    (spec_folder / "latin1.yaml").write_bytes("description: caf\xe9".encode("latin-1"))
    with pytest.raises(SpecError) as caught:
        load_spec(spec_folder / name if name else spec_folder, registry=REGISTRY)
    assert caught.value.problem.strip()


# ---------------------------------------------------------------------------------------------
# 4. YAML edge cases
# ---------------------------------------------------------------------------------------------


def _laughs(levels: int, width: int, inner: str = "lol") -> str:
    lines = [f"l0: &l0 {inner}"]
    for level in range(1, levels + 1):
        lines.append(f"l{level}: &l{level} [" + ", ".join([f"*l{level - 1}"] * width) + "]")
    return "\n".join(lines)


def _nested(kind: str, depth: int) -> str:
    if kind == "flow_list":
        return "[" * depth + "]" * depth
    if kind == "open_list":
        return "[" * depth
    if kind == "flow_map":
        return "{a: " * depth + "b" + "}" * depth
    if kind == "dash":
        return "- " * depth + "x"
    if kind == "block_map":
        return "".join(" " * i + "a:\n" for i in range(depth))
    if kind == "block_list":
        return "".join("  " * i + "-\n" for i in range(depth))
    if kind == "inverters":
        return "trees: {main: {root: " + "{inverter: {child: " * depth + "Success" + "}}" * depth + "}}"
    if kind == "sequences":
        opening = "{sequence: {memory: true, children: ["
        return "trees: {main: {root: " + opening * depth + "Success" + "]}}" * depth + "}}"
    if kind == "subtrees":
        trees = [f"t{i}: {{root: {{subtree: {{ref: t{i + 1}}}}}}}" for i in range(depth)]
        return "main: t0\ntrees: {" + ", ".join([*trees, f"t{depth}: {{root: Success}}"]) + "}"
    if kind == "value":
        return (
            "trees: {main: {root: {SetBlackboard: {key: '{k}', value: " + "[" * depth + "]" * depth + "}}}}"
        )
    raise AssertionError(kind)


NESTINGS = [
    "flow_list",
    "open_list",
    "flow_map",
    "dash",
    "block_map",
    "block_list",
    "inverters",
    "sequences",
    "subtrees",
    "value",
]

TAGGED = [
    '!!python/object/apply:os.system ["echo"]',
    f"!!python/object/apply:builtins.exec [\"open('{MARKER}', 'w').close()\"]",
    f"!!python/object/new:builtins.exec [\"open('{MARKER}', 'w').close()\"]",
    f"!!python/object/apply:pathlib.Path.touch [!!python/object/apply:pathlib.Path ['{MARKER}']]",
    "!!python/name:os.system",
    "!!python/module:os",
    "!!python/tuple [1, 2]",
    "!!python/object:collections.OrderedDict {}",
    "!!binary aGVsbG8=",
    "!!binary ==not base64",
    "!!set {a, b}",
    "!!omap [{a: 1}, {b: 2}]",
    "!!pairs [{a: 1}, {a: 2}]",
    "!!timestamp 2001-12-14",
    "!!timestamp 2001-02-29",
    "!!int abc",
    "!!int ''",
    "!!float x",
    "!!bool maybe",
    "!!null [1]",
    "!!str {a: 1}",
    "!!map [1, 2]",
    "!!seq {a: 1}",
    "!!map abc",
    "!!seq abc",
    "!custom value",
    "!<tag:example.com,2000:x> 1",
    "!<!> x",
    "{<<: [1, 2]}",
    "{<<: {a: 1}, b: 2}",
    "{? [a]: 1}",
    "{? {a: 1}: 1}",
]

DUPLICATES = [
    "trees: {main: {root: Success}, main: {root: Failure}}",
    "trees: {main: {root: Success, root: Failure}}",
    "version: 1\nversion: 1\ntrees: {main: {root: Success}}",
    "blackboard: {1: a, 0x1: b}\ntrees: {main: {root: Success}}",
    "blackboard: {true: a, yes: b}\ntrees: {main: {root: Success}}",
    "blackboard: {1: a, 1.0: b}\ntrees: {main: {root: Success}}",
    "trees: {main: {root: {sequence: {memory: true, memory: false, children: [Success]}}}}",
    "trees: {main: {root: {Log: {message: a, message: b}}}}",
    "blackboard: {.nan: a, .nan: b}\ntrees: {main: {root: Success}}",
    "a: &a {x: 1}\nb: {<<: *a, x: 2}\ntrees: {main: {root: Success}}",
]

LONG = [
    "trees: {{main: {{root: {{Log: {{message: '{}'}}}}}}}}",
    "trees: {{main: {{root: {{Success: {{name: '{}'}}}}}}}}",
    "trees: {{main: {{root: '{}'}}}}",
    "trees: {{'{}': {{root: Success}}}}",
    "blackboard: {{'{}': 1}}\ntrees: {{main: {{root: Success}}}}",
    "description: '{}'\ntrees: {{main: {{root: Success}}}}",
    "{}: 1",
    "trees: {{main: {{root: {{subtree: {{ref: '{}'}}}}}}}}",
]

edge_cases = st.one_of(
    st.builds(_laughs, st.integers(1, 9), st.integers(1, 10), st.sampled_from(["lol", "x" * 1000, "{a: 1}"])),
    st.builds(
        lambda laughs, use: (
            laughs + "\ntrees: {main: {root: {SetBlackboard: {key: '{k}', value: *l" + str(use) + "}}}}"
        ),
        st.builds(_laughs, st.just(4), st.integers(1, 10)),
        st.integers(0, 4),
    ),
    # Up to 400 levels: past the YAML limit (200) and, through subtrees, the node limit (100). Deeper
    # documents are in test_bad_documents_give_clear_spec_errors (PyYAML takes ~1.5 s on 5000 '[').
    st.builds(_nested, st.sampled_from(NESTINGS), st.integers(1, 400)),
    st.builds(
        lambda template, tagged: template.format(tagged),
        st.sampled_from(TEXT_TEMPLATES),
        st.sampled_from(TAGGED),
    ),
    st.sampled_from(DUPLICATES),
    st.builds(
        lambda template, size, char: template.format(char * size),
        st.sampled_from(LONG),
        st.sampled_from([1, 1023, 1025, 10_000, 200_000]),
        st.sampled_from(["x", "é", "\U0001f600", "\u2028"]),
    ),
    st.builds(
        lambda text: "trees: {main: {root: {Log: {message: " + yaml.safe_dump(text).strip() + "}}}}",
        st.text(alphabet=st.characters(exclude_categories=("Cs",)), max_size=100),
    ),
)


@pytest.mark.parametrize("tagged", TAGGED)
def test_no_tag_runs_code(tagged: str) -> None:
    text = "blackboard:\n  entry: " + tagged + "\ntrees: {main: {root: Success}}"
    if "python/" in tagged:
        with pytest.raises(SpecError, match="could not determine a constructor"):
            loads_spec(text, label=LABEL, registry=REGISTRY)
    else:
        _load("test_no_tag_runs_code", text)
    assert not MARKER.exists(), "a YAML tag ran code"


@_settings("test_yaml_edge_cases")
@given(text=edge_cases)
def test_yaml_edge_cases(text: str) -> None:
    _load("test_yaml_edge_cases", text)
    assert not MARKER.exists(), "a YAML tag ran code"


# ---------------------------------------------------------------------------------------------
# Edge cases that must fail in a particular way (the bugs the fuzzing found stay fixed)
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("main: [a]\ntrees: {main: {root: Success}}", "'main' must name one of the trees, got a list"),
        ("main: {a: 1}\ntrees: {main: {root: Success}}", "'main' must name one of the trees, got a mapping"),
        ("x: " + "1" * 5000, "is too large (more than 1000 digits)"),
        ("x: -0x" + "f" * 900, "is too large (more than 1000 digits)"),
        ("x: 2020-13-45", "'2020-13-45' is not a valid date or time"),
        ("x: 2001-12-14 21:59:43 +99:00", "is not a valid date or time"),
        ("x: !!int abc", "'abc' is not an integer"),
        ("x: !!int ''", "'' is not an integer"),
        ("x: !!float _", "'_' is not a number"),
        ("x: !!bool maybe", "'maybe' is not true or false"),
        ("x: !!timestamp nope", "'nope' is not a valid date or time"),
        ("x: !!map abc", "the tag !!map needs a mapping, found a plain value"),
        ("x: !!seq {a: 1}", "the tag !!seq needs a sequence, found a mapping"),
        ("x: !!int [1]", "the tag !!int needs a plain value, found a sequence"),
        ("a: &a [*a]", "nested more than 200 levels deep"),
        ("trees: {main: {root: Success, root: Failure}}", "duplicate key 'root' (first on line 1)"),
        (
            "trees:\n  main:\n    root: Success\n  main:\n    root: Failure",
            "fuzz.yaml:4: duplicate key 'main'",
        ),
        ("[" * 5000, "nested too deeply"),
        ("- " * 5000 + "x", "nested"),
        (_nested("block_list", 5000), "nested"),
        (_nested("flow_map", 5000), "nested"),
        (_nested("sequences", 5000), "nested"),
        (_laughs(9, 10), "expands to more than"),
        ('x: !!python/object/apply:os.system ["echo"]', "could not determine a constructor"),
        (
            "trees: {main: {root: {subtree: {ref: t, params: {r: [1]}}}}, "
            "t: {params: [r], root: {Log: {message: '{r." + "1" * 5000 + "}'}}}}",
            "is past the end (length 1)",
        ),
        ("trees: {main: {root: {Log: {self: 1}}}}", "Log has no parameter 'self'"),
        (
            "trees: {main: {root: {timeout: {seconds: .nan, child: Success}}}}",
            "'seconds' must be a number >= 0",
        ),
        ("trees: {main: {root: {Wait: {seconds: .nan}}}}", "parameter 'seconds' must be a number, got nan"),
        (
            "trees: {main: {root: {timeout: {seconds: " + "9" * 400 + ", child: Success}}}}",
            "'seconds' must be at most 1.79769e+308 (or .inf)",
        ),
        (
            "trees: {main: {root: {SearchPlace: {place: a, target: b, duration_s: " + "9" * 400 + "}}}}",
            "parameter 'duration_s' must be a number of at most 1.79769e+308 in size (or .inf)",
        ),
        (
            "trees: {main: {root: {subtree: {ref: main}}}}",
            "subtrees include each other in a loop: main -> main",
        ),
        (_nested("inverters", 99), "nested more than 200 levels deep"),
        (_nested("subtrees", 150), "nodes are nested more than 100 deep"),
    ],
    ids=lambda value: value[:40],
)
def test_bad_documents_give_clear_spec_errors(text: str, message: str) -> None:
    with pytest.raises(SpecError) as caught:
        loads_spec(text, label=LABEL, registry=REGISTRY)
    assert message in str(caught.value)
    if caught.value.location is not None:
        assert caught.value.location.file == LABEL


def test_fuzz_total() -> None:
    assert sum(EXAMPLES.values()) >= MIN_TOTAL
    if not all(_runs[name] for name in EXAMPLES):
        pytest.skip("not every fuzz test ran")
    assert sum(_runs[name] for name in EXAMPLES) >= MIN_TOTAL, _runs
