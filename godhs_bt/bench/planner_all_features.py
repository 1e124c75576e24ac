"""``godhs-bt bench planner --all-features``: every carrier feature of the bundled scenes planned,
none executed, each with its plan's figures or the planner's reason for none.

Where Table II's run (:mod:`godhs_bt.bench.planner`) samples features to execute, this sweep
answers whether the planner has a plan for every feature at all, and for one without, whether
any reachable camera pose could have seen it.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

from godhs_bt.bench.planner_measure import (
    OBSERVABLE_SAMPLES,
    close_again,
    failed_stage,
    free_start,
    observability,
    one_core,
    percentile,
    place_robot,
)
from godhs_bt.bench.report import at_most, markdown_table


def plan_only(
    chosen: list[tuple[str, str, str]], fidelity: str = "kinematic", observable: bool = True
) -> dict[str, Any]:
    """Plan each of ``chosen`` without executing it, as :func:`godhs_bt.bench.planner.run` plans
    (the same start, door opened first, the same options): per feature, planned or not and why,
    and the counts.

    A feature is ``planned`` when the planner returns a plan (some EE pose seen and reached by
    IK); its ``coverage`` is the share of its map the reached EE poses see by the planner's
    own test, and a plan below the target share says why in ``reason``. One without a plan has
    the planner's reason and the ``stage`` that gave it. With ``observable``, each feature
    whose map could be made has the figures of
    :func:`~godhs_bt.bench.planner_measure.observability` too (a top no reachable pose sees has
    ``observable_share`` 0). A carrier with no free start for the executed run is planned all
    the same where nothing must be opened (``no_start`` says why there is none).
    """
    import numpy as np

    from godhs_bt.caches import Caches
    from godhs_bt.errors import GodhsError
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.plan_view import open_to_plan
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.errors import ChassisError, ViewpointError
    from godhs_bt.planning.features import predict_feature_map
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    caches = Caches()
    kinematics, reach = caches.robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    rows: dict[str, dict[str, Any]] = {}
    began_sweep = time.perf_counter()
    world: Any = None
    current = ""
    try:
        for scene_name, carrier, feature in chosen:
            if scene_name != current:
                if world is not None:
                    world.close()
                scene = load_scene(resolve_scene_path(scene_name))
                world = DarkoWorld(scene=scene, fidelity=fidelity)
                floor, current = world.floor_map(0.05), scene_name
            model = scene.carrier(carrier)
            grid = floor_grid(floor)
            row: dict[str, Any]
            opened = False
            no_start = ""
            try:
                opening = feature == "inside" and bool(model.model.opening)
                try:
                    start = free_start(
                        floor, carrier_cloud(world, carrier, swept=True), model, opening, caches=caches
                    )
                except GodhsError as exc:
                    # The plan does not depend on where the robot is (the floor plan is the
                    # scene's, the cloud the carrier's), only opening a door does; the executed
                    # run has no start there.
                    if opening:
                        raise
                    no_start = str(exc)
                else:
                    place_robot(world, start)
                if opening:
                    # Closed again afterwards even when it opened only part of the way.
                    opened = True
                    open_to_plan(world, carrier)
                cloud = carrier_cloud(world, carrier)
                with one_core():
                    began = time.perf_counter()
                    plan = plan_feature(
                        cloud, feature, FreeSpace(grid=grid), kinematics, reach, options, floor=grid
                    )
                    ms = (time.perf_counter() - began) * 1e3
                row = {
                    "planned": True,
                    "coverage": round(plan.coverage, 4),
                    "plan_ms": round(ms, 1),
                    "points": len(plan.feature_map),
                    "ee_poses": sum(len(a) for a in plan.ch.assignments),
                    "ch_poses": len(plan.ch.poses),
                    "refused_ee_poses": len(plan.ch.unreached),
                }
                if plan.ee.reason:
                    row["reason"] = plan.ee.reason
                if no_start:
                    row["no_start"] = no_start
                if observable:
                    covered = plan.ee.covered
                    row.update(
                        observability(
                            cloud, plan.feature_map, grid, kinematics, reach, options, covered, covered
                        )
                    )
            except GodhsError as exc:
                row = {"planned": False, "stage": failed_stage(exc), "reason": str(exc)}
                if observable and isinstance(exc, (ViewpointError, ChassisError)):
                    # Nothing seen: is there anything a reachable pose could see?
                    feature_map = predict_feature_map(
                        feature, cloud.points, cloud.footprint, cloud.box, floor=grid
                    )
                    none = np.zeros(len(feature_map), dtype=bool)
                    found = observability(cloud, feature_map, grid, kinematics, reach, options, none, none)
                    row.update(found)
            finally:
                if opened:
                    close_again(world, carrier, start)
            rows[f"{scene_name}/{carrier}/{feature}"] = row
    finally:
        if world is not None:
            world.close()
    planned = [row for row in rows.values() if row["planned"]]
    stages: dict[str, int] = {}
    for row in rows.values():
        if not row["planned"]:
            stages[row["stage"]] = stages.get(row["stage"], 0) + 1
    coverage = [row["coverage"] for row in planned]
    of_observable = [row["coverage_of_observable"] for row in planned if row.get("coverage_of_observable")]
    plan_ms = [row["plan_ms"] for row in planned]
    return {
        "features": len(rows),
        "planned": len(planned),
        "without_plan": len(rows) - len(planned),
        "without_plan_by_stage": dict(sorted(stages.items())),
        "planned_without_start": sum(bool(row.get("no_start")) for row in planned),
        "without_plan_none_observable": sum(
            not row["planned"] and row.get("observable_share") == 0.0 for row in rows.values()
        ),
        "coverage_median": statistics.median(coverage) if coverage else None,
        "coverage_at_least_0.9": sum(c >= 0.9 for c in coverage),
        "coverage_of_observable_median": statistics.median(of_observable) if of_observable else None,
        "coverage_of_observable_at_least_0.9": sum(c >= 0.9 for c in of_observable),
        "observable_upper_bound": sum(bool(row.get("observable_upper_bound")) for row in planned),
        "observable_samples": OBSERVABLE_SAMPLES if observable else 0,
        "plan_ms_median": statistics.median(plan_ms) if plan_ms else None,
        "plan_ms_p95": percentile(plan_ms, 0.95),
        "sweep_s": round(time.perf_counter() - began_sweep, 1),
        "per_feature": rows,
    }


def plan_only_table(results: dict[str, Any]) -> str:
    """The sweep's counts, and each feature without a plan with its reason."""
    rows: list[Any] = [
        ("features", results["features"], "every carrier feature of the bundled scenes"),
        ("planned", results["planned"], "a plan with at least one EE pose seen and reached; "
         f"{results['planned_without_start']} of them round a carrier with no free start for the "
         "executed run (no_start)"),
        ("without a plan", results["without_plan"], "by stage: " + (
            ", ".join(f"{k} {v}" for k, v in results["without_plan_by_stage"].items()) or "none")),
        ("without a plan, nothing observable", results["without_plan_none_observable"],
         "no sampled reachable camera pose sees any point of them"),
        ("coverage_median", results["coverage_median"],
         "of the planned features' points, by the planner's test"),
        ("coverage >= 0.9", results["coverage_at_least_0.9"], f"of {results['planned']} planned"),
        ("coverage_of_observable_median", results["coverage_of_observable_median"],
         "of the points some reachable camera pose sees (sampled)"),
        ("coverage_of_observable >= 0.9", results["coverage_of_observable_at_least_0.9"],
         f"of {results['planned']} planned; for {results['observable_upper_bound']} of them the "
         "IK checks ran out, so their observable share is an upper bound"),
        ("plan_ms_median", results["plan_ms_median"], "one core", at_most(500)),
        ("plan_ms_p95", results["plan_ms_p95"], ""),
        ("sweep_s", results["sweep_s"], "wall time of the sweep"),
    ]  # fmt: skip
    lines = [markdown_table(rows), "", "| feature | stage | reason |", "|---|---|---|"]
    for name, row in results["per_feature"].items():
        if not row["planned"]:
            seen = row.get("observable_share")
            note = f" (observable share {seen:.2f})" if seen is not None else ""
            lines.append(f"| {name} | {row['stage']} | {row['reason']}{note} |")
    return "\n".join(lines)
