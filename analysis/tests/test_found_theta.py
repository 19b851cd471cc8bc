"""θ found by the sweep: builds fitted to a memory budget (fit_memory_of) give Table 1's, the
claims' and the bench summary's equal memory as built; Figure 5 over segments per curve; files
written before the two columns existed still load."""
from __future__ import annotations

import pandas as pd

import synthetic
from synthetic import SPEC
from hairbench_analysis import bench, claims, fig5, table1
from hairbench_analysis.cli import main
from hairbench_analysis.results import MB, load, per_theta

FIT_THETA, FIT_MRPS = 0.04, 7.0  # the fitted builds: θ = 0.04's, at an MRPS no line gives


def with_fits(directory, variants=synthetic.BT_VARIANTS, budget="embree"):
    """A synthetic run plus, per model and variant, a build fitted to `budget`: θ = 0.04's rows
    again with fit_memory_of set, embree's memory and every pass at FIT_MRPS."""
    run = synthetic.write(directory)
    rows = pd.read_csv(run / "results.csv", keep_default_na=False)
    fit = rows[rows["variant"].isin(variants) & (rows["theta"].astype(str) == str(FIT_THETA))].copy()
    fit["fit_memory_of"] = budget
    fit["mrps"] = FIT_MRPS
    fit["mem_total"] = round(SPEC["embree"].mem(None) * MB)  # fitted: at embree's memory
    pd.concat([rows, fit]).to_csv(run / "results.csv", index=False)
    return run


def row(table, model, variant):
    return table[(table["model"] == model) & (table["variant"] == variant)].iloc[0]


def test_old_results_without_the_new_columns_load(tmp_path):
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    rows.drop(columns=["segments_per_curve", "fit_memory_of", "traces"]).to_csv(run / "results.csv", index=False)
    res = load(run)
    assert (res.runs["fit_memory_of"] == "").all() and res.runs["segments_per_curve"].isna().all()
    assert (res.reps["traces"] == 1).all()
    table, _ = table1.compute(res)
    assert (table.loc[table["variant"].isin(synthetic.BT_VARIANTS), "equal_memory"] == "interpolated").all()


def test_table1_reads_equal_memory_from_fitted_builds(tmp_path):
    res = load(with_fits(tmp_path / "run"))
    assert list(per_theta(res.runs[res.runs["threads"] == 2], "curly-t", "quant-bt")["theta"]) == \
        list(synthetic.THETAS)  # the fitted builds are not points of the θ sweep
    table, _ = table1.compute(res)
    for v in synthetic.BT_VARIANTS:
        r = row(table, "curly-t", v)
        assert r["budget_mb"] == SPEC["embree"].mem(None)  # embree's memory, not the common largest
        assert (r["coh_mrps"], r["incoh_mrps"]) == (FIT_MRPS, FIT_MRPS)
        assert (r["theta_lo"], r["theta_hi"]) == (FIT_THETA, FIT_THETA)
        assert r["equal_memory"] == "fit_memory_of embree"
    md = table1.markdown(table, 2)
    assert "| 0.04 (fit_memory_of embree) |" in md and "fitted to that budget" in md
    # A budget asked for is interpolated as before.
    asked, _ = table1.compute(res, budget_mb=110)
    assert row(asked, "curly-t", "quant-bt")["equal_memory"] == "interpolated"


def test_fitted_builds_of_only_some_variants_leave_interpolation(tmp_path):
    res = load(with_fits(tmp_path / "run", variants=("quant-bt",)))
    table, _ = table1.compute(res)
    assert row(table, "curly-t", "quant-bt")["equal_memory"] == "interpolated"


def test_a_budget_in_mb_is_its_number(tmp_path):
    res = load(with_fits(tmp_path / "run", budget="45.0MB"))
    table, _ = table1.compute(res)
    assert row(table, "fur-t", "aabb-bt")["budget_mb"] == 45.0


def test_a_share_of_a_variants_memory_is_that_share(tmp_path):
    res = load(with_fits(tmp_path / "run", budget="0.7*embree"))
    table, _ = table1.compute(res)
    assert abs(row(table, "fur-t", "aabb-bt")["budget_mb"] - 0.7 * SPEC["embree"].mem(None)) < 1e-9


def test_claims_say_the_equal_memory_was_fitted(tmp_path):
    res = load(with_fits(tmp_path / "run"))
    found, threads = claims.evaluate(res)
    text = claims.markdown(res, found, threads)
    assert "coherent at 90 MB (fit_memory_of embree): quant-bt 7.00, aabb-bt 7.00, woop-bt 7.00 MRPS" in text


def test_bench_chooses_among_builds_fitted_to_embree(tmp_path):
    text = bench.report(load(with_fits(tmp_path / "run")))
    # Without them θ = 0.06 (78 MB, 15 MRPS) is chosen; with them the fitted θ = 0.04 build is.
    assert "curly-t coherent: quant-bt θ=0.04 (fit_memory_of embree) 7.00 MRPS" in text, text


def test_figures_over_theta_show_each_theta_once(tmp_path):
    d = with_fits(tmp_path / "run")
    assert main(["all", str(d)]) == 0
    assert (d / "figures" / "fig4_curly-t.png").is_file() and (d / "figures" / "fig6.png").is_file()


def test_fig5_over_segments_per_curve(tmp_path, results):
    fig = fig5.draw(results, x="segments-per-curve")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "segments per curve" and not ax.xaxis_inverted()
    # synthetic.segments: 2, 3, 4, 5 segments per curve at θ = 0.08 … 0.02, on every model.
    swept = [list(line.get_xdata()) for line in ax.get_lines() if len(line.get_xdata()) == len(synthetic.THETAS)]
    assert swept and all(x == [2.0, 3.0, 4.0, 5.0] for x in swept)
    assert main(["fig5", str(results.dir), "--x", "segments-per-curve", "--out", str(tmp_path / "f")]) == 0
    assert (tmp_path / "f" / "fig5_segments_per_curve.png").is_file()
    assert not (tmp_path / "f" / "fig5.png").exists()
