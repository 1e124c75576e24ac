"""Writing a benchmark's results: results/NAME.json and a Markdown table."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path
from typing import Any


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


def markdown_table(rows: list[tuple[str, Any, str]]) -> str:
    """A Markdown table of (figure, value, note) rows."""
    lines = ["| figure | value | note |", "|---|---|---|"]
    for figure, value, note in rows:
        shown = f"{value:.4g}" if isinstance(value, float) else str(value)
        lines.append(f"| {figure} | {shown} | {note} |")
    return "\n".join(lines)
