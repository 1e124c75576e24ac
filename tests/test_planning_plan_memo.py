"""The planner stages' memo: a pair of plans made once is handed out again, the same, and what it
cannot hand out the same (an EE plan without its pool on other CH inputs) is made again."""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest

from godhs_bt.errors import GodhsError, MissingDependencyError
from godhs_bt.planning.errors import ChassisError, OutOfReachError
from godhs_bt.planning.plan_memo import PlanMemo


@dataclasses.dataclass
class Plan:
    """Stands in for an EEPlan: poses, and a pool only a plan made has."""

    poses: list[str]
    pool: object | None = None

    def copy(self) -> Plan:
        return dataclasses.replace(self, poses=list(self.poses))


class Stages:
    """An EE stage and a CH stage that count their calls."""

    def __init__(self) -> None:
        self.made = 0
        self.planned: list[Plan] = []

    def make(self) -> Plan:
        self.made += 1
        return Plan(["a", "b"], pool=object())

    def plan(self, ee: Plan) -> tuple[Plan, dict[str, Any]]:
        self.planned.append(ee)
        if ee.pool is None:
            raise AssertionError("the CH stage needs the pool to replace refused poses")
        return Plan([*ee.poses, "c"], pool=ee.pool), {"ch": [1, 2]}


def test_a_pair_made_once_is_handed_out_again_as_it_was_made() -> None:
    memo, stages = PlanMemo(8), Stages()
    first = memo.ee_plan("k", stages.make)
    made = memo.ch_plan(first, "inputs", stages.plan)
    again = memo.ee_plan("k", stages.make)
    remembered = memo.ch_plan(again, "inputs", stages.plan)
    assert (stages.made, len(stages.planned)) == (1, 1)
    assert again.poses == first.poses and again.pool is None
    assert remembered[0].poses == made[0].poses and remembered[1] == made[1]
    # Copies: what a caller changes is not changed in the memo.
    remembered[1]["ch"].append(3)
    assert memo.ch_plan(memo.ee_plan("k", stages.make), "inputs", stages.plan)[1] == {"ch": [1, 2]}


def test_an_ee_plan_from_the_memo_on_other_ch_inputs_is_made_again_with_its_pool() -> None:
    memo, stages = PlanMemo(8), Stages()
    memo.ch_plan(memo.ee_plan("k", stages.make), "inputs", stages.plan)
    result = memo.ch_plan(memo.ee_plan("k", stages.make), "moved since", stages.plan)
    assert stages.made == 2 and stages.planned[-1].pool is not None
    assert result[0].poses == ["a", "b", "c"]


def test_plans_of_unreadable_inputs_or_unknown_ee_plans_are_made_every_time() -> None:
    memo, stages = PlanMemo(8), Stages()
    memo.ch_plan(memo.ee_plan(None, stages.make), "inputs", stages.plan)
    memo.ch_plan(memo.ee_plan(None, stages.make), "inputs", stages.plan)
    memo.ch_plan(Plan(["x"], pool=object()), "inputs", stages.plan)
    memo.ch_plan(memo.ee_plan("k", stages.make), None, stages.plan)
    assert (stages.made, len(stages.planned)) == (3, 4)


def test_failures_are_remembered_as_their_reasons() -> None:
    memo, stages = PlanMemo(8), Stages()

    def unseen() -> Plan:
        stages.made += 1
        raise GodhsError("no pose sees the feature")

    for _ in range(2):
        with pytest.raises(GodhsError, match="no pose sees the feature"):
            memo.ee_plan("dark", unseen)
    assert stages.made == 1

    def unreachable(ee: Plan) -> Any:
        stages.planned.append(ee)
        raise GodhsError("IK failed for every EE pose")

    for _ in range(2):
        with pytest.raises(GodhsError, match="IK failed"):
            memo.ch_plan(memo.ee_plan("far", stages.make), "inputs", unreachable)
    assert (stages.made, len(stages.planned)) == (2, 1)


def test_a_remembered_failure_is_raised_again_of_its_class_with_its_cause() -> None:
    # The failure tables read the cause off the error's class: a search planning a feature that
    # another search of the process planned before must fail of the same cause, not of "other",
    # and with the same message, whatever the class's constructor takes.
    memo = PlanMemo(8)
    made = {
        "high": OutOfReachError("the top stands above every camera pose the arm reaches"),
        "open3d": MissingDependencyError("open3d", "open3d", "libusb-1.0 is missing"),
    }

    def failing(key: str) -> Any:
        def make() -> Plan:
            raise made[key]

        return make

    def no_pose(ee: Plan) -> Any:
        raise ChassisError("no free chassis pose reaches the feature")

    for _ in range(2):
        with pytest.raises(OutOfReachError) as high:
            memo.ee_plan("high", failing("high"))
        assert high.value.cause == "out_of_reach" and str(high.value) == str(made["high"])
        with pytest.raises(MissingDependencyError) as missing:
            memo.ee_plan("open3d", failing("open3d"))
        assert str(missing.value) == str(made["open3d"]) and missing.value.module == "open3d"
        with pytest.raises(ChassisError) as boxed:
            memo.ch_plan(memo.ee_plan("boxed", Stages().make), "inputs", no_pose)
        assert boxed.value.cause == "no_chassis_pose"
        assert str(boxed.value) == "no free chassis pose reaches the feature"


def test_the_oldest_pairs_are_forgotten_beyond_the_capacity() -> None:
    memo, stages = PlanMemo(2), Stages()
    for key in ("a", "b", "c"):
        memo.ch_plan(memo.ee_plan(key, stages.make), "inputs", stages.plan)
    memo.ch_plan(memo.ee_plan("a", stages.make), "inputs", stages.plan)
    assert stages.made == 4
    memo.clear()
    memo.ee_plan("c", stages.make)
    assert stages.made == 5
