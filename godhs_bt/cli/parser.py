"""The parser of ``godhs-bt``: the global options, then one subparser per command module.

Each command module declares its own subparser (``add_parser(commands)``) and sets its
``handle`` as the parser's ``handler`` default; :data:`COMMANDS` lists them in the order
``godhs-bt --help`` shows them. The command modules import only argparse at start-up, so
building the whole parser stays as light as ``--version`` needs.
"""

from __future__ import annotations

import argparse
from typing import Any

from godhs_bt.cli import ask, bench, eval_reasoner, nodes, plan, render, report, run, scene, sweep
from godhs_bt.cli import map as map_command

COMMANDS = (run, render, nodes, bench, report, sweep, ask, eval_reasoner, scene, map_command, plan)


def version() -> str:
    """The installed version of godhs-bt (the package's own when it is not installed)."""
    from importlib import metadata

    try:
        return metadata.version("godhs-bt")
    except metadata.PackageNotFoundError:
        from godhs_bt import __version__

        return __version__


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``godhs-bt`` and all its commands."""
    parser = argparse.ArgumentParser(
        prog="godhs-bt",
        description="Behaviour trees for language-guided object search (GODHS): run, render and "
        "inspect tree specs.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {version()}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")
    # --debug is taken after the subcommand too; there it must not reset one given before it.
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True
    real_add_parser = commands.add_parser

    def add_parser(name: str, **kwargs: Any) -> argparse.ArgumentParser:
        return real_add_parser(name, parents=[debug, *kwargs.pop("parents", [])], **kwargs)

    commands.add_parser = add_parser  # type: ignore[method-assign]
    for command in COMMANDS:
        command.add_parser(commands)
    return parser
