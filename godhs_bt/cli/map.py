"""``godhs-bt map show``: draw what an exploration mapped, from its episode log
(:mod:`godhs_bt.map_view`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from godhs_bt.cli.options import add_show_command

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``map`` and its ``show`` subcommand."""
    map_show = add_show_command(
        commands,
        ("map", "draw what an exploration mapped", "Draw the map of an episode log."),
        ("draw an episode's map", "Draw the occupancy map, the rooms with their inferred types, the robot's "
         "path and the carriers with their IDs, from an episode log of an exploration."),
    )  # fmt: skip
    map_show.add_argument("log", type=Path, metavar="LOG", help="the episode log (JSON lines)")
    map_show.add_argument("--png", type=Path, required=True, metavar="OUT", help="the PNG to write")
    map_show.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Draw the map of the episode log."""
    from godhs_bt.map_view import draw

    print(f"wrote {draw(args.log, args.png)}")
    return 0
