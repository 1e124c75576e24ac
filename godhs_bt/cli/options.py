"""What several commands share: the language-model options, comma-separated lists, loading a
spec by file or bundled name, and a command whose only subcommand is ``show``.

Nothing here imports more than argparse at start-up; the session and the spec loader are
imported inside the functions that need them.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from typing import TypeAlias

    # The object ``add_subparsers`` returns, to which each command module adds its parser.
    Commands: TypeAlias = "argparse._SubParsersAction[argparse.ArgumentParser]"


def comma_list(text: str) -> tuple[str, ...]:
    """``a, b,,c`` as ``("a", "b", "c")``: an option's comma-separated list."""
    return tuple(item.strip() for item in text.split(",") if item.strip())


def load_spec_arg(spec_arg: str) -> Any:
    """The spec that SPEC names: a file, or the name of a bundled tree."""
    from godhs_bt.bt.spec import load_spec, resolve_spec_path

    return load_spec(resolve_spec_path(spec_arg))


def add_llm_options(parser: argparse.ArgumentParser) -> None:
    """The language-model options of ``run``, ``ask`` and ``eval-reasoner``."""
    parser.add_argument(
        "--llm",
        default="prior",
        metavar="BACKEND",
        help="prior (offline, the default), ollama:MODEL, openai:MODEL or faulty:RATE:BACKEND",
    )
    parser.add_argument(
        "--llm-host",
        metavar="URL",
        help="the model server (default: OLLAMA_HOST or localhost for ollama, OPENAI_BASE_URL for openai)",
    )
    parser.add_argument("--llm-timeout-s", type=float, default=60.0, metavar="S", help="per call (60)")
    parser.add_argument(
        "--prompts", type=Path, metavar="DIR", help="a folder of prompts replacing the shipped ones"
    )
    parser.add_argument(
        "--cache", type=Path, metavar="FILE", help="reply cache (default for ollama: the user cache folder)"
    )
    parser.add_argument("--no-cache", action="store_true", help="never read or write cached replies")


def llm_options(args: argparse.Namespace) -> dict[str, Any]:
    """The language-model options of ``run``, ``ask`` and ``eval-reasoner``, as Session takes them."""
    from godhs_bt.session import DEFAULT_CACHE

    return {
        "llm": args.llm,
        "llm_host": args.llm_host,
        "llm_timeout_s": args.llm_timeout_s,
        "prompts": args.prompts,
        "cache": None if args.no_cache else (args.cache or DEFAULT_CACHE),
    }


def add_show_command(
    commands: Commands, command: tuple[str, str, str], show: tuple[str, str]
) -> argparse.ArgumentParser:
    """``godhs-bt COMMAND show``: the command (name, help, description) and its show subcommand
    (help, description), whose parser is returned for its arguments."""
    name, help_text, description = command
    parser = commands.add_parser(name, help=help_text, description=description)
    subcommands = parser.add_subparsers(dest=f"{name}_command", metavar="SUBCOMMAND")
    subcommands.required = True
    return subcommands.add_parser("show", help=show[0], description=show[1])
