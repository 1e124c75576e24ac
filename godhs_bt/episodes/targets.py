"""Target files: which object to search for in which home, and where it was put.

A target file is a YAML list; each entry is one search::

    - {scene: flat, target: orange}                            # where the scene keeps it
    - {scene: flat, target: shampoo, carrier: sofa_1, feature: top, misplaced: true}
    - {scene: homes/mine.yaml, target: stapler}                # relative to this file

``scene`` is a bundled scene's name or a scene file (a relative path is relative to the target
file). ``target`` is an item type. With ``carrier`` (and ``feature``, one of the carrier's
features; the first one by default) the target is put there for the episode: every item of its
type in the scene is replaced by that one. Without, the scene's own items of the type are the
targets, and the scene must hold at least one. ``misplaced`` marks a target put where people
would not keep it; it changes nothing in the search and is reported apart.

Everything is checked when the file is loaded, against the scenes it names: a bad entry is an
error naming the file, the line and what is valid.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from godhs_bt.errors import GodhsError

KEYS = ("scene", "target", "carrier", "feature", "misplaced")
# The highest carrier top a misplaced target is drawn onto [m]: the wrist camera reaches about
# 1.6 m and must look down onto a top to see what lies on it.
MAX_TOP_M = 1.1


class TargetFileError(GodhsError):
    """A target file breaks the format, or names a scene, type, carrier or feature that is not there."""


@dataclass(frozen=True)
class SearchTarget:
    """One search of a target file.

    Attributes:
        scene: the scene as written (a bundled scene's name or a path).
        scene_path: the scene file it names.
        target: the item type searched for (the class the entry's phrase resolved to,
            :func:`godhs_bt.reasoning.phrases.resolve_target`).
        carrier: the carrier the target is put on or in, or None for the scene's own placement.
        feature: the carrier's feature it is put on or in (None with ``carrier`` None).
        misplaced: whether it was put where people would not keep it.
        source: ``FILE:LINE`` of the entry.
        phrase: the target as the entry wrote it, when that is not the class's own name
            (``"the Orange"``); None otherwise. The episode's session grounds it again and logs it.
    """

    scene: str
    scene_path: Path
    target: str
    carrier: str | None = None
    feature: str | None = None
    misplaced: bool = False
    source: str = ""
    phrase: str | None = None

    def key(self) -> dict[str, Any]:
        """What identifies the search (its scene by the name as written, so a moved folder keeps it)."""
        return {
            "scene": self.scene,
            "target": self.target,
            "carrier": self.carrier,
            "feature": self.feature,
            "misplaced": self.misplaced,
        }

    def scene_with_target(self) -> Any:
        """The scene of the episode: the scene file's, with the target put where this entry says."""
        return place_target(_scene(self.scene_path), self.target, self.carrier, self.feature)


@cache
def _scene(path: Path) -> Any:
    from godhs_bt.sim.scene import load_scene

    return load_scene(path)


def place_target(scene: Any, target: str, carrier: str | None, feature: str | None) -> Any:
    """``scene`` with every item of type ``target`` replaced by one on ``carrier``'s ``feature``;
    ``scene`` itself when ``carrier`` is None."""
    from godhs_bt.sim.scene import Item

    if carrier is None:
        return scene
    found = scene.carrier(carrier)
    feature = feature or found.model.features[0]
    items = (*(item for item in scene.items if item.type != target), Item(target, carrier, feature))
    return dataclasses.replace(scene, items=items)


def default_targets_path() -> Path:
    """The bundled target file of ``bench search``: every bundled scene, 81 searches."""
    from importlib import resources

    return Path(str(resources.files("godhs_bt.sim").joinpath("targets.yaml")))


def generated_targets_path() -> Path:
    """The generated target file of ``bench search --set generated``: 200 searches over 50
    generated homes, whose scene files stand beside it (``sim/generated/``; made by
    ``scripts/make_generated_set.py``)."""
    from importlib import resources

    return Path(str(resources.files("godhs_bt.sim").joinpath("generated").joinpath("targets.yaml")))


def everyday_targets_path() -> Path:
    """The target file of ``bench search --set everyday``: 80 searches over 20 generated homes that
    declare everyday things the catalogue lacks (``sim/generated/everyday.yaml``, beside the
    homes; made by ``scripts/make_generated_set.py``)."""
    from importlib import resources

    return Path(str(resources.files("godhs_bt.sim").joinpath("generated").joinpath("everyday.yaml")))


def load_targets(path: str | Path) -> list[SearchTarget]:
    """Load and check a target file (see the module docstring).

    Raises:
        TargetFileError: with the file, the line, what is wrong and what is valid.
    """
    from godhs_bt import yaml_lines
    from godhs_bt.sim.scene import SceneError, find_scene_beside

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise TargetFileError(f"cannot read the target file {path}: {exc.strerror or exc}") from None
    try:
        document = yaml_lines.load(text)
    except yaml_lines.YamlError as exc:
        raise TargetFileError(f"{path}:{exc.line}: {exc.problem}") from None
    if not isinstance(document, list) or not document:
        raise TargetFileError(
            f"{path}: a target file is a non-empty YAML list of "
            "{scene: NAME|PATH, target: TYPE, carrier: ID, feature: F, misplaced: BOOL}"
        )
    targets = []
    for index, entry in enumerate(document):
        line = getattr(entry, "line", 0) or getattr(document, "line_of", lambda _: 0)(index) or 0
        where = f"{path}:{line}"
        if not isinstance(entry, dict):
            raise TargetFileError(f"{where}: an entry is a mapping with scene and target, got {entry!r}")
        unknown = sorted(set(entry) - set(KEYS))
        if unknown:
            raise TargetFileError(f"{where}: unknown key(s) {', '.join(map(str, unknown))}", choices=KEYS)
        for key in ("scene", "target"):
            if not isinstance(entry.get(key), str) or not entry[key]:
                raise TargetFileError(f"{where}: '{key}' is required and is a name")
        for key in ("carrier", "feature"):
            if entry.get(key) is not None and not isinstance(entry[key], str):
                raise TargetFileError(f"{where}: '{key}' is a name, got {entry[key]!r}")
        if not isinstance(entry.get("misplaced", False), bool):
            raise TargetFileError(f"{where}: 'misplaced' is true or false, got {entry['misplaced']!r}")
        if entry.get("feature") is not None and entry.get("carrier") is None:
            raise TargetFileError(f"{where}: a 'feature' needs the 'carrier' it belongs to")
        written = entry["scene"]
        scene_path, bundled = find_scene_beside(written, path.parent)
        if scene_path is None:
            raise TargetFileError(
                f"{where}: no scene '{written}' (not a file relative to the target file, not a bundled "
                "scene)",
                choices=bundled,
            )
        try:
            scene = _scene(scene_path.resolve())
        except SceneError as exc:
            raise TargetFileError(f"{where}: scene '{written}': {exc}") from None
        name, feature = _checked(scene, entry, where)
        targets.append(
            SearchTarget(
                scene=written,
                scene_path=scene_path.resolve(),
                target=name,
                carrier=entry.get("carrier"),
                feature=feature,
                misplaced=bool(entry.get("misplaced", False)),
                source=where,
                phrase=entry["target"] if entry["target"] != name else None,
            )
        )
    return targets


def _checked(scene: Any, entry: dict[str, Any], where: str) -> tuple[str, str | None]:
    """Check an entry against its scene: the class its target phrase names, and the feature the
    target is put on (None: the scene's own placement)."""
    from godhs_bt.catalogue import ITEMS
    from godhs_bt.reasoning.phrases import UnknownTargetError, resolve_target

    types = [*ITEMS, *scene.item_types]
    try:
        target = resolve_target(entry["target"], types).name
    except UnknownTargetError as exc:
        raise TargetFileError(f"{where}: {exc}", choices=types) from None
    carrier_id = entry.get("carrier")
    if carrier_id is None:
        if not any(item.type == target for item in scene.items):
            raise TargetFileError(
                f"{where}: scene '{scene.name}' holds no {target}; name the 'carrier' (and 'feature') to "
                "put it on",
                choices=sorted({item.type for item in scene.items}),
            )
        return target, None
    carriers = {carrier.id: carrier for carrier in scene.carriers}
    if carrier_id not in carriers:
        raise TargetFileError(
            f"{where}: scene '{scene.name}' has no carrier '{carrier_id}'", choices=carriers
        )
    features: Sequence[str] = carriers[carrier_id].model.features
    feature = entry.get("feature") or features[0]
    if feature not in features:
        raise TargetFileError(
            f"{where}: a {carriers[carrier_id].model.name} has no feature '{feature}'", choices=features
        )
    return target, str(feature)


def draw_targets(
    scene_names: Sequence[str],
    kept: int,
    misplaced: int | Sequence[int],
    seed: int = 0,
    max_top_m: float = MAX_TOP_M,
) -> list[dict[str, Any]]:
    """A target set over scenes: per scene, ``kept`` item types drawn among those the scene holds
    (where its author put them), and ``misplaced`` items of the scene moved onto the top of a
    carrier the generator's placement table (``placements.yaml``) never puts that type on in that
    room type: where people would not keep it. Only tops at most ``max_top_m`` high are drawn:
    DARKO's wrist camera sees no higher top. Deterministic in ``seed``; entries as in a target file.

    ``misplaced`` may be one number for every scene or one per scene.
    """
    import random

    from godhs_bt.sim.generator import default_placements
    from godhs_bt.sim.scene import resolve_scene_path

    table = default_placements()
    rng = random.Random(seed)
    per_scene = [misplaced] * len(scene_names) if isinstance(misplaced, int) else list(misplaced)
    entries: list[dict[str, Any]] = []
    for name, moved in zip(scene_names, per_scene, strict=True):
        scene = _scene(resolve_scene_path(name).resolve())
        types = sorted({item.type for item in scene.items})
        for target in rng.sample(types, min(kept, len(types))):
            entries.append({"scene": name, "target": target})
        rooms = {room.id: room.type for room in scene.rooms}
        drawn = rng.sample(types, len(types))
        for target in drawn[:moved]:
            tops = [
                carrier.id
                for carrier in scene.carriers
                if "top" in carrier.model.features
                and carrier.size_m[2] <= max_top_m
                and not table.allows(target, rooms[carrier.room], carrier.model.name, "top")
                and not any(item.type == target and item.carrier == carrier.id for item in scene.items)
            ]
            if tops:
                entries.append(
                    {
                        "scene": name,
                        "target": target,
                        "carrier": rng.choice(sorted(tops)),
                        "feature": "top",
                        "misplaced": True,
                    }
                )
    return entries


def target_lines(entries: Sequence[Mapping[str, Any]]) -> str:
    """The entries of :func:`draw_targets` as the lines of a target file, one flow mapping each."""
    lines = []
    for entry in entries:
        fields = ", ".join(
            f"{key}: {str(value).lower() if isinstance(value, bool) else value}"
            for key, value in entry.items()
        )
        lines.append(f"- {{{fields}}}\n")
    return "".join(lines)


__all__ = [
    "SearchTarget",
    "TargetFileError",
    "default_targets_path",
    "draw_targets",
    "everyday_targets_path",
    "generated_targets_path",
    "load_targets",
    "place_target",
    "target_lines",
]
