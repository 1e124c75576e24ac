"""Building py_trees nodes from the nodes of a spec, checking each one on the way.

A :class:`Builder` builds one tree instance: it looks the node's kind up in the
table of :mod:`~godhs_bt.bt.spec.kinds` or, failing that, in the registry of
behaviour types, checks the node's settings, and builds it. Subtrees get
their own scope (explicit parameters, a private blackboard namespace per
instance); a ranked expansion's template is built once now (to check it) and
again for every element while the tree runs. When the world's capabilities
are known, every leaf is checked to need only what the world provides.
"""

from __future__ import annotations

import difflib
import hashlib
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import py_trees

from godhs_bt import yaml_lines
from godhs_bt.bt.ranked_expansion import RankedExpansion, element_id
from godhs_bt.bt.spec.kinds import KINDS, NODE_KINDS
from godhs_bt.bt.spec.reading import IDENT, REQUIRED, kind_of, line_of
from godhs_bt.errors import ParameterError, SpecError, SpecLocation
from godhs_bt.params import Deferred, Ref, absolute_key, parse_ref, walk_path

if TYPE_CHECKING:
    from godhs_bt.bt.spec.document import Loader, Spec, TreeDef

MAX_NODES = 20_000
MAX_DEPTH = 100

Node = py_trees.behaviour.Behaviour


@dataclass(frozen=True)
class Scope:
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
class At:
    """The location of the node being built."""

    spec: Spec
    line: int
    path: tuple[str, ...]

    def loc(self, line: int | None = None) -> SpecLocation:
        return SpecLocation(self.spec.source.label, line or self.line, " > ".join(self.path))

    def error(self, problem: str, line: int | None = None, choices: Any = None) -> SpecError:
        return SpecError(problem, self.loc(line), choices)


@dataclass
class NodeContext:
    """One node being built: its settings, where it is, and readers that fail with its location.

    The factories of :mod:`~godhs_bt.bt.spec.kinds` read every setting through it.
    """

    builder: Builder
    kind: str
    name: str
    body: Mapping[str, Any]
    at: At
    scope: Scope
    depth: int

    @property
    def what(self) -> str:
        return f"{self.kind} '{self.name}'"

    def error(self, problem: str, key: str | None = None, choices: Any = None) -> SpecError:
        """A SpecError at this node, on the line of setting ``key`` when given."""
        return self.at.error(problem, line_of(self.body, key) if key is not None else None, choices)

    def require(self, key: str, hint: str) -> Any:
        if key not in self.body:
            raise self.error(f"{self.what} needs '{key}': {hint}")
        return self.body[key]

    def flag(self, key: str, default: Any = REQUIRED) -> bool:
        if key not in self.body and default is not REQUIRED:
            return bool(default)
        value = self.require(key, "true or false")
        if not isinstance(value, bool):
            raise self.error(f"{self.what}: '{key}' must be true or false, got {kind_of(value)}", key)
        return value

    def choice(self, key: str, choices: Any) -> str:
        value = self.require(key, "one of " + ", ".join(choices))
        if not isinstance(value, str) or value not in choices:
            raise self.error(f"{self.what}: {key} {value!r} is not valid", key, choices)
        return value

    def number(self, key: str, integer: bool, minimum: float) -> Any:
        value = self.require(key, f"a number >= {minimum}")
        ok_type = int if integer else (int, float)
        # `value != value` is NaN, which compares false with everything and so passes `< minimum`.
        if isinstance(value, bool) or not isinstance(value, ok_type) or value != value or value < minimum:
            kind = "a whole number" if integer else "a number"
            raise self.error(f"{self.what}: '{key}' must be {kind} >= {minimum}, got {kind_of(value)}", key)
        if not integer and isinstance(value, int) and value > sys.float_info.max:
            # Used as a float, which an integer this large cannot become (OverflowError).
            raise self.error(
                f"{self.what}: '{key}' must be at most {sys.float_info.max:g} (or .inf), "
                f"got {kind_of(value)}",
                key,
            )
        return value

    def child(self, key: str = "child") -> Node:
        raw = self.require(key, "a node")
        child_at = At(self.at.spec, self.at.line, (*self.at.path, key))
        return self.builder.node(raw, child_at, self.scope, line_of(self.body, key), self.depth + 1)

    def children(self, key: str = "children") -> list[Node]:
        children_raw = self.require(key, "a list of nodes")
        if not isinstance(children_raw, list) or not children_raw:
            raise self.error(f"{self.what}: '{key}' must be a non-empty list of nodes", key)
        prefix = () if key == "children" else (key,)
        return [
            self.builder.node(
                raw,
                At(self.at.spec, self.at.line, (*self.at.path, *prefix, f"[{index}]")),
                self.scope,
                line_of(children_raw, index),
                self.depth + 1,
            )
            for index, raw in enumerate(children_raw)
        ]

    def value(self, raw: Any) -> Any:
        return self.builder.value(raw, self.scope, self.at)


def segment(text: str) -> str:
    """A blackboard namespace segment for ``text``, distinct for distinct texts.

    Characters a key cannot hold become ``_``; a short digest of the original keeps
    texts apart that only differ in those characters ("a-b" and "a_b").
    """
    if re.fullmatch(r"[A-Za-z0-9_]+", text):
        return text
    digest = hashlib.blake2s(text.encode("utf-8", "surrogatepass"), digest_size=3).hexdigest()
    return (re.sub(r"[^A-Za-z0-9_]", "_", text) or "_") + "_" + digest


class Builder:
    """Builds the py_trees nodes of one tree instance (and, later, of ranked children).

    Args:
        loader: parses the other spec files that subtrees refer to.
        spec: the spec whose trees are built.
        provides: the capabilities of the world the tree will run in, each leaf checked
            against them; None when the world is not known yet.
        world_name: what messages call that world (the spec's world type by default).
    """

    def __init__(
        self,
        loader: Loader,
        spec: Spec,
        provides: tuple[type, ...] | None = None,
        world_name: str | None = None,
    ) -> None:
        self.loader = loader
        self.spec = spec
        self.registry = spec.registry
        self.provides = provides
        self.world_name = world_name
        self.count = 0
        self.stack: list[tuple[str, str]] = []
        self.namespaces: set[str] = set()
        # The other spec files the tree's subtrees came from, in the order first used, and the
        # global keys ({/key}) their nodes refer to, shared by every builder of the tree: what
        # their blackboards give those keys is the run's default (Spec.initial_blackboard).
        self.included: dict[str, Spec] = {}
        self.referenced: dict[str, set[str]] = {}
        self.root_label = spec.source.label

    def tree(self, definition: TreeDef) -> Node:
        at = At(self.spec, definition.line, (f"tree '{definition.name}'",))
        self.stack.append((self.spec.source.label, definition.name))
        try:
            return self.node(definition.root, at, Scope({}), definition.line, depth=0)
        finally:
            self.stack.pop()

    # -- nodes ---------------------------------------------------------------------------------

    def node(self, raw: Any, at: At, scope: Scope, line: int, depth: int) -> Node:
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
            raise at.error(f"a node must be a mapping or a behaviour type ID, got {kind_of(raw)}", line)
        if not isinstance(kind, str):
            raise at.error(f"a node's kind must be text, got {kind_of(kind)}", line, choices=self._kinds())
        if not isinstance(body, dict):
            raise at.error(
                f"the settings of '{kind}' must be a mapping (name: ..., ...), got {kind_of(body)}", line
            )
        line = getattr(body, "line", 0) or line
        name = body.get("name", kind)
        if not isinstance(name, str) or not name.strip():
            raise at.error(f"the name of a '{kind}' node must be non-empty text, got {kind_of(name)}", line)
        here = At(at.spec, line, (*at.path, f"{kind} '{name}'" if name != kind else kind))

        node_kind = KINDS.get(kind)
        if node_kind is not None:
            allowed = ("name", *node_kind.settings)
            for key in body:
                if key not in allowed:
                    raise here.error(
                        f"{kind} '{name}' has no setting {key!r}", line_of(body, key), choices=allowed
                    )
            return node_kind.build(NodeContext(self, kind, name, body, here, scope, depth))
        if kind in self.registry:
            return self.leaf(kind, name, body, here, scope)
        # The valid names are many (a long list is cut short): the nearest come first.
        close = difflib.get_close_matches(str(kind), self._kinds(), n=3)
        hint = f" (did you mean {', '.join(close)}?)" if close else ""
        raise at.error(f"unknown node kind or behaviour type '{kind}'{hint}", line, choices=self._kinds())

    def _kinds(self) -> list[str]:
        return [*NODE_KINDS, *self.registry.type_ids]

    def leaf(self, type_id: str, name: str, body: Mapping[str, Any], at: At, scope: Scope) -> Node:
        btype = self.registry.get(type_id)
        self._check_capabilities(btype.type_id, btype.requires, at)
        values = {}
        for key, raw in body.items():
            if key == "name":
                continue
            if not isinstance(key, str):
                raise at.error(
                    f"{type_id}: parameter names are text, got {kind_of(key)}", choices=btype.names
                )
            if key not in btype.names:
                # Checked here, not only by the factory: a name such as 'self' would clash with
                # the factory's own arguments and come back as a confusing TypeError.
                raise at.error(f"{type_id} has no parameter {key!r}", line_of(body, key), choices=btype.names)
            values[key] = self.value(raw, scope, At(at.spec, line_of(body, key), at.path))
        try:
            return btype.factory(name=name, **values)
        except ParameterError as exc:
            line = line_of(body, _named_param(str(exc), btype.names)) or at.line
            raise at.error(exc.problem, line, choices=exc.choices) from None
        except (TypeError, ValueError) as exc:
            raise at.error(f"{type_id} could not be built from these values: {exc}") from None

    def _check_capabilities(self, type_id: str, requires: tuple[type, ...], at: At) -> None:
        if self.provides is None:
            return
        missing = [c.__name__ for c in requires if c not in self.provides]
        if not missing:
            return
        from godhs_bt.world import world_types

        world = self.world_name or self.spec.world_type_name or "the world of this run"
        suitable = [name for name, kind in world_types().items() if all(c in kind.provides for c in requires)]
        provided = ", ".join(c.__name__ for c in self.provides) or "nothing"
        raise at.error(
            f"{type_id} needs a world with {', '.join(missing)}, which {world} does not provide "
            f"(it provides {provided}); use a world type that does",
            choices=suitable,
        )

    def subtree(self, node: NodeContext) -> Node:
        name, body, at, scope, depth = node.name, node.body, node.at, node.scope, node.depth
        what = node.what
        ref = node.require("ref", "a tree name, or 'file.yaml#tree'")
        if not isinstance(ref, str) or not ref:
            raise at.error(f"{what}: 'ref' must be a tree name or 'file.yaml#tree'", line_of(body, "ref"))
        spec = self.spec
        file_part, _, tree_name = ref.rpartition("#") if "#" in ref else ("", "", ref)
        if file_part or ref.endswith((".yaml", ".yml")):
            if not file_part:
                file_part, tree_name = ref, ""
            spec = self._other_file(file_part, at, line_of(body, "ref"))
            tree_name = tree_name or spec.main
        if tree_name not in spec.trees:
            raise at.error(
                f"{what}: no tree '{tree_name}' in {spec.source.label}",
                line_of(body, "ref"),
                choices=spec.trees,
            )
        definition = spec.trees[tree_name]
        frame = (spec.source.label, tree_name)
        if frame in self.stack:
            chain = " -> ".join(t for _, t in [*self.stack, frame])
            raise at.error(f"{what}: subtrees include each other in a loop: {chain}", line_of(body, "ref"))

        params_raw = body.get("params", {})
        if not isinstance(params_raw, dict):
            raise at.error(
                f"{what}: 'params' must be a mapping of parameter names to values", line_of(body, "params")
            )
        bindings: dict[str, Any] = {}
        for key, raw in params_raw.items():
            if key not in definition.params:
                raise at.error(
                    f"{what}: tree '{tree_name}' has no parameter {key!r}",
                    line_of(params_raw, key),
                    choices=definition.params,
                )
            bindings[key] = self.value(raw, scope, At(at.spec, line_of(params_raw, key), at.path))
        for key, default in definition.params.items():
            if key not in bindings:
                if default is REQUIRED:
                    raise at.error(
                        f"{what}: tree '{tree_name}' needs the parameter '{key}'", choices=definition.params
                    )
                bindings[key] = default
        segments = self._namespace((*scope.segments, segment(name)))
        inner = Scope(bindings, segments, "/" + "/".join(segments))
        inner_at = At(spec, definition.line, (*at.path, f"tree '{tree_name}'"))
        if spec.source.label != self.root_label:
            self.included.setdefault(spec.source.label, spec)
        builder = self if spec is self.spec else Builder(self.loader, spec, self.provides, self.world_name)
        if builder is not self:
            builder.count, builder.stack, builder.namespaces = self.count, self.stack, self.namespaces
            builder.included, builder.referenced = self.included, self.referenced
            builder.root_label = self.root_label
        self.stack.append(frame)
        try:
            built = builder.node(definition.root, inner_at, inner, definition.line, depth + 1)
        finally:
            self.stack.pop()
        self.count = builder.count
        if name != "subtree":
            built.name = name
        return built

    def _namespace(self, segments: tuple[str, ...]) -> tuple[str, ...]:
        candidate, n = segments, 1
        while "/".join(candidate) in self.namespaces:
            n += 1
            candidate = (*segments[:-1], f"{segments[-1]}_{n}")
        self.namespaces.add("/".join(candidate))
        return candidate

    def _other_file(self, relative: str, at: At, line: int) -> Spec:
        folder = self.spec.source.folder
        if folder is None:
            raise at.error(f"cannot resolve '{relative}': {self.spec.source.label} has no folder", line)
        target = folder.joinpath(relative)
        try:
            beside = target.is_file()
        except OSError as exc:
            raise at.error(f"cannot open '{relative}': {exc}", line) from None
        if not beside:
            # A spec of one's own may build on the shipped trees ("godhs.yaml#explore") from any
            # folder; a file of that name beside it comes first.
            from godhs_bt.bt.spec.document import bundled_trees

            bundled = bundled_trees()
            if relative not in bundled:
                raise at.error(
                    f"no spec file '{relative}' next to {self.spec.source.label}, nor a bundled tree",
                    line,
                    choices=sorted(bundled),
                )
            target = bundled[relative]
        return self.loader.files.get(str(target)) or self.loader.load_file(target)

    def ranked(self, node: NodeContext) -> Node:
        name, body, at, scope, depth = node.name, node.body, node.at, node.scope, node.depth
        what = node.what
        over = self.value(node.require("over", "the ranked list, e.g. '{rooms}'"), scope, at)
        if not isinstance(over, Ref):
            raise at.error(
                f"{what}: 'over' must be a blackboard reference to a list, such as '{{rooms}}', "
                f"got {kind_of(over)}",
                line_of(body, "over"),
            )
        var = node.require("as", "the loop variable's name, e.g. room")
        if not isinstance(var, str) or not IDENT.match(var):
            raise at.error(f"{what}: 'as' must be an identifier, got {kind_of(var)}", line_of(body, "as"))
        preempt = node.flag("preempt", default=False)
        reason = None
        if "reason" in body:
            reason = self.value(body["reason"], scope, at)
            if not isinstance(reason, Ref):
                raise at.error(f"{what}: 'reason' must be a blackboard reference", line_of(body, "reason"))
        template = node.require("child", "the subtree built for each element")
        child_line = line_of(body, "child")
        child_at = At(at.spec, at.line, (*at.path, "child"))

        def build_child(element: Any, builder: Builder = self) -> Node:
            # Runs while the tree runs, once per element; a fresh builder keeps counts per child.
            # The template was checked against the world's capabilities when the tree was built.
            fresh = Builder(builder.loader, builder.spec)
            fresh.stack = list(builder.stack)
            fresh.included, fresh.referenced = builder.included, builder.referenced
            fresh.root_label = builder.root_label
            child_scope = Scope(
                {**scope.bindings, var: element},
                (*scope.segments, segment(f"{name}_{element_id(element)}")),
                scope.namespace,
            )
            return fresh.node(template, child_at, child_scope, child_line, depth + 1)

        preview_scope = Scope(
            {**scope.bindings, var: Deferred(var)}, (*scope.segments, segment(name)), scope.namespace
        )
        preview = self.node(template, child_at, preview_scope, child_line, depth + 1)
        preview.name = f"{preview.name}[<{var}>]"
        return RankedExpansion(
            name=name, ranking=over, build_child=build_child, preempt=preempt, reason=reason, preview=preview
        )

    # -- values --------------------------------------------------------------------------------

    def value(self, raw: Any, scope: Scope, at: At) -> Any:
        """Resolve one spec value in ``scope``: a literal, a Ref or a Deferred."""
        parsed = parse_ref(raw)
        if parsed is None:
            return yaml_lines.plain(raw)
        key, path = parsed
        if key.startswith("/"):
            if at.spec.source.label != self.root_label:
                self.referenced.setdefault(at.spec.source.label, set()).add(key)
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
