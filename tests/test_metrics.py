"""The paper's search metrics."""

from __future__ import annotations

import pytest

from godhs_bt.metrics import osr


def test_osr_weighs_rooms_carriers_and_regions_as_the_paper_does() -> None:
    assert osr(1.0, 0.0, 0.0) == pytest.approx(0.2)
    assert osr(0.0, 1.0, 0.0) == pytest.approx(0.3)
    assert osr(0.0, 0.0, 1.0) == pytest.approx(0.5)
    assert osr(40.0, 30.0, 20.0) == pytest.approx(27.0)  # percent in, percent out
