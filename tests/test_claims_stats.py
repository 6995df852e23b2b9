"""The claims' paired statistics (issue 26): verdicts on constructed cases, the statistics against
scipy.stats on hand-made data, seed stability and ``uavplan reproduce --seeds``."""
from __future__ import annotations

import itertools
import json
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from uavplan import cli
from uavplan.experiments import reproduce_seeds
from uavplan.experiments.claims import claims_markdown, compare, stability, stability_markdown
from uavplan.experiments.paired import _signed_rank_cdf, paired

scipy_stats = pytest.importorskip("scipy.stats")
ROOT = Path(__file__).resolve().parents[1]


def _cases(ours, theirs):
    return {f"map {i}": (float(a), float(b)) for i, (a, b) in enumerate(zip(ours, theirs))}


# Hand-made lengths: 20 maps whose baseline lengths vary, ours 12% shorter with a spread.
BASE = np.array([50.0 + 3.0 * i for i in range(20)])
SPREAD = np.array([(-1) ** i * 0.2 * (i % 5) for i in range(20)])  # in percent points, symmetric


# --- Verdicts ------------------------------------------------------------------------------------


def test_a_clear_effect_holds_and_the_summary_keeps_the_counts():
    ours = BASE * (1 - (12.0 + SPREAD) / 100)
    claim = compare("x.shorter", "2", "A is shorter", "Table 2", _cases(ours, BASE))
    assert claim.verdict == "holds"
    f = claim.figures
    assert f["n"] == 20 and f["true_on"] == 20 and f["test"] == "wilcoxon" and f["decided_on"] == "percent"
    relative = 100 * (ours - BASE) / BASE
    assert f["effect_pct"] == pytest.approx(_hodges_lehmann(relative))
    assert f["median_pct"] == pytest.approx(np.median(relative))
    assert f["ci_pct"][0] < f["effect_pct"] < f["ci_pct"][1] < 0
    assert f["effect"] == pytest.approx(_hodges_lehmann(ours - BASE))
    assert f["median"] == pytest.approx(np.median(ours - BASE))
    assert claim.summary.startswith("better on 20 of 20 maps, shift -12")
    assert "p < 1e-6" in claim.summary or "p = " in claim.summary


def _hodges_lehmann(d):
    """The median of the Walsh averages, enumerated pair by pair."""
    return float(np.median([(x + y) / 2 for x, y in itertools.combinations_with_replacement(d, 2)]))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-100, 100, allow_nan=False), min_size=1, max_size=40), st.integers(0, 2))
def test_the_effect_is_the_estimate_of_its_own_interval(d, ties):
    d = [0.0] * ties + d
    s = paired(d, [0.0] * len(d))
    assert s.ci[0] <= s.effect <= s.ci[1]
    expected = _hodges_lehmann(d) if s.test == "wilcoxon" else float(np.median(d))
    assert s.effect == pytest.approx(expected, abs=1e-12)


def test_every_recorded_comparative_claim_shows_an_effect_inside_its_interval():
    record = json.loads((ROOT / "docs" / "results" / "claims.json").read_text())
    compared = [c for c in record["claims"] if "test" in c["figures"] and c["figures"]["n"]]
    assert compared
    for c in compared:
        f = c["figures"]
        percent = f["decided_on"] == "percent"
        effect, (low, high) = (f["effect_pct"], f["ci_pct"]) if percent else (f["effect"], f["ci"])
        low = -math.inf if low is None else low
        high = math.inf if high is None else high
        assert low <= effect <= high, c["id"]


def test_a_clear_opposite_does_not_hold():
    ours = BASE * (1 + (5.0 + SPREAD) / 100)
    claim = compare("x.shorter", "2", "A is shorter", "Table 2", _cases(ours, BASE))
    assert claim.verdict == "does not hold" and claim.figures["true_on"] == 0
    # The same numbers, the claim the other way round ("A is longer"), hold.
    assert compare("x.longer", "2", "A is longer", "Table 2", _cases(ours, BASE), better="higher").verdict == "holds"


def test_noise_is_inconclusive():
    # Differences symmetric about zero: as many maps better as worse, by the same amounts.
    noise = np.array([(-1) ** i * (1 + i // 2) for i in range(20)], dtype=float)
    claim = compare("x.shorter", "2", "A is shorter", "Table 2", _cases(BASE + noise, BASE))
    assert claim.verdict == "inconclusive" and claim.figures["p_value"] > 0.5
    low, high = claim.figures["ci_pct"]
    assert low < 0 < high
    # Seeded Gaussian noise around no effect: still undecided.
    rng = np.random.default_rng(26)
    ours = BASE * (1 + rng.normal(0.0, 2.0, BASE.size) / 100)
    assert paired(ours, BASE).p_value > 0.05
    assert compare("x.noise", "2", "A is shorter", "Table 2", _cases(ours, BASE)).verdict == "inconclusive"


def test_the_papers_stated_size_missed_does_not_hold():
    ours = BASE * (1 - (2.0 + SPREAD) / 100)  # clearly shorter, by about 2%
    shorter = _cases(ours, BASE)
    assert compare("x", "10", "A is shorter", "Table 10", shorter).verdict == "holds"
    missed = compare("x", "10", "A is shorter by 10%", "Table 10", shorter, size=10.0)
    assert missed.verdict == "does not hold" and "short of the paper's 10%" in missed.summary
    assert compare("x", "10", "A is shorter by 1.5%", "Table 10", shorter, size=1.5).verdict == "holds"
    # The interval straddles the stated size: undecided.
    low, high = missed.figures["ci_pct"]
    assert compare("x", "10", "A", "T", shorter, size=-(low + high) / 2).verdict == "inconclusive"
    # "Up to 8.67%": the best case must reach it.
    best = compare("x", "6", "A is shorter by up to 8.67%", "Tables 6-7", shorter, best=8.67)
    assert best.verdict == "does not hold" and "up to 8.67%" in best.summary
    assert compare("x", "6", "A is shorter by up to 2.5%", "Tables 6-7", shorter, best=2.5).verdict == "holds"


def test_a_relative_change_of_our_own_value_and_a_higher_is_better_metric():
    # The paper's rate gain: (A* - base) / A*.
    rate = np.linspace(0.5, 0.9, 12)
    base = rate * (1 - 0.30)
    gain = compare("x", "11", "A raises the rate by 26%", "Table 11", _cases(rate, base), better="higher", percent_of="ours", size=26.0)
    assert gain.verdict == "holds" and gain.figures["effect_pct"] == pytest.approx(30.0)


def test_too_few_cases_and_missing_values_are_inconclusive():
    claim = compare("x", "8", "A is shorter", "Table 8", {"map 1": (1.0, 2.0), "map 2": (1.0, 2.0), "map 3": (1.0, 3.0)})
    assert claim.verdict == "inconclusive" and claim.figures["n"] == 3 and claim.figures["true_on"] == 3
    assert claim.figures["ci_pct"] == [-math.inf, math.inf] and "too few cases for a 95% interval" in claim.summary
    gaps = compare("x", "8", "A", "T", {**_cases(BASE * 0.9, BASE), "lost": (math.nan, 1.0)})
    assert gaps.figures["cases"] == 21 and gaps.figures["n"] == 20 and "(1 without a value)" in gaps.summary
    with pytest.raises(ValueError, match="cases"):
        compare("x", "8", "A", "T", {})
    with pytest.raises(ValueError, match="better"):
        compare("x", "8", "A", "T", {"a": (1.0, 2.0)}, better="less")


def test_ties_dominating_take_the_sign_test():
    ours = BASE.copy()
    ours[:3] -= 1.0  # three maps better, seventeen tied
    claim = compare("x", "2", "A expands fewer nodes", "Table 2", _cases(ours, BASE))
    f = claim.figures
    assert f["test"] == "sign" and "(sign test)" in claim.summary and ", tied on 17" in claim.summary
    assert f["p_value"] == pytest.approx(scipy_stats.binomtest(3, 3, 0.5).pvalue)
    # The median case is a tie, surely: the claim does not hold for it, however the untied cases lean.
    assert f["effect_pct"] == 0.0 and f["ci_pct"] == [0.0, 0.0] and claim.verdict == "does not hold"
    # Six of twenty better: the median may be below zero, or a tie.
    ours[3:6] -= 1.0
    six = compare("x", "2", "A expands fewer nodes", "Table 2", _cases(ours, BASE))
    assert six.figures["ci_pct"][0] < 0 == six.figures["ci_pct"][1] and six.verdict == "inconclusive"


def test_the_unit_decides_where_a_reference_is_not_positive():
    ours, theirs = np.linspace(-1.0, 1.0, 10), np.linspace(-1.0, 1.0, 10) + 0.5
    claim = compare("x", "2", "A is lower", "T", _cases(ours, theirs))
    assert claim.figures["decided_on"] == "unit" and claim.figures["effect_pct"] is None and claim.verdict == "holds"
    assert claim.figures["effect"] == pytest.approx(-0.5)


# --- The statistics against scipy.stats -----------------------------------------------------------

# Hand-made differences with distinct Walsh averages.
HAND = [0.713, -0.352, 1.914, 2.457, 0.161, 1.068, 3.329, -1.208, 0.559, 1.613, 2.071, 0.947]


def test_p_values_are_scipys():
    a = np.array(HAND) + 10.0
    stats = paired(a, np.full(len(HAND), 10.0))
    assert stats.test == "wilcoxon" and stats.p_value == pytest.approx(scipy_stats.wilcoxon(np.array(HAND)).pvalue)
    assert stats.median == pytest.approx(np.median(HAND))
    assert (stats.lower, stats.higher, stats.ties) == (2, 10, 0)


@pytest.mark.parametrize("n", [6, 7, 9, 12])
def test_the_interval_is_the_set_of_shifts_the_exact_test_accepts(n):
    d = np.array(HAND[:n])
    low, high = paired(d, np.zeros(n)).ci
    walsh = np.sort([(d[i] + d[j]) / 2 for i in range(n) for j in range(i, n)])
    gap = np.min(np.diff(walsh)) / 4
    assert gap > 0

    def accepted(theta: float) -> bool:
        return scipy_stats.wilcoxon(d - theta, method="exact").pvalue > 0.05

    assert accepted(low + gap) and accepted(high - gap)
    assert not accepted(low - gap) and not accepted(high + gap)


def test_the_sign_interval_is_the_set_of_medians_the_sign_test_accepts():
    d = np.array([0.0] * 9 + [-0.4, -0.9, -1.3, 0.6, -2.1, -0.2, 1.1])  # ties dominate
    stats = paired(d, np.zeros(d.size))
    assert stats.test == "sign"
    low, high = stats.ci
    values = np.unique(d)
    gap = np.min(np.diff(values)) / 4

    def accepted(theta: float) -> bool:
        below, above = int(np.sum(d < theta)), int(np.sum(d > theta))
        return scipy_stats.binomtest(below, below + above, 0.5).pvalue > 0.05 if below + above else True

    assert accepted(low + gap) and accepted(high - gap)
    assert not accepted(low - gap) and not accepted(high + gap)


def test_the_exact_signed_rank_distribution_is_the_enumeration():
    n = 10
    counts = np.zeros(n * (n + 1) // 2 + 1)
    for signs in itertools.product((0, 1), repeat=n):
        counts[sum(rank for rank, positive in zip(range(1, n + 1), signs) if positive)] += 1
    assert np.allclose(_signed_rank_cdf(n), np.cumsum(counts) / 2**n)


def test_many_cases_use_the_normal_approximation_close_to_the_exact_interval():
    rng = np.random.default_rng(5)
    d = rng.normal(1.0, 1.0, 80)
    low, high = paired(d, np.zeros(80)).ci
    walsh = np.sort([(d[i] + d[j]) / 2 for i in range(80) for j in range(i, 80)])
    # The approximation's order statistic is within one of scipy's normal-approximation test.
    inside = [t for t in walsh[::7] if scipy_stats.wilcoxon(d - t, method="approx", correction=True).pvalue > 0.05]
    assert abs(low - min(inside)) <= 7 * np.max(np.diff(walsh)) and abs(high - max(inside)) <= 7 * np.max(np.diff(walsh))
    assert low < np.median(d) < high


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="a, b"):
        paired([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="confidence"):
        paired([1.0], [2.0], confidence=1.5)
    empty = paired([math.nan], [1.0])
    assert empty.n == 0 and empty.test == "none"


# --- Seed stability ------------------------------------------------------------------------------


def _record(*verdicts: str, quick: bool = False) -> dict:
    return {
        "quick": quick,
        "claims": [{"id": f"c{i}", "report": "2", "statement": f"C{i}", "verdict": v} for i, v in enumerate(verdicts)],
    }


def test_stability_counts_stable_changing_and_flipping_claims():
    record = stability(
        {
            0: _record("holds", "holds", "inconclusive", "holds", "inconclusive"),
            1: _record("holds", "inconclusive", "inconclusive", "does not hold", "holds partly"),
            2: _record("holds", "holds", "inconclusive", "holds", "inconclusive"),
        }
    )
    by_id = {c["id"]: c for c in record["claims"]}
    assert [by_id[f"c{i}"]["stable"] for i in range(5)] == [True, False, True, False, False]
    assert [by_id[f"c{i}"]["changes"] for i in range(5)] == [False, True, False, True, False]
    assert [by_id[f"c{i}"]["flips"] for i in range(5)] == [False, False, False, True, False]
    assert (record["count"], record["stable"], record["changes"], record["flips"]) == (5, 2, 2, 1)
    assert by_id["c3"]["verdicts"] == {"0": "holds", "1": "does not hold", "2": "holds"}
    markdown = stability_markdown(record)
    assert "| C3 (`c3`) | 2 | holds | does not hold | holds | **no: a decided verdict changes** |" in markdown
    # A claim a failed report left undecided on one seed.
    partial = stability({0: _record("holds"), 1: {"claims": []}})
    assert partial["claims"][0]["verdicts"] == {"0": "holds", "1": "not decided"} and partial["changes"] == 1
    with pytest.raises(ValueError, match="records"):
        stability({})


def test_the_claim_table_shows_cases_effect_and_seeds():
    claim = compare("x.shorter", "2", "A is shorter", "Table 2", _cases(BASE * 0.88, BASE), headline=True).to_json()
    record = {"seed": 0, "claims": [json.loads(json.dumps(claim, allow_nan=True))]}
    seeds = stability({0: record, 1: record})
    lines = claims_markdown(record, stability=seeds).splitlines()
    assert lines[0] == "| Paper's claim | Verdict on our maps | Better on | Effect [95% CI] | Seeds 0, 1 |"
    assert lines[2] == "| A is shorter (Table 2) | holds | 20 of 20 | -12% [-12, -12] | stable |"
    assert lines[-1].startswith("Seeds 0, 1 (`uavplan reproduce --seeds`): 1 of 1 claims stable")


# --- uavplan reproduce --seeds -------------------------------------------------------------------


def test_the_seeds_command_writes_every_seeds_verdicts(tmp_path, capsys):
    out = tmp_path / "seeds"
    assert cli.main(["reproduce", "--tables", "1,2", "--quick", "--quiet", "--seeds", "0,1", "--out", str(out)]) == 0
    assert "claims stable" in capsys.readouterr().out
    record = json.loads((out / "stability.json").read_text())
    assert record["seeds"] == [0, 1] and record["quick"] is True and record["command"] == "uavplan reproduce --quick --seeds 0,1"
    per_seed = {seed: json.loads((out / f"claims-seed{seed}.json").read_text()) for seed in (0, 1)}
    assert [r["seed"] for r in per_seed.values()] == [0, 1]
    for claim in record["claims"]:
        for seed in (0, 1):
            (decided,) = [c for c in per_seed[seed]["claims"] if c["id"] == claim["id"]]
            assert claim["verdicts"][str(seed)] == decided["verdict"]
        assert claim["stable"] == (len(set(claim["verdicts"].values())) == 1)
    assert {c["id"] for c in record["claims"]} >= {"m1.table1.rule", "m1.table2.shorter"}
    # Table 2's claims rest on the four maps and their seeded variants, other variants per seed.
    shorter = [c for c in per_seed[0]["claims"] if c["id"] == "m1.table2.shorter"][0]
    assert shorter["figures"]["n"] == 4 + shorter["figures"]["variants"] == 16
    assert (out / "stability.md").read_text().startswith("# Seed stability of the claims")
    assert not (out / "claims.json").exists()
    # The claim table of a claims.json with a stability.json beside it shows the seeds.
    (out / "claims.json").write_text((out / "claims-seed0.json").read_text())
    assert cli.main(["claims", str(out / "claims.json"), "--all"]) == 0
    assert "Seeds 0, 1 |" in capsys.readouterr().out.splitlines()[0]


def test_the_seeds_run_on_an_executor_equals_the_local_one():
    local, _ = reproduce_seeds(["2"], seeds=(3, 4), quick=True, progress=False)
    with ThreadPoolExecutor(2) as pool:
        threads, runs = reproduce_seeds(["2"], seeds=(3, 4), quick=True, progress=False, executor=pool)
    assert [r.settings.seed for r in runs] == [3, 4]
    # Verdicts of the deterministic metrics (not the times) are the same wherever the maps ran.
    deterministic = [c for c in local["claims"] if not c["id"].endswith("faster")]
    assert deterministic == [c for c in threads["claims"] if not c["id"].endswith("faster")]


def test_a_seeds_run_on_a_dask_cluster():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            record, runs = reproduce_seeds(["3"], seeds=(0, 1), quick=True, progress=False, executor=client.get_executor())
    assert record["seeds"] == [0, 1] and all(run.ok for run in runs)
    assert {c["id"] for c in record["claims"]} == {f"m1.table3.{k}" for k in ("fewer_expanded", "shorter", "less_turning", "faster")}


def test_bad_seeds_are_named(capsys):
    assert cli.main(["reproduce", "--tables", "1", "--seeds", "0,x"]) == 2
    assert "--seeds: expected comma-separated integers such as 0,1,2, got '0,x'" in capsys.readouterr().err
    assert cli.main(["reproduce", "--tables", "1", "--seed", "2", "--seeds", "0,1"]) == 2
    assert "--seed and --seeds: choose one" in capsys.readouterr().err
    with pytest.raises(ValueError, match="seeds: expected at least one seed and no repeats"):
        reproduce_seeds(["1"], seeds=(0, 0))
