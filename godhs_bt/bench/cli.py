"""Start-up time of the command line, against the bare interpreter, in one run.

``godhs-bt --help`` should answer about as fast as Python starts: the CLI
imports heavy modules (py_trees, the simulator, open3d, pinocchio) only inside
the commands that need them. This benchmark times ``--help``, ``render demo``
(a real command: it loads the registry and a spec) and ``python -c pass`` as
subprocesses, interleaved run by run so that a busy machine slows all three
alike, and reports the medians and what ``--help`` costs beyond Python itself.

It also checks, in a fresh interpreter, that importing the framework's light
modules pulls in none of the heavy libraries (``heavy_modules_on_import`` must
stay empty), and reports which of them a ``render demo`` loads.
"""

from __future__ import annotations

import importlib.util
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from godhs_bt.bench.report import markdown_table, write_results

HEAVY_MODULES = ("open3d", "pybullet", "pinocchio")
LIGHT_IMPORTS = ("godhs_bt", "godhs_bt.cli", "godhs_bt.bt.spec", "godhs_bt.bt.registry")
FULL_RUNS, QUICK_RUNS = 20, 8


def commands() -> dict[str, list[str]]:
    """The timed command lines; the CLI runs with this interpreter, like the baseline."""
    cli = [sys.executable, "-m", "godhs_bt.cli"]
    return {
        "help": [*cli, "--help"],
        "render": [*cli, "render", "demo"],
        "python": [sys.executable, "-c", "pass"],
    }


def _run(command: list[str], cwd: str) -> float:
    """Wall time of one run in milliseconds; raises if the command fails."""
    start = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, check=False)
    elapsed = (time.perf_counter() - start) * 1e3
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited with {done.returncode}: {done.stderr.strip()}")
    return elapsed


def heavy_modules(code: str, cwd: str) -> list[str]:
    """Which heavy modules are in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    probe = (
        f"{code}\nimport json, sys\n"
        f"print(json.dumps([m for m in {list(HEAVY_MODULES)!r} if m in sys.modules]), file=sys.stderr)"
    )
    done = subprocess.run([sys.executable, "-c", probe], cwd=cwd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"the import probe failed: {done.stderr.strip()}")
    # The probe's answer is the last line: the code run before it may print too.
    found: list[str] = json.loads(done.stderr.strip().splitlines()[-1])
    return found


def run(runs: int) -> dict[str, Any]:
    """Measure; returns the figures written to ``results/cli.json``."""
    timed = commands()
    samples: dict[str, list[float]] = {name: [] for name in timed}
    # A folder of its own, so that no file called 'demo' where the benchmark is started is taken
    # for the bundled tree.
    with tempfile.TemporaryDirectory(prefix="godhs-bench-cli-") as cwd:
        for command in timed.values():  # once untimed: the first run also fills the OS file cache
            _run(command, cwd)
        names = list(timed)
        for r in range(runs):
            for name in names[r % len(names) :] + names[: r % len(names)]:
                samples[name].append(_run(timed[name], cwd))
        on_import = heavy_modules("import " + ", ".join(LIGHT_IMPORTS), cwd)
        on_render = heavy_modules("from godhs_bt.cli import main\nmain(['render', 'demo'])", cwd)
    ms = {name: statistics.median(values) for name, values in samples.items()}
    return {
        "help_ms": ms["help"],
        "render_ms": ms["render"],
        "python_ms": ms["python"],
        "help_minus_python_ms": ms["help"] - ms["python"],
        "render_minus_python_ms": ms["render"] - ms["python"],
        "heavy_modules_on_import": on_import,
        "heavy_modules_on_render": on_render,
        "heavy_modules_installed": [m for m in HEAVY_MODULES if importlib.util.find_spec(m) is not None],
        "imports_checked": list(LIGHT_IMPORTS),
        "runs": runs,
        "commands": {name: " ".join(command) for name, command in timed.items()},
    }


def table(results: dict[str, Any]) -> str:
    """The Markdown table of the figures."""
    runs = results["runs"]
    rows: list[tuple[str, Any, str]] = [
        ("help_ms", results["help_ms"], f"`python -m godhs_bt.cli --help`, median of {runs}"),
        ("render_ms", results["render_ms"], f"`python -m godhs_bt.cli render demo`, median of {runs}"),
        ("python_ms", results["python_ms"], f"`python -c pass`, median of {runs}"),
        ("help_minus_python_ms", results["help_minus_python_ms"], "what --help adds to Python's start"),
        ("render_minus_python_ms", results["render_minus_python_ms"], "what render demo adds"),
        (
            "heavy_modules_on_import",
            ", ".join(results["heavy_modules_on_import"]) or "none",
            "after import " + ", ".join(results["imports_checked"]) + " (must be none)",
        ),
        (
            "heavy_modules_on_render",
            ", ".join(results["heavy_modules_on_render"]) or "none",
            "after render demo in a fresh interpreter",
        ),
        (
            "heavy_modules_installed",
            ", ".join(results["heavy_modules_installed"]) or "none",
            "importable here, so the two checks above could catch them",
        ),
    ]
    return markdown_table(rows)


def main(quick: bool, out_dir: Path, runs: int | None = None) -> int:
    """``godhs-bt bench cli``: measure, write ``out_dir/cli.json``, print the table."""
    results = run(runs or (QUICK_RUNS if quick else FULL_RUNS))
    path = write_results("cli", {"quick": quick, **results}, out_dir)
    print(table(results))
    print(f"\nwrote {path}")
    if results["heavy_modules_on_import"]:
        heavy = ", ".join(results["heavy_modules_on_import"])
        print(f"godhs-bt bench cli: heavy modules are imported with the framework: {heavy}", file=sys.stderr)
    return 0
