"""Content digests and the memo: equal content, one name; any difference, another; the oldest forgotten."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from godhs_bt.planning.memo import DigestError, Memo, digest


@dataclasses.dataclass(frozen=True)
class Map:
    cells: np.ndarray
    origin: tuple[float, float]
    note: str = ""
    inner: Map | None = None


def a_map() -> Map:
    return Map(np.arange(12, dtype=np.float64).reshape(3, 4), (0.5, -1.0), "x")


def test_equal_content_in_other_objects_has_one_digest() -> None:
    assert digest(a_map()) == digest(a_map())
    assert digest(a_map(), [1, {"b": 2, "a": {3}}]) == digest(a_map(), [1, {"a": {3}, "b": 2}])
    assert digest(np.float64(0.25)) == digest(0.25)


@pytest.mark.parametrize(
    "changed",
    [
        lambda m: dataclasses.replace(m, cells=m.cells + np.eye(3, 4) * 1e-12),
        lambda m: dataclasses.replace(m, cells=m.cells.astype(np.float32)),
        lambda m: dataclasses.replace(m, cells=m.cells.reshape(4, 3)),
        lambda m: dataclasses.replace(m, cells=m.cells.T.copy()),
        lambda m: dataclasses.replace(m, origin=(0.5, -1.0000001)),
        lambda m: dataclasses.replace(m, origin=[0.5, -1.0]),
        lambda m: dataclasses.replace(m, note="y"),
        lambda m: dataclasses.replace(m, inner=a_map()),
    ],
    ids=[
        "a value",
        "the dtype",
        "the shape",
        "the order",
        "a float",
        "a list for a tuple",
        "a string",
        "a field",
    ],
)
def test_any_difference_changes_the_digest(changed: object) -> None:
    assert digest(changed(a_map())) != digest(a_map())  # type: ignore[operator]


class Grid:
    """A plain object, as an occupancy grid is."""

    def __init__(self, cells: np.ndarray) -> None:
        self.cells = cells
        self.resolution_m = 0.05


def test_a_plain_object_is_read_by_its_attributes() -> None:
    assert digest(Grid(np.zeros(3))) == digest(Grid(np.zeros(3)))
    assert digest(Grid(np.zeros(3))) != digest(Grid(np.ones(3)))
    changed = Grid(np.zeros(3))
    changed.resolution_m = 0.1
    assert digest(changed) != digest(Grid(np.zeros(3)))


def test_what_it_cannot_read_is_refused_not_taken_for_something_else() -> None:
    import threading

    with pytest.raises(DigestError, match=r"cannot digest a builtins\.object"):
        digest(object())
    with pytest.raises(DigestError, match="lock"):
        digest(Grid(threading.Lock()))  # type: ignore[arg-type]
    with pytest.raises(DigestError, match="module"):
        digest(np)
    with pytest.raises(DigestError, match="Python objects"):
        digest(np.array([object()]))
    with pytest.raises(DigestError, match="function"):
        digest({"f": lambda: 0})


def test_the_memo_forgets_the_least_recently_used_beyond_its_capacity() -> None:
    memo: Memo[str] = Memo(2)
    memo.put("a", "A")
    memo.put("b", "B")
    assert memo.get("a") == "A"  # a is now the more recent
    memo.put("c", "C")
    assert (memo.get("b"), memo.get("a"), memo.get("c")) == (None, "A", "C")
    made: list[str] = []
    assert memo.get_or_make("d", lambda: made.append("d") or "D") == "D"
    assert memo.get_or_make("d", lambda: made.append("d") or "D") == "D"
    assert made == ["d"] and len(memo) == 2
    assert (memo.hits, memo.misses) == (4, 2)
    memo.clear()
    assert memo.get("d") is None
    with pytest.raises(ValueError, match="at least one"):
        Memo(0)
