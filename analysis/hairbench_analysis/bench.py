"""The performance targets of issue #27 (and #7's Woop(B) floor) on runs of configs/bench.json.

1. Speed at no more memory: Quant(Bθ) at its best θ and configuration reaches >= 1.3x embree's
   MRPS on every model, both ray kinds, with mem_total no larger than embree's (where the sweep
   fitted Quant(Bθ) builds to embree's memory or a share of it, fit_memory_of: embree, only those).
   θ → ∞ counts too: Quant(B) (quant-b, the input curves not pre-subdivided) in any configuration,
   for on straight real strands subdividing costs more than it culls.
1b. Where the run also has embree tracing 8-ray packets (option packets), target 1's choices
   against that row: the same >= 1.3x, on the ratio of the two rows' medians (embree's single
   rays are the ones timed beside each pass).
2. Memory at no less speed: on every model one configuration of ours (any variant, θ, leaf and
   width) within 0.7x embree's mem_total matches embree's MRPS (>= 1.0x) on both ray kinds.
3. The mechanism: L2 misses per ray at or below embree's on the curly and fur models'
   incoherent rays, from callgrind (scripts/count-instructions over the rows targets 1 and 2
   chose, written by scripts/bench as cache.csv), with instructions per ray beside them.
4. Quant(Bθ) built at the smallest θ of each model costs <= 1.5x embree's build seconds per
   primitive (build_s + prim_gen_s + compress_s over `segments`; embree's over its curves) at the
   same threads, and its build's peak memory (build_peak_mem) is < 3x the finished mem_total.
   Over several rounds, the median of the rounds' own ratios (each round builds both once).
5. The most threads in the run trace >= 1.8x faster than one thread, for every variant (every
   model, θ and ray kind): reported as the smallest ratio per variant, each ratio the median of
   the pass-by-pass ratios (repetition i at each thread count, timed one after the other).
6. Woop(B) reaches >= 0.8x embree's MRPS on every model and ray kind (issue #7).
   In 1, 2 and 6 every row of a variant counts, whatever its label: a run may hold it at several
   leaf sizes (variants[].leaf_size), with boxed leaves (option leaf = boxes or obbs) and 8-wide
   nodes (option width = 8), our extensions of the paper's layout, and the best configuration is
   named with its leaf size, leaf layout and width.

All ratios are between rows of one run, MRPS are medians over repetitions. Where the run timed
embree beside every variant (config key paired_with: embree), the ratios of 1, 2 and 6 are the
medians of the pass-by-pass ratios to embree's pass beside each, and the best configuration is
chosen by them; each such ratio is printed with its 95 % interval over the passes
(results.median_interval), so that a verdict within the passes' spread of its target reads as
one. Writes bench.md, which ends with what limits targets 1 and 2: the rows they chose and
embree's, with their counters per ray (per_ray).
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import pandas as pd

from . import style
from .scaling import CASE, most_threads, pass_ratios
from .results import (EMBREE, QUANT_B, QUANT_BT, RAY_KINDS, WOOP_B, Missing, Results, at_threads, builds, cpu_name,
                      fit_budget)

QUANT_OVER_EMBREE = 1.3
MEMORY_SHARE = 0.7
SPEED_AT_LESS_MEMORY = 1.0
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
    its leaves carry per-segment boxes (option leaf = boxes, obbs or axis-obbs), "8-wide" for 8-wide
    nodes (option width = 8) and "framed quantized nodes" for quantized nodes that keep their
    own frame (option quant_frame = own), "nodes filled to k" where the builder split children
    of more than k primitives into a node's free slots (option fill, with its fill_cost),
    "quantized OBB nodes" for OBB nodes of one rotation and 8-bit child boxes (option
    obb_node = quantized): our extensions of the paper's layout; "k rays in turn" where a thread
    traced k rays' walks in turn (option rays_in_turn), our extension of its traversal."""
    options = str(row.get("options", "")).replace(" ", "")
    leaf = {'"leaf":"boxes"': ", boxed leaves", '"leaf":"obbs"': ", oriented leaf boxes",
            '"leaf":"axis-obbs"': ", axis-coded oriented leaf boxes"}
    extension = next((name for key, name in leaf.items() if key in options), "")
    if '"width":8' in options:
        extension += ", 8-wide"
    if '"quant_frame":"own"' in options:
        extension += ", framed quantized nodes"
    fill = re.search(r'"fill":(\d+)', options)
    if fill and int(fill.group(1)) > 0:
        cost = re.search(r'"fill_cost":(\d+)', options)
        extension += f", nodes filled to {fill.group(1)}" + (f" (leaf cost {cost.group(1)})" if cost else "")
    if '"obb_node":"quantized"' in options:
        extension += ", quantized OBB nodes"
    turn = re.search(r'"rays_in_turn":(\d+)', options)
    if turn and int(turn.group(1)) > 1:
        extension += f", {turn.group(1)} rays in turn"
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


def _paired_interval(row: pd.Series) -> tuple[float, float] | None:
    """Where the row's passes were paired with embree's: the 95 % interval of their ratios'
    median (results.median_interval); else None."""
    lo, hi = row.get("paired_ratio_lo"), row.get("paired_ratio_hi")
    if row.get("paired_variant") != EMBREE or pd.isna(lo) or pd.isna(hi):
        return None
    return lo, hi


def _spread(row: pd.Series, target: float) -> str:
    """The row's paired interval (_paired_interval), and whether the target lies in it, so that
    a verdict the passes' spread could turn reads as such."""
    interval = _paired_interval(row)
    if interval is None:
        return ""
    lo, hi = interval
    within = "; the target lies in it" if lo < target <= hi else ""
    return f" [passes {lo:.2f}–{hi:.2f}{within}]"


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
    embree's memory or a share of it (fit_memory_of embree, 0.7*embree), only fitted rows are
    chosen from: memory as built, not a θ list's. Quant(B) rows (θ → ∞) within the memory count
    beside them, when the run has any."""
    q = _mrps(runs_t, m, QUANT_BT, kind, by="base_variant")
    fits = q[q["mem_total"] <= e["mem_total"]]
    fitted = fits["fit_memory_of"].fillna("").astype(str).map(lambda b: fit_budget(b)[1] == EMBREE)
    if fitted.any():
        fits = fits[fitted]
    try:
        b = _mrps(runs_t, m, QUANT_B, kind, by="base_variant")
        fits = pd.concat([fits, b[b["mem_total"] <= e["mem_total"]]])
    except Missing:
        pass
    return None if fits.empty else _best_over_embree(fits, e)


def _best_woop(runs_t: pd.DataFrame, m: str, kind: str, e: pd.Series) -> tuple[pd.Series, float, str]:
    """Target 2's choice: the Woop(B) row (any configuration) with the best ratio to embree."""
    return _best_over_embree(_mrps(runs_t, m, WOOP_B, kind, by="base_variant"), e)


def _target1_choices(runs_t: pd.DataFrame, models: list[str]):
    """Per model and ray kind, target 1's choice: (m, kind, embree's row, _best_quant's result,
    None), or (m, kind, None, None, the Missing error) where a row it needs is missing."""
    for m in models:
        for kind in RAY_KINDS:
            try:
                e = _mrps(runs_t, m, EMBREE, kind).iloc[0]
                yield m, kind, e, _best_quant(runs_t, m, kind, e), None
            except Missing as err:
                yield m, kind, None, None, err


def target1(runs_t: pd.DataFrame, models: list[str]) -> list[tuple[bool | None, str]]:
    out = []
    for m, kind, e, best, err in _target1_choices(runs_t, models):
        if err is not None:
            out.append((None, f"{m} {kind}: {err}"))
            continue
        if best is None:
            out.append((False, f"{m} {kind}: no θ of {QUANT_BT} within embree's {e['mem_total'] / 1e6:.2f} MB"))
            continue
        q, r, against = best
        out.append((r >= QUANT_OVER_EMBREE,
                    f"{m} {kind}: {_name(q)}{_theta(q)} {q['mrps']:.2f} MRPS "
                    f"({q['mem_total'] / 1e6:.2f} MB) vs {against} "
                    f"({e['mem_total'] / 1e6:.2f} MB): {_times(r, QUANT_OVER_EMBREE)}{_spread(q, QUANT_OVER_EMBREE)} "
                    f"(target {QUANT_OVER_EMBREE}x)"))
    return out


def _packets(runs_t: pd.DataFrame, m: str, kind: str) -> pd.Series | None:
    """Embree's row tracing 8-ray packets (rtcIntersect8; option packets) on m, or None."""
    sel = runs_t[(runs_t["model"] == m) & (runs_t["ray_kind"] == kind) & (runs_t["base_variant"] == EMBREE)]
    sel = sel[sel["options"].fillna("").astype(str).str.replace(" ", "").str.contains('"packets":true', regex=False)]
    return None if sel.empty else sel.iloc[0]


def target1_packets(runs_t: pd.DataFrame, models: list[str]) -> list[tuple[bool | None, str]]:
    """Target 1's choices against embree's 8-ray packets, where the run has such a row: ours may
    trace several rays in turn (option rays_in_turn), and the packets are embree's way of taking
    several rays at once. The ratio of the two rows' medians (embree's single rays are the ones
    timed beside each pass)."""
    out = []
    for m, kind, _, best, err in _target1_choices(runs_t, models):
        p = _packets(runs_t, m, kind)
        if p is None:
            continue
        if err is not None:
            out.append((None, f"{m} {kind}: {err}"))
            continue
        if best is None:
            out.append((False, f"{m} {kind}: no θ of {QUANT_BT} within embree's memory"))
            continue
        q = best[0]
        r = q["mrps"] / p["mrps"]
        out.append((r >= QUANT_OVER_EMBREE,
                    f"{m} {kind}: {_name(q)}{_theta(q)} {q['mrps']:.2f} MRPS vs {p['variant']} "
                    f"{p['mrps']:.2f} MRPS: {_times(r, QUANT_OVER_EMBREE)} (target {QUANT_OVER_EMBREE}x)"))
    return out


def woop_target(runs_t: pd.DataFrame, models: list[str]) -> list[tuple[bool | None, str]]:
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
                                              f"{_times(r, WOOP_OVER_EMBREE)}{_spread(w, WOOP_OVER_EMBREE)} "
                                              f"(target {WOOP_OVER_EMBREE}x)"))
    return out


CONFIGURATION = ["variant", "theta", "fit_memory_of"]


def _best_small(runs_t: pd.DataFrame, m: str, e: dict) -> tuple[pd.Series, dict] | None:
    """Target 2's choice on model m: among our configurations (variant label, θ, fit) within
    MEMORY_SHARE of embree's memory, the one whose worse ray kind is fastest against embree;
    its row per ray kind with (ratio, how) per kind. None when none fits, or none has both kinds."""
    budget = MEMORY_SHARE * e[RAY_KINDS[0]]["mem_total"]
    ours = runs_t[(runs_t["model"] == m) & (runs_t["base_variant"] != EMBREE) & (runs_t["mem_total"] <= budget)]
    best = None
    for _, g in ours.groupby(CONFIGURATION, dropna=False, sort=False):
        rows = {kind: g[g["ray_kind"] == kind] for kind in RAY_KINDS}
        if any(r.empty for r in rows.values()):
            continue
        ratios = {kind: _over_embree(rows[kind].iloc[0], e[kind]) for kind in RAY_KINDS}
        worst = min(r for r, _ in ratios.values())
        if best is None or worst > best[0]:
            best = (worst, rows[RAY_KINDS[0]].iloc[0], {k: (rows[k].iloc[0], *ratios[k]) for k in RAY_KINDS})
    return None if best is None else (best[1], best[2])


def target2(runs_t: pd.DataFrame, models: list[str]) -> list[tuple[bool | None, str]]:
    """Memory at no less speed: one configuration per model for both ray kinds."""
    out = []
    for m in models:
        try:
            e = {kind: _mrps(runs_t, m, EMBREE, kind).iloc[0] for kind in RAY_KINDS}
        except Missing as err:
            out.append((None, f"{m}: {err}"))
            continue
        budget = MEMORY_SHARE * e[RAY_KINDS[0]]["mem_total"]
        best = _best_small(runs_t, m, e)
        if best is None:
            out.append((False, f"{m}: no configuration of ours within {MEMORY_SHARE}x embree's memory "
                               f"({budget / 1e6:.2f} MB)"))
            continue
        row, per_kind = best
        share = row["mem_total"] / e[RAY_KINDS[0]]["mem_total"]
        kinds = ", ".join(f"{kind} {r['mrps']:.2f} MRPS vs {how}: {_times(x, SPEED_AT_LESS_MEMORY)}"
                          f"{_spread(r, SPEED_AT_LESS_MEMORY)}"
                          for kind, (r, x, how) in per_kind.items())
        ok = all(x >= SPEED_AT_LESS_MEMORY for _, x, _ in per_kind.values())
        out.append((ok, f"{m}: {_name(row)}{_theta(row)} {row['mem_total'] / 1e6:.2f} MB = {share:.2f}x embree's "
                        f"{e[RAY_KINDS[0]]['mem_total'] / 1e6:.2f} MB; {kinds} (target ≥ {SPEED_AT_LESS_MEMORY}x "
                        f"on both in ≤ {MEMORY_SHARE}x the memory)"))
    return out


PER_RAY = [("AABB", "visits_aabb"), ("quant.", "visits_quant"), ("OBB", "visits_obb"), ("leaves", "visits_leaf"),
           ("segments reached", "segment_tests"), ("curves loaded", "segment_loads"), ("pieces", "piece_tests")]


def _chosen(runs_t: pd.DataFrame, m: str, kind: str):
    """Embree's row and the (title, (row, ratio, how)) targets 1 and 2 chose on model m and ray
    kind (each None when nothing fits), or None without embree's rows."""
    try:
        e = {k: _mrps(runs_t, m, EMBREE, k).iloc[0] for k in RAY_KINDS}
    except Missing:
        return None
    try:
        speed = _best_quant(runs_t, m, kind, e[kind])
    except Missing:
        speed = None
    small = _best_small(runs_t, m, e)
    return e[kind], [("1. speed", speed), (f"2. memory ≤ {MEMORY_SHARE}x", small and small[1][kind])]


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


def build_target(runs: pd.DataFrame, models: list[str], reps: pd.DataFrame | None = None) -> list[tuple[bool | None, str]]:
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


def scaling_target(runs: pd.DataFrame, reps: pd.DataFrame | None = None) -> list[tuple[bool | None, str]]:
    """Given the repetitions (`reps`, as report() does), each row's ratio is the median of the
    pass-by-pass ratios: the sweep times repetition i at every thread count one after the other,
    so pass i at the most threads and pass i at one thread ran seconds apart, and a drift of the
    machine between them is smaller than across the whole row. Over several rounds, the smallest
    case also lists its rounds' own medians: a slow spell of one core, which slows the 2-thread
    passes only, shows as one round below the others. Called without them, the ratio of the rows'
    medians."""
    try:
        most = most_threads(runs)
    except Missing as err:
        return [(None, str(err))]
    keys = list(CASE)
    by_pass = None
    if reps is not None and "rep" in reps.columns:
        rounds = ["round"] if "round" in reps.columns and reps["round"].nunique() > 1 else []
        by_pass = pass_ratios(reps, most, keys + rounds + ["rep"])
        ratio = by_pass.groupby(keys, dropna=False, sort=False)["ratio"].median().reset_index()
        how = "pass by pass"
    else:
        ratio = pass_ratios(runs, most, keys)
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


CACHE = [("instructions", "instructions", "{:,.0f}"), ("branch misses", "branch_misses", "{:.1f}"),
         ("L1d misses", "l1d_misses", "{:.1f}"), ("L2 misses", "l2_misses", "{:.1f}")]


def _cache_row(cache: pd.DataFrame, m: str, kind: str, variant: str, theta) -> pd.Series | None:
    sel = cache[(cache["model"] == m) & (cache["ray_kind"] == kind) & (cache["variant"] == variant)]
    sel = sel[sel["theta"].isna()] if pd.isna(theta) else sel[(sel["theta"] - theta).abs() <= 1e-6 * abs(theta)]
    return None if sel.empty else sel.iloc[0]


def target3(runs_t: pd.DataFrame, cache: pd.DataFrame | None, models: list[str]) -> list[tuple[bool | None, str]]:
    """Per model in cache.csv, incoherent rays: the L2 misses per ray of the row target 1 chose
    against embree's, instructions beside them."""
    if cache is None:
        return [(None, "no cache.csv beside bench.md: scripts/bench writes it (scripts/count-instructions "
                       "over each configuration)")]
    out = []
    kind = "incoherent"
    for m in [m for m in models if m in set(cache["model"])]:
        e = _cache_row(cache, m, kind, EMBREE, float("nan"))
        try:
            chosen = _best_quant(runs_t, m, kind, _mrps(runs_t, m, EMBREE, kind).iloc[0])
        except Missing as err:
            out.append((None, f"{m} {kind}: {err}"))
            continue
        c = None if chosen is None else _cache_row(cache, m, kind, chosen[0]["variant"], chosen[0]["theta"])
        if e is None or c is None:
            out.append((None, f"{m} {kind}: cache.csv lacks embree's row or target 1's choice"))
            continue
        q = chosen[0]
        out.append((c["l2_misses"] <= e["l2_misses"],
                    f"{m} {kind}: {_name(q)}{_theta(q)} {c['l2_misses']:.1f} L2 misses per ray vs embree "
                    f"{e['l2_misses']:.1f}: {c['l2_misses'] / e['l2_misses']:.2f}x (target ≤ 1x); instructions "
                    f"{c['instructions']:,.0f} vs {e['instructions']:,.0f}"))
    return out


def cache_table(cache: pd.DataFrame) -> list[str]:
    """Every row of cache.csv: callgrind's figures per ray of one timed pass on one thread."""
    lines = ["| model, rays | configuration | rays | " + " | ".join(n for n, _, _ in CACHE) + " |",
             "|---|---|---:|" + "---:|" * len(CACHE)]
    where = None
    for _, r in cache.iterrows():
        at = f"{r['model']} {r['ray_kind']}"
        theta = "" if pd.isna(r["theta"]) else f" θ={r['theta']:g}"
        lines.append(f"| {at if at != where else ''} | {r['variant']}{theta} | {int(r['rays']):,} | "
                     + " | ".join(f.format(r[c]) for _, c, f in CACHE) + " |")
        where = at
    return lines


def report(res: Results, cache: pd.DataFrame | None = None) -> str:
    runs_t, threads = at_threads(res.runs)
    sections = [
        (f"1. Speed at no more memory: Quant(Bθ), θ up to ∞ (Quant(B)), ≥ {QUANT_OVER_EMBREE}x embree within its memory "
         f"({threads} threads)", target1(runs_t, res.models)),
        (f"1b. Target 1's choices against embree's 8-ray packets (rtcIntersect8; rows' medians, "
         f"{threads} threads)", target1_packets(runs_t, res.models)),
        (f"2. Memory at no less speed: ≥ {SPEED_AT_LESS_MEMORY}x embree on both ray kinds in ≤ {MEMORY_SHARE}x "
         f"its memory ({threads} threads)", target2(runs_t, res.models)),
        ("3. The mechanism: L2 misses per ray ≤ embree's, incoherent rays (callgrind, one thread)",
         target3(runs_t, cache, res.models)),
        (f"4. Quant(Bθ) build ≤ {BUILD_PER_PRIM}x embree per primitive, peak < {BUILD_PEAK}x the structure",
         build_target(res.runs, res.models, res.reps)),
        (f"5. thread scaling ≥ {SCALING}x", scaling_target(res.runs, res.reps)),
        (f"6. Woop(B) ≥ {WOOP_OVER_EMBREE}x embree ({threads} threads)", woop_target(runs_t, res.models)),
    ]
    rounds = res.meta.get("rounds")
    where = f"{res.dir} ({len(rounds)} rounds: {', '.join(rounds)}; each row's median over all their " \
            f"repetitions; ratios as each target says)" if isinstance(rounds, list) else str(res.dir)
    lines = [f"# Performance targets (issue #27) on {where}", ""]
    if "paired_ratio_lo" in runs_t.columns and runs_t["paired_ratio_lo"].notna().any():
        lines += ["Beside a ratio to embree timed pass by pass, in brackets: the interval that holds the median "
                  "of such ratios with 95 % probability if the passes were independent (order statistics of "
                  "the passes' ratios; their range below 6 passes). Passes of one round share its hour, so "
                  "it understates the spread between rounds; where the target lies in it, another run could "
                  "turn the verdict.", ""]
    cpus = res.meta.get("round_cpus") or [cpu_name(res.meta.get("cpu"))]
    if len(set(cpus)) > 1:
        lines += [f"**The rounds ran on different CPUs** ({'; '.join(c or '?' for c in cpus)}): their "
                  "repetitions are pooled, so a ratio here mixes hosts.", ""]
    else:
        lines += [f"CPU: {cpus[0] or 'not recorded'}.", ""]
    lines += ["`bench.png` beside this file draws every row of ours per model at its memory and speed against "
              "embree's, the regions targets 1 and 2 ask for shaded.", ""]
    for title, checks in sections:
        if not checks and title.startswith("1b."):
            continue  # no embree row with packets in the run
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
    if cache is not None:
        lines += ["## Per ray in the caches: callgrind", "",
                  "`scripts/count-instructions` on one thread, one timed pass, simulated caches of this "
                  "machine's sizes (the L1d and L2 sizes in cache.csv), every configuration at its θ in the "
                  "first round; the ray sets are smaller than the sweep's (cache.csv's `rays`).", ""]
        lines += cache_table(cache) + [""]
    return "\n".join(lines)


def points(runs_t: pd.DataFrame, model: str) -> pd.DataFrame:
    """Every row of ours on `model` as a point of bench.png: its memory over embree's (mem_share),
    its MRPS over embree's as targets 1, 2 and 6 take it (ratio; with the passes' 95 % interval,
    lo and hi, where embree was timed beside it), by variant label, base variant, θ and ray kind.
    Empty without embree's rows on the model."""
    cols = ["variant", "base_variant", "theta", "ray_kind", "mem_share", "ratio", "lo", "hi"]
    out = []
    for kind in RAY_KINDS:
        try:
            e = _mrps(runs_t, model, EMBREE, kind).iloc[0]
        except Missing:
            continue
        ours = runs_t[(runs_t["model"] == model) & (runs_t["ray_kind"] == kind) & (runs_t["base_variant"] != EMBREE)]
        for _, row in ours.iterrows():
            r, _ = _over_embree(row, e)
            lo, hi = _paired_interval(row) or (None, None)
            out.append([row["variant"], row["base_variant"], row["theta"], kind, row["mem_total"] / e["mem_total"],
                        r, lo, hi])
    return pd.DataFrame(out, columns=cols)


def draw(res: Results):
    """bench.png: per model, each row of ours (one colour per configuration) at its memory and
    speed against embree's (1, 1), coherent rays filled, incoherent hollow, with the regions
    targets 1 (Quant rows only) and 2 ask for shaded: which configuration reaches which target,
    and how far the others lie from it, at a glance."""
    runs_t, threads = at_threads(res.runs)
    pts = {m: points(runs_t, m) for m in res.models}
    models = [m for m in res.models if not pts[m].empty]
    if not models:
        raise Missing("no model with embree's rows and ours to draw")
    labels = list(dict.fromkeys(runs_t.loc[runs_t["base_variant"] != EMBREE, "variant"]))
    colors = {lab: style.CONFIG_COLORS[i % len(style.CONFIG_COLORS)] for i, lab in enumerate(labels)}
    cols = min(2, len(models))
    rows = -(-len(models) // cols)
    fig, axes = style.plt.subplots(rows, cols, figsize=(4.0 * cols + 2.6, 3.1 * rows), squeeze=False)
    for ax in axes.flat[len(models):]:
        ax.set_visible(False)
    legend = {}
    for ax, m in zip(axes.flat, models):
        p = pts[m]
        top = max(QUANT_OVER_EMBREE + 0.15, float(p[["ratio", "hi"]].max().max()) + 0.05)
        bottom = min(0.75, float(p[["ratio", "lo"]].min().min()) - 0.05)
        right = max(1.1, float(p["mem_share"].max()) + 0.05)
        legend.setdefault("target1", ax.fill_between(
            [0, 1], QUANT_OVER_EMBREE, top, color="#238b45", alpha=0.12, linewidth=0,
            label=f"target 1: Quant ≥ {QUANT_OVER_EMBREE}x in ≤ embree's memory"))
        legend.setdefault("target2", ax.fill_between(
            [0, MEMORY_SHARE], SPEED_AT_LESS_MEMORY, top, color="#2171b5", alpha=0.12, linewidth=0,
            label=f"target 2: ≥ {SPEED_AT_LESS_MEMORY}x on both kinds in ≤ {MEMORY_SHARE}x its memory"))
        ax.axhline(1.0, color="0.5", linewidth=0.8)
        ax.axvline(1.0, color="0.5", linewidth=0.8)
        for (lab, kind), g in p.groupby(["variant", "ray_kind"], sort=False):
            err = None
            if g["lo"].notna().any():  # the passes' interval, where embree was timed beside the row
                err = [(g["ratio"] - g["lo"].fillna(g["ratio"])).to_numpy(dtype=float),
                       (g["hi"].fillna(g["ratio"]) - g["ratio"]).to_numpy(dtype=float)]
            h = ax.errorbar(g["mem_share"], g["ratio"], yerr=err, fmt="o", ms=4.5, color=colors[lab],
                            elinewidth=0.7, mfc="none" if kind != RAY_KINDS[0] else colors[lab], label=lab)
            if kind == RAY_KINDS[0]:
                legend.setdefault(lab, h)
        legend.setdefault("embree", ax.scatter([1.0], [1.0], marker="*", s=70, color=style.color(EMBREE), zorder=3,
                                               label="embree"))
        ax.set_xlim(0, right)
        ax.set_ylim(bottom, top)
        ax.set_title(m)
        ax.set_xlabel("memory / embree's")
        ax.set_ylabel(f"MRPS / embree's ({threads} threads)")
    for kind, face in zip(RAY_KINDS, ("0.4", "none")):
        legend[kind] = style.plt.Line2D([], [], marker="o", linestyle="none", color="0.4", mfc=face,
                                        label=f"{kind} rays")
    fig.legend(list(legend.values()), [h.get_label() for h in legend.values()], loc="outside right upper")
    return fig


def load_cache(path: Path | None) -> pd.DataFrame | None:
    """cache.csv as scripts/bench writes it, or None where there is none."""
    if path is None or not path.exists():
        return None
    return pd.read_csv(path)


def run(res: Results, out: Path, cache: Path | None = None) -> list[Path]:
    text = report(res, load_cache(cache if cache is not None else out / "cache.csv"))
    print(text)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "bench.md"
    path.write_text(text)
    try:
        fig = draw(res)
    except Missing as err:  # bench.md says what cannot be judged; the figure has nothing to draw
        print(f"no bench.png: {err}", file=sys.stderr)
        return [path]
    return [path] + style.save(fig, out, "bench")
