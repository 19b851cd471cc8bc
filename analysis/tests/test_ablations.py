"""Ablations on synthetic sweeps: a tag's rows stand in for its variant's, and a tag that moves a
verdict the paper's way is named, one that moves it by noise or the wrong way is not."""
from __future__ import annotations

from dataclasses import replace

import pandas as pd

import synthetic
from hairbench_analysis import ablations, paper
from hairbench_analysis.cli import main
from hairbench_analysis.results import load
from synthetic import SPEC, Line

# Quant(Bθ) at 0.5× its coherent MRPS: equal-memory Quant/Woop(Bθ) drops below 1.
SLOW = replace(SPEC["quant-bt"], coh=Line(10.5, -50))
# At 0.99×: across no threshold by more than noise.
ALMOST = replace(SPEC["quant-bt"], coh=Line(21 * 0.99, -100 * 0.99))


def sweep(tmp_path, **tags):
    variants = tuple(synthetic.SPEC) + tuple(f"quant-bt@{t}" for t in tags)
    d = synthetic.write(tmp_path / "abl", variants=variants, overrides={f"quant-bt@{t}": s for t, s in tags.items()})
    return load(d)


def test_a_tag_stands_in_for_its_variant_only(tmp_path):
    res = sweep(tmp_path, slow=SLOW, almost=ALMOST)
    assert ablations.tags(res) == ["slow", "almost"]
    slow = ablations.with_tag(res, "slow").runs
    assert set(slow["variant"]) == set(synthetic.SPEC)  # the other tag's rows are gone, names plain
    plain = ablations.with_tag(res, None).runs
    q = lambda df: df[(df["variant"] == "quant-bt") & (df["ray_kind"] == "coherent")]["mrps"].max()
    assert q(slow) == q(plain) / 2
    woop = lambda df: df[df["variant"] == "woop-bt"].sort_values(["model", "theta", "ray_kind", "threads"])["mrps"]
    pd.testing.assert_series_equal(woop(slow), woop(plain))


def test_flips_name_the_tag_that_moves_a_verdict_the_papers_way(tmp_path):
    a = ablations.evaluate(sweep(tmp_path, slow=SLOW, almost=ALMOST))
    # wavy: the paper's Quant/Woop(Bθ) is 0.99 (< 1), ours 1.83; halving Quant's MRPS puts it below 1.
    base = a.cells[(ablations.BASELINE, "T1-mem-QW-coh", "wavy-t")]
    assert base.verdict == paper.NOT
    flips = a.flips("T1-mem-QW-coh", "wavy-t")
    assert [t for t, _ in flips] == ["slow"]
    assert flips[0][1].value == base.value / 2 and flips[0][1].verdict == paper.HOLDS
    # fur: the paper's 1.70 held; the slow tag breaks it, which is no flip.
    assert a.cells[("slow", "T1-mem-QW-coh", "fur-t")].verdict == paper.NOT
    assert a.flips("T1-mem-QW-coh", "fur-t") == []


def test_no_tag_no_ablation(tmp_path):
    res = load(synthetic.write(tmp_path / "plain"))
    try:
        ablations.evaluate(res)
        raise AssertionError("expected Missing")
    except ablations.Missing as e:
        assert "VARIANT@TAG" in str(e)


def test_report_explains_with_the_ablations(tmp_path, capsys):
    res = sweep(tmp_path, slow=SLOW)
    main_run = synthetic.write(tmp_path / "main")
    out = tmp_path / "report.md"
    assert main(["paper", str(main_run), "--ablations", str(res.dir), "--out", str(out)]) == 0
    text = out.read_text()
    why = text[text.index("## Why the statements that do not hold do not"):text.index("## Figures")]
    line = next(x for x in why.splitlines() if x.startswith("- **T1-mem-QW-coh**"))
    assert "wavy-t: baseline 1.83✗ (does not hold) → `slow` 0.916✓ (holds)" in line
    assert "fur-t: baseline" in line and "no ablation flips it" in line
    table = (res.dir / "ablations.md").read_text()
    assert "| statement | paper | baseline | slow |" in table
    assert main(["ablations", str(res.dir), "--out", str(tmp_path / "a.md")]) == 0
    assert (tmp_path / "a.md").read_text() == table
