"""The spec document: reading a YAML file into named trees, its blackboard and its world.

See :mod:`godhs_bt.bt.spec` for the format. :class:`Loader` parses each file once and
checks it by building its trees; :class:`Spec` is the result.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import py_trees

from godhs_bt import yaml_lines
from godhs_bt.bt.registry import Registry, default_registry
from godhs_bt.bt.spec.builder import Builder
from godhs_bt.bt.spec.kinds import NODE_KINDS
from godhs_bt.bt.spec.reading import IDENT, REQUIRED, kind_of, line_of
from godhs_bt.errors import SettingError, SpecError, SpecLocation
from godhs_bt.params import absolute_key

if sys.version_info >= (3, 11):
    from importlib.resources.abc import Traversable
else:
    from importlib.abc import Traversable

SPEC_VERSION = 1
_BLACKBOARD_KEY = re.compile(r"^/?[A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z_][A-Za-z0-9_]*)*$")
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
        return [name for name, default in self.params.items() if default is REQUIRED]


@dataclass
class Spec:
    """A loaded and checked tree spec.

    Attributes:
        source: where it came from.
        description: the spec's own description.
        main: the name of the tree that :meth:`build` builds by default.
        blackboard: initial blackboard entries (absolute key -> value).
        world: the ``world`` section (``type`` and its settings, checked), or None.
        trees: the named trees.
        registry: the behaviour types its nodes come from (with those of its world type).
    """

    source: SpecSource
    description: str
    main: str
    blackboard: dict[str, Any]
    world: dict[str, Any] | None
    trees: dict[str, TreeDef]
    registry: Registry = field(repr=False, default_factory=default_registry)
    _loader: Loader | None = field(default=None, repr=False)
    # Per tree, the other spec files its last build took subtrees from, and the global keys
    # their nodes refer to (Builder.included, Builder.referenced).
    _included: dict[str, tuple[dict[str, Spec], dict[str, set[str]]]] = field(
        default_factory=dict, repr=False
    )

    @property
    def world_type_name(self) -> str | None:
        """The type of the spec's world, None without a ``world`` section."""
        return None if self.world is None else str(self.world["type"])

    @property
    def provides(self) -> tuple[type, ...] | None:
        """The capabilities of the spec's world, None without a ``world`` section."""
        if self.world is None:
            return None
        from godhs_bt.world import world_type

        return world_type(self.world["type"]).provides

    def build(
        self,
        tree: str | None = None,
        provides: tuple[type, ...] | None = None,
        world_name: str | None = None,
    ) -> py_trees.behaviour.Behaviour:
        """Build a fresh instance of a tree (the main one by default).

        Args:
            tree: the tree's name.
            provides: the capabilities of the world it will run in, when the spec has no
                ``world`` section (with one, its world type's); every leaf is checked to need
                only these.
            world_name: what messages call that world (its class, for a world handed in).

        Raises:
            SpecError: if the tree is unknown, needs parameters, or has a leaf that needs a
                capability the world lacks.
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
        loader = self._loader or Loader(self.registry)
        if provides is None:
            provides = self.provides
        builder = Builder(loader, self, provides, world_name)
        root = builder.tree(definition)
        self._included[name] = (builder.included, builder.referenced)
        return root

    def initial_blackboard(self, tree: str | None = None) -> dict[str, Any]:
        """The blackboard a run of ``tree`` (the main one by default) starts with: this spec's
        ``blackboard`` over what the other spec files its subtrees come from give the global keys
        (``{/key}``) their own nodes refer to, the file used first winning among those. A
        variant that takes ``godhs.yaml#room`` runs with the entries godhs.yaml gives that tree
        (its re-ranking flags, its empty lists), unless it sets them itself; what a file gives
        keys only its other trees use (a demo's carrier) stays out.

        Raises:
            SpecError: as :meth:`build`, for a tree not built yet.
        """
        name = tree or self.main
        if name not in self._included:
            dispose(self.build(name))
        included, referenced = self._included[name]
        entries: dict[str, Any] = {}
        for label, other in reversed(list(included.items())):
            keys = referenced.get(label, set())
            entries.update({key: value for key, value in other.blackboard.items() if key in keys})
        entries.update(self.blackboard)
        return entries


def load_spec(spec: str | Path | Traversable, registry: Registry | None = None) -> Spec:
    """Load and check a spec file (a path, or a resource such as a bundled tree).

    Raises:
        SpecError: for anything wrong with the file or any tree reachable from its main tree.
    """
    source = Path(spec) if isinstance(spec, str) else spec
    loader = Loader(registry or default_registry())
    return loader.load_file(source)


def loads_spec(text: str, label: str = "<string>", registry: Registry | None = None) -> Spec:
    """Load and check a spec from text; relative subtree files resolve from the current folder."""
    loader = Loader(registry or default_registry())
    return loader.load_text(text, SpecSource(label, Path.cwd()))


# ---------------------------------------------------------------------------------------------
# Parsing the document
# ---------------------------------------------------------------------------------------------


class Loader:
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
        if document is None:
            raise SpecError(
                "the spec is empty (nothing but blanks or comments): a spec is a mapping with "
                "'trees' (and optional " + ", ".join(k for k in TOP_LEVEL_KEYS if k != "trees") + ")",
                SpecLocation(source.label),
            )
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
                + f", got {kind_of(document)}",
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
            if not isinstance(name, str) or not IDENT.match(name):
                raise SpecError(f"tree name {name!r} must be an identifier (letters, digits, _)", where(line))
            trees[name] = self._parse_tree(name, raw, line, where)

        main = document.get("main")
        if main is None:
            main = "main" if "main" in trees else next(iter(trees)) if len(trees) == 1 else None
        if not isinstance(main, str) or main not in trees:
            raise SpecError(
                f"'main' must name one of the trees, got {kind_of(main)}"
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
                    where(line_of(blackboard_raw, key)),
                )
            blackboard[absolute_key(key)] = yaml_lines.plain(value)

        world = document.get("world")
        registry = self.registry
        if world is not None:
            world, registry = self._parse_world(world, document.line_of("world"), where)
        return Spec(source, description, main, blackboard, world, trees, registry, self)

    def _parse_world(
        self, world: Any, line: int, where: Callable[[int, str], SpecLocation]
    ) -> tuple[dict[str, Any], Registry]:
        """The checked world section, and the registry with the world type's own behaviours."""
        from godhs_bt.world import world_type, world_type_names

        types = world_type_names()
        if not isinstance(world, dict) or not isinstance(world.get("type"), str):
            raise SpecError("world must be a mapping with a 'type'", where(line, ""), choices=types)
        if world["type"] not in types:
            raise SpecError(
                f"unknown world type {world['type']!r}", where(line_of(world, "type"), ""), choices=types
            )
        kind = world_type(world["type"])
        settings = {key: yaml_lines.plain(value) for key, value in world.items() if key != "type"}
        try:
            kind.check(settings)
        except SettingError as exc:
            setting_line = line_of(world, exc.setting) if exc.setting is not None else 0
            raise SpecError(f"world: {exc.problem}", where(setting_line or line, ""), exc.choices) from None
        return {"type": kind.name, **settings}, self.registry.with_modules(kind.behaviours)

    def _parse_tree(
        self, name: str, raw: Any, line: int, where: Callable[[int, str], SpecLocation]
    ) -> TreeDef:
        path = f"tree '{name}'"
        if not isinstance(raw, yaml_lines.LineDict):
            raise SpecError(
                f"a tree is a mapping with 'root' (and optional 'params'), got {kind_of(raw)}",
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
            item_line = line_of(params_raw, index)
            if isinstance(item, str):
                pname, default = item, REQUIRED
            elif isinstance(item, dict) and len(item) == 1:
                ((pname, default),) = item.items()
            else:
                raise SpecError(
                    f"params[{index}] must be a name or {{name: default}}, got {kind_of(item)}",
                    where(item_line, path),
                )
            if not isinstance(pname, str) or not IDENT.match(pname):
                raise SpecError(f"parameter name {pname!r} must be an identifier", where(item_line, path))
            if pname in params:
                raise SpecError(f"parameter '{pname}' is declared twice", where(item_line, path))
            params[pname] = default if default is REQUIRED else yaml_lines.plain(default)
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
                root = Builder(self, spec, spec.provides).tree(definition)
                dispose(root)


def _parent_of(item: Traversable) -> Traversable | None:
    # Resources from importlib are Paths in every install layout this package supports.
    return item.parent if isinstance(item, Path) else None


def dispose(root: py_trees.behaviour.Behaviour) -> None:
    """Release the blackboard clients of a tree that will not run again (py_trees keeps them globally)."""
    for node in root.iterate():
        for client in getattr(node, "blackboards", []):
            # py_trees' own unregister() trips over a key registered for both read and write.
            keys = set(client.read) | set(client.write) | set(client.exclusive)
            for key in keys:
                client.unregister_key(key, clear=False, update_namespace_cache=False)
            py_trees.blackboard.Blackboard.clients.pop(client.id(), None)
