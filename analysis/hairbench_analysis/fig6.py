"""Figure 6: nodes visited (millions) by type over θ, one panel per ray kind (fig6.pdf/png).

Quant(Bθ) on the curly model by default, as in the paper. AABB(B) and Woop(B), when the run has
their counters, stand first as reference bars, as in Figure 4. The counters come from one
counting pass and do not depend on the thread count.
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from . import style
from .results import (AABB_B, QUANT_BT, WOOP_B, Missing, Results, at_threads, present, ray_kinds, rows,
                      without_fits)

VISITS = {"AABB": "visits_aabb", "quantized": "visits_quant", "OBB": "visits_obb", "leaves": "visits_leaf"}


def default_model(res: Results) -> str:
    curly = res.models_with_style("curly")
    return curly[0] if curly else res.models[0]


def draw(res: Results, variant: str = QUANT_BT, model: str | None = None):
    model = model or default_model(res)
    runs, _ = at_threads(res.runs)
    runs = without_fits(runs)
    sweep = rows(runs, model, variant)
    counters = list(VISITS.values())
    if sweep[counters].isna().all().all():
        raise Missing(f"{variant} on model {model} has no traversal counters")
    refs = [rows(runs, model, r) for r in present(runs, model, (AABB_B, WOOP_B)) if r != variant]
    refs = pd.concat([r for r in refs if r[counters].notna().any().any()] or [sweep.iloc[:0]])
    kinds = ray_kinds(sweep)
    fig, axes = style.plt.subplots(1, len(kinds), figsize=style.PANELS_2, squeeze=False)
    for ax, kind in zip(axes[0], kinds):
        ref = refs[refs["ray_kind"] == kind]
        own = sweep[sweep["ray_kind"] == kind].sort_values("theta", ascending=False)
        bars = pd.concat([ref, own])
        ticks = [style.label(v) for v in ref["variant"]] + \
            ([style.theta_label(t) for t in own["theta"]] if own["theta"].notna().all()
             else [style.label(variant)])
        style.stacked_bars(ax, style.bar_positions(len(ref), len(own)),
                           {name: bars[col] / 1e6 for name, col in VISITS.items()}, ticks)
        ax.set_title(f"{style.label(variant)}, {model}, {kind} rays")
    axes[0][0].set_ylabel("nodes visited [millions]")
    style.stack_legend(fig, axes[0][0])
    return fig


def run(res: Results, out: Path, variant: str = QUANT_BT, model: str | None = None) -> list[Path]:
    return style.save(draw(res, variant, model), out, "fig6")
