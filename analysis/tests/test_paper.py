"""The paper report on synthetic results with known answers, and end to end on the kept runs."""
from __future__ import annotations

from pathlib import Path

import pytest

import synthetic
from hairbench_analysis import paper
from hairbench_analysis.cli import main
from hairbench_analysis.paper import CANNOT, DIRECTION, HOLDS, NOT, STATEMENTS
from hairbench_analysis.results import load
from synthetic import SPEC

REAL = [Path("/work/main/results/paper-scale"), Path("/work/main/results/paper-real")]


def cells(res):
    return {sid: {m: c for (_, m), c in by_model.items()} for sid, by_model in paper.evaluate([res])[1].items()}


def test_statement_ids_are_unique():
    ids = [s.id for s in STATEMENTS]
    assert len(ids) == len(set(ids))


def test_known_answers(results):
    got = cells(results)
    # Equal memory at Quant(Bθ)'s largest memory (θ = 0.02): Woop(Bθ) reaches it at the θ below.
    budget = SPEC["quant-bt"].mem(0.02)
    woop_theta = SPEC["woop-bt"].mem.inverse(budget)
    ratio = SPEC["quant-bt"].coh(0.02) / SPEC["woop-bt"].coh(woop_theta)
    wavy, fur = got["T1-mem-QW-coh"]["wavy-t"], got["T1-mem-QW-coh"]["fur-t"]
    assert wavy.value == pytest.approx(ratio) and fur.value == pytest.approx(ratio)
    # Paper: wavy 21.8 / 22.1 < 1, so ours (1.83) is on the other side; dog 29.3 / 17.2 = 1.70 is within 25 %.
    assert (wavy.verdict, fur.verdict) == (NOT, HOLDS)
    assert wavy.paper == pytest.approx(21.8 / 22.1) and fur.paper == pytest.approx(29.3 / 17.2)
    assert wavy.note == f"interpolated at {budget:.4g} MB"
    woop = got["4.2-woop-3x"]["curly-t"]
    assert (woop.value, woop.verdict) == (pytest.approx(SPEC["woop-bt"].mem(0.02) / SPEC["woop-b"].mem(None)), HOLDS)
    assert got["4.2-obb-fifth"]["curly-t"].verdict == DIRECTION  # 0.06: a smaller share than the paper's fifth
    assert got["4.1-compress"]["curly-t"].verdict == NOT  # no compression time: a share far off
    leaf = got["fig6-leaf"]["curly-t"]
    assert leaf.verdict == CANNOT and leaf.value > 0 and leaf.note.startswith("the paper gives no number")
    assert got["abs-double"]["wavy-t"].verdict == CANNOT  # said of curly hair and fur only


def test_missing_rows_cannot_be_judged(make_results):
    got = cells(make_results(drop=(("curly-t", "woop-b"),)))
    c = got["4.2-quant-20"]["curly-t"]
    assert (c.verdict, c.note) == (CANNOT, "no rows of woop-b on model curly-t")
    assert got["4.2-quant-20"]["wavy-t"].verdict == HOLDS


def test_command_writes_one_row_per_statement_and_links(tmp_path, capsys):
    d = synthetic.write(tmp_path / "run")
    (d / "figures").mkdir()
    (d / "figures" / "fig5.png").write_bytes(b"")
    (d / "figures" / "claims.md").write_text("")
    out = tmp_path / "report" / "paper.md"
    assert main(["paper", str(d), "--out", str(out)]) == 0
    text = out.read_text()
    for s in STATEMENTS:
        assert sum(line.startswith(f"| {s.id} |") for line in text.splitlines()) == 1
    assert "![fig5](../run/figures/fig5.png)" in text and "(../run/figures/claims.md)" in text
    assert "fig6.png" not in text  # only figures that exist
    assert "commit 0000000" in text and "CPU synthetic CPU" in text
    assert main(["paper", str(tmp_path / "none"), "--out", str(out)]) == 2


@pytest.mark.skipif(not all(d.is_dir() for d in REAL), reason="the kept paper-scale / paper-real runs are absent")
def test_command_on_the_kept_runs(tmp_path):
    out = tmp_path / "paper.md"
    assert main(["paper", *map(str, REAL), "--out", str(out)]) == 0
    lines = out.read_text().splitlines()
    header = next(line for line in lines if line.startswith("| id |"))
    models = [m for d in REAL for m in load(d).models]
    assert header.count("|") == 6 + len(models)
    for s in STATEMENTS:
        row = [line for line in lines if line.startswith(f"| {s.id} |")]
        assert len(row) == 1 and row[0].count("|") == 6 + len(models)
    assert "fit_memory_of embree" in out.read_text()  # paper-real's Bθ builds fitted to Embree's memory


def test_a_range_on_both_sides_of_one_holds_only_inside_it():
    # Quant/Woop(Bθ) coherent at equal memory: the paper's wavy 0.99, curly 1.30, dog 1.70.
    rng = (21.8 / 22.1, 29.3 / 17.2)
    assert paper.judge(1.2, rng, share=False) == HOLDS
    assert paper.judge(0.9, rng, share=False) == NOT  # within 25 % of 0.99, but slower than Woop
    assert paper.judge(1.9, rng, share=False) == NOT
    # A range on one side keeps the tolerance and the direction.
    assert paper.judge(1.1, (1.27, 1.54), share=False) == HOLDS
    assert paper.judge(1.05, (1.41, 1.70), share=False) == DIRECTION
    assert paper.judge(0.9, (1.27, 1.54), share=False) == NOT
