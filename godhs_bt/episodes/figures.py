"""The figures of a set of search episodes: their rates with 95% confidence intervals, success with
its interval, times, path lengths and the language model's calls.

Success is given twice: over all the episodes, and over those whose target some camera pose sees
(``success_feasible``: the records' ``feasible``, :mod:`godhs_bt.episodes.feasibility`), the
infeasible ones counted apart. A record that does not say (``feasible`` None or missing: an answer
that could not be found, a record from before it was asked) counts as feasible, so that the
feasible success is never flattered by what is not known.

``bench search`` makes Table I with them and ``godhs-bt report`` each row of a sweep's report, so
the two agree to the digit. A rate's interval is Student's t on the episodes' rates, clipped to
[0, 100]; success, a proportion near 1, takes Wilson's score interval, which stays within [0, 1]
and is good for few episodes too. Episodes whose worker died are not finished and count nowhere.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping, Sequence
from typing import Any

RATES = ("R_r", "R_c", "R_i", "OSR")


def mean_interval(values: Sequence[float], confidence: float = 0.95) -> tuple[float, float, float]:
    """The mean of ``values`` and its confidence interval (Student's t), as (mean, low, high)."""
    from scipy import stats

    n = len(values)
    if n == 0:
        return (math.nan, math.nan, math.nan)
    mean = statistics.fmean(values)
    if n == 1:
        return (mean, math.nan, math.nan)
    half = float(stats.t.ppf((1 + confidence) / 2, n - 1)) * statistics.stdev(values) / math.sqrt(n)
    return (mean, mean - half, mean + half)


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval of a proportion (fractions), good also near 0 and 1 and for small n."""
    from scipy import stats

    if n == 0:
        return (math.nan, math.nan)
    z = float(stats.norm.ppf((1 + confidence) / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (centre - half, centre + half)


def aggregate(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The figures of one tree's episodes (see the module docstring).

    An episode that crashed or whose exploration failed counts as a failed search; its rates are
    those of what it searched before (none when it never started searching). Episodes whose worker
    died are not finished and count nowhere (``unfinished``).
    """
    finished = [r for r in records if r.get("outcome") != "worker_died"]
    figures: dict[str, Any] = {"episodes": len(finished), "unfinished": len(records) - len(finished)}
    for rate in RATES:
        mean, low, high = mean_interval([float(r.get(rate, 0.0)) for r in finished])
        figures[rate] = rounded(mean)
        # A rate lies in [0, 100]: so does its interval (the t interval of few episodes need not).
        figures[f"{rate}_ci95"] = [
            rounded(max(0.0, low) if math.isfinite(low) else low),
            rounded(min(100.0, high) if math.isfinite(high) else high),
        ]
    found = sum(bool(r.get("found")) for r in finished)
    low, high = wilson_interval(found, len(finished))
    figures["success"] = rounded(100.0 * found / len(finished)) if finished else math.nan
    figures["success_ci95"] = [rounded(100 * low), rounded(100 * high)]
    feasible = [r for r in finished if r.get("feasible") is not False]
    found_feasible = sum(bool(r.get("found")) for r in feasible)
    low, high = wilson_interval(found_feasible, len(feasible))
    figures["success_feasible"] = rounded(100.0 * found_feasible / len(feasible)) if feasible else math.nan
    figures["success_feasible_ci95"] = [rounded(100 * low), rounded(100 * high)]
    figures["episodes_feasible"] = len(feasible)
    figures["infeasible"] = len(finished) - len(feasible)
    figures["feasibility_unknown"] = sum(r.get("feasible") is None for r in finished)
    # Seen although judged unseeable: the sampling missed the pose the robot took.
    figures["found_infeasible"] = sum(bool(r.get("found")) and r.get("feasible") is False for r in finished)
    for outcome in ("crashed", "explore_failed"):
        figures[outcome] = sum(r.get("outcome") == outcome for r in finished)
    walls = [float(r["wall_time_s"]) for r in finished if "wall_time_s" in r]
    sims = [float(r["sim_time_s"]) for r in finished if "sim_time_s" in r]
    figures["search_wall_s_median"] = rounded(statistics.median(walls)) if walls else math.nan
    figures["search_wall_s_total"] = rounded(sum(walls))
    figures["search_sim_s_median"] = rounded(statistics.median(sims)) if sims else math.nan
    for path in ("search_base_path_m", "search_ee_path_m"):
        lengths = [float(r[path]) for r in finished if r.get(path) is not None]
        figures[f"{path}_median"] = rounded(statistics.median(lengths)) if lengths else math.nan
    figures["llm_calls"] = sum(int(r.get("llm_calls", 0)) for r in finished)
    figures["llm_fallbacks"] = sum(int(r.get("llm_fallbacks", 0)) for r in finished)
    figures["llm_corrections"] = sum(int(r.get("llm_corrections", 0)) for r in finished)
    figures["behaviour_errors"] = sum(int(r.get("errors", 0)) for r in finished)
    for misplaced, name in ((False, "kept"), (True, "misplaced")):
        part = [r for r in finished if bool(r.get("key", {}).get("misplaced")) == misplaced]
        figures[f"OSR_{name}"] = (
            rounded(statistics.fmean(float(r.get("OSR", 0.0)) for r in part)) if part else None
        )
        figures[f"success_{name}"] = (
            rounded(100.0 * sum(bool(r.get("found")) for r in part) / len(part)) if part else None
        )
        figures[f"episodes_{name}"] = len(part)
    return figures


def rounded(value: float) -> float:
    return round(value, 2) if math.isfinite(value) else math.nan


__all__ = ["RATES", "aggregate", "mean_interval", "rounded", "wilson_interval"]
