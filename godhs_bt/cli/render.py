"""``godhs-bt render``: print a spec's static tree, and write it as DOT (PNG, SVG with graphviz)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from godhs_bt.cli.exits import EXIT_FOUND
from godhs_bt.cli.options import load_spec_arg

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``render`` and its options."""
    render = commands.add_parser(
        "render", help="print a spec's tree", description="Print the static tree of a spec."
    )
    render.add_argument("spec", metavar="SPEC")
    render.add_argument("--tree", help="the tree to render (default: the spec's main tree)")
    render.add_argument("--ascii", action="store_true", help="ASCII instead of unicode")
    render.add_argument(
        "--dot",
        type=Path,
        metavar="FILE",
        help="also write DOT to FILE, and PNG and SVG beside it with graphviz",
    )
    render.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Print the spec's tree (and write its DOT)."""
    from godhs_bt.bt.render import graphviz_available, tree_text, write_dot

    spec = load_spec_arg(args.spec)
    root = spec.build(args.tree)
    print(tree_text(root, ascii_only=args.ascii))
    if args.dot is not None:
        written = write_dot(root, args.dot)
        print("wrote " + ", ".join(str(p) for p in written))
        if not graphviz_available():
            print("graphviz is not installed, so no PNG or SVG: install it with `apt-get install graphviz`")
    return EXIT_FOUND
