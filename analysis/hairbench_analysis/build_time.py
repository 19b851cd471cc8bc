"""Build time over primitive count (Section 4.1): build_time.pdf/png and build_time.csv.

One point per build (model × variant × θ): `build_s` (the hierarchy build; primitive generation and
compression are the separate prim_gen_s and compress_s) over `segments`. A least-squares line
per variant, with its R² in the legend and the CSV.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from . import style
from .results import Missing, Results, builds

FIT_COLUMNS = ["variant", "points", "distinct_segments", "slope_s_per_mprim", "intercept_s", "r2",
               "segments_min", "segments_max"]


def fit(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """slope, intercept, R² of y ≈ slope·x + intercept; NaN with fewer than two distinct x."""
    if len(np.unique(x)) < 2:
        return np.nan, np.nan, np.nan
    slope, intercept = np.polyfit(x, y, 1)
    ss_res = float(np.sum((y - (slope * x + intercept)) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    return slope, intercept, 1.0 - ss_res / ss_tot if ss_tot > 0 else np.nan


def points(res: Results) -> pd.DataFrame:
    pts = builds(res.runs).dropna(subset=["segments", "build_s"])
    if pts.empty:
        raise Missing("no builds with both segments and build_s")
    return pts


def fits(res: Results) -> pd.DataFrame:
    out = []
    for variant, g in points(res).groupby("variant", sort=False):
        x, y = g["segments"].to_numpy(float), g["build_s"].to_numpy(float)
        slope, intercept, r2 = fit(x, y)
        out.append([variant, len(g), len(np.unique(x)), slope * 1e6, intercept, r2, x.min(), x.max()])
    return pd.DataFrame(out, columns=FIT_COLUMNS)


def draw(res: Results, table: pd.DataFrame):
    pts = points(res)
    markers = style.model_lines(res.styles)
    fig, ax = style.plt.subplots(figsize=style.SINGLE)
    handles = []
    for _, f in table.iterrows():
        g = pts[pts["variant"] == f["variant"]]
        c = style.color(f["variant"])
        for model, gm in g.groupby("model", sort=False):
            ax.scatter(gm["segments"] / 1e6, gm["build_s"], color=c, marker=markers[model]["marker"], s=18)
        text = style.label(f["variant"])
        if not np.isnan(f["r2"]):
            xs = np.array([f["segments_min"], f["segments_max"]]) / 1e6
            ax.plot(xs, f["slope_s_per_mprim"] * xs + f["intercept_s"], color=c, lw=1)
            text += f": {f['slope_s_per_mprim']:.3g} s/M, R²={f['r2']:.3f}"
        handles.append(Line2D([], [], color=c, label=text))
    handles += [Line2D([], [], color="k", ls="", marker=markers[m]["marker"], label=m) for m in res.models]
    fig.legend(handles=handles, loc="outside right upper")
    ax.set_xlabel("primitives (segments) [millions]")
    ax.set_ylabel("build time [s]")
    ax.set_title("Construction time (build_s)")
    return fig


def run(res: Results, out: Path) -> list[Path]:
    table = fits(res)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv = out / "build_time.csv"
    table.to_csv(csv, index=False)
    return style.save(draw(res, table), out, "build_time") + [csv]
