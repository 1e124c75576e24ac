"""The import graph points one way: every import of the project goes to its own layer or a lower one.

The layers, lowest first, are the picture of docs/ (the layout page). A library (planning,
mapping, navigation, reasoning, metrics) knows nothing of trees, behaviours or pybullet; the
framework core (bt/) knows no behaviour; a behaviour no simulator; nothing below the command line
knows the command line, but for the benchmark that times its start-up. Imports inside functions
and under ``TYPE_CHECKING`` count as much as any: a lazy import is still a dependency.
"""

from __future__ import annotations

import ast
from pathlib import Path

from .conftest import REPO

# The folders of the source tree and the packages they install as (pyproject's package-dir).
PACKAGES = {
    "godhs_bt": "godhs_bt",
    "behaviours": "godhs_bt.behaviours",
    "sim": "godhs_bt.sim",
    "robots": "godhs_bt.robots",
}

LAYERS: list[tuple[str, tuple[str, ...]]] = [
    (
        "vocabulary",
        (
            "godhs_bt.vocabulary",
            "godhs_bt.errors",
            "godhs_bt.params",
            "godhs_bt.yaml_lines",
            "godhs_bt.deps",
            "godhs_bt.events",
            "godhs_bt.catalogue",
        ),
    ),
    ("world protocol", ("godhs_bt.capabilities", "godhs_bt.sensing", "godhs_bt.world", "godhs_bt.robots")),
    # The caches are plain containers of the libraries' memos, handed to them by a session.
    (
        "libraries",
        (
            "godhs_bt.reasoning",
            "godhs_bt.planning",
            "godhs_bt.mapping",
            "godhs_bt.navigation",
            "godhs_bt.metrics",
            "godhs_bt.caches",
        ),
    ),
    ("session services", ("godhs_bt.services",)),
    ("tree framework", ("godhs_bt.bt",)),
    ("behaviours", ("godhs_bt.behaviours",)),
    ("simulator", ("godhs_bt.sim",)),
    # The reasoner's scores in scenes (its searches, withheld names) read scene files, the simulator's.
    ("evaluation", ("godhs_bt.reasoning.search_eval", "godhs_bt.reasoning.withheld")),
    ("session", ("godhs_bt.session", "godhs_bt.map_view", "godhs_bt.plan_view")),
    ("episodes", ("godhs_bt.episodes",)),
    ("testing", ("godhs_bt.testing",)),
    ("benchmarks", ("godhs_bt.bench",)),
    ("command line", ("godhs_bt.cli", "godhs_bt")),
]

# The one import upwards: a benchmark of the command line's start-up runs the command line.
ALLOWED = {("godhs_bt.bench", "godhs_bt.cli")}


def layer_of(module: str) -> int:
    """The index in LAYERS of the longest prefix naming ``module``."""
    best, length = -1, -1
    for index, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > length:
                best, length = index, len(prefix)
    assert best >= 0, f"{module} is in no layer: add it to LAYERS (and to the layout page's picture)"
    return best


def module_name(path: Path) -> str:
    relative = path.relative_to(REPO)
    parts = list(relative.with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join([PACKAGES[parts[0]], *parts[1:]])


def imports(path: Path) -> set[str]:
    """The project's modules that ``path`` imports, anywhere in it."""
    module = module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join([*base, *([node.module] if node.module else [])])
            else:
                target = node.module or ""
            # `from godhs_bt import yaml_lines` imports the module godhs_bt.yaml_lines.
            found.update(f"{target}.{alias.name}" for alias in node.names)
    return {name for name in found if name.startswith("godhs_bt.")}


def upward_imports() -> list[str]:
    problems = []
    for folder in PACKAGES:
        for path in sorted((REPO / folder).rglob("*.py")):
            module = module_name(path)
            here = layer_of(module)
            for target in sorted(imports(path)):
                there = layer_of(target)
                allowed = any(module.startswith(a) and target.startswith(b) for a, b in ALLOWED)
                if there > here and not allowed:
                    problems.append(
                        f"{path.relative_to(REPO)}: {module} ({LAYERS[here][0]}) imports {target} "
                        f"({LAYERS[there][0]})"
                    )
    return problems


def test_no_module_imports_from_a_higher_layer() -> None:
    problems = upward_imports()
    assert not problems, "imports against the layers:\n" + "\n".join(problems)


def test_the_check_sees_an_upward_import() -> None:
    # The check itself: a library importing a behaviour is named.
    assert layer_of("godhs_bt.planning.chassis") < layer_of("godhs_bt.behaviours.planning")
    assert layer_of("godhs_bt.bt.spec.builder") < layer_of("godhs_bt.sim.world")
    assert layer_of("godhs_bt") == len(LAYERS) - 1
