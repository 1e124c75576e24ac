"""``godhs-bt plan show``: plan one feature of a carrier as the tree does and draw the plan
(:mod:`godhs_bt.plan_view`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from godhs_bt.cli.options import add_show_command

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``plan`` and its ``show`` subcommand."""
    plan_show = add_show_command(
        commands,
        ("plan", "draw a feature's pose plan", "Plan one feature of a carrier and draw it."),
        ("draw a feature's plan", "Plan one feature of one carrier of a scene as the tree does and draw it "
         "from above and from the side: the carrier cloud, the feature map, the EE poses as camera "
         "frusta, the CH poses and both tours."),
    )  # fmt: skip
    plan_show.add_argument("--scene", required=True, metavar="NAME|FILE", help="a bundled scene or a file")
    plan_show.add_argument("--carrier", required=True, metavar="ID", help="the carrier's ID in the scene")
    plan_show.add_argument("--feature", required=True, metavar="F", help="top, bottom, sides or inside")
    plan_show.add_argument("--order", default="both", metavar="ORDER",
                           help="unsorted, ee, ch, both (default) or optimal")  # fmt: skip
    plan_show.add_argument("--png", type=Path, required=True, metavar="OUT", help="the PNG to write")
    plan_show.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Plan the feature and draw the plan."""
    from godhs_bt.plan_view import draw

    print(f"wrote {draw(args.scene, args.carrier, args.feature, args.png, args.order)}")
    return 0
