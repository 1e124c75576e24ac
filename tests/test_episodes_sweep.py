"""Sweep files: the product (or list) of their axes as episodes, checked whole at load, with the
file, the line and what is valid in every error; generated homes the same on every load."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from godhs_bt.cli import main
from godhs_bt.episodes.run import EpisodeConfig
from godhs_bt.episodes.sweep import SweepError, episodes, load_sweep
from godhs_bt.episodes.targets import default_targets_path, load_targets

REPO = Path(__file__).resolve().parents[1]


def _sweep(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_sweep_is_the_product_of_its_axes(tmp_path: Path) -> None:
    path = _sweep(
        tmp_path,
        "trees: [godhs, nearest]\nscenes: [studio]\ntargets: every_item\n"
        "fault_rate: [0.0, 0.2]\nseeds: 0..2\n",
    )
    sweep = load_sweep(path, tmp_path / "out")
    from godhs_bt.sim.scene import load_scene, resolve_scene_path

    types = sorted({item.type for item in load_scene(resolve_scene_path("studio")).items})
    assert len(sweep.configs) == 2 * len(types) * 2 * 3
    assert {c.llm for c in sweep.configs} == {"prior", "faulty:0.2:prior"}
    assert {c.seed for c in sweep.configs} == {0, 1, 2}
    assert sorted({c.target.target for c in sweep.configs}) == types
    assert len({c.id for c in sweep.configs}) == len(sweep.configs)
    assert f"{len(sweep.configs)} episodes" in sweep.describe()
    # A home's episodes come one after another, the trees innermost: its first one explores it.
    first = sweep.configs[0]
    assert (sweep.configs[1].tree, sweep.configs[1].target) == ("nearest", first.target)


def test_generated_homes_are_written_once_and_named_the_same_on_every_load(tmp_path: Path) -> None:
    path = _sweep(tmp_path, "trees: [godhs]\nscenes: [{generate: {seeds: 3..6, rooms: 3..5}}]\n")
    first = load_sweep(path, tmp_path / "a")
    again = load_sweep(path, tmp_path / "b")
    assert [c.id for c in first.configs] == [c.id for c in again.configs]
    names = sorted({c.target.scene for c in first.configs})
    assert len(names) == 4 and all(n.startswith("gen-s") for n in names)
    rooms = {int(n.rsplit("-r", 1)[1]) for n in names}
    assert rooms <= {3, 4, 5}
    for name in names:
        written = (tmp_path / "a" / "scenes" / f"{name}.yaml").read_text()
        assert written == (tmp_path / "b" / "scenes" / f"{name}.yaml").read_text()
    # Every item type of each home is searched for (targets: every_item, the default with scenes).
    from godhs_bt.sim.scene import load_scene

    for name in names:
        scene = load_scene(tmp_path / "a" / "scenes" / f"{name}.yaml")
        searched = {c.target.target for c in first.configs if c.target.scene == name}
        assert searched == {item.type for item in scene.items}


def test_a_target_file_is_read_relative_to_the_sweep_and_cut_to_its_scenes(tmp_path: Path) -> None:
    shutil.copy(default_targets_path(), tmp_path / "targets.yaml")
    (tmp_path / "targets.yaml").write_text(
        "- {scene: flat, target: orange}\n- {scene: studio, target: mug}\n- {scene: studio, target: shoe}\n"
    )
    path = _sweep(tmp_path, "trees: [godhs]\ntargets: targets.yaml\n")
    assert len(load_sweep(path, tmp_path / "out").configs) == 3
    path = _sweep(tmp_path, "trees: [godhs]\nscenes: [studio]\ntargets: targets.yaml\n")
    assert [c.target.target for c in load_sweep(path, tmp_path / "out").configs] == ["mug", "shoe"]


def test_runs_are_a_list_of_sweeps_and_an_episode_named_twice_runs_once(tmp_path: Path) -> None:
    path = _sweep(
        tmp_path,
        "scenes: [studio]\ntargets: {draw: {kept: 2, seed: 1}}\ntrees: [godhs]\n"
        "runs:\n  - {trees: [godhs, random]}\n  - {fault_rate: 0.2}\n  - {trees: [godhs]}\n",
    )
    sweep = load_sweep(path, tmp_path / "out")
    pairs = {(c.tree, c.llm) for c in sweep.configs}
    assert pairs == {("godhs", "prior"), ("random", "prior"), ("godhs", "faulty:0.2:prior")}
    assert len(sweep.configs) == 3 * 2 and sweep.repeated == 2
    assert "named twice, run once" in sweep.describe()


def test_the_bench_search_is_a_sweep_and_its_episode_ids_stay_what_they_were(tmp_path: Path) -> None:
    from godhs_bt.bench.search import _configs
    from godhs_bt.episodes.explored import key_id

    targets = load_targets(default_targets_path())
    configs = _configs(("godhs", "random"), targets, "prior", "kinematic", 0, False, tmp_path)
    assert len(configs) == 2 * len(targets)
    orange = next(c for c in configs if c.target.target == "orange" and c.tree == "godhs")
    # The ID is the key's, with no prompts entry when the shipped prompts are used.
    assert orange.id == key_id({**orange.key()}) and "prompts" not in orange.key()
    assert EpisodeConfig("godhs", orange.target, prompts="mine").key()["prompts"] == "mine"
    same = episodes(("godhs", "random"), targets, explored_dir=tmp_path)
    assert [c.id for c in same] == [c.id for c in configs]


def test_repeats_are_further_episodes_of_the_same_search(tmp_path: Path) -> None:
    path = _sweep(tmp_path, "trees: [random]\nscenes: [studio]\ntargets: {draw: {kept: 1}}\nrepeats: 3\n")
    sweep = load_sweep(path, tmp_path / "out")
    assert [c.repeat for c in sweep.configs] == [0, 1, 2]
    assert len({c.tree_seed() for c in sweep.configs}) == 3  # random search draws anew in each


def test_prompt_folders_are_checked_and_named_in_the_episode(tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    shutil.copy(REPO / "prompts" / "sort_rooms.yaml", mine / "sort_rooms.yaml")
    path = _sweep(
        tmp_path, "trees: [godhs]\nscenes: [studio]\ntargets: {draw: {kept: 1}}\nprompts: [null, mine]\n"
    )
    sweep = load_sweep(path, tmp_path / "out")
    assert [c.prompts for c in sweep.configs] == [None, str(mine.resolve())]
    # The key names the folder as the sweep does: the same ID wherever the sweep's folder lies.
    assert [c.key().get("prompts") for c in sweep.configs] == [None, "mine"]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "trees: [godhs]\nscenes: [studio]\nfidelty: kinematic\n",
            r"sweep.yaml:3: the sweep has no key 'fidelty'.*fidelity",
        ),
        (
            "trees: [godhs, nearst]\nscenes: [studio]\n",
            r"sweep.yaml:1: tree 'nearst'.*valid choices: .*nearest",
        ),
        ("trees: [godhs]\nscenes: [flatt]\n", r"sweep.yaml:2: no scene 'flatt'.*valid choices: .*flat"),
        (
            "trees: [godhs]\nscenes: [studio]\nseeds: 3..1\n",
            r"sweep.yaml:3: 'seeds' is a whole number.*A\.\.B",
        ),
        (
            "trees: [godhs]\nscenes: [{generate: {seeds: 0..2, rooms: 40}}]\n",
            r"'rooms' 40 is not from 2 to 30",
        ),
        (
            "trees: [godhs]\nscenes: [studio]\nllm: [prior, olama:x]\n",
            r"sweep.yaml:3: unknown language model 'olama:x'.*ollama:MODEL",
        ),
        (
            "trees: [godhs]\nscenes: [studio]\nfault_rate: 1.5\n",
            r"sweep.yaml:3: a fault rate is a number from 0 to 1",
        ),
        ("trees: [godhs]\nscenes: [studio]\nllm: faulty:0.1:prior\nfault_rate: 0.2\n", r"already faulty"),
        ("trees: [godhs]\nscenes: [studio]\nprompts: nowhere\n", r"sweep.yaml:3: .*nowhere does not exist"),
        ("trees: [godhs]\ntargets: every_item\n", r"sweep.yaml:2: 'every_item' needs the 'scenes'"),
        ("trees: [godhs]\nscenes: [studio]\ntargets: {pick: 3}\n", r"valid choices: .*every_item"),
        ("scenes: [studio]\n", r"names its 'trees'"),
        (
            "trees: [godhs]\nscenes: [studio]\nruns: [{tree: [godhs]}]\n",
            r"sweep.yaml:3: a run has no key 'tree'",
        ),
        ("- trees\n", r"a sweep file is a mapping of axes"),
    ],
)
def test_a_bad_sweep_is_an_error_naming_the_line_and_what_is_valid(
    tmp_path: Path, text: str, message: str
) -> None:
    with pytest.raises(SweepError, match=message):
        load_sweep(_sweep(tmp_path, text), tmp_path / "out")


def test_sweep_check_counts_the_episodes_and_runs_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _sweep(tmp_path, "trees: [godhs, nearest]\nscenes: [studio]\ntargets: {draw: {kept: 2}}\n")
    assert main(["sweep", str(path), "--check", "--out", str(tmp_path / "out")]) == 0
    assert "4 episodes (2 trees, 2 searches)" in capsys.readouterr().out
    assert not (tmp_path / "out" / "episodes.jsonl").exists()
    bad = _sweep(tmp_path, "trees: [godhs]\nscenes: [studio]\nseeds: -1\n")
    assert main(["sweep", str(bad), "--check", "--out", str(tmp_path / "out")]) == 2
    assert "sweep.yaml:3: 'seeds' -1 is not at least 0" in capsys.readouterr().err


def test_the_shipped_generated_sweep_runs_the_four_strategies_over_the_generated_set(tmp_path: Path) -> None:
    from godhs_bt.episodes.sweep import resolve_sweep_path

    sweep = load_sweep(resolve_sweep_path("generated"), tmp_path)
    configs = list(sweep.configs)
    assert len(configs) == 800
    assert {c.tree for c in configs} == {"godhs", "coverage", "random", "nearest"}
    assert len({c.target.scene for c in configs}) == 50
    with pytest.raises(SweepError, match=r"not a shipped sweep.*generated"):
        resolve_sweep_path(tmp_path / "no_such.yaml")
