"""The documentation site stays whole and true: every page its tables of contents name exists,
every page is in one, CI builds it strictly, the examples its pages show load and pass as
written, and every module and name of the project they mention is there (the README's own
commands are tested in tests/test_readme.py)."""

from __future__ import annotations

import importlib
import importlib.util
import re
import sys
from pathlib import Path

import pytest
import yaml

from godhs_bt.bt.spec import loads_spec
from godhs_bt.testing import fake_registry

from .conftest import REPO

if sys.version_info >= (3, 11):
    import tomllib
else:  # mypy brings tomli on Python 3.10
    import tomli as tomllib

DOCS = REPO / "docs"
BUILD = "sphinx-build -W --keep-going -b html docs build/docs"


def pages() -> dict[str, str]:
    """Every Markdown page of the site by its name in a toctree (``api/index``), with its text."""
    return {
        path.relative_to(DOCS).with_suffix("").as_posix(): path.read_text(encoding="utf-8")
        for path in sorted(DOCS.rglob("*.md"))
        if "_scripts" not in path.parts
    }


def page(name: str) -> str:
    return (DOCS / f"{name}.md").read_text(encoding="utf-8")


def blocks(name: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", page(name), flags=re.S)


def block(name: str, language: str, starts: str) -> str:
    return next(b for b in blocks(name, language) if b.startswith(starts))


def toctree_entries(name: str, text: str) -> list[str]:
    """The pages a page's toctrees name, as names relative to the docs folder."""
    folder = Path(name).parent
    entries = []
    for tree in re.findall(r"```\{toctree\}\n(.*?)```", text, flags=re.S):
        for line in tree.splitlines():
            line = line.strip()
            if line and not line.startswith(":"):
                entries.append((folder / line).as_posix())
    return entries


def test_every_page_a_toctree_names_exists_and_every_page_is_named() -> None:
    site = pages()
    named = {entry: name for name, text in site.items() for entry in toctree_entries(name, text)}
    missing = {entry: name for entry, name in named.items() if entry not in site}
    assert not missing, f"toctree entries without a page (entry: the page naming it): {missing}"
    assert set(site) - set(named) == {"index"}, "pages in no toctree"


def test_the_front_page_is_the_readme() -> None:
    assert page("index").startswith("```{include} ../README.md\n")


def test_ci_builds_the_docs_strictly_after_the_type_check() -> None:
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert f'docs_command="{BUILD}"' in ci and 'echo "$docs_command"' in ci
    assert ci.index("python scripts/typecheck.py") < ci.index(BUILD) < ci.index("python -m pytest -q")


def test_the_docs_packages_are_an_extra_that_dev_installs() -> None:
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = project["optional-dependencies"]
    assert {re.split(r"[<>=]", r)[0] for r in extras["docs"]} >= {"sphinx", "myst-parser", "furo"}
    assert "godhs-bt[docs]" in extras["dev"]


# Names the pages mention that are no module of the package: entry-point groups.
NOT_MODULES = {"godhs_bt.worlds", "godhs_bt.behaviours"}


def resolves(name: str) -> bool:
    """Whether a dotted name is a module of the package or a name in one."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for attribute in parts[i:]:
                obj = getattr(obj, attribute)
        except AttributeError:
            return False
        return True
    return False


def test_every_module_and_name_the_pages_mention_is_there() -> None:
    texts = {**pages(), "README": (REPO / "README.md").read_text(encoding="utf-8")}
    # What moved where names the old places on purpose.
    texts["layout"] = texts["layout"].split("\n## Where things moved", 1)[0]
    mentioned = {
        (name, where)
        for where, text in texts.items()
        for span in re.findall(r"`([^`\n]+)`", text)
        for name in re.findall(r"\bgodhs_bt(?:\.[A-Za-z_]\w*)+", span)
        if name not in NOT_MODULES
    }
    assert mentioned
    assert sorted(m for m in mentioned if not resolves(m[0])) == []


def test_the_spec_skeleton_loads() -> None:
    skeleton = block("trees", "yaml", "version: 1 ")
    spec = loads_spec(skeleton.replace("<node>", "Success"), label="docs/trees.md")
    assert spec.main == "main" and spec.trees["search_room"].required_params == ["room"]


def test_every_node_example_builds() -> None:
    examples = next(b for b in blocks("trees", "yaml") if "# Composites" in b)
    nodes = yaml.safe_load(examples)
    kinds = {next(iter(node)) for node in nodes}
    assert {
        "sequence",
        "selector",
        "parallel",
        "retry",
        "timeout",
        "repeat",
        "inverter",
        "one_shot",
        "eternal_guard",
        "condition",
        "status_to_blackboard",
        "failure_is_success",
        "subtree",
        "ranked",
    } <= kinds
    for node in nodes:
        document = {
            "trees": {
                "main": {"root": node},
                "search_room": {"params": ["room", {"duration_s": 2.0}], "root": "Success"},
            }
        }
        loads_spec(
            yaml.safe_dump(document), label=f"docs {next(iter(node))}", registry=fake_registry()
        ).build()


def test_the_tree_variant_builds_on_the_bundled_godhs_tree_from_any_folder(tmp_path: Path) -> None:
    from godhs_bt.bt.spec import bundled_trees, load_spec

    variant = block("trees", "yaml", "# my_search.yaml")
    (tmp_path / "my_search.yaml").write_text(variant, encoding="utf-8")
    spec = load_spec(tmp_path / "my_search.yaml")
    root = spec.build()
    assert [child.name for child in root.children] == ["ExploreHome", "SortRooms", "Rooms"]
    # It runs with every entry godhs.yaml's rooms read (its flags, its empty lists), which it
    # does not copy: without them, each room's search failed at its first tick.
    godhs = load_spec(bundled_trees()["godhs.yaml"]).blackboard
    initial = spec.initial_blackboard()
    for key in ("/second_pass", "/tried_carriers", "/rerank_after_carrier", "/searched_carriers"):
        assert initial[key] == godhs[key], key


def test_the_behaviour_example_and_its_test_pass(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    module = block("behaviours", "python", "# my_robot/behaviours.py")
    test = block("behaviours", "python", "# tests/test_count_down.py")
    package = tmp_path / "my_robot"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "behaviours.py").write_text(module)
    (tmp_path / "test_count_down.py").write_text(test)
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        test_module = importlib.import_module("test_count_down")
        test_module.test_count_down_runs_then_succeeds()
    finally:
        for name in ("my_robot", "my_robot.behaviours", "test_count_down"):
            sys.modules.pop(name, None)


def test_the_session_example_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    example = block("python", "python", "from godhs_bt import Session")
    (tmp_path / "trees").symlink_to(REPO / "trees", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    exec(compile(example, "docs/python.md", "exec"), namespace)
    assert (tmp_path / "runs" / "demo.jsonl").stat().st_size > 0
    assert namespace["result"].outcome.value == "found"


def test_the_scene_examples_load() -> None:
    from godhs_bt.catalogue import ITEMS
    from godhs_bt.sim.scene import loads_scene

    home = block("scenes", "yaml", "# my_home.yaml")
    assert loads_scene(home, "my_home.yaml").items[0].type == "orange"
    workshop = block("scenes", "yaml", "# my_workshop.yaml")
    scene = loads_scene(workshop, "my_workshop.yaml")
    assert scene.carrier("bench").model.name == "workbench" and scene.item_type("stapler").shape == "box"
    assert f"Item types (`godhs_bt.catalogue.ITEMS`): {len(ITEMS)} common" in page("scenes").replace(
        "\n", " "
    )


def test_the_scene_example_s_and_the_bundled_scenes_table_s_counts_are_true() -> None:
    from godhs_bt.sim.scene import bundled_scenes, load_scene, loads_scene

    scenes = page("scenes")
    scene = loads_scene(block("scenes", "yaml", "# my_home.yaml"), "docs/scenes.md")
    assert (len(scene.rooms), len(scene.carriers), len(scene.items)) == (2, 2, 2)
    for name, path in sorted(bundled_scenes().items()):
        scene = load_scene(path)
        counts = (len(scene.rooms), len(scene.doors), len(scene.carriers), len(scene.items))
        assert f"| `{name}` | {' | '.join(str(n) for n in counts)} |" in scenes, name


def test_the_placement_table_example_loads() -> None:
    from godhs_bt.sim.generator import loads_placements

    example = block("scenes", "yaml", "orange:")
    assert loads_placements(example, "docs/scenes.md").entries["orange"][0].model == "fridge"


def test_the_sweep_example_loads(tmp_path: Path) -> None:
    from godhs_bt.episodes.sweep import load_sweep

    example = block("sweeps", "yaml", "# compare.yaml")
    (tmp_path / "compare.yaml").write_text(example, encoding="utf-8")
    sweep = load_sweep(tmp_path / "compare.yaml", tmp_path / "out")
    assert {c.tree for c in sweep.configs} == {"godhs", "nearest"}
    assert {c.llm for c in sweep.configs} == {"prior", "faulty:0.2:prior"}
    assert len({c.target.scene for c in sweep.configs}) == 21


def test_the_layers_picture_is_drawn_from_the_layers_the_tests_hold() -> None:
    script = DOCS / "_scripts" / "layers.py"
    spec = importlib.util.spec_from_file_location("docs_layers", script)
    assert spec is not None and spec.loader is not None
    layers = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(layers)
    rules, allowed = layers.read_rules()
    from .test_layers import ALLOWED, LAYERS

    assert rules == LAYERS and allowed == ALLOWED
    stale = "docs/layers.dot is not what docs/_scripts/layers.py draws: rerun it, commit both files"
    assert (DOCS / "layers.dot").read_text(encoding="utf-8") == layers.dot_source(rules, allowed), stale
    svg = (DOCS / "layers.svg").read_text(encoding="utf-8")
    for name, _ in LAYERS:
        assert f">{name}<" in svg, f"docs/layers.svg lacks the layer {name!r}: rerun docs/_scripts/layers.py"
    assert "```{image} layers.svg" in page("layout")


# The packages whose API pages are made, each with its folder (pyproject's package-dir), and the
# modules of the top level that have theirs; every module of them has a section on a page.
API = {
    "godhs_bt.bt": "godhs_bt/bt",
    "godhs_bt.reasoning": "godhs_bt/reasoning",
    "godhs_bt.testing": "godhs_bt/testing",
    "godhs_bt.planning": "godhs_bt/planning",
    "godhs_bt.navigation": "godhs_bt/navigation",
    "godhs_bt.mapping": "godhs_bt/mapping",
    "godhs_bt.behaviours": "behaviours",
    "godhs_bt.sim": "sim",
    "godhs_bt.episodes": "godhs_bt/episodes",
}
API_MODULES = (
    "godhs_bt",
    "godhs_bt.params",
    "godhs_bt.yaml_lines",
    "godhs_bt.vocabulary",
    "godhs_bt.events",
    "godhs_bt.catalogue",
    "godhs_bt.errors",
    "godhs_bt.capabilities",
    "godhs_bt.world",
    "godhs_bt.sensing",
    "godhs_bt.metrics",
    "godhs_bt.robots.config",
    "godhs_bt.session",
    "godhs_bt.services",
    "godhs_bt.caches",
)


def test_every_module_of_the_documented_packages_has_its_api_section() -> None:
    documented = set(re.findall(r"^\.\. automodule:: (\S+)$", "\n".join(pages().values()), flags=re.M))
    expected = set(API_MODULES)
    for package, folder in API.items():
        for path in (REPO / folder).rglob("*.py"):
            parts = path.relative_to(REPO / folder).with_suffix("").parts
            expected.add(".".join([package, *(parts[:-1] if parts[-1] == "__init__" else parts)]))
    assert sorted(expected - documented) == [], "modules without an API section in docs/api/"


def test_every_file_the_pages_name_is_in_the_repository() -> None:
    texts = {**pages(), "README": (REPO / "README.md").read_text(encoding="utf-8")}
    texts["layout"] = texts["layout"].split("\n## Where things moved", 1)[0]
    folders = "godhs_bt|behaviours|sim|robots|prompts|trees|scripts|tests|docs"
    named = {
        (path.rstrip("."), where)
        for where, text in texts.items()
        for span in re.findall(r"`([^`\n]+)`", text)
        # A pattern (`prompts/KIND.yaml`, `tests/test_<module>.py`) names no one file.
        if "<" not in span and not re.search(r"/[A-Z]+\.", span)
        for path in re.findall(rf"(?<![\w./])((?:{folders})/[\w./-]*)", span)
    }
    assert named
    assert sorted((path, where) for path, where in named if not (REPO / path).exists()) == []


def test_every_place_the_layout_names_is_there() -> None:
    layout = page("layout").split("\n## Where each concept lives\n", 1)[1]
    tree = re.search(r"```\n(.*?)```", layout, flags=re.S)
    assert tree is not None
    places, folder = [], ""
    for line in tree[1].splitlines():
        match = re.match(r"^( {0,2})([\w.]+/?)\s", line)
        if match is None:
            continue  # a description carried on to the next line
        indent, name = match.groups()
        if not indent:
            folder = name
        places.append(name if not indent else folder + name)
    assert len(places) > 30
    assert [place for place in places if not (REPO / place).exists()] == []
    # Every folder and module of the package is named.
    package = {p.name + ("/" if p.is_dir() else "") for p in (REPO / "godhs_bt").iterdir()}
    package -= {"__pycache__/", "__init__.py", "py.typed"}
    assert sorted(package - {place.removeprefix("godhs_bt/") for place in places}) == []
