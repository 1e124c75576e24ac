"""The benchmarks run end to end at a tiny size and write complete results.

Timings are never asserted (they depend on the machine); what is asserted is
that the figures are there, and the checks that make a comparison fair.
"""

from __future__ import annotations

import importlib
import inspect
import json
import math
from pathlib import Path
from typing import Any

import pytest

from godhs_bt.bench import BENCHMARKS, ticks
from godhs_bt.bench import cli as cli_bench
from godhs_bt.bt.runner import reset_blackboard
from godhs_bt.bt.spec import loads_spec
from godhs_bt.cli import main as cli_main

TINY = ticks.Sizes(loads=1, rounds=2, ticks=3, warmup=2, compare=6)


def _figures(path: Path, keys: tuple[str, ...]) -> dict[str, Any]:
    results: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    for key in keys:
        assert key in results, key
        assert isinstance(results[key], (int, float)) and not isinstance(results[key], bool), key
        assert math.isfinite(results[key]), key
    assert "machine" in results
    return results


def test_every_benchmark_has_a_main_taking_quick_and_out_dir() -> None:
    for name, module_name in BENCHMARKS.items():
        main = importlib.import_module(module_name).main
        assert {"quick", "out_dir"} <= set(inspect.signature(main).parameters), name


def test_an_unknown_benchmark_is_a_usage_error(tmp_path: Path) -> None:
    assert cli_main(["bench", "no_such_bench", "--out", str(tmp_path)]) == 2


def test_ticks_writes_every_figure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert ticks.main(quick=True, out_dir=tmp_path, sizes=TINY) == 0
    positive = ("spec_load_ms", "us_per_tick_spec", "us_per_tick_pytrees", "ratio")
    extra = ("ratio_round_median", "us_per_tick_runner", "ratio_runner", "us_per_tick_pytrees_tree")
    results = _figures(tmp_path / "ticks.json", positive + extra)
    for key in positive + extra:
        assert results[key] > 0, key
    assert results["nodes_spec"] == results["nodes_pytrees"] == ticks.NODES
    assert results["ticks_compared"] == TINY.compare
    assert results["root_statuses"] == ["RUNNING"]
    assert "| ratio |" in capsys.readouterr().out


def test_the_description_counts_the_ranked_children_once_expanded() -> None:
    tree = ticks.description()
    assert ticks.count_nodes(tree) == ticks.NODES
    kinds = set()

    def walk(node: ticks.Node | ticks.Ranked) -> None:
        if isinstance(node, ticks.Ranked):
            kinds.add("ranked")
            walk(node.template(lambda f: f))
            return
        kinds.add(node.kind)
        for child in node.children:
            walk(child)

    walk(tree)
    assert {"sequence", "selector", "parallel", "ranked", "inverter", "failure_is_success", "retry"} <= kinds
    assert {"CheckBlackboard", "SetBlackboard", "TickCounter", "SuccessEveryN", "Periodic"} <= kinds
    assert {"Success", "Failure", "Running"} <= kinds


def _fresh_pair(pytrees_nodes: int = ticks.NODES, pytrees_level: int | None = None) -> tuple[Any, Any]:
    entries = {**ticks.blackboard(ticks.SPEC_NS), **ticks.blackboard(ticks.PYTREES_NS)}
    if pytrees_level is not None:
        entries[f"/{ticks.PYTREES_NS}/level"] = pytrees_level
    reset_blackboard(entries)
    spec_root = loads_spec(ticks.spec_text(ticks.description())).build()
    return spec_root, ticks.pytrees_tree(ticks.description(pytrees_nodes))


def test_the_fairness_check_passes_for_the_same_tree() -> None:
    spec_root, pytrees_root = _fresh_pair()
    fairness = ticks.check_fair(spec_root, pytrees_root, ticks=10)
    assert fairness["nodes_spec"] == fairness["nodes_pytrees"] == ticks.NODES


def test_the_fairness_check_catches_a_different_node_count() -> None:
    spec_root, pytrees_root = _fresh_pair(pytrees_nodes=ticks.NODES - 1)
    with pytest.raises(AssertionError, match="nodes"):
        ticks.check_fair(spec_root, pytrees_root, ticks=3)


def test_the_fairness_check_catches_different_statuses() -> None:
    # Below the threshold, the py_trees tree's Level checks fail where the spec's succeed.
    spec_root, pytrees_root = _fresh_pair(pytrees_level=1)
    with pytest.raises(AssertionError, match="statuses differ"):
        ticks.check_fair(spec_root, pytrees_root, ticks=3)


def test_cli_writes_every_figure_and_imports_no_heavy_module(tmp_path: Path) -> None:
    assert cli_bench.main(quick=True, out_dir=tmp_path, runs=1) == 0
    results = _figures(tmp_path / "cli.json", ("help_ms", "render_ms", "python_ms", "help_minus_python_ms"))
    for key in ("help_ms", "render_ms", "python_ms"):
        assert results[key] > 0, key
    assert results["heavy_modules_on_import"] == []
    assert isinstance(results["heavy_modules_on_render"], list)


def test_sim_benchmark_writes_its_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from godhs_bt.bench import sim as sim_bench

    tiny = sim_bench.Sizes(legs=1, carriers=1, renders=1, fk_configurations=5, scenes=("studio",))
    assert sim_bench.main(quick=True, out_dir=tmp_path, sizes=tiny) == 0
    results = _figures(
        tmp_path / "sim.json",
        (
            "realtime_factor",
            "realtime_factor_lidar",
            "realtime_factor_kinematic",
            "realtime_factor_lidar_kinematic",
            "slowest_scene_ratio",
            "physics_step_ms",
            "camera_ms_320x240",
            "camera_ms_640x480",
            "lidar_ms",
            "fk_error_mm_max",
            "fk_error_deg_max",
        ),
    )
    # Agreement is asserted, as in the kinematics test; speed is not.
    assert results["fk_error_mm_max"] < 1.0 and results["fk_error_deg_max"] < 0.1
    assert set(results["worlds"]) == {"empty", "studio"}
    for world in results["worlds"].values():
        assert set(world) == {"dynamic", "kinematic"}
        # Both fidelities drove the same route for the same simulated time, give or take a tick.
        assert world["kinematic"]["drive_sim_s"] == pytest.approx(world["dynamic"]["drive_sim_s"], abs=0.2)
        assert world["dynamic"]["drive_sim_s"] > 0
    out = capsys.readouterr().out
    assert "| studio | kinematic |" in out and "| realtime_factor |" in out


def test_reasoning_benchmark_writes_its_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from godhs_bt.bench import reasoning as reasoning_bench

    assert reasoning_bench.main(quick=True, out_dir=tmp_path, rounds=2, cases=200) == 0
    results = _figures(
        tmp_path / "reasoning.json", ("pipeline_overhead_ms", "prior_ms", "fuzz_cases", "fuzz_failures")
    )
    assert results["fuzz_cases"] == 200 and results["fuzz_failures"] == 0
    out, err = capsys.readouterr()
    assert "| fuzz_failures |" in out and "falling back" not in err


def test_a_missed_target_is_marked_in_the_table_and_named_on_stderr(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from godhs_bt.bench.report import at_least, at_most, print_table

    rows = [
        ("ratio", 1.31, "spec / py_trees", at_most(1.2)),
        ("realtime_factor", 27.0, "sim / wall", at_least(20)),
        ("nodes", 200, "count"),
    ]
    print_table("demo", rows, tmp_path / "demo.json")
    out, err = capsys.readouterr()
    assert "| ratio | **1.31** (missed) | spec / py_trees (target <= 1.2) |" in out
    assert "| realtime_factor | 27 | sim / wall (target >= 20) |" in out
    assert err.strip().splitlines() == ["godhs-bt bench demo: ratio = 1.31 misses its target <= 1.2"]
    assert not at_least(20).met(float("nan"))
