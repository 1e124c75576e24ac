"""The godhs-bt command line: commands, output and exit codes."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from godhs_bt import cli
from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.registry import default_registry

from .conftest import needs_graphviz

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


def test_run_demo_finds_the_target(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "run", "demo", "--no-log")
    assert code == 0
    assert "outcome: found" in out and "1 reorder(s)" in out


def test_run_status_shows_trees_and_reorders(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "run", "demo", "--no-log", "--status", "--every", "40", "--ascii")
    assert code == 0
    assert "--- tick 40" in out and "--- final" in out
    assert "Rooms reordered" in out and "living_room > kitchen > bedroom > bathroom" in out
    assert "{o} Rooms [*]" in out or "{o} Rooms [o]" in out
    assert "found orange at kitchen" in out


def test_run_writes_the_episode_log(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    log = tmp_path / "episode.jsonl"
    code, out, _ = run_cli(capsys, "run", "demo", "--log", str(log))
    assert code == 0 and str(log) in out
    events = [json.loads(line) for line in log.read_text().splitlines()]
    kinds = [e["event"] for e in events]
    assert kinds[0] == "spec" and kinds[1] == "episode_start" and kinds[-1] == "episode_end"
    assert "reorder" in kinds and "status" in kinds and "write" in kinds
    assert events[-1]["outcome"] == "found"


def test_run_set_overrides_the_blackboard(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "run", "demo", "--no-log", "--set", "rooms=[kitchen, bedroom]")
    assert code == 0 and "0 reorder(s)" in out
    code, _, _ = run_cli(capsys, "run", "demo", "--no-log", "--set", "target=banana")
    assert code == 1
    code, _, err = run_cli(capsys, "run", "demo", "--no-log", "--set", "nokey")
    assert code == 2 and "KEY=VALUE" in err


def test_run_budget_is_exit_1(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "run", "demo", "--no-log", "--max-ticks", "5")
    assert code == 1 and "outcome: budget" in out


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


@needs_graphviz
def test_render_text_ascii_and_dot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, out, _ = run_cli(capsys, "render", "demo")
    assert code == 0 and "ObjectSearch" in out and "Room[<room>]" in out
    code, out, _ = run_cli(capsys, "render", "demo", "--ascii")
    assert code == 0 and "{o} Rooms" in out and out.isascii()
    code, out, _ = run_cli(capsys, "render", "demo", "--dot", str(tmp_path / "demo.dot"))
    assert code == 0
    assert (tmp_path / "demo.dot").read_text().lstrip().startswith(("digraph", "strict digraph"))
    assert (tmp_path / "demo.png").exists() and (tmp_path / "demo.svg").exists()


def test_render_without_graphviz_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("shutil.which", lambda name: None)
    code, out, _ = run_cli(capsys, "render", "demo", "--dot", str(tmp_path / "t.dot"))
    assert code == 0 and "graphviz is not installed" in out and "apt-get install graphviz" in out
    assert (tmp_path / "t.dot").exists() and not (tmp_path / "t.png").exists()


def test_nodes_lists_types_with_params_and_keys(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "nodes")
    assert code == 0
    assert "GoToPlace" in out and "param place: a string (required)" in out
    assert "key   arrived: write (default {robot_place}, logged)" in out
    assert "node kinds: sequence, selector, parallel" in out
    code, out, _ = run_cli(capsys, "nodes", "PromoteHinted")
    assert code == 0 and "stand-in for re-ranking" in out and "key   ranking: readwrite" in out
    code, _, err = run_cli(capsys, "nodes", "Nope")
    assert code == 2 and "GoToPlace" in err


def test_unknown_benchmark_is_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "bench", "nope")
    assert code == 2 and "ticks" in err


def test_usage_errors_are_exit_2() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "godhs_bt.cli", "frobnicate"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 2 and "invalid choice" in result.stderr


def test_installed_entry_point_answers_help() -> None:
    result = subprocess.run(["godhs-bt", "run", "--help"], capture_output=True, text=True, check=False)
    assert result.returncode == 0 and "--status" in result.stdout and "--max-ticks" in result.stdout


def test_status_shows_the_last_statuses_when_a_budget_ends_the_run(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run_cli(
        capsys, "run", "demo", "--no-log", "--status", "--every", "1000", "--max-ticks", "30", "--ascii"
    )
    assert code == 1
    final = out.split("--- final, tick 30")[1]
    assert "GoToPlace [*]" in final and "to living_room" in final


def test_a_world_error_at_setup_is_a_usage_error(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = tmp_path / "no_world.yaml"
    spec.write_text("trees:\n  main:\n    root: {timeout: {seconds: 1, clock: sim, child: Running}}\n")
    code, out, err = run_cli(capsys, "run", str(spec), "--no-log")
    assert code == 2 and "outcome: error (WorldError during setup)" in out
    assert "clock: sim needs a world" in err and "Traceback" not in err


def test_run_drives_darko_in_the_pybullet_world(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    log = tmp_path / "drive.jsonl"
    code, out, _ = run_cli(capsys, "run", "darko_drive", "--log", str(log))
    assert code == 0 and "outcome: succeeded" in out
    poses = [json.loads(line)["value"] for line in log.read_text().splitlines() if '"/base_pose"' in line]
    assert poses[-1] == pytest.approx([4.5, 0.0, 1.5708], abs=0.04)


def test_nodes_lists_the_capabilities_each_behaviour_requires(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["nodes"]) == 0
    out = capsys.readouterr().out
    blocks = {block.split()[0]: block for block in out.split("\n\n") if block.strip()}
    assert "requires Base" in blocks["MoveBase"]
    assert "requires Camera" in blocks["Capture"]
    assert "requires" not in blocks["SortCarriers"]
    assert "only in worlds of type fake" in blocks["GoToPlace"]
    assert "darko:" in out and "provides Clock, Base, Arm, Lidar, Camera, Articulation" in out
    assert cli.main(["nodes", "MoveArm"]) == 0
    assert "requires Arm" in capsys.readouterr().out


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


def test_ctrl_c_stops_the_run_cleanly_logs_the_end_and_exits_130(tmp_path: Path) -> None:
    spec = tmp_path / "forever.yaml"
    spec.write_text("trees: {main: {root: {TickCounter: {name: Forever, duration: 100000000}}}}\n")
    log = tmp_path / "forever.jsonl"
    process = subprocess.Popen(
        [sys.executable, "-m", "godhs_bt.cli", "run", str(spec), "--log", str(log), "--rate", "50"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # Interrupted once the run is under way (its first events are in the log); a busy machine
    # may take a while to start the interpreter.
    deadline = time.monotonic() + 120
    while not (log.exists() and "episode_start" in log.read_text()):
        assert time.monotonic() < deadline and process.poll() is None, "the run did not start"
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 130, err
    assert "outcome: interrupted (interrupted by SIGINT)" in out
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert events[-1]["event"] == "episode_end" and events[-1]["outcome"] == "interrupted"
    assert any(e["event"] == "status" and e["node"] == "Forever" and e["new"] == "invalid" for e in events)


def test_quick_runs_never_share_a_log(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for _ in range(3):
        assert run_cli(capsys, "run", "demo")[0] == 0
    logs = sorted((tmp_path / "runs").glob("demo-*.jsonl"))
    assert len(logs) == 3
    for log in logs:
        assert [json.loads(line)["event"] for line in log.read_text().splitlines()].count("episode_end") == 1


def test_an_existing_log_is_not_appended_to_unless_asked(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    log = tmp_path / "run.jsonl"
    assert run_cli(capsys, "run", "demo", "--log", str(log))[0] == 0
    code, _, err = run_cli(capsys, "run", "demo", "--log", str(log))
    assert code == 2 and "exists already" in err
    assert run_cli(capsys, "run", "demo", "--log", str(log), "--append-log")[0] == 0
    ends = [line for line in log.read_text().splitlines() if '"episode_end"' in line]
    assert len(ends) == 2


def test_outcome_says_found_only_for_a_search_that_found_its_target(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert "outcome: found" in run_cli(capsys, "run", "demo", "--no-log")[1]
    spec = tmp_path / "ok.yaml"
    spec.write_text("trees: {main: {root: Success}}\n")
    code, out, _ = run_cli(capsys, "run", str(spec), "--no-log")
    assert code == 0 and "outcome: succeeded" in out


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--max-wall-s", "-1"], "--max-wall-s must be a number more than 0"),
        (["--max-wall-s", "0"], "--max-wall-s must be a number more than 0"),
        (["--rate", "-5"], "--rate must be a number more than 0"),
        (["--max-ticks", "-3"], "--every and --max-ticks must be at least 1"),
        (["--set", "tagret=apple"], "--set tagret: no node of this spec reads it"),
        (["--fidelity", "kinematic"], "fake world has no setting 'fidelity'"),
    ],
)
def test_bad_run_options_are_exit_2_naming_the_option(
    capsys: pytest.CaptureFixture[str], argv: list[str], words: str
) -> None:
    code, _, err = run_cli(capsys, "run", "demo", "--no-log", *argv)
    assert code == 2 and words in err, err


def test_set_names_the_keys_the_spec_uses_and_set_new_adds_one(capsys: pytest.CaptureFixture[str]) -> None:
    _, _, err = run_cli(capsys, "run", "demo", "--no-log", "--set", "tagret=apple")
    assert "valid choices:" in err and "target" in err and "rooms" in err
    assert (
        run_cli(capsys, "run", "demo", "--no-log", "--set", "target=orange", "--set-new", "note=hi")[0] == 0
    )


def test_debug_is_taken_before_and_after_the_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    assert run_cli(capsys, "--debug", "run", "demo", "--no-log")[0] == 0
    assert run_cli(capsys, "run", "demo", "--no-log", "--debug")[0] == 0
    assert cli._parser().parse_args(["--debug", "nodes"]).debug is True
    assert cli._parser().parse_args(["nodes", "--debug"]).debug is True
    assert cli._parser().parse_args(["nodes"]).debug is False


def test_bench_help_lists_every_benchmark(capsys: pytest.CaptureFixture[str]) -> None:
    from godhs_bt.bench import BENCHMARKS, SUMMARIES

    with pytest.raises(SystemExit):
        cli.main(["bench", "--help"])
    out = capsys.readouterr().out
    assert set(SUMMARIES) == set(BENCHMARKS)
    for name, line in SUMMARIES.items():
        assert f"  {name}" in out and line in out


def test_an_empty_spec_says_it_is_empty(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = tmp_path / "empty.yaml"
    spec.write_text("# nothing yet\n")
    code, _, err = run_cli(capsys, "run", str(spec), "--no-log")
    assert code == 2 and "the spec is empty" in err


def test_log_messages_print_after_what_stdout_printed_before_them(tmp_path: Path) -> None:
    code = (
        "import logging, sys; from godhs_bt import cli; cli._show_log_messages();"
        "print('first'); logging.getLogger('godhs_bt.x').warning('second')"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout == "first\n" and done.stderr == "godhs-bt: WARNING: second\n"
