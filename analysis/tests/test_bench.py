"""The bench summary (issue #27's targets) on synthetic results with known ratios."""
from __future__ import annotations

from dataclasses import replace

import pytest

import synthetic
from synthetic import SPEC, Line
from hairbench_analysis import bench
from hairbench_analysis.results import load


def test_targets_on_known_ratios(tmp_path):
    text = bench.report(load(synthetic.write(tmp_path / "run")))
    # quant-bt within embree's 90 MB: θ 0.08 (58 MB) and 0.06 (78 MB); the best is 0.06 at 21 − 6 = 15 MRPS.
    assert "curly-t coherent: quant-bt θ=0.06 15.00 MRPS (78.00 MB) vs embree 12.00 MRPS (90.00 MB): 1.25x" in text
    assert "## FAIL: 1." in text
    assert "woop-b 9.00 MRPS vs embree 12.00 MRPS: 0.75x" in text and "## FAIL: 6." in text
    assert "## PASS: 5." in text and "smallest 2.00x" in text  # one thread is half of two
    assert "no build_peak_mem in the run" in text


def test_a_faster_quant_passes(tmp_path):
    fast = replace(SPEC["quant-bt"], coh=Line(30, -100), incoh=Line(15, -50))
    text = bench.report(load(synthetic.write(tmp_path / "run", overrides={"quant-bt": fast})))
    assert "## PASS: 1." in text, text


def test_the_best_leaf_size_of_a_variant_counts(tmp_path):
    # The same run with quant-bt and woop-b also at leaf size 1, labelled apart: twice as fast,
    # quant-bt at 1.2x the memory. The best fitting configuration is reported with its leaf size.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    extra = rows[rows["variant"].isin(["quant-bt", "woop-b"])].copy()
    extra["variant"] = extra["variant"] + "-1"
    extra["leaf_size"] = 1
    extra["mrps"] *= 2
    extra["seconds"] /= 2
    quant = extra["base_variant"] == "quant-bt"
    extra.loc[quant, "mem_total"] = (extra.loc[quant, "mem_total"] * 1.2).round()
    pd.concat([rows, extra]).to_csv(run / "results.csv", index=False)
    text = bench.report(load(run))
    # θ 0.08 at leaf size 1 is 58 x 1.2 = 69.6 MB, within embree's 90 MB; 0.06 is 93.6 MB, not.
    assert "curly-t coherent: quant-bt-1 (leaf size 1) θ=0.08" in text, text
    assert "woop-b-1 (leaf size 1) 18.00 MRPS vs embree 12.00 MRPS: 1.50x" in text
    assert "## PASS: 6." in text


def test_boxed_leaves_are_named_as_such(tmp_path):
    # woop-b again with boxed leaves at leaf size 16 (option leaf = boxes), faster still: the
    # summary names the layout, so a reader sees it is not the paper's leaf.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    extra = rows[rows["variant"] == "woop-b"].copy()
    extra["leaf_size"] = 16

    def report_with(label: str, options: str, speedup: float) -> str:
        # woop-b's rows again under `label`, `speedup` times faster than the last ones.
        extra["variant"] = label
        extra["options"] = options
        extra["mrps"] *= speedup
        extra["seconds"] /= speedup
        pd.concat([rows, extra]).to_csv(run / "results.csv", index=False)
        return bench.report(load(run))

    text = report_with("woop-b-boxes16", '{"kernel":"simd","leaf":"boxes"}', 3)
    assert "woop-b-boxes16 (leaf size 16, boxed leaves)" in text, text
    assert "woop-b-obbs16 (leaf size 16, oriented leaf boxes)" in report_with(
        "woop-b-obbs16", '{"kernel":"simd","leaf":"obbs"}', 2)
    assert "woop-b-w8 (leaf size 16, oriented leaf boxes, 8-wide)" in report_with(
        "woop-b-w8", '{"kernel":"simd","leaf":"obbs","width":8}', 2)
    assert "woop-b-fq (leaf size 16, oriented leaf boxes, 8-wide, framed quantized nodes)" in report_with(
        "woop-b-fq", '{"kernel":"simd","leaf":"obbs","width":8,"quant_frame":"own"}', 2)
    assert "woop-b-fill (leaf size 16, oriented leaf boxes, 8-wide, nodes filled to 1 (leaf cost 16))" in report_with(
        "woop-b-fill", '{"fill":1,"fill_cost":16,"kernel":"simd","leaf":"obbs","width":8}', 2)
    assert "woop-b-qobb (leaf size 16, oriented leaf boxes, 8-wide, quantized OBB nodes)" in report_with(
        "woop-b-qobb", '{"kernel":"simd","leaf":"obbs","obb_node":"quantized","width":8}', 2)
    assert "woop-b-turn (leaf size 16, oriented leaf boxes, 8-wide, 8 rays in turn)" in report_with(
        "woop-b-turn", '{"kernel":"simd","leaf":"obbs","rays_in_turn":8,"width":8}', 2)
    # One ray at a time and fill 0 are the paper's: nothing to name.
    assert "woop-b-one (leaf size 16, oriented leaf boxes, 8-wide)" in report_with(
        "woop-b-one", '{"kernel":"simd","leaf":"obbs","rays_in_turn":1,"width":8}', 2)
    assert "woop-b-nofill (leaf size 16, oriented leaf boxes, 8-wide)" in report_with(
        "woop-b-nofill", '{"fill":0,"fill_cost":16,"kernel":"simd","leaf":"obbs","width":8}', 2)


def test_paired_passes_give_the_pass_by_pass_ratio(tmp_path):
    # embree timed beside every variant (paired_with): woop-b's passes ran while the machine
    # drifted, every pass of it and the embree pass beside it slowed alike, a different amount
    # each; embree's own row ran in a fast spell. The row medians would say 9/12 = 0.75x; the
    # pass-by-pass ratio is 0.85x wherever the drift fell, and names embree's passes beside it.
    # The pairs' ratios differ (0.75x in the third pass, 0.85x otherwise), so that their median
    # (0.85x) is not the ratio of the medians of the two columns.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    rows["paired_variant"] = ""
    woop = rows["variant"] == "woop-b"
    assert rows.loc[woop, "rep"].max() >= 2  # at least three pairs per row
    slow = 1.0 / (1.0 + 0.1 * rows.loc[woop, "rep"])
    ratio = rows.loc[woop, "rep"].map(lambda rep: 0.75 if rep == 2 else 0.85)
    rows.loc[woop, "paired_variant"] = "embree"
    rows.loc[woop, "paired_mrps"] = rows.loc[woop, "mrps"] / ratio * slow
    rows.loc[woop, "mrps"] *= slow
    reps = rows[woop & (rows["model"] == "curly-t") & (rows["ray_kind"] == "coherent") & (rows["threads"] == 2)]
    assert abs(reps["mrps"].median() / reps["paired_mrps"].median() - 0.85) > 0.01
    rows.to_csv(run / "results.csv", index=False)
    text = bench.report(load(run))
    assert "curly-t coherent: woop-b" in text and "vs embree beside it" in text, text
    assert ": 0.85x [passes 0.75–0.85; the target lies in it] (target 0.8x)" in text, text
    # bench.png draws the same ratio, its passes' interval as the error bar.
    from hairbench_analysis.results import at_threads
    p = bench.points(at_threads(load(run).runs)[0], "curly-t")
    w = p[(p["variant"] == "woop-b") & (p["ray_kind"] == "coherent")].iloc[0]
    assert (w["ratio"], w["lo"], w["hi"]) == pytest.approx((0.85, 0.75, 0.85))
    assert "## PASS: 6." in text
    assert "quant-bt θ=0.06 15.00 MRPS (78.00 MB) vs embree 12.00 MRPS" in text  # quant-bt was not paired

    # Paired with another variant, a row's ratio to embree is the ratio of the rows' medians
    # again (woop-b's drifted median 8.25 MRPS).
    rows["paired_variant"] = rows["paired_variant"].replace("embree", "embree-4v")
    rows.to_csv(run / "results.csv", index=False)
    assert "curly-t coherent: woop-b 8.25 MRPS vs embree 12.00 MRPS: 0.69x" in bench.report(load(run))

    # Results from before the paired columns load and give the same.
    rows.drop(columns=["paired_variant", "paired_mrps"]).to_csv(run / "results.csv", index=False)
    assert "curly-t coherent: woop-b 8.25 MRPS vs embree 12.00 MRPS: 0.69x" in bench.report(load(run))


def test_the_median_interval_is_the_order_statistics_that_hold_it_at_95_percent():
    from hairbench_analysis.results import median_interval
    # P(Binomial(10, 1/2) <= 1) = 11/1024 <= 2.5 % < P(<= 2): the 2nd and 9th of ten.
    assert median_interval([5, 1, 9, 3, 7, 2, 10, 4, 8, 6]) == (2, 9)
    # Of twenty, the 6th and 15th (P(<= 5) = 2.07 %, P(<= 6) = 5.77 %).
    assert median_interval(range(20, 0, -1)) == (6, 15)
    # Below six no pair reaches 95 %: the range. Missing values are dropped.
    assert median_interval([3.0, float("nan"), 1.0, 2.0]) == (1.0, 3.0)
    lo, hi = median_interval([])
    assert lo != lo and hi != hi


def test_a_paired_ratio_shows_its_passes_interval_and_whether_the_target_lies_in_it(tmp_path):
    # woop-b's passes against embree's beside them: 0.78x, 0.85x and 0.86x on curly-t's coherent
    # rays, and 0.85x in every pass elsewhere. Woop's target is 0.8x: the first case passes on its
    # median (0.85x), within its passes' spread of the target; the others clear it.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    woop = rows["variant"] == "woop-b"
    case = woop & (rows["model"] == "curly-t") & (rows["ray_kind"] == "coherent")
    ratio = pd.Series(0.85, index=rows.index)
    ratio[case] = rows.loc[case, "rep"].map({0: 0.78, 1: 0.85, 2: 0.86})
    rows["paired_variant"] = ""
    rows.loc[woop, "paired_variant"] = "embree"
    rows.loc[woop, "paired_mrps"] = rows.loc[woop, "mrps"] / ratio[woop]
    rows.to_csv(run / "results.csv", index=False)
    text = bench.report(load(run))
    assert ": 0.85x [passes 0.78–0.86; the target lies in it] (target 0.8x)" in text, text
    assert ": 0.85x [passes 0.85–0.85] (target 0.8x)" in text, text
    assert "95 % probability" in text  # the interval explained once, above the targets
    # Without paired passes there is no interval, and no word of one.
    rows.drop(columns=["paired_variant", "paired_mrps"]).to_csv(run / "results.csv", index=False)
    text = bench.report(load(run))
    assert "[passes" not in text and "95 % probability" not in text


def test_a_ratio_just_below_its_target_shows_a_third_decimal():
    assert bench._times(0.7966, 0.8) == "0.797x"
    assert bench._times(0.79996, 0.8) == "0.79996x"
    assert bench._times(0.8004, 0.8) == "0.80x"  # a pass needs no more
    assert bench._times(0.75, 0.8) == "0.75x"


def test_rounds_pool_their_repetitions(tmp_path):
    # Three rounds of one config: in round 2 embree ran slow (half speed) and in round 3 woop-b
    # did. Pooled, each row's median is over all 3 × reps repetitions, so neither spell decides.
    import pandas as pd
    from hairbench_analysis import cli
    from hairbench_analysis.results import ResultsError, load_rounds
    dirs = [synthetic.write(tmp_path / f"round-{i}") for i in (1, 2, 3)]
    for d, slow in ((dirs[1], "embree"), (dirs[2], "woop-b")):
        rows = pd.read_csv(d / "results.csv")
        rows.loc[rows["variant"] == slow, "mrps"] /= 2
        rows.to_csv(d / "results.csv", index=False)
    res = load_rounds(dirs)
    assert len(res.reps) == 3 * len(load(dirs[0]).reps)
    assert (res.runs["reps"] == 3 * load(dirs[0]).runs["reps"]).all()
    text = bench.report(res)
    # The ratio of the undisturbed rounds (each median a little lower: 3 of 9 values halved).
    assert "curly-t coherent: woop-b 8.10 MRPS vs embree 10.80 MRPS: 0.75x" in text, text
    assert "3 rounds" in text
    assert "curly-t coherent: woop-b 9.00 MRPS vs embree 6.00 MRPS: 1.50x" in bench.report(load(dirs[1]))  # one round alone
    assert cli.main(["bench", *map(str, dirs), "--out", str(tmp_path / "out")]) == 0
    assert "3 rounds" in (tmp_path / "out" / "bench.md").read_text()
    # Rounds of different configs are refused.
    rows = pd.read_csv(dirs[2] / "results.csv")
    rows[rows["variant"] != "woop-b"].to_csv(dirs[2] / "results.csv", index=False)
    with pytest.raises(ResultsError, match="rounds must run one config"):
        load_rounds(dirs)  # rounds with different rows are not pooled


def test_rounds_pool_a_fitted_build_whose_theta_moved(tmp_path):
    # A fit aims at Embree's memory, which varies a little from one of its builds to the next,
    # so each round may find another θ for the same fitted build: it is still one build, pooled
    # under round 1's θ. A θ that moves without a target is another config, refused.
    import pandas as pd
    from hairbench_analysis.results import ResultsError, load_rounds
    dirs = [synthetic.write(tmp_path / f"round-{i}", variants=("woop-b", "quant-bt", "embree")) for i in (1, 2)]
    for i, d in enumerate(dirs):
        rows = pd.read_csv(d / "results.csv")
        q = rows["variant"] == "quant-bt"
        rows = rows[~q | (rows["theta"] == 0.04)].copy()  # one fitted build per model
        q = rows["variant"] == "quant-bt"
        rows["fit_memory_of"] = rows["fit_memory_of"].astype(object)
        rows.loc[q, "fit_memory_of"] = "embree"
        rows.loc[q, "theta"] *= 1.0 + 0.01 * i  # round 2 found θ 1 % coarser
        rows.loc[q, "mem_total"] *= 1.0 - 0.01 * i
        rows.to_csv(d / "results.csv", index=False)
    one = load_rounds(dirs[:1])
    both = load_rounds(dirs)
    qb = both.runs[both.runs["variant"] == "quant-bt"]
    assert len(qb) == len(one.runs[one.runs["variant"] == "quant-bt"])
    assert (qb["theta"] == 0.04).all() and (qb["reps"] == 2 * len(synthetic.REP_FACTORS)).all()
    assert (qb["mem_total"] < one.runs.loc[one.runs["variant"] == "quant-bt", "mem_total"].values).all()
    rows = pd.read_csv(dirs[1] / "results.csv", dtype={"fit_memory_of": object})
    rows.loc[rows["variant"] == "quant-bt", "fit_memory_of"] = ""
    rows.to_csv(dirs[1] / "results.csv", index=False)
    with pytest.raises(ResultsError, match="rounds must run one config"):
        load_rounds(dirs)  # a θ that moved without a target is another build


def test_thread_scaling_is_taken_pass_by_pass(tmp_path):
    # woop-b's passes drift: repetition 0, 1, 2 runs at 1, 0.4, 0.7 of its speed at both thread
    # counts alike (they are timed one after the other), and at 2 threads pass 2 is a further
    # 0.85x, so the pass-by-pass ratios are 2, 2, 1.7 (median 2.0x) while the ratio of the rows'
    # medians is 1.7x. Without the repetitions the rows' medians are all there is.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    woop = rows["variant"] == "woop-b"
    assert rows.loc[woop, "rep"].max() >= 2
    assert rows.loc[woop, "rep"].max() == 2
    rows.loc[woop, "mrps"] *= rows.loc[woop, "rep"].map({0: 1.0, 1: 0.4, 2: 0.7})
    rows.loc[woop & (rows["threads"] == 2) & (rows["rep"] == 2), "mrps"] *= 0.85
    rows.to_csv(run / "results.csv", index=False)
    res = load(run)
    text = bench.report(res)
    assert "woop-b: 2 threads / 1 thread (pass by pass), smallest 2.00x" in text, text
    by_rows = bench.scaling_target(res.runs)
    line = next(t for _, t in by_rows if t.startswith("woop-b:"))
    assert "(rows' medians)" in line and "smallest 1.70x" in line, line


def test_build_ratio_over_rounds_is_the_median_of_each_rounds_own(tmp_path):
    # Three rounds; embree's builds ran at half speed in rounds 2 and 3, quant-bt's in round 3.
    # The rounds' own ratios are r, r / 2 and r (median r), while the pooled medians' ratio is
    # r / 2: the summary takes the rounds' median and lists all three.
    import pandas as pd
    from hairbench_analysis.results import load_rounds
    dirs = [synthetic.write(tmp_path / f"round-{i}") for i in (1, 2, 3)]
    from hairbench_analysis.results import builds
    q, e = bench._pick_builds(builds(load(dirs[0]).runs), "curly-t")
    r = bench._build_per_prim(q) / bench._build_per_prim(e)
    for d, slow in ((dirs[1], "embree"), (dirs[2], "embree"), (dirs[2], "quant-bt")):
        rows = pd.read_csv(d / "results.csv")
        for col in ("build_s", "prim_gen_s", "compress_s"):
            rows.loc[rows["variant"] == slow, col] *= 2
        rows.to_csv(d / "results.csv", index=False)
    res = load_rounds(dirs)
    line = next(t for _, t in bench.build_target(res.runs, ["curly-t"], res.reps))
    assert f"median of 3 rounds' ratios ({r:.2f}, {r / 2:.2f}, {r:.2f})" in line, line
    assert f"threads: {r:.2f}x" in line and abs(r / 2 - r) > 0.01


def test_thread_scaling_pairs_passes_across_rounds(tmp_path):
    # Two rounds, each with woop-b's passes drifting as in the test above (repetitions at 1, 0.4
    # and 0.7 of its speed at both thread counts, pass 2 at 2 threads a further 0.85x): the
    # rounds' repetitions, numbered across rounds, still pair each 2-thread pass with the
    # 1-thread pass timed beside it (ratios 2, 2, 1.7, 2, 2, 1.7: median 2.0x), where the rows'
    # pooled medians say 1.70x.
    import pandas as pd
    from hairbench_analysis.results import load_rounds
    dirs = [synthetic.write(tmp_path / f"round-{i}") for i in (1, 2)]
    for d in dirs:
        rows = pd.read_csv(d / "results.csv")
        woop = rows["variant"] == "woop-b"
        assert rows.loc[woop, "rep"].max() == 2
        rows.loc[woop, "mrps"] *= rows.loc[woop, "rep"].map({0: 1.0, 1: 0.4, 2: 0.7})
        rows.loc[woop & (rows["threads"] == 2) & (rows["rep"] == 2), "mrps"] *= 0.85
        rows.to_csv(d / "results.csv", index=False)
    res = load_rounds(dirs)
    line = next(t for _, t in bench.scaling_target(res.runs, res.reps) if t.startswith("woop-b:"))
    assert "(pass by pass), smallest 2.00x" in line, line
    assert "; rounds 2.00, 2.00)" in line, line  # each round's own median, the same drift in both
    pooled = next(t for _, t in bench.scaling_target(res.runs) if t.startswith("woop-b:"))
    assert "(rows' medians), smallest 1.70x" in pooled, pooled


def test_thread_scaling_lists_each_rounds_median_of_the_smallest_case(tmp_path):
    # Round 2's 2-thread passes of woop-b at 0.7 of round 1's (a slow spell of one core), its
    # 1-thread passes as they were: the smallest case's line shows round 1 at 2.00x and round 2
    # at 1.40x, where the pooled passes give one median between them.
    import pandas as pd
    from hairbench_analysis.results import load_rounds
    dirs = [synthetic.write(tmp_path / f"round-{i}") for i in (1, 2)]
    rows = pd.read_csv(dirs[1] / "results.csv")
    slow = (rows["variant"] == "woop-b") & (rows["threads"] == 2)
    rows.loc[slow, "mrps"] *= 0.7
    rows.to_csv(dirs[1] / "results.csv", index=False)
    res = load_rounds(dirs)
    ok, line = next((ok, t) for ok, t in bench.scaling_target(res.runs, res.reps) if t.startswith("woop-b:"))
    assert "; rounds 2.00, 1.40)" in line, line
    assert not ok, line  # the pooled median, 1.70x, is below 1.8


def test_per_ray_table_shows_the_chosen_rows_with_their_counters_per_ray(tmp_path):
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    text = bench.report(load(run))
    table = text[text.index("## Per ray"):].splitlines()
    speed = next(line for line in table if line.startswith("| curly-t coherent | 1. speed: quant-bt θ=0.06"))
    cells = [c.strip() for c in speed.strip("|").split("|")]
    assert cells[3:5] == ["15.00", "1.25x"], speed  # target 1's row and ratio
    rows = pd.read_csv(run / "results.csv")
    q = rows[(rows["model"] == "curly-t") & (rows["variant"] == "quant-bt") & (rows["theta"] == 0.06)
             & (rows["ray_kind"] == "coherent")].iloc[0]
    assert cells[5:] == [f"{q[c] / q['rays']:.1f}" for _, c in bench.PER_RAY], speed
    # The next line is target 2's row (θ 0.08 in 58 MB, 13 MRPS: 1.08x), then embree's.
    i = table.index(speed)
    assert "2. memory ≤ 0.7x: quant-bt θ=0.08" in table[i + 1] and "| 1.08x |" in table[i + 1], table[i + 1]
    assert table[i + 2].startswith("|  | embree | 90.0 MB | 12.00 | 1 |"), table[i + 2]


def test_memory_target_takes_one_configuration_for_both_ray_kinds(tmp_path):
    # Within 0.7 x 90 MB only quant-bt θ 0.08 (58 MB): 13 / 12 coherent, 6.5 / 5 incoherent.
    text = bench.report(load(synthetic.write(tmp_path / "run")))
    assert ("curly-t: quant-bt θ=0.08 58.00 MB = 0.64x embree's 90.00 MB; coherent 13.00 MRPS vs embree "
            "12.00 MRPS: 1.08x, incoherent 6.50 MRPS vs embree 5.00 MRPS: 1.30x") in text, text
    assert "## PASS: 2." in text
    # Slower coherent rays at that θ fail it, though incoherent rays still beat embree.
    slow = replace(SPEC["quant-bt"], coh=Line(19, -100))
    text = bench.report(load(synthetic.write(tmp_path / "slow", overrides={"quant-bt": slow})))
    assert "## FAIL: 2." in text and "coherent 11.00 MRPS vs embree 12.00 MRPS: 0.92x" in text, text
    # Larger structures: nothing fits.
    big = replace(SPEC["quant-bt"], mem=Line(238, -1000))
    text = bench.report(load(synthetic.write(tmp_path / "big", overrides={"quant-bt": big})))
    assert "curly-t: no configuration of ours within 0.7x embree's memory (63.00 MB)" in text, text


def _cache(path, l2_quant: float):
    import pandas as pd
    rows = [{"model": "curly-t", "ray_kind": "incoherent", "variant": v, "base_variant": v, "theta": t,
             "rays": 1000, "instructions": i, "branch_misses": 40.0, "l1d_misses": 30.0, "l2_misses": l2,
             "l1d_bytes": 49152, "l2_bytes": 2097152}
            for v, t, i, l2 in [("embree", float("nan"), 5705, 11.2), ("quant-bt", 0.06, 5400, l2_quant),
                                ("quant-bt", 0.08, 5300, 9.0)]]
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def test_mechanism_judges_target_1s_row_against_embree(tmp_path):
    res = load(synthetic.write(tmp_path / "run"))
    assert "## CANNOT JUDGE: 3." in bench.report(res)  # no cache.csv
    text = bench.report(res, bench.load_cache(_cache(tmp_path / "c.csv", 12.5)))
    # Target 1 chose θ 0.06 on incoherent rays; θ 0.08's fewer misses do not count for it.
    assert ("curly-t incoherent: quant-bt θ=0.06 12.5 L2 misses per ray vs embree 11.2: 1.12x (target ≤ 1x); "
            "instructions 5,400 vs 5,705") in text, text
    assert "## FAIL: 3." in text
    assert "| curly-t incoherent | embree | 1,000 | 5,705 | 40.0 | 30.0 | 11.2 |" in text
    assert "## PASS: 3." in bench.report(res, bench.load_cache(_cache(tmp_path / "c.csv", 11.0)))


def test_cli_reads_the_cache_beside_bench_md(tmp_path):
    from hairbench_analysis.cli import main
    run = synthetic.write(tmp_path / "run")
    out = tmp_path / "out"
    out.mkdir()
    _cache(out / "cache.csv", 11.0)
    assert main(["bench", str(run), "--out", str(out)]) == 0
    assert "## PASS: 3." in (out / "bench.md").read_text()
    assert main(["bench", str(run), "--out", str(out), "--cache", str(_cache(tmp_path / "c.csv", 12.0))]) == 0
    assert "## FAIL: 3." in (out / "bench.md").read_text()


def test_structure_table_shows_the_chosen_builds_and_embrees_statistics(tmp_path):
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    text = bench.report(load(run))
    table = text[text.index("## Structures"):].splitlines()
    rows = pd.read_csv(run / "results.csv")

    def cells(line):
        return [c.strip() for c in line.strip("|").split("|")]

    curly = next(i for i, line in enumerate(table) if line.startswith("| curly-t |"))
    quant = next(line for line in table[curly:] if "1. speed: quant-bt θ=0.06" in line)
    q = rows[(rows["model"] == "curly-t") & (rows["variant"] == "quant-bt") & (rows["theta"] == 0.06)].iloc[0]
    c = cells(quant)
    assert c[2:7] == [f"{int(q[k]):,}" for k in ("segments", "nodes_aabb", "nodes_quant", "nodes_obb", "leaves")], quant
    assert c[7] == f"{q['segments'] / q['leaves']:.1f}", quant
    assert c[8:] == [f"{(q['mem_total'] - q['mem_curves']) / 1e6:.1f} MB", f"{q['mem_curves'] / 1e6:.1f} MB"], quant
    embree = next(line for line in table[table.index(quant):] if "embree (its own build statistics)" in line)
    assert cells(embree)[4] == "", "embree has no quantized nodes: " + embree


def test_quant_b_counts_as_quant_at_theta_infinity(tmp_path):
    # Quant(B) beside the fitted Quant(Bθ) rows: at twice θ 0.06's speed within embree's memory it
    # is target 1's choice (straight real strands, where subdividing does not pay); over embree's
    # memory it is not, and the θ row stands.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    b = rows[(rows["variant"] == "quant-bt") & (rows["theta"] == 0.06)].copy()
    b["variant"] = b["base_variant"] = "quant-b"
    b["theta"] = float("nan")
    b["mrps"] *= 2
    b["seconds"] /= 2

    def report_at(mem: float) -> str:
        b["mem_total"] = mem
        pd.concat([rows, b]).to_csv(run / "results.csv", index=False)
        return bench.report(load(run))

    text = report_at(60e6)
    assert "curly-t coherent: quant-b 30.00 MRPS (60.00 MB) vs embree 12.00 MRPS (90.00 MB): 2.50x" in text, text
    text = report_at(95e6)
    assert "curly-t coherent: quant-bt θ=0.06 15.00 MRPS (78.00 MB)" in text, text


def test_the_summary_names_the_cpu_and_flags_rounds_on_different_ones(tmp_path):
    import json
    from hairbench_analysis.results import cpu_name, load_rounds
    zen3 = {"model": "AMD EPYC", "family": "25", "model_number": "1", "stepping": "1", "cores": 2}
    assert cpu_name(zen3) == "AMD EPYC (family 25, model 1, stepping 1)"
    assert cpu_name({"model": "AMD EPYC"}) == "AMD EPYC"  # meta.json from before the ids
    assert cpu_name("synthetic CPU") == "synthetic CPU"
    dirs = [synthetic.write(tmp_path / f"round-{i}") for i in (1, 2)]
    for d, family in zip(dirs, ("25", "23")):
        meta = json.loads((d / "meta.json").read_text())
        meta["cpu"] = dict(zen3, family=family)
        (d / "meta.json").write_text(json.dumps(meta))
    one = bench.report(load_rounds(dirs[:1]))
    assert "CPU: AMD EPYC (family 25, model 1, stepping 1)." in one and "different CPUs" not in one
    both = bench.report(load_rounds(dirs))
    assert ("**The rounds ran on different CPUs** (AMD EPYC (family 25, model 1, stepping 1); "
            "AMD EPYC (family 23, model 1, stepping 1))") in both


def test_figure_points_are_each_rows_memory_and_speed_against_embree(tmp_path):
    # curly-t coherent: embree 12 MRPS in 90 MB; quant-bt θ=0.06 15 MRPS in 78 MB, woop-b 9 MRPS.
    from hairbench_analysis.results import at_threads
    runs_t, _ = at_threads(load(synthetic.write(tmp_path / "run")).runs)
    p = bench.points(runs_t, "curly-t")
    assert "embree" not in set(p["base_variant"])
    q = p[(p["variant"] == "quant-bt") & (p["theta"] == 0.06) & (p["ray_kind"] == "coherent")].iloc[0]
    assert q["mem_share"] == pytest.approx(78 / 90) and q["ratio"] == pytest.approx(15 / 12)
    w = p[(p["variant"] == "woop-b") & (p["ray_kind"] == "coherent")].iloc[0]
    assert w["ratio"] == pytest.approx(0.75)
    assert p["lo"].isna().all()  # nothing was timed beside embree
    assert bench.points(runs_t, "no-such-model").empty


def test_run_writes_the_summary_and_the_figure(tmp_path):
    paths = bench.run(load(synthetic.write(tmp_path / "run")), tmp_path / "out")
    assert [p.name for p in paths] == ["bench.md", "bench.pdf", "bench.png"]
    assert all(p.stat().st_size > 0 for p in paths)
    assert "`bench.png` beside this file" in paths[0].read_text()


def test_a_run_without_embree_writes_the_summary_but_no_figure(tmp_path):
    variants = tuple(v for v in synthetic.SPEC if v != "embree")
    paths = bench.run(load(synthetic.write(tmp_path / "run", variants=variants)), tmp_path / "out")
    assert [p.name for p in paths] == ["bench.md"]
    assert "CANNOT JUDGE" in paths[0].read_text()


def test_target_1_is_also_taken_against_embrees_packets(tmp_path):
    # embree again, tracing 8-ray packets, at 1.25x its single rays: target 1's choice (15 MRPS
    # against 12) reads 1.00x against the packets' 15, in a section of its own.
    import pandas as pd
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    assert "1b." not in bench.report(load(run))  # no packets row, no section
    extra = rows[rows["variant"] == "embree"].copy()
    extra["variant"] = "embree-packets"
    extra["options"] = '{"hair_accel": "default", "packets": true}'
    extra["mrps"] *= 1.25
    extra["seconds"] /= 1.25
    pd.concat([rows, extra]).to_csv(run / "results.csv", index=False)
    text = bench.report(load(run))
    assert "## FAIL: 1b. Target 1's choices against embree's 8-ray packets" in text, text
    assert "curly-t coherent: quant-bt θ=0.06 15.00 MRPS vs embree-packets 15.00 MRPS: 1.00x" in text, text
    # The packets row is embree's, not a row of ours: targets 1 and 6 still take embree's single rays.
    assert "curly-t coherent: quant-bt θ=0.06 15.00 MRPS (78.00 MB) vs embree 12.00 MRPS (90.00 MB): 1.25x" in text
    assert "woop-b 9.00 MRPS vs embree 12.00 MRPS: 0.75x" in text
