"""Write the generated benchmark set of ``godhs-bt bench search --set generated`` (sim/generated/).

Homes the search was not built on: 50 homes drawn by the scene generator
(:func:`godhs_bt.sim.generator.generate`, seeds 1000 to 1049, each seed's room count drawn from
3 to 9 by the seed), their scene files written as they were drawn, so that the set stays the same
when the generator changes; and 200 searches over them, 3 item types kept where the home keeps
them and 1 misplaced per home (:func:`godhs_bt.episodes.targets.draw_targets`, seed 0). A test
checks that this script reproduces the shipped files. Usage:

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
    for name, text in homes().items():
        (args.out / name).write_text(text, encoding="utf-8")
    (args.out / "targets.yaml").write_text(targets(args.out), encoding="utf-8")
    print(f"wrote {len(SEEDS)} homes and their targets to {args.out}")


if __name__ == "__main__":
    main()
