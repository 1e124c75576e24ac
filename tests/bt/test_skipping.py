"""Which ticks the runner may skip: every node a tick reached RUNNING, each waiting or inert."""

from __future__ import annotations

from collections.abc import Callable

import py_trees

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.bt.recovery import RecoveryNode
from godhs_bt.bt.skipping import UNTIL_WRITTEN, waits_of


class Waiting(Behaviour):
    """RUNNING, waiting for ``wait`` (None: must be ticked)."""

    def __init__(self, name: str, wait: Callable[[], bool] | None) -> None:
        super().__init__(name)
        self.wait = wait

    def awaits(self) -> Callable[[], bool] | None:
        return self.wait

    def update(self) -> Status:
        return Status.RUNNING


class BusySequence(py_trees.composites.Sequence):
    """A sequence of a user's that does something of its own at every tick."""


def ticked(root: py_trees.behaviour.Behaviour) -> set[py_trees.behaviour.Behaviour]:
    return set(root.tick())


def never() -> bool:
    return False


def test_a_tick_whose_leaves_all_wait_under_inert_composites_is_skipped() -> None:
    first, second = Waiting("first", never), Waiting("second", never)
    root = py_trees.composites.Parallel(
        "both", py_trees.common.ParallelPolicy.SuccessOnAll(), children=[first, second]
    )
    waits = waits_of(ticked(root))
    assert waits is not None and len(waits) == 2


def test_a_leaf_that_must_be_ticked_a_subclass_that_does_not_say_so_or_only_blackboard_waits_are_not() -> (
    None
):
    assert (
        waits_of(ticked(py_trees.composites.Sequence("s", memory=True, children=[Waiting("w", None)])))
        is None
    )
    assert waits_of(ticked(BusySequence("busy", memory=True, children=[Waiting("w", never)]))) is None
    assert (
        waits_of(
            ticked(py_trees.composites.Sequence("s", memory=True, children=[Waiting("w", UNTIL_WRITTEN)]))
        )
        is None
    )
    # A plain py_trees leaf declares no wait.
    running = py_trees.behaviours.Running("running")
    assert waits_of(ticked(py_trees.composites.Sequence("s", memory=True, children=[running]))) is None


def test_a_composite_of_godhs_that_says_it_is_inert_is_passed() -> None:
    node = RecoveryNode("recover", Waiting("action", never), [Waiting("fix", never)], retries=1)
    assert waits_of(ticked(node)) is not None


def test_a_node_that_finished_in_the_tick_is_not_skipped() -> None:
    done = py_trees.behaviours.Success("done")
    root = py_trees.composites.Sequence("s", memory=False, children=[done, Waiting("w", never)])
    assert waits_of(ticked(root)) is None
