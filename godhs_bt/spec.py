"""Tree specs: YAML documents that wire registered behaviour types into py_trees trees.

A spec names its trees; one of them is the main tree, the others are subtrees
that nodes instantiate with explicit parameters::

    version: 1
    main: main
    blackboard: {target: orange, rooms: [kitchen, bedroom]}
    world: {type: fake, places: {...}}
    trees:
      main:
        root:
          ranked:
            name: Rooms
            over: "{rooms}"
            as: room
            child: {subtree: {ref: search_room, params: {room: "{room}"}}}
      search_room:
        params: [room, {duration_s: 2.0}]
        root:
          GoToPlace: {place: "{room}"}

Every node is a mapping with one key, its kind: a composite (``sequence``,
``selector``, ``parallel``), a decorator (``retry``, ``timeout``, ...), a
``subtree`` reference, a ``ranked`` expansion, or a behaviour type ID from the
registry. A bare type ID (``- Success``) is a leaf without parameters.

Values written ``{key}`` are blackboard references, resolved when the node
ticks. Inside a subtree, ``{name}`` is one of the subtree's parameters when it
declares one by that name (the caller's value or reference is substituted),
otherwise a key private to that subtree instance; ``{/key}`` is always the
global entry. In a ranked expansion's template, ``{<as>}`` is the element.

Everything is checked at load: :func:`load_spec` builds the main tree (and the
trees that take no parameters) once and raises :class:`~godhs_bt.errors.SpecError`
with the file, line, node path and valid choices at the first problem. Only
``yaml.safe_load`` semantics are used; nothing in a spec is evaluated as code.
"""

from __future__ import annotations

import hashlib
import re
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import py_trees

from godhs_bt import yaml_lines
from godhs_bt.errors import ParameterError, SpecError, SpecLocation
from godhs_bt.params import Deferred, Ref, absolute_key, parse_ref, walk_path
from godhs_bt.ranked_expansion import RankedExpansion, element_id
from godhs_bt.registry import Registry, default_registry
from godhs_bt.sim_timeout import SimTimeout

if sys.version_info >= (3, 11):
    from importlib.resources.abc import Traversable
else:
    from importlib.abc import Traversable

SPEC_VERSION = 1
MAX_NODES = 20_000
MAX_DEPTH = 100

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_BLACKBOARD_KEY = re.compile(r"^/?[A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z_][A-Za-z0-9_]*)*$")
_REQUIRED: Any = object()

COMPOSITES = ("sequence", "selector", "parallel")
STATUS_CONVERSIONS: dict[str, type[py_trees.decorators.Decorator]] = {
    "running_is_failure": py_trees.decorators.RunningIsFailure,
    "running_is_success": py_trees.decorators.RunningIsSuccess,
    "failure_is_success": py_trees.decorators.FailureIsSuccess,
    "failure_is_running": py_trees.decorators.FailureIsRunning,
    "success_is_failure": py_trees.decorators.SuccessIsFailure,
    "success_is_running": py_trees.decorators.SuccessIsRunning,
    "passthrough": py_trees.decorators.PassThrough,
}
DECORATORS = (
    "retry",
    "timeout",
    "repeat",
    "inverter",
    "one_shot",
    "eternal_guard",
    "condition",
    "status_to_blackboard",
    *STATUS_CONVERSIONS,
)
NODE_KINDS = (*COMPOSITES, *DECORATORS, "subtree", "ranked")
# A timeout counts wall-clock seconds (py_trees' own, right on a robot) or the world's simulated ones.
CLOCKS = ("wall", "sim")
PARALLEL_POLICIES = ("success_on_all", "success_on_one", "success_on_selected")
ONE_SHOT_POLICIES = {
    "on_completion": py_trees.common.OneShotPolicy.ON_COMPLETION,
    "on_successful_completion": py_trees.common.OneShotPolicy.ON_SUCCESSFUL_COMPLETION,
}
STATUSES = {
    "success": py_trees.common.Status.SUCCESS,
    "failure": py_trees.common.Status.FAILURE,
    "running": py_trees.common.Status.RUNNING,
}
TOP_LEVEL_KEYS = ("version", "description", "main", "blackboard", "world", "trees")
TREE_KEYS = ("description", "params", "root")


# ---------------------------------------------------------------------------------------------
# Sources and the loaded spec
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SpecSource:
    """Where a spec's text comes from: a label for messages and the folder for relative refs."""

    label: str
    folder: Traversable | None


def bundled_trees() -> dict[str, Traversable]:
    """The tree specs shipped in the package (``godhs_bt.trees``), by file name."""
    folder = resources.files("godhs_bt.trees")
    return {item.name: item for item in folder.iterdir() if item.name.endswith(".yaml")}


def resolve_spec_path(spec: str) -> Traversable:
    """A spec given on the command line: an existing file, or the name of a bundled tree.

    Raises:
        SpecError: when neither exists, listing the bundled trees.
    """
    path = Path(spec)
    if path.is_file():
        return path
    bundled = bundled_trees()
    for candidate in (spec, f"{spec}.yaml"):
        if candidate in bundled:
            return bundled[candidate]
    raise SpecError(
        f"no spec file '{spec}' (not a file, not a bundled tree)",
        choices=sorted(name.removesuffix(".yaml") for name in bundled),
    )


@dataclass
class TreeDef:
    """One named tree of a spec: its parameters (name -> default or required) and root node."""

    name: str
    params: dict[str, Any]
    root: Any
    line: int
    description: str = ""

    @property
    def required_params(self) -> list[str]:
        return [name for name, default in self.params.items() if default is _REQUIRED]


@dataclass
class Spec:
    """A loaded and checked tree spec.

    Attributes:
        source: where it came from.
        description: the spec's own description.
        main: the name of the tree that :meth:`build` builds by default.
        blackboard: initial blackboard entries (absolute key -> value).
        world: the ``world`` section (``type`` and its settings), or None.
        trees: the named trees.
    """

    source: SpecSource
    description: str
    main: str
    blackboard: dict[str, Any]
    world: dict[str, Any] | None
    trees: dict[str, TreeDef]
    registry: Registry = field(repr=False, default_factory=default_registry)
    _loader: _Loader | None = field(default=None, repr=False)

    def build(self, tree: str | None = None) -> py_trees.behaviour.Behaviour:
        """Build a fresh instance of a tree (the main one by default).

        Raises:
            SpecError: if the tree is unknown or needs parameters.
        """
        name = tree or self.main
        if name not in self.trees:
            raise SpecError(f"no tree '{name}' in {self.source.label}", choices=self.trees)
        definition = self.trees[name]
        if definition.required_params:
            raise SpecError(
                f"tree '{name}' needs parameters ({', '.join(definition.required_params)}); "
                "it can only be built as a subtree"
            )
        loader = self._loader or _Loader(self.registry)
        return _Builder(loader, self).tree(definition)


def load_spec(spec: str | Path | Traversable, registry: Registry | None = None) -> Spec:
    """Load and check a spec file (a path, or a resource such as a bundled tree).

    Raises:
        SpecError: for anything wrong with the file or any tree reachable from its main tree.
    """
    source = Path(spec) if isinstance(spec, str) else spec
    loader = _Loader(registry or default_registry())
    return loader.load_file(source)


def loads_spec(text: str, label: str = "<string>", registry: Registry | None = None) -> Spec:
    """Load and check a spec from text; relative subtree files resolve from the current folder."""
    loader = _Loader(registry or default_registry())
    return loader.load_text(text, SpecSource(label, Path.cwd()))


# ---------------------------------------------------------------------------------------------
# Parsing the document
# ---------------------------------------------------------------------------------------------


class _Loader:
    """Parses spec files (each once) and checks them by building their trees."""

    def __init__(self, registry: Registry) -> None:
        self.registry = registry
        self.files: dict[str, Spec] = {}

    def load_file(self, path: Traversable) -> Spec:
        label = str(path)
        if label in self.files:
            return self.files[label]
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise SpecError(f"no such spec file: {label}") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise SpecError(f"cannot read spec file {label}: {exc}") from None
        except ValueError as exc:  # a path the OS cannot take, such as one with a NUL character
            raise SpecError(f"cannot read spec file {label!r}: {exc}") from None
        folder = path.parent if isinstance(path, Path) else _parent_of(path)
        return self.load_text(text, SpecSource(label, folder))

    def load_text(self, text: str, source: SpecSource) -> Spec:
        try:
            document = yaml_lines.load(text)
        except yaml_lines.YamlError as exc:
            raise SpecError(exc.problem, SpecLocation(source.label, exc.line)) from None
        spec = self._parse(document, source)
        self.files[source.label] = spec
        self._check(spec)
        return spec

    def _parse(self, document: Any, source: SpecSource) -> Spec:
        def where(line: int, path: str = "") -> SpecLocation:
            return SpecLocation(source.label, line, path)

        if not isinstance(document, yaml_lines.LineDict):
            raise SpecError(
                "a spec is a mapping with the keys "
                + ", ".join(TOP_LEVEL_KEYS)
                + f", got {_kind_of(document)}",
                where(getattr(document, "line", 0)),
            )
        for key in document:
            if key not in TOP_LEVEL_KEYS:
                raise SpecError(
                    f"unknown top-level key {key!r}", where(document.line_of(key)), choices=TOP_LEVEL_KEYS
                )
        version = document.get("version", SPEC_VERSION)
        if version != SPEC_VERSION or isinstance(version, bool):
            raise SpecError(
                f"unsupported spec version {version!r}", where(document.line_of("version")), choices=["1"]
            )
        description = document.get("description", "")
        if not isinstance(description, str):
            raise SpecError("description must be text", where(document.line_of("description")))

        trees_raw = document.get("trees")
        if not isinstance(trees_raw, yaml_lines.LineDict) or not trees_raw:
            raise SpecError(
                "a spec needs 'trees': a mapping of tree names to trees", where(document.line_of("trees"))
            )
        trees = {}
        for name, raw in trees_raw.items():
            line = trees_raw.line_of(name)
            if not isinstance(name, str) or not _IDENT.match(name):
                raise SpecError(f"tree name {name!r} must be an identifier (letters, digits, _)", where(line))
            trees[name] = self._parse_tree(name, raw, line, where)

        main = document.get("main")
        if main is None:
            main = "main" if "main" in trees else next(iter(trees)) if len(trees) == 1 else None
        if not isinstance(main, str) or main not in trees:
            raise SpecError(
                f"'main' must name one of the trees, got {_kind_of(main)}"
                if main is not None
                else "the spec has several trees "
                "and none is called 'main': say which one runs with 'main: NAME'",
                where(document.line_of("main")),
                choices=trees,
            )

        blackboard_raw = document.get("blackboard", {})
        if not isinstance(blackboard_raw, dict):
            raise SpecError(
                "blackboard must be a mapping of keys to values", where(document.line_of("blackboard"))
            )
        blackboard = {}
        for key, value in blackboard_raw.items():
            if not isinstance(key, str) or not _BLACKBOARD_KEY.match(key):
                raise SpecError(
                    f"blackboard key {key!r} must be a name like 'target' or 'robot/pose'",
                    where(_line_of(blackboard_raw, key)),
                )
            blackboard[absolute_key(key)] = yaml_lines.plain(value)

        world = document.get("world")
        if world is not None:
            from godhs_bt.world import world_types

            types = world_types()
            if not isinstance(world, dict) or not isinstance(world.get("type"), str):
                raise SpecError(
                    "world must be a mapping with a 'type'", where(document.line_of("world")), choices=types
                )
            if world["type"] not in types:
                raise SpecError(
                    f"unknown world type {world['type']!r}", where(_line_of(world, "type")), choices=types
                )
            world = yaml_lines.plain(world)
        return Spec(source, description, main, blackboard, world, trees, self.registry, self)

    def _parse_tree(
        self, name: str, raw: Any, line: int, where: Callable[[int, str], SpecLocation]
    ) -> TreeDef:
        path = f"tree '{name}'"
        if not isinstance(raw, yaml_lines.LineDict):
            raise SpecError(
                f"a tree is a mapping with 'root' (and optional 'params'), got {_kind_of(raw)}",
                where(line, path),
            )
        for key in raw:
            if key not in TREE_KEYS:
                hint = " (put the node under 'root:')" if key in NODE_KINDS or key in self.registry else ""
                raise SpecError(
                    f"unknown key {key!r} in a tree{hint}", where(raw.line_of(key), path), choices=TREE_KEYS
                )
        if "root" not in raw:
            raise SpecError("a tree needs a 'root' node", where(raw.line, path))
        params: dict[str, Any] = {}
        params_raw = raw.get("params", [])
        if not isinstance(params_raw, list):
            raise SpecError(
                "params is a list of names (required) or {name: default} (optional)",
                where(raw.line_of("params"), path),
            )
        for index, item in enumerate(params_raw):
            item_line = _line_of(params_raw, index)
            if isinstance(item, str):
                pname, default = item, _REQUIRED
            elif isinstance(item, dict) and len(item) == 1:
                ((pname, default),) = item.items()
            else:
                raise SpecError(
                    f"params[{index}] must be a name or {{name: default}}, got {_kind_of(item)}",
                    where(item_line, path),
                )
            if not isinstance(pname, str) or not _IDENT.match(pname):
                raise SpecError(f"parameter name {pname!r} must be an identifier", where(item_line, path))
            if pname in params:
                raise SpecError(f"parameter '{pname}' is declared twice", where(item_line, path))
            params[pname] = default if default is _REQUIRED else yaml_lines.plain(default)
        description = raw.get("description", "")
        return TreeDef(
            name, params, raw["root"], raw.line, description if isinstance(description, str) else ""
        )

    def _check(self, spec: Spec) -> None:
        # Build (and discard) the main tree and every tree that needs no parameters, so that
        # every node reachable from them is checked now; trees with parameters are checked
        # where they are instantiated.
        for name, definition in spec.trees.items():
            if name == spec.main or not definition.required_params:
                root = _Builder(self, spec).tree(definition)
                dispose(root)


def _parent_of(item: Traversable) -> Traversable | None:
    # Resources from importlib are Paths in every install layout this package supports.
    return item.parent if isinstance(item, Path) else None


def _line_of(container: Any, key: Any) -> int:
    line_of = getattr(container, "line_of", None)
    return line_of(key) if line_of is not None else 0


def _kind_of(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return f"{type(value).__name__} {value!r}"[:80]


def dispose(root: py_trees.behaviour.Behaviour) -> None:
    """Release the blackboard clients of a tree that will not run (py_trees keeps them globally)."""
    for node in root.iterate():
        for client in getattr(node, "blackboards", []):
            # py_trees' own unregister() trips over a key registered for both read and write.
            keys = set(client.read) | set(client.write) | set(client.exclusive)
            for key in keys:
                client.unregister_key(key, clear=False, update_namespace_cache=False)
            py_trees.blackboard.Blackboard.clients.pop(client.unique_identifier, None)


# ---------------------------------------------------------------------------------------------
# Building trees
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Scope:
    """Names visible to the nodes being built.

    Attributes:
        bindings: subtree parameters and loop variables -> literal, Ref or Deferred.
        segments: the path of subtree instances and ranked children down to here, from which
            subtree instances get unique private namespaces.
        namespace: the private blackboard namespace of the innermost subtree instance.
    """

    bindings: Mapping[str, Any]
    segments: tuple[str, ...] = ()
    namespace: str = "/"


@dataclass(frozen=True)
class _At:
    """The location of the node being built."""

    spec: Spec
    line: int
    path: tuple[str, ...]

    def loc(self, line: int | None = None) -> SpecLocation:
        return SpecLocation(self.spec.source.label, line or self.line, " > ".join(self.path))

    def error(self, problem: str, line: int | None = None, choices: Any = None) -> SpecError:
        return SpecError(problem, self.loc(line), choices)


def _segment(text: str) -> str:
    """A blackboard namespace segment for ``text``, distinct for distinct texts.

    Characters a key cannot hold become ``_``; a short digest of the original keeps
    texts apart that only differ in those characters ("a-b" and "a_b").
    """
    if re.fullmatch(r"[A-Za-z0-9_]+", text):
        return text
    digest = hashlib.blake2s(text.encode("utf-8", "surrogatepass"), digest_size=3).hexdigest()
    return (re.sub(r"[^A-Za-z0-9_]", "_", text) or "_") + "_" + digest


class _Builder:
    """Builds the py_trees nodes of one tree instance (and, later, of ranked children)."""

    def __init__(self, loader: _Loader, spec: Spec) -> None:
        self.loader = loader
        self.spec = spec
        self.registry = loader.registry
        self.count = 0
        self.stack: list[tuple[str, str]] = []
        self.namespaces: set[str] = set()

    def tree(self, definition: TreeDef) -> py_trees.behaviour.Behaviour:
        at = _At(self.spec, definition.line, (f"tree '{definition.name}'",))
        self.stack.append((self.spec.source.label, definition.name))
        try:
            return self.node(definition.root, at, _Scope({}), definition.line, depth=0)
        finally:
            self.stack.pop()

    # -- nodes ---------------------------------------------------------------------------------

    def node(self, raw: Any, at: _At, scope: _Scope, line: int, depth: int) -> py_trees.behaviour.Behaviour:
        self.count += 1
        if self.count > MAX_NODES:
            raise at.error(f"the tree has more than {MAX_NODES} nodes", line)
        if depth > MAX_DEPTH:
            raise at.error(f"nodes are nested more than {MAX_DEPTH} deep", line)
        line = getattr(raw, "line", 0) or line
        if isinstance(raw, str):
            kind, body = raw, yaml_lines.LineDict()
            body.line = line
        elif isinstance(raw, dict):
            if len(raw) != 1:
                raise at.error(
                    "a node is a mapping with exactly one key, its kind "
                    f"(got {', '.join(repr(k) for k in raw) or 'no keys'})",
                    line,
                    choices=self._kinds(),
                )
            ((kind, body),) = raw.items()
            if body is None:
                body = yaml_lines.LineDict()
                body.line = line
        else:
            raise at.error(f"a node must be a mapping or a behaviour type ID, got {_kind_of(raw)}", line)
        if not isinstance(kind, str):
            raise at.error(f"a node's kind must be text, got {_kind_of(kind)}", line, choices=self._kinds())
        if not isinstance(body, dict):
            raise at.error(
                f"the settings of '{kind}' must be a mapping (name: ..., ...), got {_kind_of(body)}", line
            )
        line = getattr(body, "line", 0) or line
        name = body.get("name", kind)
        if not isinstance(name, str) or not name.strip():
            raise at.error(f"the name of a '{kind}' node must be non-empty text, got {_kind_of(name)}", line)
        here = _At(at.spec, line, (*at.path, f"{kind} '{name}'" if name != kind else kind))

        if kind in COMPOSITES:
            return self.composite(kind, name, body, here, scope, depth)
        if kind in DECORATORS:
            return self.decorator(kind, name, body, here, scope, depth)
        if kind == "subtree":
            return self.subtree(name, body, here, scope, depth)
        if kind == "ranked":
            return self.ranked(name, body, here, scope, depth)
        if kind in self.registry:
            return self.leaf(kind, name, body, here, scope)
        raise at.error(f"unknown node kind or behaviour type '{kind}'", line, choices=self._kinds())

    def _kinds(self) -> list[str]:
        return [*NODE_KINDS, *self.registry.type_ids]

    def _check_keys(self, body: Mapping[str, Any], allowed: tuple[str, ...], what: str, at: _At) -> None:
        for key in body:
            if key not in allowed:
                raise at.error(f"{what} has no setting {key!r}", _line_of(body, key), choices=allowed)

    def _require(self, body: Mapping[str, Any], key: str, what: str, hint: str, at: _At) -> Any:
        if key not in body:
            raise at.error(f"{what} needs '{key}': {hint}")
        return body[key]

    def _bool(self, body: Mapping[str, Any], key: str, what: str, at: _At, default: Any = _REQUIRED) -> bool:
        if key not in body and default is not _REQUIRED:
            return bool(default)
        value = self._require(body, key, what, "true or false", at)
        if not isinstance(value, bool):
            raise at.error(
                f"{what}: '{key}' must be true or false, got {_kind_of(value)}", _line_of(body, key)
            )
        return value

    def _choice(self, body: Mapping[str, Any], key: str, what: str, choices: Any, at: _At) -> str:
        value = self._require(body, key, what, "one of " + ", ".join(choices), at)
        if not isinstance(value, str) or value not in choices:
            raise at.error(f"{what}: {key} {value!r} is not valid", _line_of(body, key), choices=choices)
        return value

    def _number(
        self, body: Mapping[str, Any], key: str, what: str, at: _At, integer: bool, minimum: float
    ) -> Any:
        value = self._require(body, key, what, f"a number >= {minimum}", at)
        ok_type = int if integer else (int, float)
        # `value != value` is NaN, which compares false with everything and so passes `< minimum`.
        if isinstance(value, bool) or not isinstance(value, ok_type) or value != value or value < minimum:
            kind = "a whole number" if integer else "a number"
            raise at.error(
                f"{what}: '{key}' must be {kind} >= {minimum}, got {_kind_of(value)}", _line_of(body, key)
            )
        if not integer and isinstance(value, int) and value > sys.float_info.max:
            # Used as a float, which an integer this large cannot become (OverflowError).
            raise at.error(
                f"{what}: '{key}' must be at most {sys.float_info.max:g} (or .inf), got {_kind_of(value)}",
                _line_of(body, key),
            )
        return value

    def _child(self, body: Mapping[str, Any], key: str, what: str, at: _At, scope: _Scope, depth: int) -> Any:
        raw = self._require(body, key, what, "a node", at)
        child_at = _At(at.spec, at.line, (*at.path, key))
        return self.node(raw, child_at, scope, _line_of(body, key), depth + 1)

    def composite(
        self, kind: str, name: str, body: Mapping[str, Any], at: _At, scope: _Scope, depth: int
    ) -> py_trees.behaviour.Behaviour:
        what = f"{kind} '{name}'"
        if kind == "parallel":
            self._check_keys(body, ("name", "policy", "synchronise", "selected", "children"), what, at)
        else:
            self._check_keys(body, ("name", "memory", "children"), what, at)
        children_raw = self._require(body, "children", what, "a list of nodes", at)
        if not isinstance(children_raw, list) or not children_raw:
            raise at.error(
                f"{what}: 'children' must be a non-empty list of nodes", _line_of(body, "children")
            )
        children = [
            self.node(
                raw,
                _At(at.spec, at.line, (*at.path, f"[{index}]")),
                scope,
                _line_of(children_raw, index),
                depth + 1,
            )
            for index, raw in enumerate(children_raw)
        ]
        if kind == "sequence":
            memory = self._bool(body, "memory", what, at)
            return py_trees.composites.Sequence(name=name, memory=memory, children=children)
        if kind == "selector":
            memory = self._bool(body, "memory", what, at)
            return py_trees.composites.Selector(name=name, memory=memory, children=children)
        policy_name = self._choice(body, "policy", what, PARALLEL_POLICIES, at)
        synchronise = self._bool(body, "synchronise", what, at, default=False)
        policy: py_trees.common.ParallelPolicy.Base
        if policy_name == "success_on_one":
            if "synchronise" in body:
                raise at.error(f"{what}: success_on_one does not synchronise", _line_of(body, "synchronise"))
            policy = py_trees.common.ParallelPolicy.SuccessOnOne()
        elif policy_name == "success_on_all":
            policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=synchronise)
        else:
            selected = self._require(
                body, "selected", what, "the names of the children that must succeed", at
            )
            names = [child.name for child in children]
            if not isinstance(selected, list) or not selected:
                raise at.error(
                    f"{what}: 'selected' must be a list of child names", _line_of(body, "selected")
                )
            picked = []
            for item in selected:
                if item not in names:
                    raise at.error(
                        f"{what}: selected child {item!r} is not among its children",
                        _line_of(body, "selected"),
                        choices=names,
                    )
                picked.append(children[names.index(item)])
            policy = py_trees.common.ParallelPolicy.SuccessOnSelected(
                children=picked, synchronise=synchronise
            )
        if "selected" in body and policy_name != "success_on_selected":
            raise at.error(
                f"{what}: 'selected' goes with policy success_on_selected", _line_of(body, "selected")
            )
        return py_trees.composites.Parallel(name=name, policy=policy, children=children)

    def decorator(
        self, kind: str, name: str, body: Mapping[str, Any], at: _At, scope: _Scope, depth: int
    ) -> py_trees.behaviour.Behaviour:
        what = f"{kind} '{name}'"
        extra: dict[str, tuple[str, ...]] = {
            "retry": ("attempts",),
            "timeout": ("seconds", "clock"),
            "repeat": ("times",),
            "one_shot": ("policy",),
            "eternal_guard": ("condition",),
            "condition": ("status",),
            "status_to_blackboard": ("key",),
        }
        self._check_keys(body, ("name", "child", *extra.get(kind, ())), what, at)
        # Settings are checked before the child so that errors point at this node first.
        if kind == "retry":
            attempts = self._number(body, "attempts", what, at, integer=True, minimum=1)
            return py_trees.decorators.Retry(
                name=name, child=self._child(body, "child", what, at, scope, depth), num_failures=attempts
            )
        if kind == "timeout":
            seconds = self._number(body, "seconds", what, at, integer=False, minimum=0)
            if seconds <= 0:
                raise at.error(f"{what}: 'seconds' must be more than 0", _line_of(body, "seconds"))
            clock = self._choice(body, "clock", what, CLOCKS, at) if "clock" in body else "wall"
            timeout_class = SimTimeout if clock == "sim" else py_trees.decorators.Timeout
            return timeout_class(
                name=name, child=self._child(body, "child", what, at, scope, depth), duration=float(seconds)
            )
        if kind == "repeat":
            times = body.get("times")
            if times == "forever":
                count = -1
            else:
                count = self._number(body, "times", what, at, integer=True, minimum=1)
            return py_trees.decorators.Repeat(
                name=name, child=self._child(body, "child", what, at, scope, depth), num_success=count
            )
        if kind == "one_shot":
            policy = self._choice(body, "policy", what, tuple(ONE_SHOT_POLICIES), at)
            return py_trees.decorators.OneShot(
                name=name,
                child=self._child(body, "child", what, at, scope, depth),
                policy=ONE_SHOT_POLICIES[policy],
            )
        if kind == "condition":
            status = self._choice(body, "status", what, tuple(STATUSES), at)
            return py_trees.decorators.Condition(
                name=name, child=self._child(body, "child", what, at, scope, depth), status=STATUSES[status]
            )
        if kind == "status_to_blackboard":
            raw_key = self._require(body, "key", what, "a blackboard reference such as '{status}'", at)
            ref = self.value(raw_key, scope, at)
            if not isinstance(ref, Ref) or ref.path:
                raise at.error(f"{what}: 'key' must be a blackboard reference such as '{{status}}'")
            return py_trees.decorators.StatusToBlackboard(
                name=name, child=self._child(body, "child", what, at, scope, depth), variable_name=ref.key
            )
        if kind == "eternal_guard":
            condition = self._child(body, "condition", what, at, scope, depth)
            return Guard(
                name=name, child=self._child(body, "child", what, at, scope, depth), condition=condition
            )
        if kind == "inverter":
            return py_trees.decorators.Inverter(
                name=name, child=self._child(body, "child", what, at, scope, depth)
            )
        return STATUS_CONVERSIONS[kind](name=name, child=self._child(body, "child", what, at, scope, depth))

    def leaf(
        self, type_id: str, name: str, body: Mapping[str, Any], at: _At, scope: _Scope
    ) -> py_trees.behaviour.Behaviour:
        btype = self.registry.get(type_id)
        values = {}
        for key, raw in body.items():
            if key == "name":
                continue
            if not isinstance(key, str):
                raise at.error(
                    f"{type_id}: parameter names are text, got {_kind_of(key)}", choices=btype.names
                )
            if key not in btype.names:
                # Checked here, not only by the factory: a name such as 'self' would clash with
                # the factory's own arguments and come back as a confusing TypeError.
                raise at.error(
                    f"{type_id} has no parameter {key!r}", _line_of(body, key), choices=btype.names
                )
            values[key] = self.value(raw, scope, _At(at.spec, _line_of(body, key), at.path))
        try:
            return btype.factory(name=name, **values)
        except ParameterError as exc:
            line = _line_of(body, _named_param(str(exc), btype.names)) or at.line
            raise at.error(exc.problem, line, choices=exc.choices) from None
        except (TypeError, ValueError) as exc:
            raise at.error(f"{type_id} could not be built from these values: {exc}") from None

    def subtree(
        self, name: str, body: Mapping[str, Any], at: _At, scope: _Scope, depth: int
    ) -> py_trees.behaviour.Behaviour:
        what = f"subtree '{name}'"
        self._check_keys(body, ("name", "ref", "params"), what, at)
        ref = self._require(body, "ref", what, "a tree name, or 'file.yaml#tree'", at)
        if not isinstance(ref, str) or not ref:
            raise at.error(f"{what}: 'ref' must be a tree name or 'file.yaml#tree'", _line_of(body, "ref"))
        spec = self.spec
        file_part, _, tree_name = ref.rpartition("#") if "#" in ref else ("", "", ref)
        if file_part or ref.endswith((".yaml", ".yml")):
            if not file_part:
                file_part, tree_name = ref, ""
            spec = self._other_file(file_part, at, _line_of(body, "ref"))
            tree_name = tree_name or spec.main
        if tree_name not in spec.trees:
            raise at.error(
                f"{what}: no tree '{tree_name}' in {spec.source.label}",
                _line_of(body, "ref"),
                choices=spec.trees,
            )
        definition = spec.trees[tree_name]
        frame = (spec.source.label, tree_name)
        if frame in self.stack:
            chain = " -> ".join(t for _, t in [*self.stack, frame])
            raise at.error(f"{what}: subtrees include each other in a loop: {chain}", _line_of(body, "ref"))

        params_raw = body.get("params", {})
        if not isinstance(params_raw, dict):
            raise at.error(
                f"{what}: 'params' must be a mapping of parameter names to values", _line_of(body, "params")
            )
        bindings: dict[str, Any] = {}
        for key, raw in params_raw.items():
            if key not in definition.params:
                raise at.error(
                    f"{what}: tree '{tree_name}' has no parameter {key!r}",
                    _line_of(params_raw, key),
                    choices=definition.params,
                )
            bindings[key] = self.value(raw, scope, _At(at.spec, _line_of(params_raw, key), at.path))
        for key, default in definition.params.items():
            if key not in bindings:
                if default is _REQUIRED:
                    raise at.error(
                        f"{what}: tree '{tree_name}' needs the parameter '{key}'", choices=definition.params
                    )
                bindings[key] = default
        segments = self._namespace((*scope.segments, _segment(name)))
        inner = _Scope(bindings, segments, "/" + "/".join(segments))
        inner_at = _At(spec, definition.line, (*at.path, f"tree '{tree_name}'"))
        builder = self if spec is self.spec else _Builder(self.loader, spec)
        if builder is not self:
            builder.count, builder.stack, builder.namespaces = self.count, self.stack, self.namespaces
        self.stack.append(frame)
        try:
            node = builder.node(definition.root, inner_at, inner, definition.line, depth + 1)
        finally:
            self.stack.pop()
        self.count = builder.count
        if name != "subtree":
            node.name = name
        return node

    def _namespace(self, segments: tuple[str, ...]) -> tuple[str, ...]:
        candidate, n = segments, 1
        while "/".join(candidate) in self.namespaces:
            n += 1
            candidate = (*segments[:-1], f"{segments[-1]}_{n}")
        self.namespaces.add("/".join(candidate))
        return candidate

    def _other_file(self, relative: str, at: _At, line: int) -> Spec:
        folder = self.spec.source.folder
        if folder is None:
            raise at.error(f"cannot resolve '{relative}': {self.spec.source.label} has no folder", line)
        target = folder.joinpath(relative)
        try:
            if not target.is_file():
                raise at.error(f"no spec file '{relative}' next to {self.spec.source.label}", line)
        except OSError as exc:
            raise at.error(f"cannot open '{relative}': {exc}", line) from None
        return self.loader.files.get(str(target)) or self.loader.load_file(target)

    def ranked(
        self, name: str, body: Mapping[str, Any], at: _At, scope: _Scope, depth: int
    ) -> py_trees.behaviour.Behaviour:
        what = f"ranked '{name}'"
        self._check_keys(body, ("name", "over", "as", "preempt", "reason", "child"), what, at)
        over = self.value(self._require(body, "over", what, "the ranked list, e.g. '{rooms}'", at), scope, at)
        if not isinstance(over, Ref):
            raise at.error(
                f"{what}: 'over' must be a blackboard reference to a list, such as '{{rooms}}', "
                f"got {_kind_of(over)}",
                _line_of(body, "over"),
            )
        var = self._require(body, "as", what, "the loop variable's name, e.g. room", at)
        if not isinstance(var, str) or not _IDENT.match(var):
            raise at.error(f"{what}: 'as' must be an identifier, got {_kind_of(var)}", _line_of(body, "as"))
        preempt = self._bool(body, "preempt", what, at, default=False)
        reason = None
        if "reason" in body:
            reason = self.value(body["reason"], scope, at)
            if not isinstance(reason, Ref):
                raise at.error(f"{what}: 'reason' must be a blackboard reference", _line_of(body, "reason"))
        template = self._require(body, "child", what, "the subtree built for each element", at)
        child_line = _line_of(body, "child")
        child_at = _At(at.spec, at.line, (*at.path, "child"))

        def build_child(element: Any, builder: _Builder = self) -> py_trees.behaviour.Behaviour:
            # Runs while the tree runs, once per element; a fresh builder keeps counts per child.
            fresh = _Builder(builder.loader, builder.spec)
            fresh.stack = list(builder.stack)
            segment = _segment(f"{name}_{element_id(element)}")
            child_scope = _Scope(
                {**scope.bindings, var: element}, (*scope.segments, segment), scope.namespace
            )
            return fresh.node(template, child_at, child_scope, child_line, depth + 1)

        preview_scope = _Scope(
            {**scope.bindings, var: Deferred(var)}, (*scope.segments, _segment(name)), scope.namespace
        )
        preview = self.node(template, child_at, preview_scope, child_line, depth + 1)
        preview.name = f"{preview.name}[<{var}>]"
        return RankedExpansion(
            name=name, ranking=over, build_child=build_child, preempt=preempt, reason=reason, preview=preview
        )

    # -- values --------------------------------------------------------------------------------

    def value(self, raw: Any, scope: _Scope, at: _At) -> Any:
        """Resolve one spec value in ``scope``: a literal, a Ref or a Deferred."""
        parsed = parse_ref(raw)
        if parsed is None:
            return yaml_lines.plain(raw)
        key, path = parsed
        if key.startswith("/"):
            return Ref(key, path)
        if key in scope.bindings:
            bound = scope.bindings[key]
            if isinstance(bound, Ref):
                return Ref(bound.key, bound.path + path)
            if isinstance(bound, Deferred):
                return Deferred(bound.name, bound.path + path)
            try:
                return walk_path(bound, path, f"{{{key}{''.join('.' + p for p in path)}}}")
            except ParameterError as exc:
                raise at.error(str(exc)) from None
        return Ref(absolute_key(key, scope.namespace), path)


def _named_param(message: str, names: list[str]) -> str | None:
    for name in names:
        if f"'{name}'" in message:
            return name
    return None


class Guard(py_trees.decorators.EternalGuard):
    """py_trees' eternal guard whose condition is a node ticked before every tick of the child.

    The child runs while the condition's status is not FAILURE; when it fails, the
    child is stopped and the guard fails.
    """

    def __init__(
        self, name: str, child: py_trees.behaviour.Behaviour, condition: py_trees.behaviour.Behaviour
    ):
        self.condition_node = condition
        super().__init__(name=name, child=child, condition=self._check)

    def _check(self) -> py_trees.common.Status:
        self.condition_node.tick_once()
        return self.condition_node.status

    def setup(self, **kwargs: Any) -> None:
        for node in self.condition_node.iterate():
            node.setup(**kwargs)


__all__ = [
    "NODE_KINDS",
    "Guard",
    "Spec",
    "SpecError",
    "SpecSource",
    "TreeDef",
    "bundled_trees",
    "dispose",
    "load_spec",
    "loads_spec",
    "resolve_spec_path",
]
