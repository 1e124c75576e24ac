"""bench planner --all-features: every feature planned or given a reason, doors shut again."""

from __future__ import annotations


def test_bench_planner_plan_only_gives_every_feature_a_plan_or_a_reason() -> None:
    # The sweep over every carrier feature (bench planner --all-features) takes minutes; two
    # features of the flat here: a chair's top, and a 1.8 m shelf's top, above every camera pose
    # the arm reaches, planned for what stands on it (seen from below, over its edge).
    from godhs_bt.bench.planner import every_feature
    from godhs_bt.bench.planner_all_features import plan_only, plan_only_table

    chosen = [("flat", "kitchen_chair_2", "top"), ("flat", "study_shelf_1", "top")]
    assert set(chosen) <= set(every_feature())
    sweep = plan_only(chosen)
    chair, shelf = (sweep["per_feature"]["/".join(f)] for f in chosen)
    assert chair["planned"] and chair["coverage"] >= 0.9 and chair["ee_poses"] >= 1
    assert chair["observable_share"] == 1.0 and chair["coverage_of_observable"] == chair["coverage"]
    assert shelf["planned"] and shelf["coverage"] >= 0.3 and shelf["highest_camera_m"] < 1.8
    # Measured against the same map: what stands on the top, which sampled camera poses see too.
    assert shelf["observable_share"] > 0.5 and 0 < shelf["coverage_of_observable"] <= 1.0
    assert "below the 95% asked" in shelf["reason"]
    assert (sweep["features"], sweep["planned"], sweep["without_plan"]) == (2, 2, 0)
    assert "flat/study_shelf_1/top" not in plan_only_table(sweep)


def test_bench_planner_shuts_a_door_it_opened_before_the_carriers_next_feature() -> None:
    # Left open after its inside, the restroom cabinet's door stood over its sides (78 % seen).
    from godhs_bt.bench.planner_all_features import plan_only

    sweep = plan_only(
        [("flat", "restroom_cabinet", "inside"), ("flat", "restroom_cabinet", "sides")], observable=False
    )
    inside, sides = sweep["per_feature"].values()
    assert inside["planned"] and sides["planned"] and sides["coverage"] >= 0.95
