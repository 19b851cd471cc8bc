"""The command line: `all` writes every file; a figure that cannot be drawn is skipped; errors are
one message and a non-zero exit."""
from __future__ import annotations

import numpy as np
import pytest

import synthetic
from hairbench_analysis import style
from hairbench_analysis.cli import main


def test_all_writes_every_expected_file(tmp_path, capsys):
    d = synthetic.write(tmp_path / "run")
    (d / "renders").mkdir()
    for name in ("wavy", "curly", "fur"):
        style.plt.imsave(d / "renders" / f"{name}.png", np.random.default_rng(1).random((8, 8)))
    assert main(["all", str(d)]) == 0
    stems = [f"fig4_{m}" for m in synthetic.MODELS] + ["fig1", "fig5", "fig5_segments_per_curve", "fig6", "build_time"]
    expected = {f"{s}.{ext}" for s in stems for ext in ("pdf", "png")} | \
        {"table1.csv", "table1.md", "table1.tex", "build_time.csv", "claims.md"}
    assert {p.name for p in (d / "figures").iterdir()} == expected
    out = capsys.readouterr().out
    assert all(f"wrote {d / 'figures' / name}" in out for name in expected)
    assert "**Summary:** 8 PASS, 0 FAIL, 0 CANNOT JUDGE." in out


def test_a_figure_without_rows_is_skipped(tmp_path, capsys):
    d = synthetic.write(tmp_path, models=("curly-t",), variants=("aabb-b", "woop-b", "embree"))
    assert main(["fig4", str(d)]) == 1
    assert "skipped fig4 curly-t: no rows of aabb-bt, woop-bt, quant-bt on model curly-t" in capsys.readouterr().out
    assert main(["fig6", str(d), "--variant", "embree"]) == 1
    assert "skipped fig6: embree on model curly-t has no traversal counters" in capsys.readouterr().out
    assert main(["all", str(d), "--out", str(tmp_path / "figs")]) == 0  # skips, writes the rest
    assert (tmp_path / "figs" / "claims.md").is_file() and (tmp_path / "figs" / "fig5.png").is_file()
    assert "skipped table1: table1: no model has" in capsys.readouterr().out


def test_table1_options_and_errors(tmp_path, capsys):
    d = synthetic.write(tmp_path / "run")
    out = tmp_path / "t1" / "equal.csv"
    assert main(["table1", str(d), "--out", str(out), "--budget-mb", "110", "--models", "fur-t,curly-t"]) == 0
    assert out.is_file() and out.with_suffix(".md").is_file() and out.with_suffix(".tex").is_file()
    assert main(["table1", str(d), "--budget-mb", "500"]) == 2
    assert "outside aabb-bt's memory [MB] range [90, 210]" in capsys.readouterr().err


def test_bad_results_are_one_message(tmp_path, capsys):
    assert main(["claims", str(tmp_path)]) == 2
    assert "results.csv: no such file" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "table1" in capsys.readouterr().out
