"""Figure 1: the renders in RESULTS_DIR/renders/*.png side by side (fig1.pdf/png), titled by file
name; renders named after a model come in the run's model order, others after them."""
from __future__ import annotations

from pathlib import Path

from . import style
from .results import RENDERS_DIR, Missing, Results


def run(res: Results, out: Path) -> list[Path]:
    folder = res.dir / RENDERS_DIR
    order = {m: i for i, m in enumerate(res.models)}
    renders = sorted(folder.glob("*.png"), key=lambda p: (order.get(p.stem, len(order)), p.name))
    if not renders:
        raise Missing(f"no {folder}/*.png")
    fig, axes = style.plt.subplots(1, len(renders), figsize=(3.2 * len(renders), 3.4), squeeze=False)
    for ax, path in zip(axes[0], renders):
        ax.imshow(style.plt.imread(path))
        ax.set_title(path.stem)
        ax.axis("off")
    return style.save(fig, out, "fig1")
