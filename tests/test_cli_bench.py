"""godhs-bt bench: the benchmarks listed in --help, an unknown one a usage error."""

from __future__ import annotations

import pytest

from godhs_bt import cli


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_unknown_benchmark_is_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "bench", "nope")
    assert code == 2 and "ticks" in err


def test_bench_help_lists_every_benchmark(capsys: pytest.CaptureFixture[str]) -> None:
    from godhs_bt.bench import BENCHMARKS, SUMMARIES

    with pytest.raises(SystemExit):
        cli.main(["bench", "--help"])
    out = capsys.readouterr().out
    assert set(SUMMARIES) == set(BENCHMARKS)
    for name, line in SUMMARIES.items():
        assert f"  {name}" in out and line in out
