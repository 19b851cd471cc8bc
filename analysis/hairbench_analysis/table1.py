"""Table 1: the three hierarchies over Bθ at equal memory and at equal performance, per model.

Equal memory: each variant's coherent and incoherent MRPS at a common memory budget. Equal
performance: each variant's memory at a common coherent MRPS. Both are interpolated linearly
between the two swept θ that bracket the budget (target): scanning from the largest θ down, the
first θ whose value equals it (used alone) or pair of consecutive θ that strictly encloses it.
Memory and MRPS need not be monotonic in θ; with that rule the answer is the one reached with
the coarsest subdivision. Never extrapolated: a value outside a variant's range is an error.
When the sweep built all three at the finest θ within one memory budget (a variant entry's
fit_memory_of, e.g. embree's memory) and no budget is asked for, equal memory is read from
those builds instead, not interpolated; the `equal_memory` column says which (e.g.
"fit_memory_of embree" or "interpolated").

Output: table1.csv (columns below; theta_lo/theta_hi are the equal-memory bracket,
perf_theta_lo/perf_theta_hi the equal-performance one, lo = the smaller θ), and .md and .tex
renderings beside it. Embree's reference row has its one memory and MRPS and no θ.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import style
from .results import BT_TRIO, EMBREE, Missing, Results, ResultsError, at_threads, fit_budget, fitted, per_theta, skipped

COLUMNS = ["model", "variant", "budget_mb", "coh_mrps", "incoh_mrps", "target_mrps", "mem_mb",
           "theta_lo", "theta_hi", "perf_theta_lo", "perf_theta_hi", "equal_memory"]
INTERPOLATED = "interpolated"


def interpolate(sweep: pd.DataFrame, by: str, value: float, at: list[str], what: str):
    """(theta_lo, theta_hi, {column: value}) where column `by` equals `value`; rule in the docstring.

    `sweep` is per_theta's table (largest θ first); `what` names the variant and unit in errors.
    """
    pts = sweep.dropna(subset=[by]).reset_index(drop=True)
    x, theta = pts[by].to_numpy(), pts["theta"].to_numpy()
    if not len(x) or not x.min() <= value <= x.max():
        span = f"[{x.min():.6g}, {x.max():.6g}]" if len(x) else "(no points)"
        raise ResultsError(f"{value:.6g} is outside {what} range {span} over θ "
                          f"{', '.join(f'{t:g}' for t in theta)}")
    for i in range(len(x)):
        if x[i] == value:
            return theta[i], theta[i], {c: pts.at[i, c] for c in at}
        if i + 1 < len(x) and min(x[i], x[i + 1]) < value < max(x[i], x[i + 1]):
            f = (value - x[i]) / (x[i + 1] - x[i])
            lo, hi = sorted((theta[i], theta[i + 1]))
            return lo, hi, {c: pts.at[i, c] + f * (pts.at[i + 1, c] - pts.at[i, c]) for c in at}
    raise AssertionError("unreachable: value lies within the points' range")


def common_value(sweeps: dict[str, pd.DataFrame], by: str, what: str) -> float:
    """The largest value inside every variant's [min, max] of column `by`."""
    ranges = {v: (s[by].min(), s[by].max()) for v, s in sweeps.items()}
    lo, hi = max(r[0] for r in ranges.values()), min(r[1] for r in ranges.values())
    if not lo <= hi:
        raise ResultsError(f"the {what} ranges do not overlap: " + "; ".join(
            f"{v} [{a:.6g}, {b:.6g}]" for v, (a, b) in ranges.items()))
    return hi


def sweeps(runs_t: pd.DataFrame, model: str) -> dict[str, pd.DataFrame]:
    """per_theta of the three variants over Bθ, from rows at one thread count; raises Missing."""
    out = {v: per_theta(runs_t, model, v) for v in BT_TRIO}
    for v, s in out.items():
        if "coherent" not in s or s["theta"].isna().any():
            raise Missing(f"{v} on model {model} has no coherent rows over θ")
        s["incoherent"] = s.get("incoherent", np.nan)
    return out


def _budget_mb(runs_t: pd.DataFrame, model: str, budget: str) -> float:
    """The MB a fit_memory_of column names: "45.0MB", a variant's label, or a share of the
    label's memory ("0.7*embree", config key fit_memory_share)."""
    share, budget = fit_budget(budget)
    if share != 1.0:
        return share * _budget_mb(runs_t, model, budget)
    if budget.endswith("MB"):
        try:
            return float(budget[:-2])
        except ValueError:
            pass  # a label that ends in MB
    return per_theta(runs_t, model, budget)["mem_mb"].iloc[0]


def fits(runs_t: pd.DataFrame, model: str) -> dict | None:
    """Equal memory from builds fitted to one budget (fit_memory_of) that all three variants have,
    as equal_memory gives it, or None. The budget in MB is the named variant's memory on the
    model, or the number the budget gives ("45.0MB")."""
    tables = {v: fitted(runs_t, model, v) for v in BT_TRIO}
    common = [b for b in tables[BT_TRIO[0]]["budget"] if all(b in set(t["budget"]) for t in tables.values())]
    if not common:
        return None
    budget = common[0]
    budget_mb = _budget_mb(runs_t, model, budget)
    out = {}
    for v, t in tables.items():
        r = t[t["budget"] == budget].iloc[0]
        out[v] = {"budget_mb": budget_mb, "coh_mrps": r.get("coherent", np.nan), "incoh_mrps": r.get("incoherent", np.nan),
                  "theta_lo": r["theta"], "theta_hi": r["theta"], "equal_memory": f"fit_memory_of {budget}"}
    return out


def equal_memory(sweeps: dict[str, pd.DataFrame], model: str, budget_mb: float | None = None,
                 fitted_builds: dict | None = None) -> dict:
    """Per variant: budget_mb, coh_mrps, incoh_mrps, theta_lo, theta_hi, equal_memory; from
    fitted_builds (fits()) when given and no budget is asked for."""
    if fitted_builds and budget_mb is None:
        return fitted_builds
    try:
        budget = common_value(sweeps, "mem_mb", "memory [MB]") if budget_mb is None else budget_mb
        out = {}
        for v, s in sweeps.items():
            lo, hi, mrps = interpolate(s, "mem_mb", budget, ["coherent", "incoherent"], f"{v}'s memory [MB]")
            out[v] = {"budget_mb": budget, "coh_mrps": mrps["coherent"], "incoh_mrps": mrps["incoherent"],
                      "theta_lo": lo, "theta_hi": hi, "equal_memory": INTERPOLATED}
        return out
    except ResultsError as e:
        raise ResultsError(f"table1, model {model}, equal memory: {e}") from e


def equal_performance(sweeps: dict[str, pd.DataFrame], model: str, target_mrps: float | None = None) -> dict:
    """Per variant: target_mrps (coherent), mem_mb, perf_theta_lo, perf_theta_hi."""
    try:
        target = common_value(sweeps, "coherent", "coherent MRPS") if target_mrps is None else target_mrps
        out = {}
        for v, s in sweeps.items():
            lo, hi, mem = interpolate(s, "coherent", target, ["mem_mb"], f"{v}'s coherent MRPS")
            out[v] = {"target_mrps": target, "mem_mb": mem["mem_mb"], "perf_theta_lo": lo, "perf_theta_hi": hi}
        return out
    except ResultsError as e:
        raise ResultsError(f"table1, model {model}, equal performance: {e}") from e


def model_rows(runs_t: pd.DataFrame, model: str, budget_mb: float | None = None,
               target_mrps: float | None = None, refs: tuple[str, ...] = (EMBREE,)) -> list[dict]:
    """Table 1's rows of one model from rows at one thread count; raises Missing or ResultsError."""
    s = sweeps(runs_t, model)

    def part(compute_part, explicit: bool) -> dict:
        # A default budget (target) that does not exist for this model leaves that half of its
        # rows empty, with the reason printed; a value the user asked for must exist.
        try:
            return compute_part()
        except ResultsError as e:
            if explicit:
                raise
            skipped(f"table1 {model}", str(e))
            return {v: {} for v in BT_TRIO}

    memory = part(lambda: equal_memory(s, model, budget_mb, fits(runs_t, model)), budget_mb is not None)
    performance = part(lambda: equal_performance(s, model, target_mrps), target_mrps is not None)
    if not any(memory.values()) and not any(performance.values()):
        raise Missing(f"neither an equal-memory budget nor an equal-performance target exists for {model}")
    out = [{"model": model, "variant": v, **memory[v], **performance[v]} for v in BT_TRIO]
    for r in refs:
        try:
            ref = per_theta(runs_t, model, r).iloc[0]
        except Missing:
            continue
        out.append({"model": model, "variant": r, "coh_mrps": ref.get("coherent", np.nan),
                    "incoh_mrps": ref.get("incoherent", np.nan), "mem_mb": ref["mem_mb"]})
    return out


def compute(res: Results, budget_mb: float | None = None, target_mrps: float | None = None,
            threads: int | None = None, models: list[str] | None = None) -> tuple[pd.DataFrame, int]:
    """Table 1 over `models` (default all; those lacking a variant are skipped) and the threads used."""
    runs, threads = at_threads(res.runs, threads)
    out = []
    for model in models or res.models:
        try:
            out += model_rows(runs, model, budget_mb, target_mrps)
        except Missing as e:
            skipped(f"table1 {model}", str(e))
    if not out:
        raise Missing(f"table1: no model has {', '.join(BT_TRIO)} with coherent rows")
    return pd.DataFrame(out, columns=COLUMNS), threads


def _fmt(x: float, spec: str) -> str:
    return "" if pd.isna(x) else format(x, spec)


def _thetas(lo: float, hi: float) -> str:
    if pd.isna(lo):
        return ""
    return f"{lo:g}" if lo == hi else f"{lo:g}–{hi:g}"


HEADER = ["model", "variant", "budget [MB]", "coh./incoh. [MRPS]", "θ", "target [MRPS]", "memory [MB]", "θ"]


def _fit_mark(r: pd.Series) -> str:
    how = r.get("equal_memory")
    return f" ({how})" if isinstance(how, str) and how.startswith("fit_memory_of") else ""


def _cells(r: pd.Series, name: str) -> list[str]:
    mb, mrps = ".4g", ".2f"  # MB to 4 digits at any model size
    return [r["model"], name, _fmt(r["budget_mb"], mb), f"{_fmt(r['coh_mrps'], mrps)} / {_fmt(r['incoh_mrps'], mrps)}",
            _thetas(r["theta_lo"], r["theta_hi"]) + _fit_mark(r), _fmt(r["target_mrps"], mrps), _fmt(r["mem_mb"], mb),
            _thetas(r["perf_theta_lo"], r["perf_theta_hi"])]


def markdown(table: pd.DataFrame, threads: int) -> str:
    lines = [f"Table 1: equal memory (MRPS at the budget) | equal performance (memory at the coherent "
             f"target). MRPS at {threads} threads, medians over repetitions; MB = 10^6 bytes; θ: the "
             "swept θ interpolated between, or, marked (fit_memory_of …), the θ the sweep fitted to "
             "that budget with real builds, read without interpolation.", "",
             "| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    lines += ["| " + " | ".join(_cells(r, style.label(r["variant"]))) + " |" for _, r in table.iterrows()]
    return "\n".join(lines) + "\n"


def latex(table: pd.DataFrame, threads: int) -> str:
    header = [h.replace("θ", r"$\theta$") for h in HEADER]
    lines = [f"% Table 1 from hairbench results: MRPS at {threads} threads; MB = 10^6 bytes.",
             r"\begin{tabular}{llrrlrrl}", r"\toprule",
             r" & & \multicolumn{3}{c}{equal memory} & \multicolumn{3}{c}{equal performance} \\",
             r"\cmidrule(lr){3-5}\cmidrule(lr){6-8}", " & ".join(header) + r" \\", r"\midrule"]
    previous = None
    for _, r in table.iterrows():
        if previous is not None and r["model"] != previous:
            lines.append(r"\midrule")
        previous = r["model"]
        cells = _cells(r, style.tex_label(r["variant"]))
        cells = [c if i == 1 else c.replace("_", r"\_").replace("–", "--") for i, c in enumerate(cells)]
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


def run(res: Results, out_file: Path, budget_mb: float | None = None, target_mrps: float | None = None,
        threads: int | None = None, models: list[str] | None = None) -> list[Path]:
    table, threads = compute(res, budget_mb, target_mrps, threads, models)
    out_file = Path(out_file)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    paths = [out_file, out_file.with_suffix(".md"), out_file.with_suffix(".tex")]
    table.to_csv(paths[0], index=False)
    paths[1].write_text(markdown(table, threads))
    paths[2].write_text(latex(table, threads))
    return paths
