"""godhs-bt run: outcomes and exit codes, the live status, the episode log, --set, budgets and
interrupts."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from godhs_bt import cli


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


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
    assert kinds[:3] == ["spec", "target", "episode_start"] and kinds[-1] == "episode_end"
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


def test_an_empty_spec_says_it_is_empty(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = tmp_path / "empty.yaml"
    spec.write_text("# nothing yet\n")
    code, _, err = run_cli(capsys, "run", str(spec), "--no-log")
    assert code == 2 and "the spec is empty" in err


def test_a_target_phrase_is_grounded_before_the_search_and_logged(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    log = tmp_path / "run.jsonl"
    argv = [
        "run",
        "godhs",
        "--scene",
        "flat",
        "--target",
        "my Cellphones",
        "--max-ticks",
        "1",
        "--log",
        str(log),
    ]
    code, out, _ = run_cli(capsys, *argv)
    assert code == 1  # the tick budget, not the phrase
    assert "target: 'my Cellphones' -> phone (synonym via cell_phone)" in out
    records = [json.loads(line) for line in log.read_text().splitlines()]
    target = next(r for r in records if r["event"] == "target")
    assert (target["phrase"], target["name"], target["how"]) == ("my Cellphones", "phone", "synonym")


def test_a_target_no_class_matches_fails_at_once_naming_the_closest(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, err = run_cli(capsys, "run", "godhs", "--scene", "flat", "--target", "unicorn", "--no-log")
    assert code == 2
    assert "no class 'unicorn' is known to the robot's perception; closest: " in err
    assert "outcome:" not in out
    code, _, err = run_cli(capsys, "run", "godhs", "--scene", "flat", "--target", "orange juice", "--no-log")
    assert code == 2 and "no class 'orange juice'" in err
