"""Thread scaling case by case and round by round (scaling.md, scaling.pdf/png).

A sweep with 1 thread and more in its `threads` times repetition i at every thread count one
after the other, so each pass at the most threads has a 1-thread pass seconds from it: their
ratio is one reading of the scaling. Per case (model, variant, θ, ray kind) the table gives each
round's median of those ratios with its smallest and largest, then the median over all rounds'
passes; the figure draws every pass's ratio. Where one case's rounds disagree by more than
the variants of one round do, the machine, not the variant, sets the figure.
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from . import style
from .results import Missing, Results, cpu_name

CASE = ["model", "variant", "theta", "fit_memory_of", "ray_kind"]


def pass_ratios(rows: pd.DataFrame, most: int, keys: list[str]) -> pd.DataFrame:
    """Per row of keys, MRPS at `most` threads over MRPS at 1 thread, as "ratio"."""
    one = rows[rows["threads"] == 1].set_index(keys)["mrps"]
    many = rows[rows["threads"] == most].set_index(keys)["mrps"]
    return (many / one).dropna().reset_index(name="ratio")


def most_threads(rows: pd.DataFrame) -> int:
    """The most threads of the rows, which must also hold 1-thread rows."""
    threads = sorted(int(t) for t in rows["threads"].unique())
    if len(threads) < 2 or threads[0] != 1:
        raise Missing(f"needs rows at 1 thread and more; the run has {threads}")
    return threads[-1]


def by_pass(res: Results) -> pd.DataFrame:
    """Every pass's ratio with its case and round (1 for a single run)."""
    reps = res.reps if "round" in res.reps.columns else res.reps.assign(round=1)
    out = pass_ratios(reps, most_threads(res.reps), CASE + ["round", "rep"])
    out["theta"] = out["theta"].astype(float)
    return out


def _case_name(case: tuple) -> str:
    model, variant, theta, fit, kind = case
    at = "" if pd.isna(theta) else f" θ={theta:g}" + (f" (fit_memory_of {fit})" if fit else "")
    return f"{model} {variant}{at} {kind}"


def table(res: Results) -> list[str]:
    ratios = by_pass(res)
    most = most_threads(res.reps)
    rounds = sorted(ratios["round"].unique())
    cpus = res.meta.get("round_cpus") or [cpu_name(res.meta.get("cpu"))]
    lines = [f"# Thread scaling: {most} threads over 1, pass by pass", "",
             f"{res.dir}; {len(rounds)} round(s); CPU: {'; '.join(sorted(set(c or '?' for c in cpus)))}. "
             f"Each cell: the median of a round's pass-by-pass ratios [smallest–largest]; \"all\" is the "
             f"median over every round's passes; \"spread\" the largest round's median less the smallest's.", "",
             "| case | " + " | ".join(f"round {r}" for r in rounds) + " | all | spread |",
             "|---|" + "---:|" * (len(rounds) + 2)]
    for case, g in ratios.groupby(CASE, dropna=False, sort=False):
        medians = g.groupby("round")["ratio"].median()
        cells = []
        for r in rounds:
            x = g.loc[g["round"] == r, "ratio"]
            cells.append(f"{x.median():.2f} [{x.min():.2f}–{x.max():.2f}]" if len(x) else "")
        lines.append(f"| {_case_name(case)} | " + " | ".join(cells) +
                     f" | {g['ratio'].median():.2f} | {medians.max() - medians.min():.2f} |")
    return lines + [""]


def draw(res: Results, target: float | None = None):
    ratios = by_pass(res)
    groups = list(ratios.groupby(CASE, dropna=False, sort=False))
    rounds = sorted(ratios["round"].unique())
    fig, ax = style.plt.subplots(figsize=(style.SINGLE[0], 0.35 * len(groups) + 1.2))
    # A pass far out of line (a 1-thread pass in a slow spell) would squeeze the rest: the axis
    # ends at 1.25x linear, and such passes are drawn at its edge as triangles.
    most = most_threads(res.reps)
    hi = 1.25 * most
    for k, r in enumerate(rounds):
        offset = (k - (len(rounds) - 1) / 2) * 0.15
        color = style.OTHER_COLORS[k % len(style.OTHER_COLORS)]
        for i, (_, g) in enumerate(groups):
            x = g.loc[g["round"] == r, "ratio"]
            ax.scatter(x[x <= hi], [i + offset] * int((x <= hi).sum()), s=9, color=color,
                       label=f"round {r}" if i == 0 else None)
            ax.scatter([hi] * int((x > hi).sum()), [i + offset] * int((x > hi).sum()), s=14, marker=">",
                       color=color)
    ax.set_xlim(min(1.0, ratios["ratio"].min() - 0.05), hi * 1.02)
    ax.axvline(most, color="0.6", linestyle="--", linewidth=0.8, label="linear")
    if target is not None:
        ax.axvline(target, color="#d62728", linestyle=":", linewidth=1.0, label=f"target {target:g}x")
    ax.set_yticks(range(len(groups)), [_case_name(case) for case, _ in groups], fontsize=6)
    ax.invert_yaxis()
    ax.set_xlabel(f"MRPS at {most} threads / MRPS at 1 thread, pass by pass")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
    return fig


def run(res: Results, out: Path, target: float | None = None) -> list[Path]:
    """scaling.md and the figure into out; `target`, a ratio to mark (issue #27's 1.8x)."""
    out.mkdir(parents=True, exist_ok=True)
    md = out / "scaling.md"
    md.write_text("\n".join(table(res)))
    return [md] + style.save(draw(res, target), out, "scaling")
