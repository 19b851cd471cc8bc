"""The paper's claims, each judged PASS / FAIL / CANNOT JUDGE on a run, with the numbers behind it
(claims.md, and printed).

A claim is judged per model (per variant for build time). One subject's verdict is FAIL if any of
its checks fails, else CANNOT JUDGE if a check lacks data, else PASS; a claim's overall verdict
is the same rule over its subjects. The thresholds below are this reproduction's reading of the
paper's words.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from . import build_time, table1
from .results import (AABB_B, AABB_BT, BT_TRIO, MB, QUANT_BT, RAY_KINDS, WOOP_B, WOOP_BT, Missing,
                      Results, ResultsError, at_threads, builds, describe_run, per_theta, rows, without_fits)

PASS, FAIL, CANNOT = "PASS", "FAIL", "CANNOT JUDGE"

QUANT_VS_WOOP_B = 1.2           # (1) "only 20% more memory than Woop(B)"
ABOUT_3X = (2.0, 4.0)           # (2) "up to 3 times": about 3× = within [2, 4]×
WITHIN = 0.05                   # (4) fastest, or within 5% of the fastest
HALF_OF_WOOP_BT = 0.55          # (6) "approximately only 50%" of Woop(Bθ)
OF_AABB_BT = 0.80               # (6) "at most 80%" of AABB(Bθ)
MIN_R2, MIN_BUILDS = 0.95, 3    # (7) linear: R² ≥ 0.95 over at least 3 distinct primitive counts
OBB_WELL_BELOW = 0.5            # (8) "well below": at most half
PAPER_FIVE = (AABB_B, WOOP_B, AABB_BT, WOOP_BT, QUANT_BT)


@dataclass
class Verdict:
    subject: str
    status: str
    detail: str


@dataclass
class Claim:
    number: int
    statement: str
    verdicts: list[Verdict] = field(default_factory=list)

    @property
    def status(self) -> str:
        return overall([v.status for v in self.verdicts])


def overall(statuses: list[str]) -> str:
    if FAIL in statuses:
        return FAIL
    return CANNOT if CANNOT in statuses or not statuses else PASS


class Run:
    """What the claims read: rows at one thread count, and Table 1 per model (computed once)."""

    def __init__(self, res: Results, threads: int | None = None):
        self.res = res
        self.runs, self.threads = at_threads(res.runs, threads)
        self._cache: dict[tuple, object] = {}

    def sweep(self, model: str, variant: str) -> pd.DataFrame:
        return self._once(("sweep", model, variant), lambda: per_theta(self.runs, model, variant))

    def best(self, model: str, variant: str, kind: str) -> tuple[float, str]:
        """The variant's highest MRPS on `kind` rays over its θ, and where ("" for variants over B)."""
        s = self.sweep(model, variant)
        if kind not in s or s[kind].isna().all():
            raise Missing(f"no {kind} rows of {variant} on model {model}")
        i = s[kind].idxmax()
        return s.at[i, kind], "" if pd.isna(s.at[i, "theta"]) else f" at θ={s.at[i, 'theta']:g}"

    def equal_memory(self, model: str) -> dict[str, dict]:
        """Table 1's equal-memory columns per variant, at its default budget."""
        return self._once(("memory", model),
                          lambda: table1.equal_memory(self._bt(model), model, None, table1.fits(self.runs, model)))

    def equal_performance(self, model: str) -> dict[str, dict]:
        """Table 1's equal-performance columns per variant, at its default target."""
        return self._once(("performance", model), lambda: table1.equal_performance(self._bt(model), model))

    def _bt(self, model: str) -> dict[str, pd.DataFrame]:
        return self._once(("bt", model), lambda: table1.sweeps(self.runs, model))

    def _once(self, key: tuple, compute):
        """compute() once per key; its ResultsError is remembered and raised again."""
        if key not in self._cache:
            try:
                self._cache[key] = compute()
            except ResultsError as e:
                self._cache[key] = e
        if isinstance(self._cache[key], ResultsError):
            raise self._cache[key]
        return self._cache[key]


def judge(subject: str, checks) -> Verdict:
    """`checks()` returns [(ok or None for "no data", text)]; a ResultsError means no data at all."""
    try:
        results = checks()
    except ResultsError as e:
        return Verdict(subject, CANNOT, str(e))
    status = overall([CANNOT if ok is None else PASS if ok else FAIL for ok, _ in results])
    return Verdict(subject, status, "; ".join(text for _, text in results))


def c1_quant_memory(run: Run) -> list[Verdict]:
    def checks(model):
        q, w = run.sweep(model, QUANT_BT).iloc[-1], run.sweep(model, WOOP_B).iloc[0]
        r = q["mem_mb"] / w["mem_mb"]
        return [(r <= QUANT_VS_WOOP_B, f"{QUANT_BT} at smallest θ={q['theta']:g}: {q['mem_mb']:.4g} MB, "
                 f"{WOOP_B}: {w['mem_mb']:.4g} MB, ratio {r:.2f} (PASS if ≤ {QUANT_VS_WOOP_B})")]
    return [judge(m, lambda m=m: checks(m)) for m in run.res.models]


def c2_woop_growth(run: Run) -> list[Verdict]:
    def checks(model):
        q, w = run.sweep(model, WOOP_BT).iloc[-1], run.sweep(model, WOOP_B).iloc[0]
        r = q["mem_mb"] / w["mem_mb"]
        return [(ABOUT_3X[0] <= r <= ABOUT_3X[1], f"{WOOP_BT} at smallest θ={q['theta']:g}: {q['mem_mb']:.4g} MB, "
                 f"{WOOP_B}: {w['mem_mb']:.4g} MB, ratio {r:.2f} (PASS if in [{ABOUT_3X[0]:g}, {ABOUT_3X[1]:g}])")]
    return [judge(m, lambda m=m: checks(m)) for m in run.res.models]


def c3_hybrids_beat_aabb(run: Run) -> list[Verdict]:
    def checks(model):
        out = []
        for kind in RAY_KINDS:
            base, _ = run.best(model, AABB_B, kind)
            for v in (WOOP_B, WOOP_BT, QUANT_BT):
                try:
                    mrps, where = run.best(model, v, kind)
                except Missing as e:
                    out.append((None, str(e)))
                    continue
                out.append((mrps > base, f"{kind}: {v}{where} {mrps:.2f} vs {AABB_B} {base:.2f} MRPS"))
        return out
    return [judge(m, lambda m=m: checks(m)) for m in run.res.models]


def c4_woop_b_on_wavy(run: Run) -> list[Verdict]:
    def checks(model):
        out = []
        for kind in RAY_KINDS:
            woop, _ = run.best(model, WOOP_B, kind)
            for v in PAPER_FIVE:
                if v == WOOP_B:
                    continue
                try:
                    mrps, where = run.best(model, v, kind)
                except Missing as e:
                    out.append((None, str(e)))
                    continue
                out.append((woop >= (1 - WITHIN) * mrps,
                            f"{kind}: {WOOP_B} {woop:.2f} vs {v}{where} {mrps:.2f} MRPS"))
        return out
    return by_style(run, ("wavy",), checks)


def c5_quant_fastest_equal_memory(run: Run) -> list[Verdict]:
    def checks(model):
        t = run.equal_memory(model)
        out = []
        for col, kind in (("coh_mrps", "coherent"), ("incoh_mrps", "incoherent")):
            others = {v: t[v][col] for v in BT_TRIO if v != QUANT_BT}
            q = t[QUANT_BT][col]
            out.append((None if np.isnan(q) else bool(q >= max(others.values())),
                        f"{kind} at {t[QUANT_BT]['budget_mb']:.4g} MB ({t[QUANT_BT]['equal_memory']}): "
                        f"{QUANT_BT} {q:.2f}, " +
                        ", ".join(f"{v} {x:.2f}" for v, x in others.items()) + " MRPS"))
        return out
    return by_style(run, ("curly", "fur"), checks)


def c6_quant_memory_equal_performance(run: Run) -> list[Verdict]:
    def checks(model):
        t = run.equal_performance(model)
        q = t[QUANT_BT]["mem_mb"]
        head = f"at {t[QUANT_BT]['target_mrps']:.2f} coherent MRPS: {QUANT_BT} {q:.4g} MB"
        return [(q <= limit * t[v]["mem_mb"], f"{head} vs {v} {t[v]['mem_mb']:.4g} MB, ratio "
                 f"{q / t[v]['mem_mb']:.2f} (PASS if ≤ {limit})")
                for v, limit in ((WOOP_BT, HALF_OF_WOOP_BT), (AABB_BT, OF_AABB_BT))]
    return [judge(m, lambda m=m: checks(m)) for m in run.res.models]


def c7_build_linear(run: Run) -> list[Verdict]:
    try:
        fits = build_time.fits(run.res)
    except ResultsError as e:
        return [Verdict("all variants", CANNOT, str(e))]
    out = []
    for _, f in fits.iterrows():
        text = f"R² {f['r2']:.4f} over {f['points']} builds, {f['distinct_segments']} primitive counts " \
               f"({f['segments_min']:.0f}–{f['segments_max']:.0f}), {f['slope_s_per_mprim']:.3g} s per million"
        if f["distinct_segments"] < MIN_BUILDS:
            out.append(Verdict(f["variant"], CANNOT, f"{f['distinct_segments']} distinct primitive counts, "
                               f"need ≥ {MIN_BUILDS}"))
        else:
            out.append(Verdict(f["variant"], PASS if f["r2"] >= MIN_R2 else FAIL, f"{text} (PASS if ≥ {MIN_R2})"))
    return out


def obb_bytes(run: Run, model: str):
    """Quant(Bθ)'s and Woop(Bθ)'s OBB bytes by θ, at every θ both were built at with OBBs (fitted builds aside)."""
    b = builds(without_fits(run.runs))
    q, w = (rows(b, model, v).set_index("theta")["mem_obb"] for v in (QUANT_BT, WOOP_BT))
    common = w.index.intersection(q.index)
    common = common[w[common] > 0]
    if common.empty:
        raise Missing(f"no θ where both {QUANT_BT} and {WOOP_BT} were built and {WOOP_BT} has OBBs")
    return q[common], w[common]


def c8_inner_obbs(run: Run) -> list[Verdict]:
    def checks(model):
        q, w = obb_bytes(run, model)
        ratios, common = q / w, q.index
        worst = ratios.idxmax()
        return [(bool(ratios.max() <= OBB_WELL_BELOW),
                 f"{QUANT_BT}/{WOOP_BT} OBB memory at θ {', '.join(f'{t:g}' for t in common)}: "
                 f"{', '.join(f'{r:.2f}' for r in ratios)}; largest {ratios.max():.2f} at θ={worst:g} "
                 f"({q[worst] / MB:.4g} vs {w[worst] / MB:.4g} MB; PASS if ≤ {OBB_WELL_BELOW})")]
    return [judge(m, lambda m=m: checks(m)) for m in run.res.models]


def by_style(run: Run, styles: tuple[str, ...], checks) -> list[Verdict]:
    out = []
    for s in styles:
        models = run.res.models_with_style(s)
        if not models:
            out.append(Verdict(s, CANNOT, f"no model with style {s} in this run"))
        out += [judge(m, lambda m=m: checks(m)) for m in models]
    return out


CLAIMS = (
    (f"Quant(Bθ) at the smallest θ needs at most {QUANT_VS_WOOP_B}× the memory of Woop(B) (§4.2)",
     c1_quant_memory),
    (f"Woop(Bθ) at the smallest θ needs about 3× the memory of Woop(B), about = within "
     f"[{ABOUT_3X[0]:g}, {ABOUT_3X[1]:g}]× (§4.2)", c2_woop_growth),
    ("Woop(B), Woop(Bθ) and Quant(Bθ) are each faster than AABB(B) on coherent and on incoherent rays; "
     "a variant over Bθ at its best θ for that ray kind (§4.3)", c3_hybrids_beat_aabb),
    (f"On wavy hair Woop(B) is the fastest of the paper's five hierarchies or within {WITHIN:.0%} of the "
     "fastest, on both ray kinds; variants over Bθ at their best θ (§4.3)", c4_woop_b_on_wavy),
    ("On curly hair and fur Quant(Bθ) is the fastest of AABB(Bθ), Woop(Bθ), Quant(Bθ) at equal memory "
     "(Table 1's budget), on both ray kinds (§4.4)", c5_quant_fastest_equal_memory),
    (f"At equal performance (Table 1's coherent target) Quant(Bθ) needs at most about half of Woop(Bθ)'s "
     f"memory (≤ {HALF_OF_WOOP_BT}×) and at most {OF_AABB_BT:.0%} of AABB(Bθ)'s (§4.4)",
     c6_quant_memory_equal_performance),
    (f"Build time (build_s) is linear in the number of primitives: R² ≥ {MIN_R2} per variant, over at "
     f"least {MIN_BUILDS} distinct primitive counts (§4.1)", c7_build_linear),
    (f"OBBs only at inner nodes cut OBB memory well below Woop(Bθ)'s: Quant(Bθ)'s mem_obb ≤ "
     f"{OBB_WELL_BELOW}× Woop(Bθ)'s at every θ both were built at (§4.2)", c8_inner_obbs),
)


def evaluate(res: Results, threads: int | None = None) -> tuple[list[Claim], int]:
    run = Run(res, threads)
    return [Claim(i, text, fn(run)) for i, (text, fn) in enumerate(CLAIMS, 1)], run.threads


def markdown(res: Results, claims: list[Claim], threads: int) -> str:
    counts = {s: sum(c.status == s for c in claims) for s in (PASS, FAIL, CANNOT)}
    lines = [f"# The paper's claims on {res.dir}", "",
             f"{describe_run(res.meta)}. MRPS at {threads} threads, medians over repetitions; "
             "MB = 10^6 bytes.", "",
             "**Summary:** " + ", ".join(f"{n} {s}" for s, n in counts.items()) + ".", ""]
    for c in claims:
        lines += [f"## {c.number}. {c.status}: {c.statement}", ""]
        lines += [f"- {v.subject}: **{v.status}**: {v.detail}" for v in c.verdicts] + [""]
    return "\n".join(lines)


def run(res: Results, out: Path, threads: int | None = None) -> list[Path]:
    claims, threads = evaluate(res, threads)
    text = markdown(res, claims, threads)
    print(text)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "claims.md").write_text(text)
    return [out / "claims.md"]
