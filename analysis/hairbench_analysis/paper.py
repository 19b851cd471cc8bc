"""The paper's quantitative statements against one or more sweeps, one Markdown report (paper.md).

One row per statement (abstract, §4.1–4.4, Table 1), with the paper's value, ours per model of every
folder, and a verdict per model. Our numbers come from the other modules (Table 1's equal memory and
performance, the claims' sweeps, build_time's fits); only the paper's values are constants here.

Absolute MRPS and MB of the paper's machine and models do not carry over, so every statement is
judged as a ratio between variants (or a share). A number is judged on its side of 1 (faster or
slower, more or less memory) and on its size: *holds* = same side and within ±25 % of the paper's
value; *direction only* = same side, further off; *does not hold* = the other side, or a bound the
paper states broken. A share (of build time, of visits) has no side: it holds within ±25 % and else
does not hold. A real groom is judged against the range over the paper's three models; where that
range lies on both sides of 1 the paper's models disagree on the side, so it holds only inside the
range itself (no tolerance) and else does not hold.
*cannot judge* = no data or no number in the paper (the reason is given).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from . import build_time, claims
from .results import (AABB_B, AABB_BT, BT_TRIO, FIGURES_DIR, QUANT_BT, RAY_KINDS, WOOP_B, WOOP_BT, Missing,
                      Results, ResultsError, builds, cpu_name, load, rows, without_fits)

HOLDS, DIRECTION, NOT, CANNOT = "holds", "direction only", "does not hold", "cannot judge"
TOLERANCE = 0.25

# Table 1 (§4.4): coherent / incoherent MRPS at equal memory, and MB at equal performance.
TABLE1 = {
    "wavy": {AABB_BT: (17.0, 7.1, 500), WOOP_BT: (22.1, 10.3, 820), QUANT_BT: (21.8, 10.0, 380)},
    "curly": {AABB_BT: (17.0, 5.6, 550), WOOP_BT: (20.2, 7.4, 900), QUANT_BT: (26.2, 9.5, 370)},
    "dog": {AABB_BT: (23.1, 6.9, 320), WOOP_BT: (17.2, 4.5, 600), QUANT_BT: (29.3, 10.6, 260)},
}
# Our generated styles and the paper's model each stands for; other styles (real grooms) are
# compared with the paper's range over its three models.
PAPER_MODEL = {"wavy": "wavy", "curly": "curly", "fur": "dog"}
# §4.1, curly model: Woop(B) 0.88 s over 100,000 primitives; Quant(Bθ) 2.7 s over about 350,000
# segments, of which 0.4 s primitive generation and 0.3 s compression.
WOOP_B_S, WOOP_B_PRIMS, QUANT_S, QUANT_PRIMS, PRIM_GEN_S, COMPRESS_S = 0.88, 100_000, 2.7, 350_000, 0.4, 0.3
UP_TO_30 = 1.30     # abstract and §1: "speed-up of up to 30%" at equal memory
MINUS_30 = 0.70     # abstract and §1: "reduce memory by up to 30%" at equal performance
DOUBLE = 2.0        # abstract: "double the number of traversed rays per second" on highly curved hair
WOOP_3X = 3.0       # §4.2: Woop(Bθ) "up to 3 times" Woop(B)
QUANT_20 = 1.2      # §4.2: Quant(Bθ) at the lowest θ "only 20% more memory" than Woop(B)
OBB_FIFTH = 0.2     # §4.2: OBB memory reduced "by up to one fifth"
HALF = 0.5          # §4.4: "approximately only 50%" of Woop(Bθ) at equal performance


@dataclass(frozen=True)
class Bound:
    """A bound the paper states rather than a number, e.g. "> 1" for "outperforms"."""
    op: str
    limit: float

    def __call__(self, x: float) -> bool:
        return {">": x > self.limit, ">=": x >= self.limit, "<=": x <= self.limit}[self.op]

    def __str__(self) -> str:
        return f"{self.op.replace('>=', '≥').replace('<=', '≤')} {self.limit:g}"


@dataclass(frozen=True)
class Statement:
    id: str
    section: str
    text: str
    paper: object            # a number, a Bound, {paper model: number}, or None (no number given)
    compute: object          # (claims.Run, model) -> (value, how it was got); raises ResultsError
    styles: tuple = ()       # only models of these styles (the paper's words are about them)
    share: bool = False      # a share of a whole: no side of 1 to compare


@dataclass
class Cell:
    value: float | None
    paper: object
    verdict: str
    note: str


def table1_ratio(ours: str, other: str, column: int):
    return {m: row[ours][column] / row[other][column] for m, row in TABLE1.items()}


def equal_memory(variant: str, other: str, kind: str):
    col = "coh_mrps" if kind == "coherent" else "incoh_mrps"

    def compute(run, model):
        t = run.equal_memory(model)
        return t[variant][col] / t[other][col], memory_source(t)
    return compute


def memory_source(t: dict) -> str:
    """Whether table1 read equal memory from fitted builds or interpolated it."""
    how = t[QUANT_BT]["equal_memory"]
    return f"fitted build ({how})" if how.startswith("fit_memory_of") else \
        f"interpolated at {t[QUANT_BT]['budget_mb']:.4g} MB"


def equal_performance(other: str):
    def compute(run, model):
        t = run.equal_performance(model)
        return t[QUANT_BT]["mem_mb"] / t[other]["mem_mb"], performance_source(t)
    return compute


def performance_source(t: dict) -> str:
    return f"interpolated at {t[QUANT_BT]['target_mrps']:.3g} coherent MRPS"


def best_of_others_at_equal_memory(run, model):
    t = run.equal_memory(model)
    return t[QUANT_BT]["coh_mrps"] / max(t[AABB_BT]["coh_mrps"], t[WOOP_BT]["coh_mrps"]), memory_source(t)


def least_of_others_at_equal_performance(run, model):
    t = run.equal_performance(model)
    return t[QUANT_BT]["mem_mb"] / min(t[AABB_BT]["mem_mb"], t[WOOP_BT]["mem_mb"]), performance_source(t)


def double_over_prior(run, model):
    q, where = run.best(model, QUANT_BT, "coherent")
    prior = max(run.best(model, v, "coherent")[0] for v in (AABB_B, WOOP_B))
    return q / prior, f"coherent, Quant(Bθ){where} over the faster of AABB(B), Woop(B)"


def smallest_theta_memory(variant: str):
    def compute(run, model):
        v, w = run.sweep(model, variant).iloc[-1], run.sweep(model, WOOP_B).iloc[0]
        return v["mem_mb"] / w["mem_mb"], f"θ={v['theta']:g}"
    return compute


def obb_memory(run, model):
    q, w = claims.obb_bytes(run, model)
    ratios = q / w
    return ratios.min(), f"smallest over θ, at θ={ratios.idxmin():g}"  # "up to": the best case


def quant_build(run, model) -> tuple:
    """Quant(Bθ)'s build at the smallest θ (most segments, as the paper's 350,000) and Woop(B)'s."""
    b = builds(without_fits(run.runs))
    q = rows(b, model, QUANT_BT).sort_values("theta").iloc[0]
    return q, rows(b, model, WOOP_B).iloc[0], q["build_s"] + q["prim_gen_s"] + q["compress_s"]


def build_per_primitive(run, model):
    # As the paper words it: Quant(Bθ) including primitive generation and compression, Woop(B) the hierarchy.
    q, w, total = quant_build(run, model)
    return (total / q["segments"]) / (w["build_s"] / w["segments"]), f"θ={q['theta']:g}, {q['segments']:.0f} vs {w['segments']:.0f} primitives"


def build_share(column: str):
    def compute(run, model):
        q, _, total = quant_build(run, model)
        return q[column] / total, f"θ={q['theta']:g}, {total:.3g} s in all"
    return compute


def build_linear(run, model):
    b = builds(without_fits(run.runs))
    r2 = {}
    for v in BT_TRIO:  # the variants over subdivided segments, whose count θ changes
        g = rows(b, model, v).dropna(subset=["segments", "build_s"])
        if g["segments"].nunique() >= claims.MIN_BUILDS:
            r2[v] = build_time.fit(g["segments"].to_numpy(float), g["build_s"].to_numpy(float))[2]
    if not r2:
        raise Missing(f"no variant over Bθ built at {claims.MIN_BUILDS} or more segment counts")
    worst = min(r2, key=r2.get)
    return r2[worst], f"smallest R² of {', '.join(r2)}: {worst}"


def beat_aabb_b(run, model):
    ratios = {(v, k): run.best(model, v, k)[0] / run.best(model, AABB_B, k)[0]
              for v in (WOOP_B, WOOP_BT, QUANT_BT) for k in RAY_KINDS}
    (v, k), r = min(ratios.items(), key=lambda x: x[1])
    return r, f"slowest: {v}, {k}, best θ"


def aabb_bt_improves(run, model):
    s = run.sweep(model, AABB_BT)
    r = min(s[k].iloc[-1] / s[k].iloc[0] for k in RAY_KINDS)
    return r, f"θ={s['theta'].iloc[-1]:g} over θ={s['theta'].iloc[0]:g}, the smaller of both ray kinds"


def woop_b_best(run, model):
    r = min(run.best(model, WOOP_B, k)[0] / max(run.best(model, v, k)[0] for v in claims.PAPER_FIVE if v != WOOP_B)
            for k in RAY_KINDS)
    return r, "over the fastest other of the paper's five (best θ), the smaller of both ray kinds"


def leaf_share(run, model):
    s = without_fits(rows(run.runs, model, QUANT_BT))
    s = s[s["ray_kind"] == "coherent"].sort_values("theta").iloc[0]
    visits = s[["visits_aabb", "visits_quant", "visits_obb", "visits_leaf"]]
    if visits.isna().all():
        raise Missing(f"{QUANT_BT} on model {model} has no traversal counters")
    return s["visits_leaf"] / visits.sum(), f"coherent, θ={s['theta']:g}"


STATEMENTS = (
    Statement("T1-mem-QW-coh", "4.4, Table 1", "equal memory: coherent MRPS Quant(Bθ) / Woop(Bθ)",
              table1_ratio(QUANT_BT, WOOP_BT, 0), equal_memory(QUANT_BT, WOOP_BT, "coherent")),
    Statement("T1-mem-QW-incoh", "4.4, Table 1", "equal memory: incoherent MRPS Quant(Bθ) / Woop(Bθ)",
              table1_ratio(QUANT_BT, WOOP_BT, 1), equal_memory(QUANT_BT, WOOP_BT, "incoherent")),
    Statement("T1-mem-QA-coh", "4.4, Table 1", "equal memory: coherent MRPS Quant(Bθ) / AABB(Bθ)",
              table1_ratio(QUANT_BT, AABB_BT, 0), equal_memory(QUANT_BT, AABB_BT, "coherent")),
    Statement("T1-mem-QA-incoh", "4.4, Table 1", "equal memory: incoherent MRPS Quant(Bθ) / AABB(Bθ)",
              table1_ratio(QUANT_BT, AABB_BT, 1), equal_memory(QUANT_BT, AABB_BT, "incoherent")),
    Statement("T1-perf-QW", "4.4, Table 1", "equal performance: MB Quant(Bθ) / Woop(Bθ)",
              table1_ratio(QUANT_BT, WOOP_BT, 2), equal_performance(WOOP_BT)),
    Statement("T1-perf-QA", "4.4, Table 1", "equal performance: MB Quant(Bθ) / AABB(Bθ)",
              table1_ratio(QUANT_BT, AABB_BT, 2), equal_performance(AABB_BT)),
    Statement("abs-30-speed", "abstract, 1", "up to +30 % at equal memory: coherent MRPS Quant(Bθ) / the faster "
              "of AABB(Bθ), Woop(Bθ)", UP_TO_30, best_of_others_at_equal_memory),
    Statement("abs-30-memory", "abstract, 1", "up to −30 % memory at equal performance: MB Quant(Bθ) / the "
              "smaller of AABB(Bθ), Woop(Bθ)", MINUS_30, least_of_others_at_equal_performance),
    Statement("abs-double", "abstract", "highly curved hair: twice the rays per second of prior work (best θ)",
              DOUBLE, double_over_prior, styles=("curly", "fur")),
    Statement("4.1-linear", "4.1", "build time linear in the segments: R² of build_s over segments, per "
              "variant over Bθ",
              Bound(">=", claims.MIN_R2), build_linear),
    Statement("4.1-per-prim", "4.1", "build time per primitive Quant(Bθ) (with primitive generation and "
              "compression) / Woop(B)", (QUANT_S / QUANT_PRIMS) / (WOOP_B_S / WOOP_B_PRIMS), build_per_primitive),
    Statement("4.1-prim-gen", "4.1", "share of primitive generation in the Quant(Bθ) build",
              PRIM_GEN_S / QUANT_S, build_share("prim_gen_s"), share=True),
    Statement("4.1-compress", "4.1", "share of compression in the Quant(Bθ) build",
              COMPRESS_S / QUANT_S, build_share("compress_s"), share=True),
    Statement("4.2-woop-3x", "4.2, Fig. 4", "Woop(Bθ) at the smallest θ up to 3× the memory of Woop(B)",
              WOOP_3X, smallest_theta_memory(WOOP_BT)),
    Statement("4.2-quant-20", "4.2, Fig. 4", "Quant(Bθ) at the smallest θ: memory / Woop(B)'s (+20 %)",
              QUANT_20, smallest_theta_memory(QUANT_BT)),
    Statement("4.2-obb-fifth", "4.2, Fig. 4", "OBB memory cut to a fifth: mem_obb Quant(Bθ) / Woop(Bθ)",
              OBB_FIFTH, obb_memory),
    Statement("4.3-beat-aabb-b", "4.3, Fig. 5", "all hierarchies outperform AABB(B), both ray kinds: slowest "
              "of Woop(B), Woop(Bθ), Quant(Bθ) / AABB(B)", Bound(">", 1.0), beat_aabb_b),
    Statement("4.3-aabb-bt-theta", "4.3, Fig. 5", "AABB(Bθ) improves as θ gets smaller: MRPS at the smallest "
              "/ the largest θ", Bound(">", 1.0), aabb_bt_improves),
    Statement("4.3-woop-b-wavy", "4.3, Fig. 5", f"Woop(B) performs best on wavy hair (within "
              f"{claims.WITHIN:.0%}): Woop(B) / the fastest other", Bound(">=", 1 - claims.WITHIN), woop_b_best,
              styles=("wavy",)),
    Statement("4.4-half", "4.4", "equal performance: Quant(Bθ) about 50 % of Woop(Bθ)'s MB",
              HALF, equal_performance(WOOP_BT)),
    Statement("4.4-80", "4.4", "equal performance: Quant(Bθ) at most 80 % of AABB(Bθ)'s MB",
              Bound("<=", claims.OF_AABB_BT), equal_performance(AABB_BT)),
    Statement("fig6-leaf", "4.3, Fig. 6", "leaves' share of the nodes Quant(Bθ) visits (the paper: a 'large "
              "impact'; Figure 6 is not in the text)", None, leaf_share, share=True),
)


def paper_value(s: Statement, style: str):
    """The paper's value for one of our models: its counterpart's, or the range over the paper's models."""
    if not isinstance(s.paper, dict):
        return s.paper
    if style in PAPER_MODEL:
        return s.paper[PAPER_MODEL[style]]
    return min(s.paper.values()), max(s.paper.values())


def judge(value: float, paper, share: bool) -> str:
    if isinstance(paper, Bound):
        return HOLDS if paper(value) else NOT
    lo, hi = paper if isinstance(paper, tuple) else (paper, paper)
    if lo < 1 < hi:  # the paper's models on both sides of 1: inside their range, or not
        return HOLDS if lo <= value <= hi else NOT
    near = lo * (1 - TOLERANCE) <= value <= hi * (1 + TOLERANCE)
    if share:  # no side: size only
        return HOLDS if near else NOT
    if (value > 1) != (lo > 1):
        return NOT
    return HOLDS if near else DIRECTION


def cell(s: Statement, run: claims.Run, model: str) -> Cell:
    style = run.res.style(model)
    paper = paper_value(s, style)
    if s.styles and style not in s.styles:
        return Cell(None, paper, CANNOT, f"the paper says this of {' and '.join(s.styles)} hair only")
    try:
        value, note = s.compute(run, model)
    except ResultsError as e:
        return Cell(None, paper, CANNOT, str(e))
    if value is None or math.isnan(value):
        return Cell(None, paper, CANNOT, f"no value ({note})")
    if paper is None:
        return Cell(value, paper, CANNOT, f"the paper gives no number; {note}")
    return Cell(value, paper, judge(value, paper, s.share), note)


def overall(verdicts: list[str]) -> str:
    """One verdict per statement: the worst of the judged models; cannot judge if none was."""
    for v in (NOT, DIRECTION, HOLDS):
        if v in verdicts:
            return v
    return CANNOT


def evaluate(folders: list[Results], threads: int | None = None) -> tuple[list[claims.Run], dict]:
    """Per statement id, {(folder index, model): Cell}."""
    runs = [claims.Run(res, threads) for res in folders]
    return runs, {s.id: {(i, m): cell(s, run, m) for i, run in enumerate(runs) for m in run.res.models}
                  for s in STATEMENTS}


def _paper_text(s: Statement) -> str:
    if s.paper is None:
        return "no number"
    if isinstance(s.paper, dict):
        return ", ".join(f"{m} {v:.2f}" for m, v in s.paper.items())
    return str(s.paper) if isinstance(s.paper, Bound) else f"{s.paper:.3g}"


def _cell_text(c: Cell, style: str) -> str:
    if c.value is None:
        return f"— **{c.verdict}**: {c.note}"
    vs = ""
    if isinstance(c.paper, tuple):
        vs = f", paper range {c.paper[0]:.2f}–{c.paper[1]:.2f}"
    elif isinstance(c.paper, float):
        vs = f", ×{c.value / c.paper:.2f} of the paper" + (f"'s {PAPER_MODEL[style]}" if style in PAPER_MODEL else "")
    return f"{c.value:.4g}{vs} **{c.verdict}** ({c.note})"


def provenance(meta: dict) -> str:
    """"commit C, clean, CPU X" from a meta.json."""
    git, cpu = meta.get("git") or {}, meta.get("cpu") or {}
    git = git if isinstance(git, dict) else {"commit": git}
    cpu = cpu_name(cpu)
    return (f"commit {git.get('commit', '?')}"
            f"{' (dirty)' if git.get('dirty') else ', clean' if git.get('dirty') is False else ''}, CPU {cpu or '?'}")


def paper_text_for(s: Statement, style: str) -> str:
    """The paper's value for a model of this style, short."""
    v = paper_value(s, style)
    if v is None:
        return "no number"
    if isinstance(v, tuple):
        return f"{v[0]:.2f}–{v[1]:.2f}"
    return str(v) if isinstance(v, Bound) else f"{v:.3g}"


def markdown(runs: list[claims.Run], table: dict, out_dir: Path, explanations: list[str] = ()) -> str:
    names = [f"{r.res.dir.name}/{m}" for r in runs for m in r.res.models]
    lines = ["# The paper's statements on our results", "",
             "M. Martinek et al., \"Compressed Bounding Volume Hierarchies for Efficient Ray Tracing of Disperse "
             "Hair\", VMV 2018, against:", ""]
    for r in runs:
        lines.append(f"- `{r.res.dir}`: {provenance(r.res.meta)}, MRPS at {r.threads} threads (medians over "
                     f"repetitions), models {', '.join(r.res.models)}")
    lines += ["", "The paper's absolute MRPS and MB come from another machine and other models: they are shown, "
              "but every statement is judged as a ratio between variants (or a share). Verdict per model: "
              f"*{HOLDS}* = same side of 1 as the paper and within ±{TOLERANCE:.0%} of its value (or its bound "
              f"kept); *{DIRECTION}* = same side, further off; *{NOT}* = the other side, or the bound broken; "
              f"*{CANNOT}* = why is given. A statement's verdict is its worst judged model's. Models: ours "
              f"{', '.join(f'{a} ↔ paper {b}' for a, b in PAPER_MODEL.items())} (by the style column); other "
              "styles (real grooms) against the range over the paper's three models (where that range lies on both sides of 1, only a value inside it holds). Equal memory is read "
              "from builds fitted to a budget when the sweep has them (fit_memory_of), else interpolated, as "
              "table1 does; each cell says which.", "",
              "| id | § | statement | paper | " + " | ".join(names) + " | verdict (the worst model's) |",
              "|---" * (5 + len(names)) + "|"]
    for s in STATEMENTS:
        cells = table[s.id]
        texts = [_cell_text(cells[(i, m)], r.res.style(m)) for i, r in enumerate(runs) for m in r.res.models]
        verdict = overall([c.verdict for c in cells.values()])
        judged = [c.verdict for c in cells.values() if c.verdict != CANNOT]
        tally = f" (holds on {judged.count(HOLDS)} of {len(judged)})" if judged else ""
        lines.append(f"| {s.id} | {s.section} | {s.text} | {_paper_text(s)} | " + " | ".join(texts)
                     + f" | **{verdict}**{tally} |")
    lines += [""] + list(explanations)
    lines += ["## Figures", ""]
    for r in runs:
        figures = r.res.dir / FIGURES_DIR
        lines += [f"### {r.res.dir}", ""]
        for stem in [f"fig4_{m}" for m in r.res.models] + ["fig5", "fig5_segments_per_curve", "fig6"]:
            png = figures / f"{stem}.png"
            if png.is_file():
                lines += [f"![{stem}]({Path(os.path.relpath(png, out_dir)).as_posix()})", ""]
        claims_md = figures / "claims.md"
        if claims_md.is_file():
            lines += [f"The claims as `claims` judges them: [{claims_md.name}]"
                      f"({Path(os.path.relpath(claims_md, out_dir)).as_posix()})", ""]
    return "\n".join(lines)


def overall_verdicts(table: dict) -> dict:
    return {sid: overall([c.verdict for c in cells.values()]) for sid, cells in table.items()}


def run(results_dirs: list[Path], out_file: Path, threads: int | None = None, ablations_dir: Path | None = None,
        sizes_dir: Path | None = None) -> list[Path]:
    from . import ablations  # it builds on this module
    folders = [load(d) for d in results_dirs]
    out_file = Path(out_file)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    runs, table = evaluate(folders, threads)
    written = []
    a = None
    if ablations_dir is not None:
        a = ablations.evaluate(load(ablations_dir), threads)
        (a.res.dir / "ablations.md").write_text(ablations.markdown(a) + "\n")
        written.append(a.res.dir / "ablations.md")
    sizes = load(sizes_dir) if sizes_dir is not None else None
    why = ablations.explanations(overall_verdicts(table), a, sizes, out_file.parent)
    out_file.write_text(markdown(runs, table, out_file.parent, why))
    return [out_file] + written
