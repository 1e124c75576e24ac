"""The documentation site stays whole and true: every page its tables of contents name exists,
every page is in one, CI builds it strictly, and the commands and examples it shows work (the
README's own are tested in tests/test_readme.py)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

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


def toctree_entries(name: str, text: str) -> list[str]:
    """The pages a page's toctrees name, as names relative to the docs folder."""
    folder = Path(name).parent
    entries = []
    for block in re.findall(r"```\{toctree\}\n(.*?)```", text, flags=re.S):
        for line in block.splitlines():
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


def test_ci_builds_the_docs_strictly_after_the_type_check() -> None:
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert f'docs_command="{BUILD}"' in ci and 'echo "$docs_command"' in ci
    assert ci.index("python scripts/typecheck.py") < ci.index(BUILD) < ci.index("python -m pytest -q")


def test_the_docs_packages_are_an_extra_that_dev_installs() -> None:
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = project["optional-dependencies"]
    assert {re.split(r"[<>=]", r)[0] for r in extras["docs"]} >= {"sphinx", "myst-parser", "furo"}
    assert "godhs-bt[docs]" in extras["dev"]
