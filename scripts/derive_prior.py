"""Regenerate the offline prior's data files in godhs_bt/reasoning/data/ from the source annotations.

The package ships the derived files; this script is how they were made (the method is
godhs_bt.reasoning.derivation's, documented there), and a test checks that running it reproduces them
byte for byte. DATA is a folder holding housekeep/placements.json (Housekeep, MIT),
procthor/placement-annotations.json and procthor/receptacles.json (ProcTHOR, Apache-2.0) and
alfred/receptacle_objects.json (ALFRED, MIT), each with its LICENSE, which is copied beside the data.
Housekeep's annotators 1-5 are used. Usage:

    python scripts/derive_prior.py --data DATA [--out godhs_bt/reasoning/data]
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path
from typing import Any

from godhs_bt.reasoning.derivation import derive

REPO = Path(__file__).resolve().parent.parent
ANNOTATORS = (0, 1, 2, 3, 4)
LICENSES = {"housekeep": "HOUSEKEEP_LICENSE", "procthor": "PROCTHOR_LICENSE", "alfred": "ALFRED_LICENSE"}


def _read(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--data", type=Path, required=True, help="folder holding housekeep/, procthor/, alfred/"
    )
    parser.add_argument("--out", type=Path, default=REPO / "godhs_bt" / "reasoning" / "data")
    args = parser.parse_args()
    tables = derive(
        _read(args.data / "housekeep" / "placements.json"),
        annotators=ANNOTATORS,
        procthor_annotations=_read(args.data / "procthor" / "placement-annotations.json"),
        procthor_receptacles=_read(args.data / "procthor" / "receptacles.json"),
        alfred=_read(args.data / "alfred" / "receptacle_objects.json")["receptacle_objects"],
    )
    args.out.mkdir(parents=True, exist_ok=True)
    for name, content in tables.items():
        (args.out / name).write_text(
            json.dumps(content, indent=1, ensure_ascii=False) + "\n", encoding="utf-8"
        )
    for source, name in LICENSES.items():
        shutil.copyfile(args.data / source / "LICENSE", args.out / name)


if __name__ == "__main__":
    main()
