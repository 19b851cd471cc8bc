"""Thread scaling per case and round (scaling.md) on synthetic results with known ratios."""
from __future__ import annotations

import pandas as pd

import synthetic
from hairbench_analysis import scaling
from hairbench_analysis.results import load, load_rounds


def _slow_two_threads(run, variant: str, factor: float) -> None:
    rows = pd.read_csv(run / "results.csv")
    rows.loc[(rows["variant"] == variant) & (rows["threads"] == 2), "mrps"] *= factor
    rows.to_csv(run / "results.csv", index=False)


def test_each_round_has_its_own_median_and_range(tmp_path):
    # Round 2's 2-thread passes of woop-b at 0.7 of round 1's, its 1-thread passes as they were:
    # woop-b's row reads 2.00 in round 1, 1.40 in round 2, spread 0.60; embree's rounds agree.
    dirs = [synthetic.write(tmp_path / f"round-{i}") for i in (1, 2)]
    _slow_two_threads(dirs[1], "woop-b", 0.7)
    text = "\n".join(scaling.table(load_rounds(dirs)))
    woop = next(line for line in text.splitlines() if line.startswith("| curly-t woop-b coherent"))
    assert "| 2.00 [2.00–2.00] | 1.40 [1.40–1.40] |" in woop and woop.endswith("| 0.60 |"), woop
    embree = next(line for line in text.splitlines() if line.startswith("| curly-t embree coherent"))
    assert embree.endswith("| 2.00 | 0.00 |"), embree
    assert "2 round(s)" in text


def test_one_pass_pair_out_of_line_moves_the_range_not_the_median(tmp_path):
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    one = (rows["variant"] == "woop-b") & (rows["threads"] == 2) & (rows["rep"] == 0)
    rows.loc[one, "mrps"] *= 0.5
    rows.to_csv(run / "results.csv", index=False)
    line = next(x for x in scaling.table(load(run)) if x.startswith("| curly-t woop-b coherent"))
    assert "| 2.00 [1.00–2.00] | 2.00 | 0.00 |" in line, line


def test_run_writes_the_table_and_the_figure(tmp_path):
    paths = scaling.run(load(synthetic.write(tmp_path / "run")), tmp_path / "out", target=1.8)
    assert [p.name for p in paths] == ["scaling.md", "scaling.pdf", "scaling.png"]
    assert all(p.stat().st_size > 0 for p in paths)


def test_a_run_at_one_thread_count_cannot_say(tmp_path):
    import pytest
    from hairbench_analysis.results import Missing
    run = synthetic.write(tmp_path / "run")
    rows = pd.read_csv(run / "results.csv")
    rows[rows["threads"] == 2].to_csv(run / "results.csv", index=False)
    with pytest.raises(Missing, match="rows at 1 thread and more"):
        scaling.table(load(run))
