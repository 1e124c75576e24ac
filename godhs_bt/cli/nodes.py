"""``godhs-bt nodes``: the behaviour types of the registry (and of each world type), with their
parameters, blackboard keys and required capabilities.

It imports the registry and the behaviours' modules, never numpy: the behaviours import their
heavy libraries when they first run, and a test holds this command to that.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from godhs_bt.cli.exits import EXIT_FOUND

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``nodes`` and its argument."""
    nodes = commands.add_parser(
        "nodes",
        help="list the behaviour types",
        description="List every registered behaviour type with its parameters and blackboard keys.",
    )
    nodes.add_argument("type_id", nargs="?", metavar="TYPE", help="show one type in full")
    nodes.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """List the behaviour types, or show one in full."""
    from godhs_bt.bt.registry import default_registry
    from godhs_bt.bt.spec import NODE_KINDS
    from godhs_bt.world import world_types

    registry = default_registry()
    kinds = world_types()
    if args.type_id:
        # A type of a world's own (the fake world's GoToPlace) is found there too.
        for kind in kinds.values():
            registry = registry.with_modules(kind.behaviours)
        print(describe_type(registry.get(args.type_id), full=True))
        return EXIT_FOUND
    for btype in registry:
        print(describe_type(btype))
        print()
    for kind in kinds.values():
        own = registry.with_modules(kind.behaviours)
        for btype in own:
            if btype.type_id not in registry:
                print(describe_type(btype) + f"\n  only in worlds of type {kind.name}")
                print()
    print("world types:")
    for kind in kinds.values():
        print(f"  {kind.name}: {kind.doc}; provides {', '.join(c.__name__ for c in kind.provides)}")
    print("node kinds: " + ", ".join(NODE_KINDS) + " (see docs/trees.md)")
    return EXIT_FOUND


def describe_type(btype: Any, full: bool = False) -> str:
    """A behaviour type's parameters and keys, as ``godhs-bt nodes`` prints them."""
    import inspect

    lines = [f"{btype.type_id}  ({btype.origin})", f"  {btype.doc}"]
    if full:
        factory_doc = inspect.getdoc(btype.factory) if inspect.isclass(btype.factory) else None
        if factory_doc and "\n" in factory_doc:
            lines += ["  " + line for line in factory_doc.splitlines()[1:] if line.strip()]
    for param in btype.params:
        default = "required" if param.required else f"default {param.default!r}"
        refs = "" if param.ref_ok else ", literal only"
        lines.append(f"  param {param.name}: {param.type_name} ({default}{refs}) - {param.doc}")
    for key in btype.keys:
        default = f"default {key.default}" if key.default else "remapping required"
        logged = ", logged" if key.log else ""
        writer = f", needs a value: {key.written_by} first" if key.written_by else ""
        lines.append(f"  key   {key.name}: {key.access} ({default}{logged}{writer}) - {key.doc}")
    if not btype.params and not btype.keys:
        lines.append("  (no parameters)")
    if btype.requires:
        lines.append("  requires " + ", ".join(c.__name__ for c in btype.requires))
    return "\n".join(lines)
