"""The godhs-bt command line as a whole: the parser and its commands, usage and internal errors,
exit codes, start-up without the heavy libraries, log messages."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from godhs_bt import cli
from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.registry import default_registry
from godhs_bt.cli.parser import build_parser

BAD_SPEC = "trees:\n  main:\n    root:\n      sequence:\n        memory: true\n        children: [Sucess]\n"


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        cli.main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.startswith("godhs-bt ")


# One command line per command that parses, to find the handler the command module declared.
COMMAND_LINES = {
    "run": ["run", "demo"],
    "render": ["render", "demo"],
    "nodes": ["nodes"],
    "bench": ["bench", "ticks"],
    "report": ["report", "results"],
    "sweep": ["sweep", "sweep.yaml"],
    "ask": ["ask", "infer_room", "--candidates", "kitchen"],
    "eval-reasoner": ["eval-reasoner"],
    "scene": ["scene", "check", "flat"],
    "map": ["map", "show", "run.jsonl", "--png", "map.png"],
    "plan": ["plan", "show", "--scene", "flat", "--carrier", "c", "--feature", "top", "--png", "plan.png"],
}


def test_each_command_is_a_module_declaring_its_parser_and_handler() -> None:
    import pkgutil

    from godhs_bt.cli.parser import COMMANDS

    shared = {"__main__", "exits", "options", "parser"}
    modules = {info.name for info in pkgutil.iter_modules(cli.__path__)} - shared
    assert {command.__name__.rpartition(".")[2] for command in COMMANDS} == modules
    (commands,) = (a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert list(commands.choices) == list(COMMAND_LINES)  # in the order of --help
    for name, argv in COMMAND_LINES.items():
        handler = build_parser().parse_args(argv).handler
        assert handler.__module__ == "godhs_bt.cli." + name.replace("-", "_") and handler.__name__ == "handle"


def test_usage_errors_are_exit_2() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "godhs_bt.cli", "frobnicate"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 2 and "invalid choice" in result.stderr


def test_installed_entry_point_answers_help() -> None:
    result = subprocess.run(["godhs-bt", "run", "--help"], capture_output=True, text=True, check=False)
    assert result.returncode == 0 and "--status" in result.stdout and "--max-ticks" in result.stdout


def test_spec_errors_are_exit_2_without_traceback(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = tmp_path / "bad.yaml"
    spec.write_text(BAD_SPEC)
    for command in ("run", "render"):
        code, _, err = run_cli(capsys, command, str(spec))
        assert code == 2
        assert f"{spec}:6" in err and "Sucess" in err and "Success" in err
        assert "Traceback" not in err
    code, _, err = run_cli(capsys, "run", str(tmp_path / "missing.yaml"))
    assert code == 2 and "demo" in err


class Boom(Behaviour):
    """Raises, as a buggy behaviour would."""

    type_id = "Boom"

    def update(self) -> Status:
        raise RuntimeError("kaboom")


@pytest.fixture
def boom_spec(tmp_path: Path) -> Iterator[Path]:
    registry = default_registry()
    registry.add(Boom)
    spec = tmp_path / "boom.yaml"
    spec.write_text("trees:\n  main:\n    root: Boom\n")
    yield spec
    registry._types.pop("Boom")


def test_internal_errors_are_exit_3_with_traceback_on_debug(
    capsys: pytest.CaptureFixture[str], boom_spec: Path, tmp_path: Path
) -> None:
    log = tmp_path / "boom.jsonl"
    code, out, err = run_cli(capsys, "run", str(boom_spec), "--log", str(log))
    assert code == 3 and "outcome: error" in out
    assert "kaboom" in err and "--debug" in err and "Traceback" not in err
    assert any(
        "Traceback" in (json.loads(line).get("traceback") or "") for line in log.read_text().splitlines()
    )
    code, _, err = run_cli(capsys, "--debug", "run", str(boom_spec), "--no-log")
    assert code == 3 and "Traceback" in err


def test_debug_is_taken_before_and_after_the_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    assert run_cli(capsys, "--debug", "run", "demo", "--no-log")[0] == 0
    assert run_cli(capsys, "run", "demo", "--no-log", "--debug")[0] == 0
    assert build_parser().parse_args(["--debug", "nodes"]).debug is True
    assert build_parser().parse_args(["nodes", "--debug"]).debug is True
    assert build_parser().parse_args(["nodes"]).debug is False


@pytest.mark.parametrize("argv", [["--help"], ["render", "demo"], ["render", "darko_drive"], ["nodes"]])
def test_the_cli_starts_without_the_heavy_libraries_or_numpy(argv: list[str]) -> None:
    code = (
        "import sys; from godhs_bt import cli\n"
        "try:\n"
        f"    cli.main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "heavy = ('numpy', 'pybullet', 'pinocchio', 'open3d')\n"
        "print('HEAVY', sorted(m for m in heavy if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "HEAVY []"


def test_log_messages_print_after_what_stdout_printed_before_them(tmp_path: Path) -> None:
    code = (
        "import logging, sys; from godhs_bt import cli; cli._show_log_messages();"
        "print('first'); logging.getLogger('godhs_bt.x').warning('second')"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout == "first\n" and done.stderr == "godhs-bt: WARNING: second\n"
