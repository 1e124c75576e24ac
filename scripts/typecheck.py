"""Type-check the whole project as it is installed: ``python scripts/typecheck.py [MYPY ARGS]``.

The design card keeps ``behaviours/``, ``sim/`` and ``robots/`` beside ``godhs_bt/``, and
setuptools' ``package-dir`` installs them as ``godhs_bt.behaviours``, ``godhs_bt.sim`` and
``godhs_bt.robots``. mypy names a module by its folder, so on the source tree it cannot see that
``godhs_bt.behaviours.planning`` is ``behaviours/planning.py``. This script lays out the installed
package as a tree of symbolic links (``build/typecheck/godhs_bt``: one link per entry of
``godhs_bt/`` and one per mapped folder, read from pyproject.toml), runs mypy on it with the
project's configuration (``mypy_path`` names that tree), and prints mypy's report with the paths
of the source tree, so that an error names the file a contributor edits.

The tree is laid anew on every run: a module added since the last run is checked too.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # mypy brings tomli on Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
TREE = ROOT / "build" / "typecheck"
PACKAGE = "godhs_bt"


def package_dirs() -> dict[str, str]:
    """The subpackages pyproject.toml maps to folders of their own: {"behaviours": "behaviours", ...}."""
    with open(ROOT / "pyproject.toml", "rb") as file:
        mapping = tomllib.load(file)["tool"]["setuptools"]["package-dir"]
    prefix = PACKAGE + "."
    return {name[len(prefix) :]: folder for name, folder in mapping.items() if name.startswith(prefix)}


def lay_tree() -> dict[str, str]:
    """Lay ``build/typecheck/godhs_bt`` out; return the link-tree prefixes and the source paths
    they stand for, longest first, to map mypy's paths back."""
    shutil.rmtree(TREE, ignore_errors=True)
    package = TREE / PACKAGE
    package.mkdir(parents=True)
    for entry in sorted((ROOT / PACKAGE).iterdir()):
        if entry.name != "__pycache__":
            (package / entry.name).symlink_to(entry)
    paths = {}
    for name, folder in package_dirs().items():
        (package / name).symlink_to(ROOT / folder, target_is_directory=True)
        paths[f"{TREE.relative_to(ROOT)}/{PACKAGE}/{name}/"] = f"{folder}/"
    paths[f"{TREE.relative_to(ROOT)}/{PACKAGE}/"] = f"{PACKAGE}/"
    return dict(sorted(paths.items(), key=lambda item: -len(item[0])))


def main(argv: list[str]) -> int:
    paths = lay_tree()
    done = subprocess.run(
        [sys.executable, "-m", "mypy", *argv], cwd=ROOT, capture_output=True, text=True, check=False
    )
    for stream, out in ((done.stdout, sys.stdout), (done.stderr, sys.stderr)):
        for line in stream.splitlines(keepends=True):
            for linked, source in paths.items():
                if line.startswith(linked):
                    line = source + line[len(linked) :]
                    break
            out.write(line)
    return done.returncode


if __name__ == "__main__":
    os.chdir(ROOT)
    sys.exit(main(sys.argv[1:]))
