"""The pose planner against the paper's Table II: each order executed by the robot, its paths and time.

For carrier features of the bundled scenes (``--quick``: four of the flat's; the full run a
deterministic sample, :data:`FULL_SAMPLE`), each feature is planned once
(:func:`godhs_bt.planning.inspection.plan_feature`, timed on one core) with the GODHS code's
camera (60 x 33.75 deg, 1 m), from the carrier's model surfaces every 1 cm (the world's
SceneGeometry, as the tree's GetCarrierCloud; an inside behind a door or drawer with it
opened first) and the scene's floor plan. Then each configuration (``unsorted``, ``ee``,
``ch``, ``both``, ``optimal``) orders the same poses (SortPoses' :func:`sort_plan`, its CH
metric the routes NavigateToCHPose drives) and the robot executes them, in the kinematic
fidelity by default, from the same start in front of the carrier: trees/inspect.yaml's
``tour`` tree, the views the inspect tree takes (NavigateToCHPose, NavigateToEEPose,
Capture), with the base's pose and the camera's position sampled every tick.

Figures, per configuration (means over the features executed):

* ``ee_ratio``: the camera's path at each CH pose, from its first capture to its last, over
  the shortest path through the same camera positions (straight lines, exact by Held-Karp);
* ``ch_ratio``: the base's path from the start to its last capture, over the shortest tour
  from the start through the same CH poses, measured in routes NavigateToCHPose drives
  (:func:`~godhs_bt.navigation.routes.route_distances`: its step out, then a path that
  holds a heading and turns where the robot can), exact by Held-Karp;
* ``time_ratio``: the execution's sim time over the ``unsorted`` one's, feature by feature.

Beside them ``plan_ms`` (median and 95th percentile per feature), ``ik_ms_median`` per
(CH, EE) pair, ``coverage_median``: the share of the feature map that the planner's own
visibility test (FoV, depth range, ray casting on the carrier) gives the EE poses the robot
captured at in the executed ``both`` order (the paper's; captures are counted when the
camera stood within 2 cm of the planned pose), and ``scaling_ms``: plan time against the
cloud's size.

Part of a feature map may be seen from no pose the robot can take (the floor deep under a bed
behind its frame, a drawer's back under the carrier's top, a top above the highest camera):
``coverage_of_observable_median`` measures the same captures against the points some reachable
camera pose sees (:func:`~godhs_bt.bench.planner_measure.observability`); the target stays on
``coverage_median``, over all the points.

``--all-features`` (:func:`~godhs_bt.bench.planner_all_features.plan_only`) plans every carrier
feature without executing: each gets a plan or the planner's reason.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path
from typing import Any

from godhs_bt.bench.planner_all_features import plan_only, plan_only_table
from godhs_bt.bench.planner_measure import (
    OBSERVABLE_IK_CHECKS,
    OBSERVABLE_SAMPLES,
    close_again,
    execute,
    failed_stage,
    free_start,
    observability,
    one_core,
    percentile,
    place_robot,
)
from godhs_bt.bench.report import at_least, at_most, markdown_table, missed_targets, write_results
from godhs_bt.vocabulary import POSE_ORDERS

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
# The full run takes every FULL_SAMPLE-th carrier feature of the bundled scenes, in a fixed
# order (scene, then the scene file's carriers, then their features): all of them (419) would
# take over an hour here (about 8 s each: a plan and five executions).
FULL_SAMPLE = 8


def every_feature() -> list[tuple[str, str, str]]:
    """Every (scene, carrier, feature) of the bundled scenes, in a fixed order: scene, then the
    scene file's carriers, then their features."""
    from godhs_bt.sim.scene import bundled_scenes, load_scene

    return [
        (name, carrier.id, feature)
        for name, path in sorted(bundled_scenes().items())
        for carrier in load_scene(path).carriers
        for feature in carrier.model.features
    ]


def features(quick: bool) -> list[tuple[str, str, str]]:
    """The (scene, carrier, feature) triples benchmarked (see :data:`QUICK`, :data:`FULL_SAMPLE`)."""
    return list(QUICK) if quick else every_feature()[::FULL_SAMPLE]


def run(quick: bool, fidelity: str = "kinematic") -> dict[str, Any]:
    """Plan and execute every benchmarked feature in every order; the figures of ``planner.json``."""
    import numpy as np

    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.caches import Caches
    from godhs_bt.errors import GodhsError
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.navigation.routes import route_distances
    from godhs_bt.plan_view import open_to_plan
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.inspection import (
        InspectionOptions,
        camera_distances,
        feature_occluder,
        plan_feature,
        seen_from,
        sort_plan,
    )
    from godhs_bt.planning.path_ratios import executed_ratios
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.planning.views import plan_views
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    caches = Caches()
    kinematics, reach = caches.robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    tour = load_spec(resolve_spec_path("inspect"))
    arc = camera_distances(kinematics)
    ratios: dict[str, dict[str, list[float]]] = {o: {"ee": [], "ch": [], "time": []} for o in POSE_ORDERS}
    plan_ms: list[float] = []
    ik_ms: list[float] = []
    coverage: list[float] = []
    planned_coverage: list[float] = []
    coverage_observable: list[float] = []
    per_feature: dict[str, dict[str, Any]] = {}
    failures: dict[str, str] = {}
    stages: dict[str, str] = {}
    scaling: dict[str, float] = {}
    worlds: dict[str, Any] = {}
    chosen = features(quick)
    try:
        for scene_name, carrier, feature in chosen:
            name = f"{scene_name}/{carrier}/{feature}"
            if scene_name not in worlds:
                scene = load_scene(resolve_scene_path(scene_name))
                world = DarkoWorld(scene=scene, fidelity=fidelity)
                worlds[scene_name] = (world, scene, world.floor_map(0.05))
            world, scene, floor = worlds[scene_name]
            model = scene.carrier(carrier)
            grid = floor_grid(floor)
            opened = False
            try:
                # With the door's sweep: the robot must not stand where the door swings open.
                opening = feature == "inside" and bool(model.model.opening)
                start = free_start(
                    floor, carrier_cloud(world, carrier, swept=True), model, opening, caches=caches
                )
                place_robot(world, start)
                if opening:
                    # Closed again afterwards even when it opened only part of the way.
                    opened = True
                    open_to_plan(world, carrier)
                cloud = carrier_cloud(world, carrier)
                occluder = feature_occluder(cloud, feature, options.voxel_m)
                with one_core():
                    began = time.perf_counter()
                    plan = plan_feature(
                        cloud, feature, FreeSpace(grid=grid), kinematics, reach, options, floor=grid
                    )
                    plan_ms.append((time.perf_counter() - began) * 1e3)
                ik_ms += plan.ch.ik_ms
                planned_coverage.append(plan.coverage)
                distances = route_distances(floor, cloud, caches=caches)
                positions = np.array([p.position for p in plan.ee.poses]).reshape(-1, 3)
                row: dict[str, Any] = {"plan_ms": round(plan_ms[-1], 1), "planned_coverage": plan.coverage}
                for order in POSE_ORDERS:
                    steps = sort_plan(plan, order, start, tuple(cloud.centroid_xy), distances, arc)
                    place_robot(world, start)
                    done = execute(
                        world,
                        tour,
                        plan_views(carrier, order, steps, kinematics),
                        floor,
                        cloud,
                        positions,
                        caches,
                    )
                    r = executed_ratios(done.track, distances, arc)
                    row[order] = {
                        "ee_ratio": r.ee_ratio, "ch_ratio": r.ch_ratio, "ee_m": r.ee_m, "ch_m": r.ch_m,
                        "sim_s": done.sim_s, "captures": len(done.track.captures), "failed": done.failed,
                    }  # fmt: skip
                    if order == "both":
                        # From where the camera was at each capture, not the planned EE pose: the
                        # base stops within its tolerance of a CH pose, which moves the camera by
                        # centimetres.
                        seen = seen_from(plan.feature_map, done.frames, options.camera, occluder)
                        row["coverage"] = float(seen.mean()) if len(seen) else 0.0
                        row["captured_planned"] = len(done.captured)
                covered = seen | plan.ee.covered
                row.update(
                    observability(cloud, plan.feature_map, grid, kinematics, reach, options, covered, seen)
                )
            except GodhsError as exc:
                failures[name] = str(exc)
                stages[name] = failed_stage(exc)
                continue
            finally:
                if opened:
                    close_again(world, carrier, start)
            coverage.append(row["coverage"])
            if row["coverage_of_observable"] is not None:
                coverage_observable.append(row["coverage_of_observable"])
            for order in POSE_ORDERS:
                ratios[order]["ee"].append(row[order]["ee_ratio"])
                ratios[order]["ch"].append(row[order]["ch_ratio"])
                unsorted = row["unsorted"]["sim_s"]
                ratios[order]["time"].append(row[order]["sim_s"] / unsorted if unsorted > 0 else 1.0)
            per_feature[name] = row
        world, _, floor = worlds["flat"] if "flat" in worlds else next(iter(worlds.values()))
        grid = floor_grid(floor)
        with one_core():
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
            key: statistics.mean(values) if values else None
            for key, values in (
                ("ee_ratio", ratios[order]["ee"]),
                ("ch_ratio", ratios[order]["ch"]),
                ("time_ratio", ratios[order]["time"]),
            )
        }
        for order in POSE_ORDERS
    }
    return {
        "configs": configs,
        "paper": PAPER,
        "features": len(chosen),
        "sampled": None if quick else f"every {FULL_SAMPLE}th carrier feature of the bundled scenes",
        "executed": len(per_feature),
        "failed": failures,
        "failed_stage": stages,
        "planned_share": len(per_feature) / len(chosen) if chosen else None,
        "fidelity": fidelity,
        "plan_ms_median": statistics.median(plan_ms) if plan_ms else None,
        "plan_ms_p95": percentile(plan_ms, 0.95),
        "ik_ms_median": statistics.median(ik_ms) if ik_ms else None,
        "ik_pairs": len(ik_ms),
        "coverage_median": statistics.median(coverage) if coverage else None,
        "planned_coverage_median": statistics.median(planned_coverage) if planned_coverage else None,
        "coverage_of_observable_median": statistics.median(coverage_observable)
        if coverage_observable
        else None,
        "observable_upper_bound": sum(bool(r.get("observable_upper_bound")) for r in per_feature.values()),
        "scaling_ms": scaling,
        "per_feature": per_feature,
        "clouds": "model surfaces every 1 cm (SceneGeometry), as GetCarrierCloud in the tree",
        "coverage": (
            "the planner's visibility (FoV, depth, occlusion) from the camera's frame at each "
            "capture of 'both'; "
            "coverage_median is over the features with a plan (executed), of all the points of "
            "their maps, and the target is on it; coverage_of_observable_median the same over "
            "the points some reachable camera pose sees (per feature observable_share: "
            f"{OBSERVABLE_SAMPLES} camera poses sampled, aimed at its points from all directions, "
            "kept when the reach test and the hand test pass, with the points the plan's poses "
            f"and the captures see; up to {OBSERVABLE_IK_CHECKS} samples that see what the plan "
            "does not asked of IK, a point only refused ones see counted unobservable, "
            "unobservable_by_ik; observable_upper_bound when the checks ran out, points unchecked "
            "samples see counted observable); planned_share the share of features with a plan; each "
            "feature without a plan is in 'failed' with its reason"
        ),
        "camera": "60 x 33.75 deg, 1 m (the GODHS code's)",
        "plan_cores": 1,
    }


def _cell(value: Any) -> str:
    return f"{value:.2f}" if isinstance(value, float) else "-"


def table(results: dict[str, Any]) -> tuple[str, list[Any]]:
    """Table II (the paper's rows beside ours) and the figures' rows with their targets."""
    header = [
        f"{name} ({who})" for name in ("EE ratio", "CH ratio", "time ratio") for who in ("paper", "ours")
    ]
    lines = ["| configuration | " + " | ".join(header) + " |", "|---" * 7 + "|"]
    for order, ours in results["configs"].items():
        paper = PAPER.get(order, {})
        cells = [f"{_cell(paper.get(k))} | {_cell(ours[k])}" for k in ("ee_ratio", "ch_ratio", "time_ratio")]
        lines.append(f"| {order} | " + " | ".join(cells) + " |")
    configs = results["configs"]
    optimal, both = configs["optimal"], configs["both"]
    faster = (
        optimal["time_ratio"] - both["time_ratio"]
        if isinstance(optimal["time_ratio"], float) and isinstance(both["time_ratio"], float)
        else None
    )
    rows: list[Any] = [
        ("optimal ee_ratio", optimal["ee_ratio"], "executed", at_most(1.10)),
        ("optimal ch_ratio", optimal["ch_ratio"], "executed", at_most(1.10)),
        ("optimal time_ratio - both's", faster, "optimal must be faster than both", at_most(-1e-9)),
        ("plan_ms_median", results["plan_ms_median"], f"over {results['executed']} features, one core",
         at_most(500)),
        ("plan_ms_p95", results["plan_ms_p95"], ""),
        ("ik_ms_median", results["ik_ms_median"], f"per (CH, EE) pair, {results['ik_pairs']} pairs"),
        ("coverage_median", results["coverage_median"],
         f"share of M_F seen from the poses captured, over the {results['executed']} features with a plan",
         at_least(0.9)),
        ("coverage_of_observable_median", results["coverage_of_observable_median"],
         "the same share of the points some reachable camera pose sees (sampled; an upper bound for "
         f"{results['observable_upper_bound']}, the IK checks run out; the target is on coverage_median)"),
        ("planned_share", results["planned_share"], f"features with a plan, of {results['features']}"),
        ("features failed", len(results["failed"]), "with a reason in the JSON: " + _stage_counts(results)),
    ]  # fmt: skip
    return "\n".join(lines), rows


def _stage_counts(results: dict[str, Any]) -> str:
    counts: dict[str, int] = {}
    for stage in results["failed_stage"].values():
        counts[stage] = counts.get(stage, 0) + 1
    return ", ".join(f"{stage} {count}" for stage, count in sorted(counts.items())) or "none"


def main(quick: bool, out_dir: Path, fidelity: str | None = None, all_features: bool = False) -> int:
    """``godhs-bt bench planner``: plan and execute, write ``out_dir/planner.json``, print the tables.

    With ``all_features``: plan every carrier feature of the bundled scenes without executing
    (:func:`~godhs_bt.bench.planner_all_features.plan_only`), write
    ``out_dir/planner_all_features.json`` (``quick``: every :data:`FULL_SAMPLE`-th), print the
    counts and every feature without a plan with its reason.
    """
    if all_features:
        chosen = every_feature()
        sweep = plan_only(chosen[::FULL_SAMPLE] if quick else chosen, fidelity or "kinematic")
        path = write_results("planner_all_features", {"quick": quick, **sweep}, out_dir)
        print(plan_only_table(sweep) + f"\n\nwrote {path}", flush=True)
        return 0
    results = run(quick, fidelity or "kinematic")
    path = write_results("planner", {"quick": quick, **results}, out_dir)
    lines, rows = table(results)
    print(lines + "\n\n" + markdown_table(rows))
    sampled = f"; {results['sampled']}" if results["sampled"] else ""
    print(
        f"\n{results['executed']} of {results['features']} features executed{sampled}; clouds: "
        f"{results['clouds']}; coverage: {results['coverage']}; scaling (ms): {results['scaling_ms']}\n"
        f"wrote {path}",
        flush=True,
    )
    for line in missed_targets(rows):
        print(f"godhs-bt bench planner: {line}", file=sys.stderr)
    return 0
