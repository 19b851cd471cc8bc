"""The performance targets of issue #7 on a run of configs/bench.json, PASS / FAIL with ratios.

1. Quant(Bθ) at its best θ reaches >= 1.3x embree's MRPS on curly and fur, both ray kinds, with
   mem_total no larger than embree's (the best θ among those that satisfy the memory bound; where
   the sweep fitted Quant(Bθ) builds to embree's memory, fit_memory_of: embree, only those).
2. Woop(B) reaches >= 0.8x embree's MRPS on every model and ray kind.
   In 1 and 2 every row of the variant counts, whatever its label: a run may hold it at several
   leaf sizes (variants[].leaf_size), with boxed leaves (option leaf = boxes or obbs) and 8-wide
   nodes (option width = 8), our extensions of the paper's layout, and the best configuration is
   named with its leaf size, leaf layout and width.
3. Quant(Bθ) built at the smallest θ of each model costs <= 1.5x embree's build seconds per
   primitive (build_s + prim_gen_s + compress_s over `segments`; embree's over its curves) at the
   same threads, and its build's peak memory (build_peak_mem) is < 3x the finished mem_total.
   Over several rounds, the median of the rounds' own ratios (each round builds both once).
4. The most threads in the run trace >= 1.8x faster than one thread, for every variant (every
   model, θ and ray kind): reported as the smallest ratio per variant, each ratio the median of
   the pass-by-pass ratios (repetition i at each thread count, timed one after the other).

All ratios are between rows of one run, MRPS are medians over repetitions. Where the run timed
embree beside every variant (config key paired_with: embree), the ratios of 1 and 2 are the
medians of the pass-by-pass ratios to embree's pass beside each, and the best configuration is
chosen by them. Writes bench.md, which ends with what limits targets 1 and 2: the rows they chose
and embree's, with their counters per ray (per_ray).
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from .results import EMBREE, QUANT_BT, RAY_KINDS, WOOP_B, Missing, Results, at_threads, builds

QUANT_OVER_EMBREE = 1.3
WOOP_OVER_EMBREE = 0.8
BUILD_PER_PRIM = 1.5
BUILD_PEAK = 3.0
SCALING = 1.8


def _mrps(runs_t: pd.DataFrame, model: str, variant: str, kind: str, by: str = "variant") -> pd.DataFrame:
    """The rows of `variant` (by label; by="base_variant": under any label, e.g. other leaf sizes)."""
    sel = runs_t[(runs_t["model"] == model) & (runs_t[by] == variant) & (runs_t["ray_kind"] == kind)]
    if sel.empty:
        raise Missing(f"no {kind} rows of {variant} on {model}")
    return sel


def _name(row: pd.Series) -> str:
    """The row's label, with its leaf size when it is not the plain variant, "boxed leaves" when
    its leaves carry per-segment boxes (option leaf = boxes or obbs), "8-wide" for 8-wide
    nodes (option width = 8) and "framed quantized nodes" for quantized nodes that keep their
    own frame (option quant_frame = own): our extensions of the paper's layout."""
    options = str(row.get("options", "")).replace(" ", "")
    leaf = {'"leaf":"boxes"': ", boxed leaves", '"leaf":"obbs"': ", oriented leaf boxes"}
    extension = next((name for key, name in leaf.items() if key in options), "")
    if '"width":8' in options:
        extension += ", 8-wide"
    if '"quant_frame":"own"' in options:
        extension += ", framed quantized nodes"
    if row["variant"] == row["base_variant"] and not extension:
        return row["variant"]
    return f"{row['variant']} (leaf size {int(row['leaf_size'])}{extension})"


def _over_embree(row: pd.Series, e: pd.Series) -> tuple[float, str]:
    """The row's MRPS over embree's and how it was taken: with embree timed beside it
    (paired_with), the median of the pass-by-pass ratios, against embree's passes beside it;
    else the ratio of the two rows' medians."""
    if row.get("paired_variant") == EMBREE and pd.notna(row.get("paired_ratio")):
        return row["paired_ratio"], f"embree beside it {row['paired_mrps']:.2f} MRPS"
    return row["mrps"] / e["mrps"], f"embree {e['mrps']:.2f} MRPS"


def _best_over_embree(rows: pd.DataFrame, e: pd.Series) -> tuple[pd.Series, float, str]:
    ratios = [_over_embree(r, e) for _, r in rows.iterrows()]
    i = max(range(len(ratios)), key=lambda k: ratios[k][0])
    return rows.iloc[i], ratios[i][0], ratios[i][1]


def _times(r: float, target: float) -> str:
    """A ratio as "0.75x", with more decimals where two would round it onto the target it misses."""
    digits = 2
    while r < target and float(f"{r:.{digits}f}") >= target and digits < 6:
        digits += 1
    return f"{r:.{digits}f}x"


def _verdict(ok: bool | None) -> str:
    return "CANNOT JUDGE" if ok is None else ("PASS" if ok else "FAIL")


def _best_quant(runs_t: pd.DataFrame, m: str, kind: str, e: pd.Series) -> tuple[pd.Series, float, str] | None:
    """Target 1's choice: the Quant(Bθ) row (any θ and configuration) within embree's memory with
    the best ratio to embree, or None when no θ fits. Where the sweep fitted Quant(Bθ) builds to
    embree's memory (fit_memory_of embree), only those are chosen from: equal memory as built."""
    q = _mrps(runs_t, m, QUANT_BT, kind, by="base_variant")
    fits = q[q["mem_total"] <= e["mem_total"]]
    if (fits["fit_memory_of"] == EMBREE).any():
        fits = fits[fits["fit_memory_of"] == EMBREE]
    return None if fits.empty else _best_over_embree(fits, e)


def _best_woop(runs_t: pd.DataFrame, m: str, kind: str, e: pd.Series) -> tuple[pd.Series, float, str]:
    """Target 2's choice: the Woop(B) row (any configuration) with the best ratio to embree."""
    return _best_over_embree(_mrps(runs_t, m, WOOP_B, kind, by="base_variant"), e)


def target1(runs_t: pd.DataFrame, models: list[str]) -> list[tuple[bool | None, str]]:
    out = []
    for m in models:
        for kind in RAY_KINDS:
            try:
                e = _mrps(runs_t, m, EMBREE, kind).iloc[0]
                best = _best_quant(runs_t, m, kind, e)
            except Missing as err:
                out.append((None, f"{m} {kind}: {err}"))
                continue
            if best is None:
                out.append((False, f"{m} {kind}: no θ of {QUANT_BT} within embree's {e['mem_total'] / 1e6:.2f} MB"))
                continue
            q, r, against = best
            out.append((r >= QUANT_OVER_EMBREE,
                        f"{m} {kind}: {_name(q)}{_theta(q)} {q['mrps']:.2f} MRPS "
                        f"({q['mem_total'] / 1e6:.2f} MB) vs {against} "
                        f"({e['mem_total'] / 1e6:.2f} MB): {_times(r, QUANT_OVER_EMBREE)} (target {QUANT_OVER_EMBREE}x)"))
    return out


def target2(runs_t: pd.DataFrame, models: list[str]) -> list[tuple[bool | None, str]]:
    out = []
    for m in models:
        for kind in RAY_KINDS:
            try:
                e = _mrps(runs_t, m, EMBREE, kind).iloc[0]
                w, r, against = _best_woop(runs_t, m, kind, e)
            except Missing as err:
                out.append((None, f"{m} {kind}: {err}"))
                continue
            out.append((r >= WOOP_OVER_EMBREE, f"{m} {kind}: {_name(w)} {w['mrps']:.2f} MRPS vs {against}: "
                                              f"{_times(r, WOOP_OVER_EMBREE)} (target {WOOP_OVER_EMBREE}x)"))
    return out


PER_RAY = [("AABB", "visits_aabb"), ("quant.", "visits_quant"), ("OBB", "visits_obb"), ("leaves", "visits_leaf"),
           ("segments reached", "segment_tests"), ("curves loaded", "segment_loads"), ("pieces", "piece_tests")]


def _chosen(runs_t: pd.DataFrame, m: str, kind: str):
    """Embree's row and the (title, (row, ratio, how)) targets 2 and 1 chose on model m and ray
    kind (Quant(Bθ)'s choice None when no θ fits), or None without embree's or Woop(B)'s rows."""
    try:
        e = _mrps(runs_t, m, EMBREE, kind).iloc[0]
        return e, [("Woop(B)", _best_woop(runs_t, m, kind, e)), ("Quant(Bθ)", _best_quant(runs_t, m, kind, e))]
    except Missing:
        return None


def _theta(row: pd.Series) -> str:
    fit = f" (fit_memory_of {row['fit_memory_of']})" if row.get("fit_memory_of") else ""
    return "" if pd.isna(row["theta"]) else f" θ={row['theta']:g}{fit}"


def per_ray(runs_t: pd.DataFrame, models: list[str]) -> list[str]:
    """What limits targets 1 and 2, as a markdown table: for each model and ray kind the rows the
    two targets chose and embree's, with memory, MRPS, the ratio to embree and the counters per
    ray (nodes visited by type, leaves, segments reached, curves loaded, pieces tested; embree
    counts none)."""
    head = "| model, rays | configuration | memory | MRPS | vs embree | " + " | ".join(n for n, _ in PER_RAY) + " |"
    lines = [head, "|" + "---|" * 2 + "---:|" * (3 + len(PER_RAY))]
    for m in models:
        for kind in RAY_KINDS:
            found = _chosen(runs_t, m, kind)
            if found is None:
                continue
            e, chosen = found
            where = f"{m} {kind}"
            for title, best in chosen:
                if best is None:
                    continue
                row, r, _ = best
                counts = " | ".join(f"{row[c] / row['rays']:.1f}" for _, c in PER_RAY)
                lines.append(f"| {where} | {title}: {_name(row)}{_theta(row)} | {row['mem_total'] / 1e6:.1f} MB | "
                             f"{row['mrps']:.2f} | {r:.2f}x | {counts} |")
                where = ""
            lines.append(f"| {where} | embree | {e['mem_total'] / 1e6:.1f} MB | {e['mrps']:.2f} | 1 | "
                         + " | ".join("" for _ in PER_RAY) + " |")
    return lines


STRUCTURE = [("AABB nodes", "nodes_aabb"), ("quant. nodes", "nodes_quant"), ("OBB nodes", "nodes_obb"),
             ("leaves", "leaves")]


def _count(row: pd.Series, column: str) -> str:
    return f"{int(row[column]):,}" if column in row and pd.notna(row[column]) else ""


def structure(runs_t: pd.DataFrame, models: list[str]) -> list[str]:
    """The structures behind the per-ray table, from the build statistics: for each model the
    configurations targets 1 and 2 chose (with the ray kinds that chose them) and embree's own
    counts (Embree reports its axis-aligned and oriented nodes and its leaves; it has no
    quantized nodes), primitives per leaf, and the memory of nodes and leaves beside the curves'."""
    head = ("| model | configuration | primitives | " + " | ".join(n for n, _ in STRUCTURE)
            + " | primitives per leaf | nodes and leaves | curves |")
    lines = [head, "|" + "---|" * 2 + "---:|" * (len(STRUCTURE) + 4)]

    def line(where: str, name: str, row: pd.Series) -> str:
        prims = int(row["segments"])
        per_leaf = f"{prims / row['leaves']:.1f}" if pd.notna(row.get("leaves")) and row["leaves"] > 0 else ""
        curves = row.get("mem_curves", 0.0)
        curves = 0.0 if pd.isna(curves) else curves
        return (f"| {where} | {name} | {prims:,} | " + " | ".join(_count(row, c) for _, c in STRUCTURE)
                + f" | {per_leaf} | {(row['mem_total'] - curves) / 1e6:.1f} MB | {curves / 1e6:.1f} MB |")

    for m in models:
        chosen: dict[tuple, tuple[str, pd.Series, list[str]]] = {}
        e = None
        for kind in RAY_KINDS:
            found = _chosen(runs_t, m, kind)
            if found is None:
                continue
            e, picks = found
            for title, best in picks:
                if best is None:
                    continue
                row = best[0]
                key = (row["variant"], None if pd.isna(row["theta"]) else row["theta"])
                chosen.setdefault(key, (title, row, []))[2].append(kind)
        if e is None:
            continue
        where = m
        for title, row, kinds in chosen.values():
            lines.append(line(where, f"{title}: {_name(row)}{_theta(row)} ({', '.join(kinds)})", row))
            where = ""
        lines.append(line(where, "embree (its own build statistics)", e))
    return lines


def _build_per_prim(r: pd.Series) -> float:
    """Build seconds per primitive, in µs: build_s + prim_gen_s + compress_s over `segments`."""
    return (r["build_s"] + r["prim_gen_s"] + r["compress_s"]) / r["segments"] * 1e6


def _pick_builds(b: pd.DataFrame, m: str) -> tuple[pd.Series, pd.Series] | None:
    """Quant(Bθ)'s build at the smallest θ of model m and embree's, or None."""
    q = b[(b["model"] == m) & (b["variant"] == QUANT_BT)]
    e = b[(b["model"] == m) & (b["variant"] == EMBREE)]
    if q.empty or e.empty:
        return None
    return q.loc[q["theta"].idxmin()], e.iloc[0]


def target3(runs: pd.DataFrame, models: list[str], reps: pd.DataFrame | None = None) -> list[tuple[bool | None, str]]:
    """Each round builds every structure once. With several rounds (`reps` carries `round`), the
    ratio is the median of the rounds' own ratios, each of two builds timed in one sweep, so a
    slow spell of the machine during one round's build of one of them decides less; the
    per-round ratios are listed."""
    out = []
    b = builds(runs)
    rounds = []
    if reps is not None and "round" in reps.columns and reps["round"].nunique() > 1:
        rounds = [builds(g) for _, g in reps.groupby("round", sort=True)]
    for m in models:
        picked = _pick_builds(b, m)
        if picked is None:
            out.append((None, f"{m}: needs {QUANT_BT} and embree builds"))
            continue
        q, e = picked
        per_round = [_build_per_prim(p[0]) / _build_per_prim(p[1])
                     for p in (_pick_builds(r, m) for r in rounds) if p is not None]
        if per_round:
            ratio = float(pd.Series(per_round).median())
            pooled = " (pooled medians)"
            how = f", median of {len(per_round)} rounds' ratios ({', '.join(f'{x:.2f}' for x in per_round)})"
        else:
            ratio, pooled, how = _build_per_prim(q) / _build_per_prim(e), "", ""
        line = (f"{m}: {QUANT_BT} θ={q['theta']:g} {_build_per_prim(q):.3f} µs per primitive ({int(q['segments'])} "
                f"segments) vs embree {_build_per_prim(e):.3f} µs ({int(e['segments'])} curves){pooled}, "
                f"{int(q['build_threads'])} threads: {ratio:.2f}x{how} (target ≤ {BUILD_PER_PRIM}x)")
        ok = ratio <= BUILD_PER_PRIM
        if "build_peak_mem" in q and pd.notna(q["build_peak_mem"]):
            peak = q["build_peak_mem"] / q["mem_total"]
            line += f"; build peak {q['build_peak_mem'] / 1e6:.1f} MB = {peak:.2f}x the structure (target < {BUILD_PEAK}x)"
            ok = ok and peak < BUILD_PEAK
        else:
            line += "; no build_peak_mem in the run"
        out.append((ok, line))
    return out


def _scaling(rows: pd.DataFrame, most: int, keys: list[str]) -> pd.DataFrame:
    """Per row of keys, MRPS at `most` threads over MRPS at 1 thread, as "ratio"."""
    one = rows[rows["threads"] == 1].set_index(keys)["mrps"]
    many = rows[rows["threads"] == most].set_index(keys)["mrps"]
    return (many / one).dropna().reset_index(name="ratio")


def target4(runs: pd.DataFrame, reps: pd.DataFrame | None = None) -> list[tuple[bool | None, str]]:
    """Given the repetitions (`reps`, as report() does), each row's ratio is the median of the
    pass-by-pass ratios: the sweep times repetition i at every thread count one after the other,
    so pass i at the most threads and pass i at one thread ran seconds apart, and a drift of the
    machine between them is smaller than across the whole row. Over several rounds, the smallest
    case also lists its rounds' own medians: a slow spell of one core, which slows the 2-thread
    passes only, shows as one round below the others. Called without them, the ratio of the rows'
    medians."""
    threads = sorted(int(t) for t in runs["threads"].unique())
    if len(threads) < 2 or threads[0] != 1:
        return [(None, f"needs rows at 1 thread and more; the run has {threads}")]
    most = threads[-1]
    keys = ["model", "variant", "theta", "fit_memory_of", "ray_kind"]
    by_pass = None
    if reps is not None and "rep" in reps.columns:
        rounds = ["round"] if "round" in reps.columns and reps["round"].nunique() > 1 else []
        by_pass = _scaling(reps, most, keys + rounds + ["rep"])
        ratio = by_pass.groupby(keys, dropna=False, sort=False)["ratio"].median().reset_index()
        how = "pass by pass"
    else:
        ratio = _scaling(runs, most, keys)
        how = "rows' medians"
    out = []
    for v, g in ratio.groupby("variant", sort=False):
        worst = g.loc[g["ratio"].idxmin()]
        theta = _theta(worst)
        per_round = ""
        if by_pass is not None and "round" in by_pass.columns:
            case = by_pass
            for k in keys:
                case = case[case[k].isna()] if pd.isna(worst[k]) else case[case[k] == worst[k]]
            medians = case.groupby("round", sort=True)["ratio"].median()
            per_round = "; rounds " + ", ".join(f"{x:.2f}" for x in medians)
        out.append((worst["ratio"] >= SCALING, f"{v}: {most} threads / 1 thread ({how}), smallest {_times(worst['ratio'], SCALING)} "
                                              f"({worst['model']}{theta} {worst['ray_kind']}{per_round}), median "
                                              f"{g['ratio'].median():.2f}x (target {SCALING}x)"))
    return out


def report(res: Results) -> str:
    runs_t, threads = at_threads(res.runs)
    styled = res.models_with_style("curly") + res.models_with_style("fur")
    sections = [
        (f"1. Quant(Bθ) ≥ {QUANT_OVER_EMBREE}x embree at no more memory (curly, fur; {threads} threads)",
         target1(runs_t, styled)),
        (f"2. Woop(B) ≥ {WOOP_OVER_EMBREE}x embree ({threads} threads)", target2(runs_t, res.models)),
        (f"3. Quant(Bθ) build ≤ {BUILD_PER_PRIM}x embree per primitive, peak < {BUILD_PEAK}x the structure",
         target3(res.runs, res.models, res.reps)),
        (f"4. thread scaling ≥ {SCALING}x", target4(res.runs, res.reps)),
    ]
    rounds = res.meta.get("rounds")
    where = f"{res.dir} ({len(rounds)} rounds: {', '.join(rounds)}; each row's median over all their " \
            f"repetitions; ratios as each target says)" if isinstance(rounds, list) else str(res.dir)
    lines = [f"# Performance targets (issue #7) on {where}", ""]
    for title, checks in sections:
        oks = [None if ok is None else bool(ok) for ok, _ in checks]  # numpy bools are not False
        overall = None if not checks or all(o is None for o in oks) else all(o is not False for o in oks)
        lines += [f"## {_verdict(overall)}: {title}", ""]
        lines += [f"- **{_verdict(ok)}**: {text}" for ok, (_, text) in zip(oks, checks)] + [""]
    lines += ["## Per ray: the rows targets 1 and 2 chose, and embree's", "",
              f"{threads} threads; MRPS the rows' medians, the ratio as targets 1 and 2 take it; "
              "counters per ray (nodes visited by type, leaves, segments reached, curves loaded, pieces).", ""]
    lines += per_ray(runs_t, res.models) + [""]
    lines += ["## Structures: the builds of those rows, and embree's", "",
              "From the build statistics: inner nodes by type, leaves, primitives (segments, or curves) per "
              "leaf, and memory without the curves beside the curves'.", ""]
    lines += structure(runs_t, res.models) + [""]
    return "\n".join(lines)


def run(res: Results, out: Path) -> list[Path]:
    text = report(res)
    print(text)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "bench.md"
    path.write_text(text)
    return [path]
