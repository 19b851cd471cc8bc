"""The paper's statements again with one setting changed: which difference between our setup and the
paper's moves a verdict (ablations.md, and the explanations in paper.md).

An ablation sweep (configs/ablations.json) runs the paper's five variants as they are and again under
labels `VARIANT@TAG`, each tag one switch (`cull-off`, `leaf-16`, `sah-embree`, …). For a tag, its
rows stand in for the untagged variant's (variants without that tag keep their own rows), and every
statement of paper.py is computed again on the result, per model. A tag *flips* a statement on a
model when it moves the verdict off *does not hold* (or from *direction only* to *holds*).

A build-size sweep (configs/ablations-build-size.json: one model at several sizes) gives §4.1's linear
build time on one model, where the paper-scale sweeps can only fit across different models.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

from . import build_time, claims, paper
from .results import Missing, Results, ResultsError, load

BASELINE = "baseline"
SEP = "@"
RANK = {paper.NOT: 0, paper.DIRECTION: 1, paper.HOLDS: 2}
# A verdict moved by less than this relative change of the value is the runs' noise, not the switch.
NOISE = 0.05
# Statements read off the builds: a tag whose trees are the baseline's (same bvh_hash) cannot move
# them, whatever its second measurement of the same build says.
BUILD_STATEMENTS = ("4.1-linear", "4.1-per-prim", "4.1-prim-gen", "4.1-compress")


def tags(res: Results) -> list[str]:
    """The ablations' tags in the order the sweep has them."""
    return list(dict.fromkeys(v.split(SEP, 1)[1] for v in res.runs["variant"] if SEP in v))


def with_tag(res: Results, tag: str | None) -> Results:
    """The results as if the tagged variants were the plain ones: `X@tag` rows renamed X, X's own
    rows dropped; every other tag's rows dropped. tag None: the untagged rows only."""
    def select(df):
        v = df["variant"]
        plain = ~v.str.contains(SEP, regex=False)
        if tag is None:
            return df[plain]
        tagged = v.str.endswith(SEP + tag)
        names = v[tagged].str.rsplit(SEP, n=1).str[0]
        out = df[tagged | (plain & ~v.isin(set(names)))].copy()
        out.loc[tagged, "variant"] = names
        return out
    return replace(res, reps=select(res.reps), runs=select(res.runs))


@dataclass
class Ablations:
    res: Results
    tags: list[str]
    runs: dict            # tag (BASELINE for none) -> claims.Run
    cells: dict           # (tag, statement id, model) -> paper.Cell
    same_trees: dict      # tag -> its builds' bvh_hash are all the untagged ones'

    def flips(self, statement: str, model: str) -> list[tuple[str, paper.Cell]]:
        """The tags that move this statement's verdict on this model the paper's way, by more than
        noise."""
        base = self.cells[(BASELINE, statement, model)]
        if base.verdict not in RANK:
            return []
        out = []
        for t in self.tags:
            c = self.cells[(t, statement, model)]
            if c.verdict not in RANK or RANK[c.verdict] <= RANK[base.verdict]:
                continue
            if statement in BUILD_STATEMENTS and self.same_trees[t]:
                continue
            if base.value and c.value and abs(math.log(c.value / base.value)) < math.log1p(NOISE):
                continue
            out.append((t, c))
        return out


def evaluate(res: Results, threads: int | None = None) -> Ablations:
    ts = tags(res)
    if not ts:
        raise Missing(f"{res.dir}: no variant labelled VARIANT{SEP}TAG, so no ablation to compare")
    runs = {BASELINE: claims.Run(with_tag(res, None), threads)} | {t: claims.Run(with_tag(res, t), threads) for t in ts}
    cells = {(t, s.id, m): paper.cell(s, run, m)
             for t, run in runs.items() for s in paper.STATEMENTS for m in res.models}
    return Ablations(res, ts, runs, cells, {t: same_trees(res, t) for t in ts})


def same_trees(res: Results, tag: str) -> bool:
    """Whether every build of the tag has the bvh_hash of the untagged variant's at its θ."""
    if "bvh_hash" not in res.runs:
        return False
    keys = ["model", "variant", "theta"]
    v = res.runs["variant"]
    tagged = res.runs[v.str.endswith(SEP + tag)].copy()
    if tagged.empty:
        return False
    tagged["variant"] = tagged["variant"].str.rsplit(SEP, n=1).str[0]
    plain = res.runs[~v.str.contains(SEP, regex=False)]
    m = tagged[keys + ["bvh_hash"]].merge(plain[keys + ["bvh_hash"]], on=keys, suffixes=("", "_plain"))
    return len(m) > 0 and bool((m["bvh_hash"] == m["bvh_hash_plain"]).all())


def _short(c: paper.Cell) -> str:
    if c.value is None:
        return "—"
    mark = {paper.HOLDS: "✓", paper.DIRECTION: "~", paper.NOT: "✗"}.get(c.verdict, "")
    return f"{c.value:.3g}{mark}"


def markdown(a: Ablations) -> str:
    cols = [BASELINE] + a.tags
    lines = ["# Ablations: the paper's statements with one setting changed", "",
             f"From `{a.res.dir}` ({paper.provenance(a.res.meta)}), MRPS at {a.runs[BASELINE].threads} threads. "
             f"Each tag's rows stand in for its variant's own (`VARIANT{SEP}TAG` in the sweep); the other variants "
             "keep theirs. Cells: our value and its verdict against the paper (✓ holds, ~ direction only, "
             "✗ does not hold, — cannot judge), as in the report. **Bold**: the tag flips the baseline's verdict "
             "the paper's way.", ""]
    for m in a.res.models:
        lines += [f"## {m}", "", "| statement | paper | " + " | ".join(cols) + " |", "|---" * (2 + len(cols)) + "|"]
        for s in paper.STATEMENTS:
            flipped = {t for t, _ in a.flips(s.id, m)}
            texts = [(f"**{_short(c)}**" if t in flipped else _short(c))
                     for t in cols for c in [a.cells[(t, s.id, m)]]]
            lines.append(f"| {s.id} | {paper.paper_text_for(s, a.res.style(m))} | " + " | ".join(texts) + " |")
        lines.append("")
    return "\n".join(lines)


def build_size_lines(res: Results) -> list[str]:
    """§4.1 on one model at several sizes: per variant the fit of build_s over segments."""
    f = build_time.fits(res)
    lines = [f"On one model at {res.runs['model'].nunique()} sizes (`{res.dir}`, "
             f"{int(res.runs['segments'].min()):,}–{int(res.runs['segments'].max()):,} segments): "
             "build_s over segments, least squares per variant:", "",
             "| variant | builds | µs per segment | R² |", "|---|---|---|---|"]
    for _, r in f.iterrows():
        lines.append(f"| {r['variant']} | {int(r['points'])} | {r['slope_s_per_mprim']:.3g} | {r['r2']:.4f} |")
    return lines


def explanations(main: dict, a: Ablations | None, sizes: Results | None, out_dir: Path) -> list[str]:
    """For every statement the main report judges *does not hold*: the ablations that flip it, with
    their numbers, or that none does. `main` is {statement id: overall verdict}."""
    lines = ["## Why the statements that do not hold do not", ""]
    if a is None:
        return lines + ["No ablation sweep was given (`--ablations DIR`).", ""]
    lines += [f"From the ablation sweep `{a.res.dir}` (models {', '.join(a.res.models)}; its full table: "
              f"[ablations.md]({Path(os.path.relpath(a.res.dir / 'ablations.md', out_dir)).as_posix()})). For each statement: the baseline's "
              "value and verdict on each model there, and each tag that moves it the paper's way (by more than "
              f"{NOISE:.0%} of the value; a tag that leaves the trees as they are cannot move a statement about "
              "builds).", ""]
    for s in paper.STATEMENTS:
        if main.get(s.id) != paper.NOT:
            continue
        parts = []
        for m in a.res.models:
            base = a.cells[(BASELINE, s.id, m)]
            if base.verdict == paper.CANNOT:
                parts.append(f"{m}: cannot be judged here ({base.note})")
                continue
            fl = a.flips(s.id, m)
            what = "; ".join(f"`{t}` {_short(c)} ({c.verdict})" for t, c in fl) or "no ablation flips it"
            parts.append(f"{m}: baseline {_short(base)} ({base.verdict}) → {what}")
        lines.append(f"- **{s.id}** ({s.text}): " + " · ".join(parts))
    lines.append("")
    if sizes is not None:
        lines += ["### §4.1 on one model", ""] + build_size_lines(sizes) + [""]
    return lines


def run(results_dir: Path, out_file: Path | None = None, threads: int | None = None) -> list[Path]:
    res = load(results_dir)
    a = evaluate(res, threads)
    out = Path(out_file) if out_file else res.dir / "ablations.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(markdown(a) + "\n")
    return [out]
