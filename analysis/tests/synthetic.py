"""Synthetic sweep results whose answers are known: memory and MRPS linear in θ, build time linear
in segments, repetitions whose median is the nominal value, half the MRPS at one thread.

With the default SPEC every claim passes; tests override a variant's lines to flip one.
"""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass, replace
from pathlib import Path

from hairbench_analysis.results import COLUMNS, MB

THETAS = (0.08, 0.06, 0.04, 0.02)
MODELS = {"wavy-t": ("wavy", 1000), "curly-t": ("curly", 1200), "fur-t": ("fur", 1500)}  # style, curves
THREADS = (1, 2)
REP_FACTORS = (1.0, 0.9, 1.1)  # median = the nominal MRPS
RAYS = 4096


@dataclass(frozen=True)
class Line:
    """a + b·θ; for variants over B (θ None) just a."""
    a: float
    b: float = 0.0

    def __call__(self, theta: float | None) -> float:
        return self.a + self.b * (theta or 0.0)

    def inverse(self, y: float) -> float:
        return (y - self.a) / self.b


@dataclass(frozen=True)
class Spec:
    mem: Line            # MB
    coh: Line            # MRPS at the most threads
    incoh: Line
    parts: dict          # fraction of mem_total per category
    swept: bool = True
    counters: bool = True
    build: Line = Line(0.01, 1e-6)  # build_s over segments


B_PARTS = {"mem_aabb": 0.4, "mem_leaf": 0.1, "mem_curves": 0.5}
SPEC = {
    "aabb-b": Spec(Line(80), Line(5), Line(2), B_PARTS, swept=False),
    "woop-b": Spec(Line(100), Line(9), Line(4.5), {"mem_aabb": 0.2, "mem_obb": 0.3, "mem_leaf": 0.1,
                                                   "mem_curves": 0.4}, swept=False),
    "aabb-bt": Spec(Line(250, -2000), Line(16, -100), Line(8, -50), {"mem_aabb": 0.6, "mem_leaf": 0.15,
                                                                      "mem_curves": 0.25}),
    "woop-bt": Spec(Line(385, -3500), Line(18, -100), Line(9, -50), {"mem_aabb": 0.1, "mem_obb": 0.6,
                                                                      "mem_leaf": 0.1, "mem_curves": 0.2}),
    "quant-bt": Spec(Line(138, -1000), Line(21, -100), Line(10.5, -50),
                     {"mem_aabb": 0.1, "mem_quant": 0.3, "mem_obb": 0.1, "mem_leaf": 0.2, "mem_curves": 0.3}),
    "embree": Spec(Line(90), Line(12), Line(5), {"mem_bvh": 0.5, "mem_leaf": 0.05, "mem_curves": 0.45},
                   swept=False, counters=False, build=Line(0.005, 5e-7)),
}
# On wavy hair Woop(B) is the fastest (claim 4).
WAVY_WOOP_B = replace(SPEC["woop-b"], coh=Line(19.5), incoh=Line(10))
BT_VARIANTS = ("aabb-bt", "woop-bt", "quant-bt")
MEM_COLUMNS = ("mem_aabb", "mem_quant", "mem_obb", "mem_leaf", "mem_curves", "mem_bvh")


def spec_for(model: str, variant: str, overrides: dict) -> Spec:
    if (model, variant) in overrides:
        return overrides[(model, variant)]
    if variant in overrides:
        return overrides[variant]
    return WAVY_WOOP_B if MODELS[model][0] == "wavy" and variant == "woop-b" else SPEC[variant]


def segments(curves: int, theta: float | None) -> int:
    return curves if theta is None else curves * (1 + round((0.1 - theta) * 50))  # 2..5 per curve


def write(directory: Path, *, models=tuple(MODELS), variants=tuple(SPEC), overrides: dict | None = None,
          drop: tuple = (), meta: bool = True) -> Path:
    """results.csv (+ meta.json) in `directory`; `drop` lists (model, variant) pairs left out."""
    overrides = overrides or {}
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for model in models:
            style, curves = MODELS[model]
            for variant in variants:
                if (model, variant) in drop:
                    continue
                s = spec_for(model, variant, overrides)
                for theta in THETAS if s.swept else (None,):
                    for row in rows(model, style, curves, variant, theta, s):
                        w.writerow(row)
    if meta:
        (directory / "meta.json").write_text(json.dumps({
            "config": {"name": "synthetic", "models": [{"name": m, "thetas": list(THETAS)} for m in models],
                       "variants": list(variants), "threads": list(THREADS)},
            "git": "0000000", "cpu": "synthetic CPU", "start": "2026-01-01T00:00:00", "end": "2026-01-01T00:01:00"}))
    return directory


def rows(model, style, curves, variant, theta, s: Spec):
    total = round(s.mem(theta) * MB)
    mem = {c: round(s.parts.get(c, 0.0) * total) for c in MEM_COLUMNS}
    mem[max(s.parts, key=s.parts.get)] += total - sum(mem.values())  # parts sum exactly to the total
    n = segments(curves, theta)
    build = {"model": model, "style": style, "curves": curves, "segments": n, "variant": variant,
             "base_variant": variant, "theta": "" if theta is None else theta, "build_s": s.build(n),
             "prim_gen_s": 0.001, "compress_s": 0.0, "build_threads": max(THREADS), **mem, "mem_total": total,
             "nodes_aabb": n // 16, "nodes_quant": "" if variant == "embree" else n // 32, "nodes_obb": n // 64,
             "leaves": n // 4,
             "levels": 3, "leaf_size": 4, "seed": 1, "options": "{}", "host": "synthetic"}
    for kind, line in (("coherent", s.coh), ("incoherent", s.incoh)):
        visits = {}
        if s.counters:
            t = theta or 0.1
            visits = {"visits_aabb": round(3e6 * (1 + 10 * t)), "visits_quant": round(2e6 * (1 - t)),
                      "visits_obb": round(1e6 * (1 + t)), "visits_leaf": round(4e6 * (1 - 5 * t)),
                      "segment_tests": 5_000_000, "piece_tests": 20_000_000}
        for threads in THREADS:
            nominal = line(theta) * threads / max(THREADS)
            for rep, factor in enumerate(REP_FACTORS):
                mrps = nominal * factor
                yield {**build, **visits, "ray_kind": kind, "rays": RAYS, "threads": threads, "rep": rep,
                       "seconds": RAYS / (mrps * 1e6), "mrps": mrps, "hits": RAYS // 2, "hit_rate": 0.5,
                       "agree_rate": 1.0, "agree_exact": 1.0}
