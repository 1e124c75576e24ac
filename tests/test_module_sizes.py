"""Modules stay small enough to read: one concept each.

A behaviour is a thin adapter that starts work in a library, polls it and reports, so no module
of behaviours/ needs more than 400 lines; no module of the project, tests included, more than 700.
A module that outgrows its limit holds two concepts: split it where they part.
"""

from __future__ import annotations

from pathlib import Path

from .conftest import REPO

BEHAVIOURS_MAX_LINES = 400
MODULE_MAX_LINES = 700
FOLDERS = ("godhs_bt", "behaviours", "sim", "robots", "tests", "scripts", "docs")


def lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def test_no_behaviour_module_is_over_its_limit() -> None:
    long = {
        str(p.relative_to(REPO)): lines(p)
        for p in (REPO / "behaviours").rglob("*.py")
        if lines(p) > BEHAVIOURS_MAX_LINES
    }
    assert not long, f"behaviour modules over {BEHAVIOURS_MAX_LINES} lines: {long}"


def test_no_module_is_over_its_limit() -> None:
    long = {
        str(p.relative_to(REPO)): lines(p)
        for folder in FOLDERS
        for p in (REPO / folder).rglob("*.py")
        if lines(p) > MODULE_MAX_LINES
    }
    assert not long, f"modules over {MODULE_MAX_LINES} lines: {long}"
