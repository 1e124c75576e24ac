"""Write the generated benchmark set of ``godhs-bt bench search --set generated`` (sim/generated/).

Homes the search was not built on: 50 homes drawn by the scene generator
(:func:`godhs_bt.sim.generator.generate`, seeds 1000 to 1049, each seed's room count drawn from
3 to 9 by the seed), their scene files written as they were drawn, so that the set stays the same
when the generator changes; and 200 searches over them, 3 item types kept where the home keeps
them and 1 misplaced per home (:func:`godhs_bt.episodes.targets.draw_targets`, seed 0). Besides,
the everyday homes of ``--set everyday``: 20 more (seeds 1050 to 1069), each declaring 4 everyday
things the catalogue lacks (``generate(..., everyday=4)``), and 80 searches, 2 declared and 2
catalogue names per home. A test checks that this script reproduces the shipped files. Usage:

    python scripts/make_generated_set.py [--out sim/generated]
"""

from __future__ import annotations

import argparse
import random
from pathlib import Path

SEEDS = range(1000, 1050)
ROOMS = (3, 9)
KEPT = 3
MISPLACED = 1
SEED = 0
# The everyday homes: more seeds, each home declaring EVERYDAY things the catalogue lacks, and the
# searches of two of those and two catalogue items per home, all kept where the home keeps them.
EVERYDAY_SEEDS = range(1050, 1070)
EVERYDAY = 4
DECLARED_TARGETS = 2
CATALOGUE_TARGETS = 2
EVERYDAY_HEADER = """\
# The searches of `godhs-bt bench search --set everyday`: 80 over 20 generated homes (the
# gen-e*.yaml beside this one), each declaring everyday things the catalogue lacks
# (sim/everyday.yaml); per home two of those and two catalogue items, kept where the home keeps
# them. Made by scripts/make_generated_set.py; the format is godhs_bt.episodes.targets'.
"""
HEADER = """\
# The searches of `godhs-bt bench search --set generated`: 200 over 50 generated homes (the
# scene files beside this one), 3 kept and 1 misplaced per home. Made by
# scripts/make_generated_set.py; the format is godhs_bt.episodes.targets'.
"""


def homes() -> dict[str, str]:
    """File name -> scene text of each home of the set."""
    from godhs_bt.sim.generator import generate

    texts = {}
    for seed in SEEDS:
        rooms = random.Random(seed).randint(*ROOMS)
        texts[f"gen-s{seed}-r{rooms}.yaml"] = generate(seed, rooms)
    return texts


def everyday_homes() -> dict[str, str]:
    """File name -> scene text of each everyday home."""
    from godhs_bt.sim.generator import generate

    texts = {}
    for seed in EVERYDAY_SEEDS:
        rooms = random.Random(seed).randint(*ROOMS)
        texts[f"gen-e{seed}-r{rooms}.yaml"] = generate(seed, rooms, everyday=EVERYDAY)
    return texts


def everyday_targets() -> str:
    """The everyday target file's text: per home, declared names first, then catalogue names."""
    from godhs_bt.catalogue import ITEMS
    from godhs_bt.episodes.targets import target_lines
    from godhs_bt.sim.scene import loads_scene

    rng = random.Random(SEED)
    entries = []
    for name, text in everyday_homes().items():
        types = sorted({item.type for item in loads_scene(text, name).items})
        declared = [t for t in types if t not in ITEMS]
        catalogue = [t for t in types if t in ITEMS]
        chosen = rng.sample(declared, DECLARED_TARGETS) + rng.sample(catalogue, CATALOGUE_TARGETS)
        entries += [{"scene": name, "target": target} for target in chosen]
    return EVERYDAY_HEADER + target_lines(entries)


def targets(folder: Path) -> str:
    """The target file's text for the homes written in ``folder``."""
    from godhs_bt.episodes.targets import draw_targets, target_lines

    names = sorted(homes(), key=lambda name: int(name.split("-")[1][1:]))
    entries = draw_targets([str(folder / name) for name in names], KEPT, MISPLACED, SEED)
    # The scenes by their file names: the target file stands beside them.
    return HEADER + target_lines([{**entry, "scene": Path(entry["scene"]).name} for entry in entries])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).parent.parent / "sim" / "generated")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name, text in {**homes(), **everyday_homes()}.items():
        (args.out / name).write_text(text, encoding="utf-8")
    (args.out / "targets.yaml").write_text(targets(args.out), encoding="utf-8")
    (args.out / "everyday.yaml").write_text(everyday_targets(), encoding="utf-8")
    print(f"wrote {len(SEEDS) + len(EVERYDAY_SEEDS)} homes and their targets to {args.out}")


if __name__ == "__main__":
    main()
