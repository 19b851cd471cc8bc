"""Figure 4: memory by category over θ, one figure per model (fig4_<model>.pdf/png).

Three panels, AABB(Bθ), Woop(Bθ), Quant(Bθ); in each, AABB(B) and Woop(B) as θ-independent
reference bars, then one stacked bar per θ (largest θ first, as the paper orders them); on the
right axis the total relative to Woop(B) in percent (the paper's black curve).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import style
from .results import AABB_B, BT_TRIO, MB, WOOP_B, Missing, Results, builds, present, rows, skipped, without_fits


def parts(b: pd.DataFrame) -> dict[str, np.ndarray]:
    """MB per category; primitives are leaf references plus curves."""
    return {"AABB": b["mem_aabb"] / MB, "OBB": b["mem_obb"] / MB, "quantized": b["mem_quant"] / MB,
            "primitives": (b["mem_leaf"] + b["mem_curves"]) / MB}


def draw(res: Results, model: str):
    b = builds(without_fits(res.runs))
    panels = present(b, model, BT_TRIO)
    if not panels:
        raise Missing(f"no rows of {', '.join(BT_TRIO)} on model {model}")
    refs = present(b, model, (AABB_B, WOOP_B))
    ref_rows = pd.concat([rows(b, model, r) for r in refs]) if refs else b.iloc[:0]
    woop = ref_rows.loc[ref_rows["variant"] == WOOP_B, "mem_total"]

    fig, axes = style.plt.subplots(1, len(panels), figsize=style.PANELS_3, sharey=True, squeeze=False)
    twins = []
    for ax, variant in zip(axes[0], panels):
        sweep = rows(b, model, variant).sort_values("theta", ascending=False)
        bars = pd.concat([ref_rows, sweep])
        x = style.bar_positions(len(ref_rows), len(sweep))
        ticks = [style.label(r) for r in refs] + [style.theta_label(t) for t in sweep["theta"]]
        style.stacked_bars(ax, x, parts(bars), ticks)
        ax.set_title(style.label(variant))
        if not woop.empty:
            twin = ax.twinx()
            twin.plot(x, 100 * bars["mem_total"].to_numpy() / woop.iloc[0], "k-o", markersize=3)
            twin.grid(False)
            twins.append(twin)
    axes[0][0].set_ylabel("memory [MB]")
    style.stack_legend(fig, axes[0][0])
    if twins:
        top = max(t.get_ylim()[1] for t in twins)
        for t in twins:
            t.set_ylim(0, top)
        twins[-1].set_ylabel(f"total relative to {style.label(WOOP_B)} [%]")
    else:
        skipped(f"fig4 {model} relative curve", f"no {WOOP_B} rows")
    fig.suptitle(f"Memory, model {model} ({res.style(model) or 'no style'})")
    return fig


def run(res: Results, out: Path) -> list[Path]:
    written = []
    for model in res.models:
        try:
            fig = draw(res, model)
        except Missing as e:
            skipped(f"fig4 {model}", str(e))
            continue
        written += style.save(fig, out, f"fig4_{style.file_stem(model)}")
    if not written:
        raise Missing("no model could be drawn")
    return written
