"""godhs-bt eval-reasoner, with the offline prior, a model that cannot be reached and one that
never gives a valid answer: against human placements, by folds, and by searches in scenes."""

from __future__ import annotations

import json
import socket
from pathlib import Path
from typing import Any

import pytest

from godhs_bt import cli
from godhs_bt.reasoning import backends
from godhs_bt.reasoning.query import Reply, Request

HOUSEKEEP = Path(__file__).resolve().parents[2] / "shared" / "data" / "housekeep" / "placements.json"


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def placements(tmp_path: Path) -> Path:
    """Three scorable (room, object) pairs in Housekeep's format, two annotators each."""
    path = tmp_path / "placements.json"
    ranks = {
        "kitchen|fridge": [[1, 1], [-1, -1]],
        "kitchen|table": [[2, 2], [1, 1]],
        "bedroom|bed": [[-1, -1], [2, 1]],
        "bedroom|shelf": [[-1, -1], [1, 2]],
    }
    data = {"room_receptacles": list(ranks), "objects": ["orange", "book"], "ranks": list(ranks.values())}
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def closed_host() -> str:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return f"http://127.0.0.1:{sock.getsockname()[1]}"


class Babbling:
    """A model whose replies never hold an answer: every query ends in the fallback."""

    name, model = "babbling", "babbling-1"

    def complete(self, request: Request) -> Reply:
        return Reply("I would look in the kitchen.", self.model)


@pytest.mark.skipif(not HOUSEKEEP.is_file(), reason="the Housekeep annotations are not beside the repo")
def test_eval_reasoner_reports_the_figures(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "eval-reasoner", "--annotations", str(HOUSEKEEP), "--limit", "40")
    assert code == 0
    results = json.loads(out)
    assert results["pairs"] == 40
    assert 0.0 <= results["top1"] <= results["mrr"] <= 1.0 and -1.0 <= results["kendall_tau"] <= 1.0
    code, out, _ = run_cli(capsys, "eval-reasoner", "--annotations", str(HOUSEKEEP), "--limit", "5", "--md")
    assert code == 0 and "| prior | 5 |" in out


def test_eval_reasoner_rejects_a_bad_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    bad = tmp_path / "a.json"
    bad.write_text('{"objects": []}')
    code, _, err = run_cli(capsys, "eval-reasoner", "--annotations", str(bad))
    assert code == 2 and "room_receptacles" in err


def test_eval_reasoner_stops_at_an_unreachable_model(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    host = closed_host()
    connections: list[Any] = []
    getaddrinfo = socket.getaddrinfo

    def connecting(*args: Any, **kwargs: Any) -> Any:
        connections.append(args)
        return getaddrinfo(*args, **kwargs)

    monkeypatch.setattr(socket, "getaddrinfo", connecting)

    code, out, err = run_cli(
        capsys, "eval-reasoner", "--annotations", str(placements(tmp_path)),
        "--llm", "ollama:qwen2.5:7b", "--llm-host", host, "--no-cache",
    )  # fmt: skip

    assert code == 2 and out == ""
    (line,) = err.splitlines()
    assert line.startswith(f"godhs-bt: error: no Ollama server at {host}: `ollama serve` is not running")
    assert len(connections) == 1  # the first pair's; the other two were not asked


def test_eval_reasoner_counts_fallbacks_and_exits_1_when_all_are(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    annotations = str(placements(tmp_path))
    code, out, err = run_cli(capsys, "eval-reasoner", "--annotations", annotations)
    assert code == 0 and err == ""
    assert json.loads(out)["fallbacks"] == 0 and json.loads(out)["pairs"] == 3

    monkeypatch.setattr(backends, "make_backend", lambda *args, **kwargs: Babbling())
    babbling = ("--annotations", annotations, "--llm", "ollama:babbling-1", "--no-cache")
    code, out, err = run_cli(capsys, "eval-reasoner", *babbling)
    assert code == 1
    assert json.loads(out)["fallbacks"] == 3
    assert "every answer was a fallback: ollama:babbling-1 gave no valid reply in 3 pairs" in err
    code, out, _ = run_cli(capsys, "eval-reasoner", *babbling, "--md")
    assert code == 1
    assert "| backend | pairs | fallbacks |" in out and "| ollama:babbling-1 | 3 | 3 |" in out


def test_eval_reasoner_scores_scenes_with_baselines(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(
        capsys,
        "eval-reasoner",
        "--scene",
        "studio",
        "--scene",
        "flat",
        "--baseline",
        "given",
        "--baseline",
        "random",
    )
    assert code == 0 and err == ""
    results = json.loads(out)
    assert list(results) == ["prior", "baseline:given", "baseline:random"]
    for result in results.values():
        assert list(result["scenes"]) == ["studio", "flat"]
        for figures in [*result["scenes"].values(), result["mean"]]:
            assert set(figures["levels"]) == {"room", "carrier", "feature"}
            for level in figures["levels"].values():
                assert set(level) == {"top1", "mrr"} and 0 <= level["top1"] <= level["mrr"] <= 1
            assert set(figures["search"]) == {"R_r", "R_c", "R_i", "OSR"}
            assert all(0 < rate <= 100 for rate in figures["search"].values())
    code, out, _ = run_cli(capsys, "eval-reasoner", "--scene", "studio", "--md")
    assert code == 0 and out.startswith("| backend | scene |") and "| prior | mean |" in out


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        ((), "either --annotations FILE (human placements) or --scene FILE|NAME"),
        (("--scene", "flat", "--annotations", "x.json"), "not both"),
        (("--scene", "flat", "--scene", "flat"), "the scene 'flat' is given twice"),
        (("--scene", "nowhere"), "no scene file 'nowhere'"),
        (("--scene", "flat", "--limit", "3"), "--limit goes with --annotations"),
    ],
)
def test_eval_reasoner_scene_errors(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], words: str
) -> None:
    code, _, err = run_cli(capsys, "eval-reasoner", *argv)
    assert code == 2 and words in err


@pytest.mark.skipif(not HOUSEKEEP.is_file(), reason="the Housekeep annotations are not beside the repo")
def test_eval_reasoner_folds_score_on_held_out_annotators(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "eval-reasoner", "--annotations", str(HOUSEKEEP), "--folds", "2", "--limit", "30"
    )
    assert code == 0
    results = json.loads(out)
    assert [f["annotators"] for f in results["folds"]] == [[1, 2], [3, 4, 5]]
    for fold in results["folds"]:
        assert fold["pairs"] == 30 and fold["fallbacks"] == 0
    assert results["mean"]["top1"] == sum(f["top1"] for f in results["folds"]) / 2
    code, out, _ = run_cli(
        capsys, "eval-reasoner", "--annotations", str(HOUSEKEEP), "--folds", "5", "--limit", "5", "--md"
    )
    assert code == 0 and "| prior, annotators 5 | 5 |" in out and "| prior, mean |" in out


def test_eval_reasoner_folds_need_the_prior_and_enough_annotators(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    annotations = str(placements(tmp_path))
    code, out, _ = run_cli(capsys, "eval-reasoner", "--annotations", annotations, "--folds", "2")
    assert code == 0 and [f["annotators"] for f in json.loads(out)["folds"]] == [[1], [2]]
    code, _, err = run_cli(capsys, "eval-reasoner", "--annotations", annotations, "--folds", "3")
    assert code == 2 and "between 2 and the number of annotators (2)" in err
    code, _, err = run_cli(
        capsys, "eval-reasoner", "--annotations", annotations, "--folds", "2", "--llm", "ollama:qwen2.5:7b"
    )
    assert code == 2 and "needs --llm prior" in err


def test_withheld_names_scores_known_withheld_and_synonym_names_per_level(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    argv = [
        "eval-reasoner",
        "--withheld-names",
        "--annotations",
        str(placements(tmp_path)),
        "--scene",
        "studio",
    ]
    code, out, _ = run_cli(capsys, *argv)
    assert code == 0
    results = json.loads(out)
    placed = results["human placements"]["levels"]
    # Three (room, object) pairs for the carriers; one case per object for the rooms.
    assert placed["carrier"]["known"]["cases"] == placed["carrier"]["withheld"]["cases"] == 3
    assert placed["room"]["known"]["cases"] == 2
    assert placed["carrier"]["known"]["mrr"] >= placed["carrier"]["withheld"]["mrr"] - 1e-9
    assert isinstance(results["human placements"]["synonyms"], dict)
    (scenes,) = [key for key in results if key.startswith("scenes ")]
    assert set(results[scenes]["levels"]) == {"room", "carrier"}
    code, out, _ = run_cli(capsys, *argv, "--md")
    assert code == 0 and "| human placements | carrier | 3 |" in out and "mrr gap" in out


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        ([], "--withheld-names scores against --annotations FILE"),
        (["--scene", "studio", "--llm", "ollama:qwen2.5:7b"], "it needs --llm prior"),
        (["--scene", "studio", "--folds", "2"], "--folds does not go with --withheld-names"),
    ],
)
def test_withheld_names_says_what_it_needs(
    capsys: pytest.CaptureFixture[str], extra: list[str], words: str
) -> None:
    code, _, err = run_cli(capsys, "eval-reasoner", "--withheld-names", *extra)
    assert code == 2 and words in err
