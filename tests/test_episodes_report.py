"""godhs-bt report: groups by any axes, the paired comparison, the inputs it reads, its outputs."""

from __future__ import annotations

import csv
import io
import json
import logging
from pathlib import Path
from typing import Any

import pytest
from scipy import stats

from godhs_bt import cli
from godhs_bt.bench.search import aggregate
from godhs_bt.episodes.report import AXES, groups, load_records, matched_pairs, paired, split_llm
from godhs_bt.episodes.store import EpisodeStore
from godhs_bt.errors import GodhsError


def _record(
    tree: str,
    osr: float,
    target: str = "orange",
    llm: str = "prior",
    seed: int = 0,
    outcome: str = "found",
    **key: Any,
) -> dict[str, Any]:
    full_key = {"tree": tree, "llm": llm, "fidelity": "kinematic", "seed": seed, "explore_each": False,
                "repeat": 0, "scene": "flat", "target": target, "carrier": None, "feature": None,
                "misplaced": False, **key}  # fmt: skip
    return {
        "id": json.dumps(full_key, sort_keys=True),
        "key": full_key,
        "outcome": outcome,
        "found": outcome == "found",
        "R_r": osr,
        "R_c": osr,
        "R_i": osr,
        "OSR": osr,
        "wall_time_s": 3.0,
        "sim_time_s": 120.0,
        "episode_wall_s": 30.0,
    }


TARGETS = ("orange", "cup", "keys", "book", "phone", "mug")
# Six searches: godhs searches less than coverage in five of them, as much in the last.
GODHS_OSR = (10.0, 20.0, 15.0, 30.0, 25.0, 40.0)
COVERAGE_OSR = (50.0, 60.0, 45.0, 55.0, 35.0, 40.0)


def _sweep() -> list[dict[str, Any]]:
    return [_record("godhs", osr, target) for osr, target in zip(GODHS_OSR, TARGETS, strict=True)] + [
        _record("coverage", osr, target) for osr, target in zip(COVERAGE_OSR, TARGETS, strict=True)
    ]


def _by_values(rows: list[Any]) -> dict[tuple[Any, ...], dict[str, Any]]:
    return {row.values: row.figures for row in rows}


def test_grouping_by_tree_gives_bench_search_s_figures_per_tree() -> None:
    records = _sweep()
    rows = groups(records, ["tree"])
    assert [row.values for row in rows] == [("coverage",), ("godhs",)]  # sorted
    godhs = _by_values(rows)[("godhs",)]
    expected = aggregate([r for r in records if r["key"]["tree"] == "godhs"])
    assert godhs["OSR"] == expected["OSR"] == pytest.approx(sum(GODHS_OSR) / 6, abs=0.01)
    assert godhs["OSR_ci95"] == expected["OSR_ci95"] and godhs["success_ci95"] == expected["success_ci95"]
    assert godhs["episodes"] == 6 and godhs["episode_wall_min_total"] == 3.0  # 6 x 30 s


def test_a_faulty_model_is_its_inner_backend_at_its_fault_rate() -> None:
    assert split_llm("faulty:0.2:prior") == ("prior", 0.2)
    assert split_llm("faulty:1.0:ollama:qwen2.5:7b") == ("ollama:qwen2.5:7b", 1.0)
    assert split_llm("prior") == ("prior", 0.0)
    records = [
        _record("godhs", 20.0),
        _record("godhs", 30.0, llm="faulty:0.2:prior"),
        _record("godhs", 40.0, llm="faulty:0.2:prior", target="cup"),
    ]
    figures = _by_values(groups(records, ["llm", "fault_rate"]))
    assert set(figures) == {("prior", 0.0), ("prior", 0.2)}
    assert figures[("prior", 0.2)]["episodes"] == 2 and figures[("prior", 0.2)]["OSR"] == 35.0
    # By llm alone the two rates are one model.
    assert _by_values(groups(records, ["llm"]))[("prior",)]["episodes"] == 3


def test_the_report_gives_success_over_the_feasible_searches_and_counts_the_infeasible(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    records = _sweep()[:6]
    for record in records:
        record["feasible"] = True
    records[0].update(found=False, cause="budget", cause_message="the tick budget ran out")
    reason = "top of shelf_2 at 1.80 m: no camera pose sees it"
    records[1].update(found=False, feasible=False, cause="infeasible", cause_message=reason)
    results = _write(tmp_path / "search.json", json.dumps({"episodes": records}))
    assert cli.main(["report", str(results)]) == 0
    lines = capsys.readouterr().out.splitlines()
    header = lines[0].split(" | ")
    godhs = next(line for line in lines if line.startswith("| godhs |")).split(" | ")
    # 4 of 6 found; of the 5 feasible, 4; one infeasible, which the cause table names.
    assert godhs[header.index("success (%)")].startswith("66.7 [")
    assert godhs[header.index("success, feasible (%)")].startswith("80.0 [")
    assert godhs[header.index("infeasible")] == "1"
    assert "| tree | failed | infeasible | budget |" in lines and "| godhs | 2 | 1 | 1 |" in lines
    assert cli.main(["report", str(results), "--csv"]) == 0
    (row,) = csv.DictReader(io.StringIO(capsys.readouterr().out))
    assert float(row["success_feasible"]) == 80.0 and row["infeasible"] == "1"
    assert float(row["success_feasible_low"]) < 80.0 < float(row["success_feasible_high"])


def test_episodes_whose_worker_died_count_nowhere() -> None:
    records = [*_sweep(), _record("godhs", 0.0, target="blanket", outcome="worker_died")]
    records.append(_record("nearest", 0.0, outcome="worker_died"))
    rows = groups(records, ["tree"])
    assert [row.values for row in rows] == [("coverage",), ("godhs",)]  # no row of dead workers only
    godhs = _by_values(rows)[("godhs",)]
    assert godhs["episodes"] == 6 and godhs["unfinished"] == 0 and godhs["episode_wall_min_total"] == 3.0
    assert paired(records, "godhs", "coverage")[0].pairs == 6


def test_the_paired_difference_and_the_sign_test_on_hand_counted_pairs() -> None:
    overall = paired(_sweep(), "godhs", "coverage")[0]
    differences = [g - c for g, c in zip(GODHS_OSR, COVERAGE_OSR, strict=True)]  # -40 -40 -30 -25 -10 0
    assert overall.values is None and overall.pairs == 6
    assert overall.mean == pytest.approx(-145 / 6)
    assert overall.low < overall.mean < overall.high < 0.0
    half = stats.t.ppf(0.975, 5) * stats.tstd(differences) / 6**0.5
    assert overall.high - overall.mean == pytest.approx(half)
    assert (overall.a_lower, overall.a_higher, overall.ties) == (5, 0, 1)
    # The tie carries no sign: 5 of 5 pairs lower, two-sided, is 2 / 2**5.
    assert overall.p_value == pytest.approx(0.0625) == pytest.approx(stats.binomtest(5, 5).pvalue)
    # Swapped, the signs swap and the p-value stays.
    swapped = paired(_sweep(), "coverage", "godhs")[0]
    assert (swapped.a_lower, swapped.a_higher, swapped.mean) == (0, 5, pytest.approx(145 / 6))
    assert swapped.p_value == pytest.approx(0.0625)


def test_pairs_match_on_the_whole_key_but_the_tree() -> None:
    records = [
        _record("godhs", 10.0),
        _record("coverage", 50.0),
        _record("coverage", 60.0, seed=1),  # another seed: not godhs's seed-0 search
        _record("coverage", 70.0, llm="faulty:0.2:prior"),  # another model
        _record("coverage", 80.0, repeat=1),  # another repeat
        _record("godhs", 90.0, target="cup"),  # no coverage episode of this search
    ]
    pairs = matched_pairs(records, "godhs", "coverage")
    assert [(a["OSR"], b["OSR"]) for a, b in pairs] == [(10.0, 50.0)]
    with pytest.raises(GodhsError, match="no episode of godhs has one of random") as info:
        matched_pairs([_record("godhs", 10.0), _record("random", 5.0, seed=1)], "godhs", "random")
    assert "valid choices: godhs, random" in str(info.value)


def test_a_pair_with_a_tree_without_episodes_names_the_trees_present() -> None:
    with pytest.raises(GodhsError, match="'nearest'") as info:
        paired(_sweep(), "godhs", "nearest")
    assert "valid choices: coverage, godhs" in str(info.value)


def test_the_pairs_per_group_of_the_other_axes() -> None:
    records = [*_sweep(), _record("godhs", 5.0, scene="studio"), _record("coverage", 50.0, scene="studio")]
    rows = paired(records, "godhs", "coverage", ["tree", "scene"])
    assert [(row.values, row.pairs) for row in rows] == [(None, 7), (("flat",), 6), (("studio",), 1)]
    assert rows[2].mean == -45.0 and rows[1].p_value == pytest.approx(0.0625)


def test_an_unknown_axis_names_the_valid_ones() -> None:
    with pytest.raises(GodhsError, match="unknown axis 'model'") as info:
        groups(_sweep(), ["tree", "model"])
    assert "valid choices: " + ", ".join(sorted(AXES)) in str(info.value)


def test_the_cli_s_help_lists_every_axis(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        cli.main(["report", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert all(axis in text for axis in AXES)


def _store(folder: Path, records: list[dict[str, Any]]) -> Path:
    store = EpisodeStore(folder)
    for record in records:
        store.add(record)
    return folder


def test_reads_a_store_folder_its_jsonl_and_a_results_json(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    records = _sweep()
    folder = _store(tmp_path / "search_episodes", records[:8])
    with (folder / "episodes.jsonl").open("a", encoding="utf-8") as out:
        out.write('{"id": "cut short by a kill\n')
    results = tmp_path / "search.json"
    results.write_text(json.dumps({"aggregate": {}, "episodes": records[6:]}), encoding="utf-8")
    with caplog.at_level(logging.WARNING):
        from_folder = load_records([folder])
    assert len(from_folder) == 8 and "episodes.jsonl:9" in caplog.text
    assert len(load_records([folder / "episodes.jsonl"])) == 8
    assert len(load_records([results])) == 6
    # Records 6 and 7 are in both: the same ID counts once, the last one read.
    changed = {**records[7], "OSR": 99.0}
    results.write_text(json.dumps({"episodes": [changed]}), encoding="utf-8")
    merged = load_records([folder, results])
    assert len(merged) == 8 and [r["OSR"] for r in merged if r["id"] == changed["id"]] == [99.0]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p / "missing", "no such file or folder"),
        (lambda p: p, "a folder without episodes.jsonl"),
        (lambda p: _write(p / "x.json", '{"aggregate": {}}'), "a JSON without an 'episodes' list"),
        (lambda p: _write(p / "x.txt", "not json"), "not readable as JSON"),
    ],
)
def test_a_bad_path_is_named_with_what_is_accepted(tmp_path: Path, make: Any, message: str) -> None:
    path = make(tmp_path)
    with pytest.raises(GodhsError, match=message) as info:
        load_records([path])
    assert str(path) in str(info.value) and "an episodes.jsonl file" in str(info.value)


def test_a_bench_out_folder_points_at_its_store(tmp_path: Path) -> None:
    _store(tmp_path / "search_episodes", _sweep())
    with pytest.raises(GodhsError, match=r"stores inside it: .*search_episodes"):
        load_records([tmp_path])


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _results(tmp_path: Path) -> Path:
    return _write(tmp_path / "search.json", json.dumps({"episodes": _sweep()}))


def test_the_cli_prints_the_groups_and_the_pairs_as_markdown(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = cli.main(["report", str(_results(tmp_path)), "--pair", "godhs,coverage"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert lines[0].startswith("| tree | episodes | R_r (%) |")
    godhs = next(line for line in lines if line.startswith("| godhs |"))
    mean, low, high = (sum(GODHS_OSR) / 6, *aggregate(_sweep()[:6])["OSR_ci95"])
    assert f"| {mean:.2f} [{low:.1f}, {high:.1f}] |" in godhs and "| 100.0 [61.0, 100.0] |" in godhs
    header = lines.index(
        "| pairs | OSR godhs - coverage (points) | godhs < coverage | godhs > coverage | ties | sign test p |"
    )
    assert lines[header + 2].startswith("| 6 | -24.17 [") and lines[header + 2].endswith(
        "| 5 | 0 | 1 | 0.0625 |"
    )
    # Per group of --by's other axes, after the row of all pairs.
    assert (
        cli.main(["report", str(_results(tmp_path)), "--by", "tree,scene", "--pair", "godhs,coverage"]) == 0
    )
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("| scene | pairs |") for line in lines)
    assert [line.split(" | ")[0] for line in lines if line.endswith("| 0.0625 |")] == ["| all", "| flat"]


def test_the_cli_with_a_bad_axis_or_path_says_so_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli.main(["report", str(_results(tmp_path)), "--by", "tree,colour"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown axis 'colour'" in err and "fault_rate" in err
    assert cli.main(["report", str(tmp_path / "nothing.json")]) == 2
    assert "nothing.json: no such file or folder" in capsys.readouterr().err


def test_the_cli_s_csv_parses_with_the_csv_module(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    results = _results(tmp_path)
    assert cli.main(["report", str(results), "--by", "tree,llm", "--csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [(row["tree"], row["llm"], row["episodes"]) for row in rows] == [
        ("coverage", "prior", "6"),
        ("godhs", "prior", "6"),
    ]
    assert float(rows[1]["OSR"]) == pytest.approx(sum(GODHS_OSR) / 6, abs=0.01)
    assert float(rows[1]["OSR_low"]) < float(rows[1]["OSR"]) < float(rows[1]["OSR_high"])
    # With --pair the pairs follow after one empty line, in the same file.
    out_file = tmp_path / "report" / "sweep.csv"
    assert (
        cli.main(["report", str(results), "--csv", "--pair", "godhs,coverage", "--out", str(out_file)]) == 0
    )
    assert capsys.readouterr().out == f"wrote {out_file}\n"
    groups_block, pairs_block = out_file.read_text(encoding="utf-8").split("\n\n")
    assert len(list(csv.DictReader(io.StringIO(groups_block)))) == 2
    (pair_row,) = csv.DictReader(io.StringIO(pairs_block))
    assert pair_row["pairs"] == "6" and float(pair_row["sign_test_p"]) == pytest.approx(0.0625)


def test_the_cli_s_png_is_a_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    picture = tmp_path / "osr.png"
    assert cli.main(["report", str(_results(tmp_path)), "--png", "--out", str(picture)]) == 0
    assert picture.read_bytes()[:4] == b"\x89PNG"
    assert capsys.readouterr().out == f"wrote {picture}\n"
