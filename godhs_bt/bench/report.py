"""Writing a benchmark's results: results/NAME.json and a Markdown table with its targets.

A row of the table is ``(figure, value, note)`` or ``(figure, value, note, target)``. A
figure that misses its :class:`Target` is marked in the table (``**1.31** (missed)``) and
named on stderr, so that a run that misses a target says so where it is seen.
"""

from __future__ import annotations

import json
import math
import platform
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal


def machine() -> dict[str, Any]:
    """What the figures were measured on."""
    import os

    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


def write_results(name: str, results: dict[str, Any], out_dir: str | Path = "results") -> Path:
    """Write ``results`` (plus the machine) to ``out_dir/NAME.json`` and return the path."""
    path = Path(out_dir) / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({**results, "machine": machine()}, indent=2) + "\n", encoding="utf-8")
    return path


@dataclass(frozen=True)
class Target:
    """What a figure should be: at most or at least ``value``."""

    op: Literal["<=", ">="]
    value: float

    def met(self, figure: Any) -> bool:
        """Whether ``figure`` meets the target (a NaN or a non-number never does)."""
        if not isinstance(figure, (int, float)) or isinstance(figure, bool) or math.isnan(figure):
            return False
        return figure <= self.value if self.op == "<=" else figure >= self.value

    def __str__(self) -> str:
        return f"target {self.op} {self.value:g}"


def at_most(value: float) -> Target:
    return Target("<=", value)


def at_least(value: float) -> Target:
    return Target(">=", value)


Row = tuple[str, Any, str] | tuple[str, Any, str, Target]


def _shown(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def markdown_table(rows: Sequence[Row]) -> str:
    """A Markdown table of (figure, value, note[, target]) rows; a missed target is marked."""
    lines = ["| figure | value | note |", "|---|---|---|"]
    for row in rows:
        figure, value, note = row[:3]
        shown = _shown(value)
        if len(row) == 4:
            target = row[3]
            note = f"{note} ({target})" if note else str(target)
            if not target.met(value):
                shown = f"**{shown}** (missed)"
        lines.append(f"| {figure} | {shown} | {note} |")
    return "\n".join(lines)


def missed_targets(rows: Sequence[Row]) -> list[str]:
    """One line per figure that misses its target: ``ratio = 1.31 misses its target <= 1.2``."""
    missed = []
    for row in rows:
        if len(row) == 4 and not row[3].met(row[1]):
            missed.append(f"{row[0]} = {_shown(row[1])} misses its {row[3]}")
    return missed


def print_table(name: str, rows: Sequence[Row], path: Path) -> None:
    """Print the table and where the results went; name every missed target on stderr."""
    print(markdown_table(rows))
    print(f"\nwrote {path}", flush=True)
    for line in missed_targets(rows):
        print(f"godhs-bt bench {name}: {line}", file=sys.stderr)
