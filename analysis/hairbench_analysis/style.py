"""The plot style every figure shares: colours per variant and per memory/visit category, line style
and marker per model, figure sizes, labels, and saving to PDF and PNG.
"""
from __future__ import annotations

import re
import zlib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # the scripts only write files
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({
    "font.size": 9, "axes.titlesize": 9, "legend.fontsize": 7.5, "axes.grid": True,
    "grid.alpha": 0.3, "axes.axisbelow": True, "savefig.bbox": "tight",
    "figure.constrained_layout.use": True,  # room for legends placed "outside" the axes
})

# Figure sizes in inches.
PANELS_3 = (10.0, 3.4)  # Figure 4: three hierarchies side by side
PANELS_2 = (9.0, 3.6)   # Figures 5 and 6: coherent | incoherent
SINGLE = (7.0, 4.0)  # with the legend right of the axes
PNG_DPI = 150

# Paper names; a label not here (a user's "embree-8v") is shown as is.
LABELS = {
    "aabb-b": "AABB(B)", "woop-b": "Woop(B)", "aabb-bt": "AABB(Bθ)", "woop-bt": "Woop(Bθ)",
    "quant-bt": "Quant(Bθ)", "quant-b": "Quant(B)", "inner-obb-bt": "InnerOBB(Bθ)",
    "quant-anyobb-bt": "QuantAnyOBB(Bθ)", "embree": "Embree", "embree-compact": "Embree compact",
}
# Over B light, over Bθ dark, one hue per hierarchy.
VARIANT_COLORS = {
    "aabb-b": "#9ecae1", "aabb-bt": "#2171b5", "woop-b": "#fdae6b", "woop-bt": "#d94801",
    "quant-b": "#a1d99b", "quant-bt": "#238b45", "inner-obb-bt": "#6a51a3",
    "quant-anyobb-bt": "#8c8c00", "embree": "#000000", "embree-compact": "#737373",
}
OTHER_COLORS = ("#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f0000", "#393b79")
# One colour per configuration (a variant's label) where several of one variant are drawn side
# by side (bench.png), in the order the run lists them.
CONFIG_COLORS = ("#238b45", "#d94801", "#2171b5", "#6a51a3", "#a1d99b", "#8c564b", "#e377c2", "#17becf",
                 "#bcbd22")
# Figure 4's colours: AABB blue, OBB yellow, quantized green, primitives red.
CATEGORY_COLORS = {"AABB": "#4e79a7", "OBB": "#edc948", "quantized": "#59a14f",
                   "primitives": "#e15759", "leaves": "#e15759"}
# Figure 5: dotted wavy, dashed curly, solid fur (the paper's dog); other models cycle the rest.
STYLE_LINES = {"wavy": ":", "curly": "--", "fur": "-"}
OTHER_LINES = ("-.", (0, (3, 1, 1, 1, 1, 1)), (0, (8, 3)), (0, (3, 4, 1, 4)))
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")


def label(variant: str) -> str:
    return LABELS.get(variant, variant)


def tex_label(variant: str) -> str:
    return label(variant).replace("_", r"\_").replace("θ", r"$_\theta$")


def color(variant: str) -> str:
    # A stable colour for unknown labels, the same in every figure.
    return VARIANT_COLORS.get(variant) or OTHER_COLORS[zlib.crc32(variant.encode()) % len(OTHER_COLORS)]


def model_lines(styles: dict[str, str]) -> dict[str, dict]:
    """Per model (of model → style), the `linestyle` (by its style) and `marker` (by its order)."""
    out, others = {}, 0
    for i, (model, style) in enumerate(styles.items()):
        if style in STYLE_LINES:
            ls = STYLE_LINES[style]
        else:
            ls, others = OTHER_LINES[others % len(OTHER_LINES)], others + 1
        out[model] = {"linestyle": ls, "marker": MARKERS[i % len(MARKERS)]}
    return out


def theta_label(theta: float) -> str:
    return f"θ={theta:g}"


def bar_positions(n_refs: int, n_sweep: int) -> np.ndarray:
    """Reference bars (over B) first, then a gap, then one bar per θ."""
    return np.concatenate([np.arange(n_refs), n_refs + 0.5 + np.arange(n_sweep)])


def stacked_bars(ax, x: np.ndarray, parts: dict[str, np.ndarray], ticks: list[str]) -> None:
    """Bars at `x` stacked from `parts` (category → heights), coloured by CATEGORY_COLORS."""
    bottom = np.zeros(len(x))
    for name, heights in parts.items():
        heights = np.nan_to_num(np.asarray(heights, dtype=float))
        ax.bar(x, heights, 0.7, bottom=bottom, color=CATEGORY_COLORS[name], label=name,
               edgecolor="white", linewidth=0.4)
        bottom += heights
    ax.set_xticks(x, ticks, rotation=45, ha="right")
    ax.grid(axis="x", visible=False)


def stack_legend(fig, ax) -> None:
    """The categories of `ax`'s stacked bars right of the figure, top of the stack first."""
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles[::-1], labels[::-1], loc="outside right upper")


def file_stem(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name)


def save(fig, out_dir: str | Path, stem: str) -> list[Path]:
    """Writes `stem`.pdf and `stem`.png into out_dir, closes the figure, returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / f"{stem}.pdf", out_dir / f"{stem}.png"]
    fig.savefig(paths[0], metadata={"CreationDate": None})  # same bytes for the same results
    fig.savefig(paths[1], dpi=PNG_DPI)
    plt.close(fig)
    return paths
