"""Benchmarks behind ``godhs-bt bench NAME``.

Each benchmark compares alternatives side by side in one run, reports ratios,
writes ``results/NAME.json`` and prints a Markdown table; ``--quick`` finishes
in under a minute. Timings live here, never in tests.
"""

from __future__ import annotations

BENCHMARKS = {
    "ticks": "godhs_bt.bench.ticks",
    "cli": "godhs_bt.bench.cli",
    "sim": "godhs_bt.bench.sim",
    "scenes": "godhs_bt.bench.scenes",
    "reasoning": "godhs_bt.bench.reasoning",
}
