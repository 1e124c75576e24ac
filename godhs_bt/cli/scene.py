"""``godhs-bt scene generate|check|show``: write a scene drawn from a seed, check a scene file,
or draw one top-down."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from godhs_bt.cli.exits import EXIT_FOUND

if TYPE_CHECKING:
    from godhs_bt.cli.options import Commands


def add_parser(commands: Commands) -> None:
    """Declare ``scene`` and its three subcommands."""
    scene = commands.add_parser(
        "scene",
        help="generate, check or draw a scene",
        description="Scene files: generate one from a seed, check one, or draw its plan as a PNG. "
        "FILE is a scene file or the name of a bundled scene.",
    )
    scene_commands = scene.add_subparsers(dest="scene_command", metavar="SUBCOMMAND")
    scene_commands.required = True
    generate = scene_commands.add_parser(
        "generate", help="write a random valid scene", description="Write a scene drawn from a seed."
    )
    generate.add_argument(
        "--seed", type=int, default=0, help="random seed (0); the same seed gives the same scene"
    )
    generate.add_argument("--rooms", type=int, default=5, metavar="K", help="number of rooms, 2 to 30 (5)")
    generate.add_argument(
        "--placements", type=Path, metavar="FILE", help="placement table of items (default: the shipped one)"
    )
    generate.add_argument(
        "--everyday",
        type=int,
        default=0,
        metavar="N",
        help="also N everyday things the catalogue lacks, declared under their own names (0)",
    )
    generate.add_argument(
        "-o", "--output", type=Path, required=True, metavar="FILE", help="the scene file to write"
    )
    check = scene_commands.add_parser(
        "check", help="check a scene file", description="Load a scene and print counts."
    )
    check.add_argument("file", metavar="FILE")
    show = scene_commands.add_parser(
        "show", help="draw a scene's plan", description="Draw a scene top-down as PNG."
    )
    show.add_argument("file", metavar="FILE")
    show.add_argument("--png", type=Path, required=True, metavar="OUT", help="the PNG to write")
    scene.set_defaults(handler=handle)


def _scene_counts(scene: Any) -> str:
    counts = (len(scene.rooms), len(scene.doors), len(scene.carriers), len(scene.items))
    return "{} rooms, {} doors, {} carriers, {} items".format(*counts)


def handle(args: argparse.Namespace) -> int:
    """Generate, check or draw a scene."""
    from godhs_bt.errors import GodhsError
    from godhs_bt.sim.scene import load_scene, loads_scene, resolve_scene_path

    if args.scene_command == "generate":
        from godhs_bt.sim.generator import generate, load_placements

        placements = load_placements(args.placements) if args.placements is not None else None
        text = generate(args.seed, args.rooms, placements, everyday=args.everyday)
        try:
            args.output.parent.mkdir(parents=True, exist_ok=True)
            args.output.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise GodhsError(f"cannot write {args.output}: {exc}") from None
        print(f"wrote {args.output}: {_scene_counts(loads_scene(text, str(args.output)))}")
        return EXIT_FOUND
    scene = load_scene(resolve_scene_path(args.file))
    if args.scene_command == "check":
        print(f"{scene.source}: ok, {_scene_counts(scene)}")
        return EXIT_FOUND
    from godhs_bt.sim.topdown import draw

    print(f"wrote {draw(scene, args.png)}: {_scene_counts(scene)}")
    return EXIT_FOUND
