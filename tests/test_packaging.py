"""The wheel holds every package of the source tree: pyproject's list names each one.

setuptools installs only the packages it is told of; an editable install finds the rest in the
checkout, so a package left off the list works here and is missing from the wheel a user installs.
"""

from __future__ import annotations

import re

from .conftest import REPO
from .test_layers import PACKAGES


def listed_packages() -> set[str]:
    # pyproject's [tool.setuptools] packages list, read without a TOML parser (tomllib is 3.11+).
    text = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    block = re.search(r"^\[tool\.setuptools\]\npackages = \[(.*?)\]", text, re.S | re.M)
    assert block, "pyproject.toml has no [tool.setuptools] packages list"
    return set(re.findall(r'"([\w.]+)"', block.group(1)))


def source_packages() -> set[str]:
    found = set()
    for folder, package in PACKAGES.items():
        for init in (REPO / folder).rglob("__init__.py"):
            parts = init.parent.relative_to(REPO / folder).parts
            found.add(".".join([package, *parts]))
    # The data folders that install as packages of their own (package-dir).
    return found | {"godhs_bt.prompts", "godhs_bt.trees"}


def test_every_package_of_the_source_tree_is_in_the_wheel() -> None:
    listed, present = listed_packages(), source_packages()
    assert not present - listed, f"add to pyproject's packages: {sorted(present - listed)}"
    assert not listed - present, f"pyproject lists packages that are not there: {sorted(listed - present)}"
