"""The README stays a true door: its two commands are there and CI runs both, its set-up is
what CI runs, its picture is in the repository, it stays short, and every page of the
documentation site it links to exists. The reference's examples moved to docs/ and are tested
where they are, in tests/test_docs.py."""

from __future__ import annotations

import re

from .conftest import REPO

README = (REPO / "README.md").read_text(encoding="utf-8")


def test_the_two_commands_are_there_and_ci_runs_both() -> None:
    main_job = "godhs-bt run godhs --scene flat --target orange"
    assert f"\n{main_job}\n" in README
    assert "\npython -m pytest -q\n" in README
    ci = (REPO / ".ci" / "run").read_text()
    assert "python -m pytest -q" in ci and main_job in ci


def test_ci_sets_up_as_the_readme_says() -> None:
    ci = (REPO / ".ci" / "run").read_text()
    assert 'setup=$(readme_block "Set-up")' in ci and 'eval "$setup"' in ci
    setup = README.split("\n## Set-up\n", 1)[1].split("\n## ", 1)[0]
    assert '\npip install -e ".[dev]"\n' in setup


def test_the_readme_is_a_door_not_the_reference() -> None:
    assert README.count("\n") < 300


def test_every_page_the_readme_links_to_exists() -> None:
    links = re.findall(r"\]\((docs/[^)#]*)(?:#[^)]*)?\)", README)
    assert len(links) > 10
    assert [link for link in links if not (REPO / link).exists()] == []


def test_the_output_tour_s_picture_is_in_the_repository_and_small() -> None:
    # The summary line shown is checked against a real run's in tests/e2e/test_godhs.py.
    picture = REPO / "docs" / "search_flat_orange.png"
    assert "](docs/search_flat_orange.png)" in README
    assert picture.read_bytes().startswith(b"\x89PNG") and picture.stat().st_size < 200_000
