"""The pose planner against the paper's Table II: path ratios of its four sorting orders and the optimum.

For carrier features of the bundled scenes (``--quick``: a few of the flat's), each is planned
once (:func:`godhs_bt.planning.inspection.plan_feature`) with the GODHS code's camera (60 x 33.75
deg, 1 m), from the carrier's model surfaces every 1 cm (the world's SceneGeometry, as the
tree's GetCarrierCloud) and the scene's floor plan, from the approach point in front of the
carrier; then each configuration orders the same poses, and its EE and CH paths are compared
with the shortest tours through them (CH distances: path lengths on the floor grid). Not yet
done: executing each order with the robot, so there is no measured ``time_ratio`` (null).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path
from typing import Any

from godhs_bt.bench.report import at_least, at_most, markdown_table, missed_targets, write_results

PAPER = {
    "unsorted": {"ee_ratio": 2.81, "ch_ratio": 2.37, "time_ratio": 1.00},
    "ee": {"ee_ratio": 1.75, "ch_ratio": 2.41, "time_ratio": 0.87},
    "ch": {"ee_ratio": 2.79, "ch_ratio": 1.60, "time_ratio": 0.83},
    "both": {"ee_ratio": 1.77, "ch_ratio": 1.59, "time_ratio": 0.66},
}
QUICK = [
    ("flat", "kitchen_table", "top"),
    ("flat", "sofa", "top"),
    ("flat", "bed", "top"),
    ("flat", "shoe_shelf", "inside"),
]


def _features(quick: bool) -> list[tuple[str, str, str]]:
    from godhs_bt.sim.scene import bundled_scenes, load_scene

    if quick:
        return QUICK
    out = []
    for name, path in sorted(bundled_scenes().items()):
        for carrier in load_scene(path).carriers:
            out += [
                (name, carrier.id, f)
                for f in carrier.model.features
                if f != "inside" or not carrier.model.opening
            ]
    return out


def run(quick: bool) -> dict[str, Any]:
    from godhs_bt.behaviours.planning import (
        carrier_cloud,
        ch_distances,
        floor_grid,
        path_planner,
        robot_model,
    )
    from godhs_bt.errors import GodhsError
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import ORDERS, InspectionOptions, path_ratios, plan_feature, sort_plan
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.route import approach
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    ratios: dict[str, dict[str, list[float]]] = {o: {"ee": [], "ch": []} for o in ORDERS}
    plan_ms: list[float] = []
    coverage: list[float] = []
    failures: dict[str, str] = {}
    scaling: dict[str, float] = {}
    worlds: dict[str, Any] = {}
    try:
        for scene_name, carrier, feature in _features(quick):
            if scene_name not in worlds:
                scene = load_scene(resolve_scene_path(scene_name))
                world = DarkoWorld(scene=scene, fidelity="kinematic")
                floor = world.floor_map(0.05)
                worlds[scene_name] = (world, scene, floor, ch_distances(path_planner(floor, margin_m=0.0)))
            world, scene, floor, distances = worlds[scene_name]
            cloud = carrier_cloud(world, carrier)
            start = approach(scene.carrier(carrier), 1.2)
            grid = floor_grid(floor)
            began = time.perf_counter()
            try:
                plan = plan_feature(
                    cloud, feature, FreeSpace(grid=grid), kinematics, reach, options, floor=grid
                )
            except GodhsError as exc:
                failures[f"{scene_name}/{carrier}/{feature}"] = str(exc)
                continue
            plan_ms.append((time.perf_counter() - began) * 1e3)
            coverage.append(plan.coverage)
            for order in ORDERS:
                steps = sort_plan(plan, order, start, cloud.centroid_xy, distances)
                r = path_ratios(steps, start, distances)
                ratios[order]["ee"].append(r.ee_ratio)
                ratios[order]["ch"].append(r.ch_ratio)
        world, scene, floor, _ = worlds[QUICK[0][0]] if QUICK[0][0] in worlds else next(iter(worlds.values()))
        grid = floor_grid(floor)
        for points, spacing in (("1k", 0.048), ("10k", 0.015), ("100k", 0.0048)):
            cloud = carrier_cloud(world, QUICK[0][1], spacing)
            began = time.perf_counter()
            plan_feature(cloud, "top", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
            scaling[points] = round((time.perf_counter() - began) * 1e3, 1)
            scaling[f"{points}_points"] = len(cloud.points)
    finally:
        for world, *_ in worlds.values():
            world.close()
    configs = {
        order: {
            "ee_ratio": statistics.mean(ratios[order]["ee"]) if ratios[order]["ee"] else None,
            "ch_ratio": statistics.mean(ratios[order]["ch"]) if ratios[order]["ch"] else None,
            "time_ratio": None,
        }
        for order in ORDERS
    }
    ms = sorted(plan_ms)
    return {
        "configs": configs,
        "paper": PAPER,
        "planned": len(plan_ms),
        "failed": failures,
        "plan_ms_median": statistics.median(ms) if ms else None,
        "plan_ms_p95": ms[min(len(ms) - 1, int(0.95 * len(ms)))] if ms else None,
        "coverage_median": statistics.median(coverage) if coverage else None,
        "scaling_ms": scaling,
        "clouds": "model surfaces every 1 cm (SceneGeometry), as GetCarrierCloud in the tree",
        "camera": "60 x 33.75 deg, 1 m (the GODHS code's)",
    }


def main(quick: bool, out_dir: Path) -> int:
    """``godhs-bt bench planner``: plan, write ``out_dir/planner.json``, print the tables."""
    results = run(quick)
    path = write_results("planner", {"quick": quick, **results}, out_dir)
    header = [
        f"{name} ({who})" for name in ("EE ratio", "CH ratio", "time ratio") for who in ("paper", "ours")
    ]
    lines = ["| configuration | " + " | ".join(header) + " |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for order, ours in results["configs"].items():
        paper = PAPER.get(order, {})

        def cell(value: Any) -> str:
            return f"{value:.2f}" if isinstance(value, float) else "-"

        lines.append(
            f"| {order} | "
            + " | ".join(
                f"{cell(paper.get(k))} | {cell(ours[k])}" for k in ("ee_ratio", "ch_ratio", "time_ratio")
            )
            + " |"
        )
    optimal = results["configs"]["optimal"]
    rows: list[Any] = [
        ("optimal ee_ratio", optimal["ee_ratio"], "", at_most(1.10)),
        ("optimal ch_ratio", optimal["ch_ratio"], "", at_most(1.10)),
        ("plan_ms_median", results["plan_ms_median"], f"over {results['planned']} features", at_most(500)),
        ("plan_ms_p95", results["plan_ms_p95"], ""),
        (
            "coverage_median",
            results["coverage_median"],
            "share of M_F seen from reached poses",
            at_least(0.9),
        ),
        ("features failed", len(results["failed"]), "with a reason in the JSON"),
    ]
    print("\n".join(lines) + "\n\n" + markdown_table(rows))
    print(f"\nclouds: {results['clouds']}; scaling (ms): {results['scaling_ms']}\nwrote {path}", flush=True)
    import sys

    for line in missed_targets(rows):
        print(f"godhs-bt bench planner: {line}", file=sys.stderr)
    return 0
