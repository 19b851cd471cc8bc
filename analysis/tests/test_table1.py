"""Table 1 on synthetic results where memory and MRPS are linear in θ, so the answers are known."""
from __future__ import annotations

import re

import math

import pandas as pd
import pytest

import synthetic
from hairbench_analysis import table1
from hairbench_analysis.results import ResultsError
from synthetic import SPEC, Line


def row(table: pd.DataFrame, model: str, variant: str) -> pd.Series:
    return table[(table["model"] == model) & (table["variant"] == variant)].iloc[0]


def test_default_budget_and_target_interpolate_linearly(results):
    table, threads = table1.compute(results)
    assert threads == 2
    assert list(table.columns[:9]) == ["model", "variant", "budget_mb", "coh_mrps", "incoh_mrps",
                                       "target_mrps", "mem_mb", "theta_lo", "theta_hi"]
    # Budget: the largest memory all three reach = Quant(Bθ)'s largest (118 MB at θ = 0.02).
    budget = SPEC["quant-bt"].mem(0.02)
    # Target: the largest coherent MRPS all three reach = AABB(Bθ)'s largest (at θ = 0.02).
    target = SPEC["aabb-bt"].coh(0.02)
    for variant, lo, hi in (("aabb-bt", 0.06, 0.08), ("woop-bt", 0.06, 0.08), ("quant-bt", 0.02, 0.02)):
        r, s = row(table, "curly-t", variant), SPEC[variant]
        theta = s.mem.inverse(budget)
        assert r["budget_mb"] == pytest.approx(budget, abs=1e-9)
        assert r["coh_mrps"] == pytest.approx(s.coh(theta), abs=1e-9)
        assert r["incoh_mrps"] == pytest.approx(s.incoh(theta), abs=1e-9)
        assert (r["theta_lo"], r["theta_hi"]) == (lo, hi)
        assert r["target_mrps"] == pytest.approx(target, abs=1e-9)
        assert r["mem_mb"] == pytest.approx(s.mem(s.coh.inverse(target)), abs=1e-9)
    assert (row(table, "curly-t", "quant-bt")[["perf_theta_lo", "perf_theta_hi"]] == [0.06, 0.08]).all()
    assert (row(table, "curly-t", "woop-bt")[["perf_theta_lo", "perf_theta_hi"]] == [0.04, 0.04]).all()


def test_given_budget_target_and_threads(results):
    table, threads = table1.compute(results, budget_mb=110, target_mrps=6.75, threads=1)
    assert threads == 1
    for variant in synthetic.BT_VARIANTS:
        r, s = row(table, "fur-t", variant), SPEC[variant]
        assert r["coh_mrps"] == pytest.approx(s.coh(s.mem.inverse(110)) / 2, abs=1e-9)
        # At one thread MRPS are half: the target is reached where the two-thread MRPS is 13.5.
        assert r["mem_mb"] == pytest.approx(s.mem(s.coh.inverse(13.5)), abs=1e-9)


def test_embree_is_a_reference_row(results):
    table, _ = table1.compute(results)
    r = row(table, "wavy-t", "embree")
    assert r["coh_mrps"] == SPEC["embree"].coh(None) and r["mem_mb"] == SPEC["embree"].mem(None)
    assert all(math.isnan(r[c]) for c in ("budget_mb", "target_mrps", "theta_lo", "theta_hi"))


def test_a_budget_outside_a_range_names_the_variant_and_range(results):
    with pytest.raises(ResultsError, match=r"model wavy-t, equal memory: 150 is outside quant-bt's memory \[MB\] "
                                           r"range \[58, 118\]"):
        table1.compute(results, budget_mb=150)
    with pytest.raises(ResultsError, match=r"outside aabb-bt's coherent MRPS range \[8, 14\]"):
        table1.compute(results, target_mrps=15)


def test_disjoint_ranges_skip_that_half_with_the_reason(make_results, capsys):
    res = make_results(overrides={"quant-bt": synthetic.replace(SPEC["quant-bt"], mem=Line(60, -100))})
    table, _ = table1.compute(res)
    assert table.loc[table["variant"] != "embree", "budget_mb"].isna().all()  # no common budget anywhere
    assert table.loc[table["variant"] != "embree", "target_mrps"].notna().all()  # equal performance still there
    assert re.search(r"memory \[MB\] ranges do not overlap: aabb-bt \[90, 210\]; "
                     r"woop-bt \[105, 315\]; quant-bt \[52, 58\]", capsys.readouterr().out)


def test_a_model_without_all_three_is_skipped(make_results, capsys):
    res = make_results(drop=(("fur-t", "woop-bt"),))
    table, _ = table1.compute(res)
    assert set(table["model"]) == {"wavy-t", "curly-t"}
    assert "skipped table1 fur-t: no rows of woop-bt on model fur-t" in capsys.readouterr().out


def test_bracket_rule_takes_the_first_pair_from_the_largest_theta():
    # Memory not monotonic in θ: 130 MB lies between θ 0.08 and 0.06, and again between 0.04 and 0.02.
    sweep = pd.DataFrame({"theta": [0.08, 0.06, 0.04, 0.02], "mem_mb": [100.0, 150.0, 120.0, 200.0],
                          "coherent": [1.0, 2.0, 3.0, 4.0]})
    lo, hi, got = table1.interpolate(sweep, "mem_mb", 130.0, ["coherent"], "test's memory")
    assert (lo, hi) == (0.06, 0.08) and got["coherent"] == pytest.approx(1.6, abs=1e-12)
    lo, hi, got = table1.interpolate(sweep, "mem_mb", 120.0, ["coherent"], "test's memory")
    assert (lo, hi) == (0.06, 0.08) and got["coherent"] == pytest.approx(1.4, abs=1e-12)
    lo, hi, got = table1.interpolate(sweep, "mem_mb", 150.0, ["coherent"], "test's memory")
    assert (lo, hi) == (0.06, 0.06) and got["coherent"] == 2.0


def test_csv_markdown_and_latex_are_written(results, tmp_path):
    paths = table1.run(results, tmp_path / "t" / "table1.csv")
    assert [p.name for p in paths] == ["table1.csv", "table1.md", "table1.tex"]
    back = pd.read_csv(paths[0])
    assert len(back) == 3 * 4
    assert "| curly-t | Quant(Bθ) | 118 | 19.00 / 9.50 | 0.02 |" in paths[1].read_text()
    tex = paths[2].read_text()
    assert r"\toprule" in tex and r"\bottomrule" in tex and r"Quant(B$_\theta$)" in tex
    assert "0.06--0.08" in tex
