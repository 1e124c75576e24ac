"""Fuzzing the spec loader with mutations of the bundled demo tree: of its structure, of its text
and of its file (the check and the strategies: spec_fuzzing)."""

from __future__ import annotations

import copy
from collections.abc import Callable
from pathlib import Path
from typing import Any

import py_trees
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from godhs_bt.bt.spec import dispose, load_spec, loads_spec
from godhs_bt.errors import SpecError

from .spec_fuzzing import (
    DEMO_TEXT,
    INTERESTING,
    KINDS,
    LABEL,
    PARAM_WORDS,
    REGISTRY,
    RUNS,
    SETTING_WORDS,
    VALID_BODIES,
    WORDS,
    YAML_FRAGMENTS,
    build_all,
    check_error,
    dump,
    flows,
    fuzz_settings,
    load,
    scalars,
    skeleton,
    values,
)

DEMO = yaml.safe_load(DEMO_TEXT)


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
        document["trees"]["helper"] = skeleton()["trees"]["helper"]
    return document


def test_the_demo_with_every_kind_loads() -> None:
    document = _demo_document(KINDS)
    # Without its fake world: the robot's behaviours need capabilities that world lacks.
    del document["world"]
    dispose(loads_spec(dump(document), label=LABEL, registry=REGISTRY).build())


@st.composite
def mutated_demo(draw: Callable[..., Any]) -> str:
    document: Any = _demo_document(draw(st.lists(st.sampled_from(KINDS), max_size=3, unique=True)))
    mutator = _Mutator(draw)
    for _ in range(draw(st.integers(1, 4))):
        document = mutator.apply(document)
    return dump(document, draw(flows))


@fuzz_settings("test_demo_structural_mutations")
@given(text=mutated_demo())
def test_demo_structural_mutations(text: str) -> None:
    load("test_demo_structural_mutations", text)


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


@fuzz_settings("test_demo_text_mutations")
@given(text=text_mutations(DEMO_TEXT))
def test_demo_text_mutations(text: str) -> None:
    load("test_demo_text_mutations", text)


@pytest.fixture(scope="module")
def spec_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # A folder with a valid second file, so that mutated references to other files resolve.
    folder = tmp_path_factory.mktemp("specs")
    (folder / "common.yaml").write_text(dump(skeleton()), encoding="utf-8")
    return folder


@fuzz_settings("test_demo_file_mutations")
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
    RUNS["test_demo_file_mutations"] += 1
    py_trees.blackboard.Blackboard.clear()
    try:
        spec = load_spec(path, registry=REGISTRY)
    except SpecError as exc:
        check_error(exc, labels)
    else:
        build_all(spec, labels)


@pytest.mark.parametrize("name", ["missing.yaml", "", "a\0b.yaml", "x" * 5000 + ".yaml", "latin1.yaml"])
def test_load_spec_of_a_bad_path_is_a_spec_error(spec_folder: Path, name: str) -> None:
    (spec_folder / "latin1.yaml").write_bytes("description: caf\xe9".encode("latin-1"))
    with pytest.raises(SpecError) as caught:
        load_spec(spec_folder / name if name else spec_folder, registry=REGISTRY)
    assert caught.value.problem.strip()
