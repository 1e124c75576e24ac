"""Sweeps: many search episodes named by their axes, checked whole before any of them runs.

A sweep file (YAML) names the axes of a comparison; its episodes are their product::

    trees: [godhs, nearest]              # tree specs: bundled names or files
    scenes:                              # bundled scenes, scene files, generated homes
      - flat
      - generate: {seeds: 0..19, rooms: 4..8}
    targets: every_item                  # or a target file, or {draw: {kept: 3, misplaced: 1}}
    llm: [prior]                         # language models (--llm values)
    fault_rate: [0.0, 0.2]               # > 0: the model behind faulty:RATE:LLM
    prompts: [null, my_prompts/]         # prompt folders (null: the shipped prompts)
    seeds: 0..1                          # world seeds
    fidelity: kinematic
    repeats: 1                           # identical episodes of each combination
    runs:                                # optional: a list of sweeps, each the axes above
      - {trees: [godhs], llm: ["ollama:qwen2.5:7b"]}     # with these replaced
      - {trees: [coverage, random]}

Every axis takes one value or a list; ``seeds``, a generator's ``seeds`` and ``rooms`` also take a
range ``A..B`` (both ends included). Without ``runs`` the sweep is the product of its axes; with
``runs``, it is the list of the runs' products (an episode named twice runs once). ``targets``:

* a target file (:mod:`godhs_bt.episodes.targets`): its searches, in the scenes of ``scenes``
  when that is given, else in the scenes it names;
* ``every_item``: every item type each scene holds, where the scene keeps it;
* ``{draw: {kept: K, misplaced: M, seed: S}}``: per scene K item types where the scene keeps them
  and M moved onto a carrier people would not put them on
  (:func:`~godhs_bt.episodes.targets.draw_targets`).

A generated home (``generate: {seeds, rooms}``) is one home per seed, drawn by
:func:`godhs_bt.sim.generator.generate`; with a range of rooms, each seed draws its room count
from it. Its scene file is written into the sweep's folder (``scenes/``) and named in the episode
by ``gen-s{seed}-r{rooms}``, so that the store's episode IDs are the same on every machine.

Relative paths (tree specs, scenes, target files, prompt folders) are relative to the sweep file.
Everything is checked when the file is loaded: a wrong value is an error naming the file, the
line and what is valid; the episode count is known before anything runs (``--check``).
``godhs-bt bench search`` is one sweep: its trees, the bundled target file, one model and seed.
"""

from __future__ import annotations

import itertools
import random
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from godhs_bt.episodes.run import EpisodeConfig
from godhs_bt.episodes.targets import SearchTarget
from godhs_bt.errors import GodhsError

AXES = ("trees", "scenes", "targets", "llm", "fault_rate", "prompts", "seeds", "fidelity", "repeats")
KEYS = (*AXES, "explore_each", "max_ticks", "max_wall_s", "runs")
TARGET_RULES = ("every_item", "{draw: {kept: K, misplaced: M, seed: S}}", "a target file")
FIDELITIES = ("kinematic", "dynamic")
# A search's budgets per episode (ticks of 0.1 s of the world, wall seconds): `godhs-bt run`'s
# tick budget, under three simulated hours. A budget guards against a search that never ends; it
# must not end the exhaustive baselines before they have searched a large home to its end (50
# simulated minutes ended a fifth of theirs), or their success rate measures the budget.
MAX_TICKS = 100_000
MAX_WALL_S = 1200.0
# The room counts the scene generator makes.
ROOMS = (2, 30)


class SweepError(GodhsError):
    """A sweep file breaks the format, or names a tree, scene, target, model or folder that is not there."""


@dataclass(frozen=True)
class Sweep:
    """The episodes of a sweep, in the order to run them (a home's episodes one after another).

    Attributes:
        source: the sweep file (or what made the sweep).
        configs: the episodes, each once.
        axes: each axis's values, as the episodes take them (for the summary).
        repeated: episodes named by more than one run, run once.
    """

    source: str
    configs: tuple[EpisodeConfig, ...]
    axes: dict[str, list[Any]] = field(default_factory=dict)
    repeated: int = 0

    def describe(self) -> str:
        """One line: the episode count and what makes it."""
        counts = ", ".join(f"{len(values)} {name}" for name, values in self.axes.items() if len(values) > 1)
        line = f"{self.source}: {len(self.configs)} episodes"
        if counts:
            line += f" ({counts})"
        if self.repeated:
            line += f"; {self.repeated} named twice, run once"
        return line


def episodes(
    trees: Sequence[str],
    targets: Sequence[SearchTarget],
    llms: Sequence[str] = ("prior",),
    seeds: Sequence[int] = (0,),
    fidelities: Sequence[str] = ("kinematic",),
    prompts: Sequence[tuple[str, str] | None] = (None,),
    repeats: int = 1,
    explore_each: bool = False,
    explored_dir: Path | None = None,
    max_ticks: int = MAX_TICKS,
    max_wall_s: float = MAX_WALL_S,
) -> list[EpisodeConfig]:
    """The product of the axes as episodes, each home's (scene, seed, model, fidelity, prompts)
    one after another, and the trees innermost: a home's first episode explores it, the others
    start from its map.

    ``repeat`` counts identical searches: a target named twice in ``targets`` and each of the
    ``repeats`` are further episodes of the same search. A prompt folder is (its name in the
    sweep, its path): the key holds the name.
    """
    configs = []
    by_scene: dict[str, list[SearchTarget]] = {}
    for target in targets:
        by_scene.setdefault(target.scene, []).append(target)
    for scene_targets in by_scene.values():
        for seed, llm, fidelity, folder in itertools.product(seeds, llms, fidelities, prompts):
            seen: dict[str, int] = {}
            for target in scene_targets:
                for _ in range(repeats):
                    repeat = seen.get(str(target.key()), 0)
                    seen[str(target.key())] = repeat + 1
                    for tree in trees:
                        configs.append(
                            EpisodeConfig(
                                tree=tree,
                                target=target,
                                llm=llm,
                                fidelity=fidelity,
                                seed=seed,
                                repeat=repeat,
                                max_ticks=max_ticks,
                                max_wall_s=max_wall_s,
                                explore_each=explore_each,
                                explored_dir=explored_dir,
                                prompts=folder[1] if folder is not None else None,
                                prompts_name=folder[0] if folder is not None else None,
                            )
                        )
    return configs


def home_of(configs: Sequence[EpisodeConfig]) -> Callable[[EpisodeConfig], str] | None:
    """The home each episode starts from (None when every episode explores for itself), computed
    once per tree and scene as placed.

    Raises:
        GodhsError: a tree has no 'explore' and 'search' tree to start a search from a home.
    """
    if all(config.explore_each for config in configs):
        return None
    from godhs_bt.bt.spec import load_spec, resolve_spec_path
    from godhs_bt.episodes.explored import key_id
    from godhs_bt.episodes.run import explore_key

    specs: dict[str, Any] = {}
    homes: dict[str, str] = {}
    # A home is the same for every target left where the scene keeps it: the scene and its
    # exploration tree are read once per home, not per episode (a sweep has thousands).
    known: dict[tuple[Any, ...], str] = {}
    for config in configs:
        if config.explore_each:
            homes[config.id] = config.id
            continue
        target = config.target
        placed = (target.target, target.carrier, target.feature) if target.carrier is not None else None
        same = (
            config.tree,
            config.fidelity,
            config.llm,
            config.seed,
            config.key().get("prompts"),
            str(target.scene_path),
            placed,
        )
        if same in known:
            homes[config.id] = known[same]
            continue
        spec = specs.get(config.tree)
        if spec is None:
            spec = specs[config.tree] = load_spec(resolve_spec_path(config.tree))
            if "explore" not in spec.trees or "search" not in spec.trees:
                raise GodhsError(
                    f"tree '{config.tree}': a search from a home explored once needs a spec with an "
                    "'explore' and a 'search' tree (or explore in each episode: explore_each)",
                    choices=spec.trees,
                )
        homes[config.id] = known[same] = key_id(explore_key(config, target.scene_with_target(), spec))
    return lambda config: homes[config.id]


def progress(total: int) -> Callable[[Mapping[str, Any], int, int], None]:
    """A progress bar for :func:`~godhs_bt.episodes.pool.run_episodes`'s ``on_record``: one line
    rewritten on a terminal, a line per episode in a log."""
    started = time.monotonic()
    tty = sys.stdout.isatty()

    def show(record: Mapping[str, Any], done: int, _: int) -> None:
        key = record.get("key", {})
        elapsed = time.monotonic() - started
        left = (total - done) * elapsed / done if done else 0.0
        what = f"{key.get('tree')} {key.get('scene')}/{key.get('target')}"
        result = (
            f"{'found' if record.get('found') else 'not found'}, OSR {record.get('OSR', 0.0):.1f}%"
            if record.get("outcome") not in ("crashed", "worker_died", "explore_failed")
            else f"{record.get('outcome')}: {str(record.get('reason'))[:80]}"
        )
        width = 30
        filled = int(width * done / total) if total else width
        bar = "#" * filled + "." * (width - filled)
        line = (
            f"[{bar}] {done}/{total} episodes, {elapsed / 60:.1f} min, ~{left / 60:.0f} min left; "
            f"{what}: {result}"
        )
        print(
            ("\r" if tty else "") + line[:160].ljust(160 if tty else 0), end="" if tty else "\n", flush=True
        )

    return show


def run_sweep(
    configs: Sequence[EpisodeConfig],
    store: Any,
    workers: int | None = None,
    ray: str | bool = False,
    on_record: Callable[[Mapping[str, Any], int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run the episodes of ``configs`` that ``store`` does not hold, and return every record.

    Args:
        configs: the episodes.
        store: their :class:`~godhs_bt.episodes.store.EpisodeStore`.
        workers: episodes at once (local processes: 1 when None; Ray: the cluster's CPUs).
        ray: False for local processes, True for a local Ray instance, or a cluster's address.
        on_record: as :func:`~godhs_bt.episodes.pool.run_episodes`'s; a progress bar when None.
    """
    from godhs_bt.episodes.pool import Workers, run_episodes

    to_run = [config for config in configs if not store.finished(config.id)]
    # Only the episodes left need their home: a finished one's exploration is on disk already.
    homes = home_of(to_run)
    pool: int | Workers = workers if workers is not None else 1
    if ray is not False and to_run:
        from godhs_bt.episodes.ray_pool import RayWorkers

        address = None if ray is True else str(ray)
        fidelities = {config.fidelity for config in to_run}
        # The largest request of the sweep's fidelities: a task that asks too little could be
        # put beside more searches than its node holds.
        fidelity = "dynamic" if "dynamic" in fidelities else "kinematic"
        pool = RayWorkers(address, workers if workers is not None or address is not None else 1, fidelity)
    show = on_record if on_record is not None else progress(len(to_run))
    records = run_episodes(configs, store, workers=pool, home_of=homes, on_record=show)
    if to_run and on_record is None and sys.stdout.isatty():
        print()
    return records


# --- the sweep file ---------------------------------------------------------------------------


def shipped_sweeps() -> dict[str, Path]:
    """The sweep files shipped with the package, by name: ``generated`` (the generated set)."""
    from importlib import resources

    generated = resources.files("godhs_bt.sim").joinpath("generated").joinpath("sweep.yaml")
    return {"generated": Path(str(generated))}


def resolve_sweep_path(config: str | Path) -> Path:
    """A sweep file given on the command line: a file, or the name of a shipped sweep."""
    path = Path(config)
    if path.is_file():
        return path
    shipped = shipped_sweeps()
    if str(config) in shipped:
        return shipped[str(config)]
    raise SweepError(f"no sweep file '{config}' (not a file, not a shipped sweep)", choices=shipped)


def load_sweep(path: str | Path, folder: str | Path) -> Sweep:
    """Load and check a sweep file (see the module docstring); generated homes are written into
    ``folder/scenes``, and the homes explored once are kept in ``folder/explored``.

    Raises:
        SweepError: with the file, the line, what is wrong and what is valid.
    """
    from godhs_bt import yaml_lines

    path = Path(path)
    folder = Path(folder)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SweepError(
            f"cannot read the sweep file {path}: {getattr(exc, 'strerror', None) or exc}"
        ) from None
    try:
        document = yaml_lines.load(text)
    except yaml_lines.YamlError as exc:
        raise SweepError(f"{path}:{exc.line}: {exc.problem}") from None
    if not isinstance(document, dict) or not document:
        raise SweepError(f"{path}: a sweep file is a mapping of axes", choices=KEYS)
    reader = _Reader(path, folder)
    base = reader.axes(document, KEYS, "the sweep")
    runs = document.get("runs")
    if runs is None:
        parts = [base]
    else:
        if not isinstance(runs, list) or not runs:
            raise SweepError(f"{reader.at(document, 'runs')}: 'runs' is a non-empty list of mappings of axes")
        parts = []
        for index, run in enumerate(runs):
            where = reader.line(document, "runs", runs, index)
            if not isinstance(run, dict):
                raise SweepError(f"{where}: a run is a mapping of axes, got {run!r}", choices=AXES)
            parts.append(
                {**base, **reader.axes(run, (*AXES, "explore_each", "max_ticks", "max_wall_s"), "a run")}
            )
    configs: dict[str, EpisodeConfig] = {}
    axes: dict[str, list[Any]] = {}
    named = 0
    for part in parts:
        mapping, rule = part["targets_rule"]
        part["targets"] = reader.targets(mapping, rule, part["scenes"])
        made = reader.episodes(part)
        named += len(made)
        for config in made:
            configs.setdefault(config.id, config)
        for name, values in (
            ("trees", part["trees"]),
            ("searches", [t.key() for t in part["targets"]]),
            ("models", part["llm"]),
            ("seeds", part["seeds"]),
            ("fidelities", part["fidelity"]),
            ("prompt folders", part["prompts"]),
        ):
            known = axes.setdefault(name, [])
            known.extend(v for v in values if v not in known)
    if not configs:
        raise SweepError(f"{path}: the sweep makes no episode")
    return Sweep(str(path), tuple(configs.values()), axes, named - len(configs))


class _Reader:
    """Reads the axes of a sweep file, each checked where it is written."""

    def __init__(self, path: Path, folder: Path) -> None:
        self.path = path
        self.folder = folder
        self._generated: dict[tuple[int, int], tuple[str, Path]] = {}

    def at(self, mapping: Any, key: str) -> str:
        line = mapping.line_of(key) if hasattr(mapping, "line_of") else 0
        return f"{self.path}:{line}" if line else str(self.path)

    def relative(self, written: str) -> Path:
        return self.path.parent / written

    def axes(self, mapping: Mapping[str, Any], allowed: Sequence[str], what: str) -> dict[str, Any]:
        """The axes ``mapping`` sets, read (defaults only for the sweep itself)."""
        unknown = [key for key in mapping if key not in allowed]
        if unknown:
            raise SweepError(
                f"{self.at(mapping, unknown[0])}: {what} has no key '{unknown[0]}'", choices=allowed
            )
        whole = what == "the sweep"
        out: dict[str, Any] = {}
        if "trees" in mapping or whole:
            out["trees"] = self.trees(mapping)
        if "scenes" in mapping or whole:
            out["scenes"] = self.scenes(mapping) if "scenes" in mapping else None
        if "targets" in mapping or whole:
            out["targets_rule"] = (mapping, mapping.get("targets"))
        if "llm" in mapping or "fault_rate" in mapping or whole:
            out["llm"] = self.models(mapping)
        if "prompts" in mapping or whole:
            out["prompts"] = self.prompts(mapping)
        if "seeds" in mapping or whole:
            out["seeds"] = self.numbers(mapping, "seeds", default=[0], low=0)
        if "fidelity" in mapping or whole:
            out["fidelity"] = self.choices(mapping, "fidelity", FIDELITIES, default=["kinematic"])
        if "repeats" in mapping or whole:
            out["repeats"] = self.count(mapping, "repeats", 1)
        if "explore_each" in mapping or whole:
            value = mapping.get("explore_each", False)
            if not isinstance(value, bool):
                raise SweepError(f"{self.at(mapping, 'explore_each')}: 'explore_each' is true or false")
            out["explore_each"] = value
        if "max_ticks" in mapping or whole:
            out["max_ticks"] = self.count(mapping, "max_ticks", MAX_TICKS)
        if "max_wall_s" in mapping or whole:
            value = mapping.get("max_wall_s", MAX_WALL_S)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value <= 0:
                raise SweepError(f"{self.at(mapping, 'max_wall_s')}: 'max_wall_s' is a number of seconds > 0")
            out["max_wall_s"] = float(value)
        return out

    def values(self, mapping: Mapping[str, Any], key: str, default: list[Any]) -> tuple[list[Any], Any]:
        """A key's values as a list (one value is a list of one), and the list's lines."""
        if key not in mapping:
            return list(default), None
        value = mapping[key]
        if isinstance(value, list):
            if not value:
                raise SweepError(f"{self.at(mapping, key)}: '{key}' is an empty list")
            return list(value), value
        return [value], None

    def line(self, mapping: Mapping[str, Any], key: str, items: Any, index: int) -> str:
        if items is not None and hasattr(items, "line_of"):
            return f"{self.path}:{items.line_of(index)}"
        return self.at(mapping, key)

    def trees(self, mapping: Mapping[str, Any]) -> list[str]:
        from godhs_bt.bt.spec import load_spec, resolve_spec_path

        values, items = self.values(mapping, "trees", [])
        if not values:
            raise SweepError(f"{self.path}: a sweep names its 'trees' (e.g. [godhs, nearest])")
        trees = []
        for index, tree in enumerate(values):
            where = self.line(mapping, "trees", items, index)
            if not isinstance(tree, str) or not tree:
                raise SweepError(f"{where}: a tree is a bundled spec's name or a spec file, got {tree!r}")
            written = str(self.relative(tree)) if self.relative(tree).is_file() else tree
            try:
                load_spec(resolve_spec_path(written))
            except GodhsError as exc:
                raise SweepError(f"{where}: tree '{tree}': {exc.problem}", choices=exc.choices) from None
            trees.append(written)
        return trees

    def scenes(self, mapping: Mapping[str, Any]) -> list[tuple[str, Path]]:
        """Each scene as written in the episodes, and its file."""
        from godhs_bt.sim.scene import SceneError, find_scene_beside, load_scene

        values, items = self.values(mapping, "scenes", [])
        scenes: list[tuple[str, Path]] = []
        for index, scene in enumerate(values):
            where = self.line(mapping, "scenes", items, index)
            if isinstance(scene, dict):
                scenes.extend(self.generated(scene, where))
                continue
            if not isinstance(scene, str) or not scene:
                raise SweepError(
                    f"{where}: a scene is a bundled scene's name, a scene file or "
                    f"{{generate: {{seeds: A..B, rooms: A..B}}}}, got {scene!r}"
                )
            found, bundled = find_scene_beside(scene, self.path.parent)
            if found is None:
                raise SweepError(
                    f"{where}: no scene '{scene}' (not a file relative to the sweep file, not a bundled "
                    "scene)",
                    choices=bundled,
                )
            try:
                load_scene(found)
            except SceneError as exc:
                raise SweepError(f"{where}: scene '{scene}': {exc}") from None
            scenes.append((scene, found.resolve()))
        return scenes

    def generated(self, entry: Mapping[str, Any], where: str) -> list[tuple[str, Path]]:
        from godhs_bt.sim.generator import generate

        if set(entry) != {"generate"} or not isinstance(entry["generate"], dict):
            raise SweepError(f"{where}: a generated scene is {{generate: {{seeds: A..B, rooms: A..B}}}}")
        spec = entry["generate"]
        unknown = [key for key in spec if key not in ("seeds", "rooms")]
        if unknown:
            raise SweepError(f"{where}: generate has no key '{unknown[0]}'", choices=("seeds", "rooms"))
        seeds = self.numbers(spec, "seeds", default=[0], low=0)
        rooms = self.numbers(spec, "rooms", default=[5], low=ROOMS[0], high=ROOMS[1])
        out = []
        for seed in seeds:
            # One home per seed; with several room counts, the seed draws its own.
            count = rooms[0] if len(rooms) == 1 else random.Random(seed).choice(rooms)
            key = (seed, count)
            if key not in self._generated:
                name = f"gen-s{seed}-r{count}"
                file = self.folder / "scenes" / f"{name}.yaml"
                text = generate(seed, count)
                if not file.is_file() or file.read_text(encoding="utf-8") != text:
                    try:
                        file.parent.mkdir(parents=True, exist_ok=True)
                        file.write_text(text, encoding="utf-8")
                    except OSError as exc:
                        raise SweepError(f"{where}: cannot write the generated scene {file}: {exc}") from None
                self._generated[key] = (name, file.resolve())
            out.append(self._generated[key])
        return out

    def targets(
        self, mapping: Mapping[str, Any], rule: Any, scenes: list[tuple[str, Path]] | None
    ) -> list[SearchTarget]:
        from godhs_bt.episodes.targets import TargetFileError, draw_targets, load_targets

        where = self.at(mapping, "targets")
        if rule is None and scenes is None:
            from godhs_bt.episodes.targets import default_targets_path

            rule = str(default_targets_path())
        if rule is None or rule == "every_item":
            if scenes is None:
                raise SweepError(f"{where}: 'every_item' needs the 'scenes' to take the items of")
            return [target for name, file in scenes for target in _every_item(name, file, where)]
        if isinstance(rule, dict):
            if set(rule) != {"draw"} or not isinstance(rule["draw"], dict):
                raise SweepError(f"{where}: a target rule is one of these", choices=TARGET_RULES)
            if scenes is None:
                raise SweepError(f"{where}: 'draw' needs the 'scenes' to draw targets in")
            draw = rule["draw"]
            unknown = [key for key in draw if key not in ("kept", "misplaced", "seed")]
            if unknown:
                raise SweepError(
                    f"{where}: draw has no key '{unknown[0]}'", choices=("kept", "misplaced", "seed")
                )
            kept = self.count(draw, "kept", 1, low=0)
            misplaced = self.count(draw, "misplaced", 0, low=0)
            seed = self.count(draw, "seed", 0, low=0)
            paths = {str(file): name for name, file in scenes}
            entries = draw_targets(list(paths), kept, misplaced, seed)
            return [_target(paths[e["scene"]], Path(e["scene"]), e, where) for e in entries]
        if not isinstance(rule, str) or not rule:
            raise SweepError(f"{where}: 'targets' is one of these", choices=TARGET_RULES)
        try:
            chosen = load_targets(self.relative(rule))
        except TargetFileError as exc:
            raise SweepError(f"{where}: {exc}") from None
        if scenes is not None:
            wanted = {str(file) for _, file in scenes}
            chosen = [t for t in chosen if str(t.scene_path) in wanted]
            if not chosen:
                raise SweepError(f"{where}: the target file {rule} has no search in the sweep's scenes")
        return chosen

    def models(self, mapping: Mapping[str, Any]) -> list[str]:
        from godhs_bt.reasoning.backends import FORMS, parse_llm_spec

        llms, items = self.values(mapping, "llm", ["prior"])
        rates, rate_items = self.values(mapping, "fault_rate", [0.0])
        for index, llm in enumerate(llms):
            where = self.line(mapping, "llm", items, index)
            if not isinstance(llm, str):
                raise SweepError(f"{where}: a language model is an --llm value, got {llm!r}", choices=FORMS)
            try:
                parse_llm_spec(llm)
            except GodhsError as exc:
                raise SweepError(f"{where}: {exc.problem}", choices=exc.choices) from None
        for index, rate in enumerate(rates):
            where = self.line(mapping, "fault_rate", rate_items, index)
            if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not 0.0 <= rate <= 1.0:
                raise SweepError(f"{where}: a fault rate is a number from 0 to 1, got {rate!r}")
            if rate > 0 and any(llm.startswith("faulty:") for llm in llms):
                raise SweepError(f"{where}: a fault rate on a model that is already faulty:RATE:INNER")
        return [llm if rate == 0 else f"faulty:{rate:g}:{llm}" for llm in llms for rate in rates]

    def prompts(self, mapping: Mapping[str, Any]) -> list[tuple[str, str] | None]:
        """Each prompt folder as the sweep names it and its path (None: the shipped prompts)."""
        from godhs_bt.reasoning.prompts import load_prompts

        values, items = self.values(mapping, "prompts", [None])
        folders: list[tuple[str, str] | None] = []
        for index, value in enumerate(values):
            where = self.line(mapping, "prompts", items, index)
            if value is None:
                folders.append(None)
                continue
            if not isinstance(value, str) or not value:
                raise SweepError(f"{where}: a prompts folder is a path, or null for the shipped prompts")
            folder = self.relative(value)
            try:
                load_prompts(folder)
            except GodhsError as exc:
                raise SweepError(f"{where}: {exc}") from None
            folders.append((value, str(folder.resolve())))
        return folders

    def numbers(
        self, mapping: Mapping[str, Any], key: str, default: list[int], low: int = 0, high: int | None = None
    ) -> list[int]:
        """Whole numbers: one, a list, or a range ``A..B``, each within [low, high]."""
        where = self.at(mapping, key)
        value = mapping.get(key)
        if value is None:
            return list(default)
        if isinstance(value, str):
            first, sep, last = value.partition("..")
            try:
                numbers = list(range(int(first), int(last) + 1)) if sep else []
            except ValueError:
                numbers = []
            if not numbers:
                raise SweepError(
                    f"{where}: '{key}' is a whole number, a list of them or a range A..B with A <= B"
                )
        elif isinstance(value, list) and value:
            numbers = value
        else:
            numbers = [value]
        for number in numbers:
            if isinstance(number, bool) or not isinstance(number, int):
                raise SweepError(
                    f"{where}: '{key}' is a whole number, a list of them or a range A..B, got {number!r}"
                )
            if number < low or (high is not None and number > high):
                bounds = f"from {low} to {high}" if high is not None else f"at least {low}"
                raise SweepError(f"{where}: '{key}' {number} is not {bounds}")
        return list(dict.fromkeys(numbers))

    def count(self, mapping: Mapping[str, Any], key: str, default: int, low: int = 1) -> int:
        value = mapping.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise SweepError(
                f"{self.at(mapping, key)}: '{key}' is a whole number of at least {low}, got {value!r}"
            )
        return value

    def choices(
        self, mapping: Mapping[str, Any], key: str, valid: Sequence[str], default: list[str]
    ) -> list[str]:
        values, items = self.values(mapping, key, default)
        for index, value in enumerate(values):
            if value not in valid:
                where = self.line(mapping, key, items, index)
                raise SweepError(f"{where}: no {key} {value!r}", choices=valid)
        return [str(v) for v in dict.fromkeys(values)]

    def episodes(self, part: Mapping[str, Any]) -> list[EpisodeConfig]:
        return episodes(
            part["trees"],
            part["targets"],
            llms=part["llm"],
            seeds=part["seeds"],
            fidelities=part["fidelity"],
            prompts=part["prompts"],
            repeats=part["repeats"],
            explore_each=part["explore_each"],
            explored_dir=self.folder / "explored",
            max_ticks=part["max_ticks"],
            max_wall_s=part["max_wall_s"],
        )


def _every_item(name: str, file: Path, where: str) -> list[SearchTarget]:
    from godhs_bt.sim.scene import load_scene

    scene = load_scene(file)
    types = sorted({item.type for item in scene.items})
    if not types:
        raise SweepError(f"{where}: scene '{name}' holds no item to search for")
    return [SearchTarget(name, file, t, source=f"{where} ({name})") for t in types]


def _target(name: str, file: Path, entry: Mapping[str, Any], where: str) -> SearchTarget:
    return SearchTarget(
        scene=name,
        scene_path=file,
        target=entry["target"],
        carrier=entry.get("carrier"),
        feature=entry.get("feature"),
        misplaced=bool(entry.get("misplaced", False)),
        source=f"{where} ({name})",
    )


__all__ = [
    "AXES",
    "Sweep",
    "SweepError",
    "episodes",
    "home_of",
    "load_sweep",
    "progress",
    "resolve_sweep_path",
    "run_sweep",
    "shipped_sweeps",
]
