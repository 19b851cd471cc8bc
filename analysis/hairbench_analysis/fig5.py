"""Figure 5: MRPS over θ, one panel per ray kind (fig5.pdf/png), or over segments per curve
(fig5_segments_per_curve.pdf/png, x="segments-per-curve").

A line per variant over Bθ and model (colour by variant, line style by model); variants without θ
(AABB(B), Woop(B), Embree, ...) are horizontal lines. θ decreases to the right, as in the paper:
finer subdivision, more segments. Segments per curve (segments / curves, unit-free) grows to the
right, so models whose sizes differ share an axis. MRPS are medians over repetitions at one
thread count.
"""
from __future__ import annotations

from pathlib import Path

from matplotlib.lines import Line2D

from . import style
from .results import Missing, Results, at_threads, per_theta, ray_kinds, references, swept


X_AXES = {"theta": ("theta", "θ"), "segments-per-curve": ("per_curve", "segments per curve")}


def draw(res: Results, threads: int | None = None, x: str = "theta"):
    column, label = X_AXES[x]
    runs, threads = at_threads(res.runs, threads)
    kinds = ray_kinds(runs)
    lines = style.model_lines(res.styles)
    over_bt = swept(runs)
    variants = over_bt + references(runs)
    fig, axes = style.plt.subplots(1, len(kinds), figsize=style.PANELS_2, squeeze=False)
    for ax, kind in zip(axes[0], kinds):
        for variant in variants:
            for model in res.models:
                try:
                    t = per_theta(runs, model, variant)
                except Missing:
                    continue
                if kind not in t:
                    continue
                if variant in over_bt:
                    if column not in t:
                        raise Missing("results.csv has no curves column: segments per curve unknown")
                    t = t.sort_values(column)
                    ax.plot(t[column], t[kind], color=style.color(variant), markersize=3.5,
                            **lines[model])
                else:
                    ax.axhline(t[kind].iloc[0], color=style.color(variant), lw=1,
                               linestyle=lines[model]["linestyle"])
        ax.set_title(f"{kind} rays, {threads} threads")
        ax.set_xlabel(label)
        if x == "theta":
            ax.invert_xaxis()
        ax.set_ylim(bottom=0)
    axes[0][0].set_ylabel("MRPS")
    by_variant = [Line2D([], [], color=style.color(v), label=style.label(v)) for v in variants]
    by_model = [Line2D([], [], color="k", label=m, **lines[m]) for m in res.models]
    fig.legend(handles=by_variant, title="variant", loc="outside right upper")
    fig.legend(handles=by_model, title="model", loc="outside right lower")
    return fig


def run(res: Results, out: Path, threads: int | None = None, x: str = "theta") -> list[Path]:
    return style.save(draw(res, threads, x), out, "fig5" if x == "theta" else "fig5_" + x.replace("-", "_"))
