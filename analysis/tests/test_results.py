"""The loader: schema checks with clear errors, medians over repetitions, selections."""
from __future__ import annotations

import math

import pandas as pd
import pytest

import synthetic
from hairbench_analysis.results import (MB, Missing, ResultsError, at_threads, builds, load,
                                        per_theta)


def test_repetitions_aggregate_to_the_median(results):
    runs, threads = at_threads(results.runs)
    assert threads == max(synthetic.THREADS)
    sweep = per_theta(runs, "curly-t", "quant-bt")
    spec = synthetic.SPEC["quant-bt"]
    assert list(sweep["theta"]) == sorted(synthetic.THETAS, reverse=True)
    for _, r in sweep.iterrows():
        assert r["coherent"] == pytest.approx(spec.coh(r["theta"]), abs=1e-12)
        assert r["incoherent"] == pytest.approx(spec.incoh(r["theta"]), abs=1e-12)
        assert r["mem_mb"] == pytest.approx(spec.mem(r["theta"]), abs=1e-12)
    assert (results.runs["reps"] == len(synthetic.REP_FACTORS)).all()


def test_variants_over_b_have_one_row_without_theta(results):
    runs, _ = at_threads(results.runs, 1)
    woop = per_theta(runs, "fur-t", "woop-b")
    assert len(woop) == 1 and math.isnan(woop["theta"].iloc[0])
    assert woop["coherent"].iloc[0] == pytest.approx(synthetic.SPEC["woop-b"].coh(None) / 2)
    b = builds(results.runs)
    assert len(b) == 3 * (3 * len(synthetic.THETAS) + 3)  # models × (Bθ variants × θ + B variants)
    assert (b["mem_total"] == b[["mem_aabb", "mem_quant", "mem_obb", "mem_leaf", "mem_curves",
                                 "mem_bvh"]].sum(axis=1)).all()
    assert b.loc[b["variant"] == "woop-b", "mem_total"].iloc[0] == 100 * MB


def test_missing_columns_are_named_with_the_file(tmp_path):
    d = synthetic.write(tmp_path)
    df = pd.read_csv(d / "results.csv", keep_default_na=False)
    df.drop(columns=["mem_obb", "visits_leaf"]).to_csv(d / "results.csv", index=False)
    with pytest.raises(ResultsError, match=r"results\.csv: missing column\(s\) mem_obb, visits_leaf"):
        load(d)


def test_a_non_number_is_named(tmp_path):
    d = synthetic.write(tmp_path)
    df = pd.read_csv(d / "results.csv", keep_default_na=False, dtype=str)
    df.loc[3, "mrps"] = "fast"
    df.to_csv(d / "results.csv", index=False)
    with pytest.raises(ResultsError, match="column mrps holds a non-number, e.g. 'fast'"):
        load(d)


def test_no_results_file_and_no_meta(tmp_path, capsys):
    with pytest.raises(ResultsError, match="results.csv: no such file"):
        load(tmp_path)
    res = load(synthetic.write(tmp_path, meta=False))
    assert res.meta == {} and "meta.json not found" in capsys.readouterr().out


def test_unknown_thread_count_and_variant(results):
    with pytest.raises(Missing, match=r"no rows with 8 threads; the run has \[1, 2\]"):
        at_threads(results.runs, 8)
    with pytest.raises(Missing, match="no rows of quant-b on model wavy-t"):
        per_theta(results.runs, "wavy-t", "quant-b")
