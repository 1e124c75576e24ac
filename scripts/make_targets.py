"""Write the bundled target file of ``godhs-bt bench search`` (godhs_bt/sim/targets.yaml, in sim/).

81 searches over the bundled scenes, as many as the paper's Table I counts: in each scene, 13
item types drawn among those it holds (where the scene puts them), and 16 in all misplaced: an
item of the scene moved onto the top of a carrier that the generator's placement table
(sim/placements.yaml) never puts that type on in that room type
(:func:`godhs_bt.episodes.targets.draw_targets`, seed 0). A test checks that this script
reproduces the shipped file. Usage:

    python scripts/make_targets.py [--out sim/targets.yaml]
"""

from __future__ import annotations

import argparse
from pathlib import Path

SCENES = ("flat", "family_house", "corridor_apartment", "many_carriers", "studio")
KEPT = 13
MISPLACED = (4, 3, 3, 3, 3)
SEED = 0
HEADER = """\
# The searches of `godhs-bt bench search`: 81 over the bundled scenes, most where the scene keeps
# the object, 16 misplaced (moved onto a carrier's top where the placement table never puts it).
# Made by scripts/make_targets.py (seed 0); the format is godhs_bt.episodes.targets'.
"""


def text() -> str:
    from godhs_bt.episodes.targets import draw_targets, target_lines

    return HEADER + target_lines(draw_targets(SCENES, KEPT, MISPLACED, SEED))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).parent.parent / "sim" / "targets.yaml")
    args = parser.parse_args()
    args.out.write_text(text(), encoding="utf-8")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
