"""Reads a sweep's `results.csv` and `meta.json` (schema in analysis/README.md) and selects from it.

One place for the file names, the variant names the paper's comparisons use, the unit of memory,
and the selections every figure shares: repetitions aggregated by median, one thread count, one
row per build, one row per θ of a sweep.
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

RESULTS_CSV = "results.csv"
META_JSON = "meta.json"
RENDERS_DIR = "renders"
FIGURES_DIR = "figures"

MB = 1e6  # bytes; the C++ summary prints MB the same way

# The registry names the paper's comparisons are made of.
AABB_B, WOOP_B = "aabb-b", "woop-b"
AABB_BT, WOOP_BT, QUANT_BT = "aabb-bt", "woop-bt", "quant-bt"
QUANT_B = "quant-b"  # Quant(B): the Quant policy and layout over the input curves, θ → ∞
EMBREE = "embree"
BT_TRIO = (AABB_BT, WOOP_BT, QUANT_BT)  # Table 1's three hierarchies over Bθ
RAY_KINDS = ("coherent", "incoherent")

# The whole schema, in the order the C++ sweep writes it.
COLUMNS = (
    "model", "style", "curves", "segments", "variant", "base_variant", "theta", "segments_per_curve",
    "fit_memory_of", "ray_kind", "rays",
    "threads", "rep", "seconds", "traces", "mrps", "paired_variant", "paired_mrps", "build_s", "prim_gen_s", "compress_s", "build_threads",
    "build_peak_mem", "mem_aabb", "mem_quant", "mem_obb", "mem_leaf", "mem_curves", "mem_bvh", "mem_total",
    "nodes_aabb", "nodes_quant", "nodes_obb", "leaves", "depth", "visits_aabb", "visits_quant",
    "visits_obb", "visits_leaf", "segment_tests", "segment_loads", "piece_tests", "hits", "hit_rate", "agree_rate",
    "agree_exact", "bvh_hash", "levels", "leaf_size", "seed", "options", "host",
)
TEXT_COLUMNS = ("model", "style", "variant", "base_variant", "fit_memory_of", "ray_kind", "paired_variant", "bvh_hash",
                "options", "host")
# Columns newer than some kept results.csv files: absent, they read as empty, and
# traces as 1 (a timed pass was then one trace).
LATER_COLUMNS = ("segments_per_curve", "fit_memory_of", "traces")
# What the analysis reads; other columns may be absent.
REQUIRED = (
    "model", "style", "segments", "variant", "theta", "ray_kind", "threads", "rep", "mrps",
    "build_s", "mem_aabb", "mem_quant", "mem_obb", "mem_leaf", "mem_curves", "mem_total",
    "visits_aabb", "visits_quant", "visits_obb", "visits_leaf",
)
# A build is known by its θ, or by the target its θ was found for (as the C++ build_key).
BUILD_KEYS = ["model", "variant", "theta", "segments_per_curve", "fit_memory_of"]
RUN_KEYS = BUILD_KEYS + ["ray_kind", "threads"]


class ResultsError(ValueError):
    """The results cannot answer the question asked; the message says why."""


class Missing(ResultsError):
    """Rows the question needs are not in the run (a model or variant was not swept)."""


@dataclass
class Results:
    dir: Path
    reps: pd.DataFrame  # results.csv as written, one row per repetition
    runs: pd.DataFrame  # one row per model × variant × θ × ray kind × threads, medians over reps
    meta: dict

    @property
    def models(self) -> list[str]:
        return list(dict.fromkeys(self.runs["model"]))

    @property
    def styles(self) -> dict[str, str]:
        """Model → its style column (wavy, curly, fur, or a user's string), in model order."""
        return {m: self.style(m) for m in self.models}

    def style(self, model: str) -> str:
        return self.runs.loc[self.runs["model"] == model, "style"].iloc[0]

    def models_with_style(self, style: str) -> list[str]:
        return [m for m in self.models if self.style(m) == style]


def load(results_dir: str | Path) -> Results:
    results_dir = Path(results_dir)
    csv = results_dir / RESULTS_CSV
    if not csv.is_file():
        raise ResultsError(f"{csv}: no such file (is {results_dir} a sweep's results directory?)")
    # Only an empty cell is "not applicable": a model called "NA" stays a name.
    reps = pd.read_csv(csv, keep_default_na=False, na_values=[""],
                       dtype={c: str for c in TEXT_COLUMNS})
    for c in LATER_COLUMNS:
        if c not in reps.columns:
            reps[c] = "" if c in TEXT_COLUMNS else 1.0 if c == "traces" else float("nan")
    missing = [c for c in REQUIRED if c not in reps.columns]
    if missing:
        raise ResultsError(f"{csv}: missing column(s) {', '.join(missing)}")
    if reps.empty:
        raise ResultsError(f"{csv}: no rows")
    for c in reps.columns:
        if c in TEXT_COLUMNS:
            reps[c] = reps[c].fillna("")
        elif c in COLUMNS and reps[c].dtype == object:  # a column not in the schema may be text
            bad = reps.loc[pd.to_numeric(reps[c], errors="coerce").isna() & reps[c].notna(), c]
            raise ResultsError(f"{csv}: column {c} holds a non-number, e.g. {bad.iloc[0]!r}")
    return Results(results_dir, reps, _median_over_reps(reps), _read_meta(results_dir / META_JSON))


def load_rounds(results_dirs: list[str | Path]) -> Results:
    """Several runs of one sweep config (rounds, e.g. scripts/bench) as one: every round's
    repetitions of a row count as repetitions of it, so a row's medians are over all rounds,
    and a slow spell of a shared machine during one round moves them little. The rounds must
    hold the same rows. A build whose θ each round found for a target (fit_memory_of,
    segments_per_curve) is that build in every round, known by its target as the C++
    build_key knows it, though the θ found may differ: Embree's memory, which a fit aims at,
    varies by about 1 % from one of its builds to the next. Such a build's rows are pooled
    under round 1's θ; its memory and segments are then medians over the rounds too."""
    if len(results_dirs) == 1:
        return load(results_dirs[0])
    loaded = [load(d) for d in results_dirs]
    target = [k for k in BUILD_KEYS if k != "theta"]

    def found(df: pd.DataFrame) -> pd.Series:
        return (df["fit_memory_of"] != "") | df["segments_per_curve"].notna()

    def identities(df: pd.DataFrame) -> set:
        keys = df[RUN_KEYS].astype(str)
        keys.loc[found(df), "theta"] = ""
        return set(map(tuple, keys.values))

    keys = [identities(r.runs) for r in loaded]
    for r, k in zip(loaded[1:], keys[1:]):
        if k != keys[0]:
            raise ResultsError(f"{r.dir}: not the rows of {loaded[0].dir} (rounds must run one config)")
    first = loaded[0].runs[found(loaded[0].runs)]
    first_theta = {tuple(map(str, k)): t for k, t in zip(first[target].values, first["theta"])}
    reps = []
    for i, r in enumerate(loaded):
        x = r.reps.copy()
        x["round"] = i + 1
        if i:
            f = found(x)
            x.loc[f, "theta"] = [first_theta[tuple(map(str, k))] for k in x.loc[f, target].values]
        reps.append(x)
    reps = pd.concat(reps, ignore_index=True)
    # Repetitions numbered across rounds, so none repeats a (row, rep) pair.
    reps["rep"] = reps.groupby(RUN_KEYS, dropna=False, sort=False).cumcount()
    runs = _median_over_reps(reps.drop(columns=["round"]))
    runs["rounds"] = len(loaded)
    meta = dict(loaded[0].meta)
    meta["rounds"] = [str(r.dir) for r in loaded]
    meta["round_cpus"] = [cpu_name(r.meta.get("cpu")) for r in loaded]
    try:
        parent = Path(os.path.commonpath([str(d) for d in results_dirs]))
    except ValueError:  # relative and absolute mixed
        parent = Path(os.path.commonpath([str(Path(d).resolve()) for d in results_dirs]))
    return Results(parent, reps, runs, meta)


def median_interval(values, level: float = 0.95) -> tuple[float, float]:
    """An interval that holds the median of the distribution `values` were drawn from with
    probability `level`, if they are independent draws, whatever that distribution: the order
    statistics x(k) and x(n + 1 - k) of the n values, k the largest with P(Binomial(n, 1/2) < k)
    <= (1 - level) / 2. Below 6 values no k reaches 95 %, and it is their range; (nan, nan) for none."""
    x = sorted(v for v in values if pd.notna(v))
    n = len(x)
    if n == 0:
        return float("nan"), float("nan")
    k, below = 0, 0.0  # below: P(Binomial(n, 1/2) < k + 1)
    while k < n // 2:
        below += math.comb(n, k) / 2 ** n
        if below > (1 - level) / 2:
            break
        k += 1
    k = max(k, 1)
    return x[k - 1], x[n - k]


def _median_over_reps(reps: pd.DataFrame) -> pd.DataFrame:
    """Medians per run; with paired passes (paired_with), also `paired_ratio`, the median of the
    pass-by-pass ratios mrps / paired_mrps, which a drift of the machine between runs leaves alone,
    and `paired_ratio_lo` and `paired_ratio_hi`, its 95 % interval (median_interval) over the passes."""
    if "paired_mrps" in reps.columns:
        reps = reps.assign(paired_ratio=reps["mrps"] / reps["paired_mrps"])
    values = [c for c in reps.columns if c not in RUN_KEYS and c != "rep"]
    agg = {c: "median" if pd.api.types.is_numeric_dtype(reps[c]) else "first" for c in values}
    groups = reps.groupby(RUN_KEYS, dropna=False, sort=False)
    runs = groups.agg(agg)
    runs["reps"] = groups.size()
    if "paired_ratio" in reps.columns:
        bounds = groups["paired_ratio"].agg(median_interval)
        runs["paired_ratio_lo"] = [b[0] for b in bounds]
        runs["paired_ratio_hi"] = [b[1] for b in bounds]
    return runs.reset_index()


def _read_meta(path: Path) -> dict:
    if not path.is_file():
        print(f"note: {path} not found; run information left out")
        return {}
    try:
        meta = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ResultsError(f"{path}: not JSON ({e})") from e
    return meta if isinstance(meta, dict) else {}


def cpu_name(cpu) -> str | None:
    """"AMD EPYC (family 25, model 1, stepping 1)" from meta.json's cpu, as far as it goes:
    hosts of one model name can be generations apart."""
    if not isinstance(cpu, dict):
        return cpu
    ids = ", ".join(f"{k} {cpu[f]}" for k, f in (("family", "family"), ("model", "model_number"),
                                                  ("stepping", "stepping")) if cpu.get(f))
    name = cpu.get("model")
    return f"{name or '?'} ({ids})" if ids else name


def describe_run(meta: dict) -> str:
    """One line naming the run, from whatever meta.json holds."""
    config = meta.get("config") if isinstance(meta.get("config"), dict) else {}
    git = meta.get("git")
    if isinstance(git, dict):
        git = git.get("commit") or git.get("describe")
    cpu = meta.get("cpu")
    if isinstance(cpu, dict):
        cpu = f"{cpu_name(cpu)}, {cpu['cores']} cores" if cpu.get("cores") else cpu_name(cpu)
    parts = [("config", config.get("name")), ("git", git), ("cpu", cpu),
             ("start", meta.get("start"))]
    return ", ".join(f"{k} {v}" for k, v in parts if v) or "no run information (meta.json)"


def at_threads(runs: pd.DataFrame, threads: int | None = None) -> tuple[pd.DataFrame, int]:
    """The rows measured with `threads` threads (default: the most threads in the run)."""
    available = sorted(int(t) for t in runs["threads"].dropna().unique())
    if not available:
        raise Missing("no thread counts in the run")
    if threads is None:
        threads = available[-1]
    elif threads not in available:
        raise Missing(f"no rows with {threads} threads; the run has {available}")
    return runs[runs["threads"] == threads], threads


def builds(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per build (model × variant × θ): memory, sizes and build times."""
    return runs.groupby(BUILD_KEYS, dropna=False, sort=False).first().reset_index()


def rows(df: pd.DataFrame, model: str, variant: str) -> pd.DataFrame:
    sel = df[(df["model"] == model) & (df["variant"] == variant)]
    if sel.empty:
        raise Missing(f"no rows of {variant} on model {model}")
    return sel


def present(df: pd.DataFrame, model: str, variants) -> list[str]:
    """Those of `variants` with rows on `model`, in the given order."""
    have = set(df.loc[df["model"] == model, "variant"])
    return [v for v in variants if v in have]


def ray_kinds(df: pd.DataFrame) -> list[str]:
    """The ray kinds in `df`: coherent, incoherent, then any others."""
    have = list(dict.fromkeys(df["ray_kind"]))
    return [k for k in RAY_KINDS if k in have] + [k for k in have if k not in RAY_KINDS]


def swept(df: pd.DataFrame) -> list[str]:
    """Variants with a θ (over Bθ), in order of appearance."""
    return list(dict.fromkeys(df.loc[df["theta"].notna(), "variant"]))


def references(df: pd.DataFrame) -> list[str]:
    """Variants without a θ (over B, and Embree), in order of appearance."""
    return list(dict.fromkeys(df.loc[df["theta"].isna(), "variant"]))


def per_theta(runs_t: pd.DataFrame, model: str, variant: str) -> pd.DataFrame:
    """One row per θ, largest θ first: theta, mem_mb and the MRPS of each ray kind as a column.

    `runs_t` holds one thread count (see at_threads). A variant over B gives one row, θ = NaN.
    Builds fitted to a memory budget are left out (see fitted); a θ reached twice (two segments per
    curve targets that give one count) counts once.
    """
    sel = without_fits(rows(runs_t, model, variant)).drop_duplicates(["theta", "ray_kind"])
    b = builds(sel)
    table = pd.DataFrame({"theta": b["theta"], "mem_mb": b["mem_total"] / MB})
    if "curves" in b:
        table["per_curve"] = b["segments"] / b["curves"]  # segments per curve, unit-free
    for kind in dict.fromkeys(sel["ray_kind"]):
        mrps = sel.loc[sel["ray_kind"] == kind, ["theta", "mrps"]].rename(columns={"mrps": kind})
        table = table.merge(mrps, on="theta", how="left")  # merge matches NaN θ with NaN θ
    return table.sort_values("theta", ascending=False, ignore_index=True)


def without_fits(df: pd.DataFrame) -> pd.DataFrame:
    """The rows of the θ sweep: builds fitted to a memory budget (fit_memory_of) left out, so that
    figures over θ show each θ once."""
    return df[df["fit_memory_of"] == ""]


def fit_budget(text: str) -> tuple[float, str]:
    """A fit_memory_of column's budget as (share, what): "0.7*embree" (config key
    fit_memory_share) is (0.7, "embree"); a label or "45.0MB" alone is (1.0, itself)."""
    share, star, what = text.partition("*")
    if star:
        try:
            return float(share), what
        except ValueError:
            pass  # a label with a star in it
    return 1.0, text


def fitted(runs_t: pd.DataFrame, model: str, variant: str) -> pd.DataFrame:
    """The variant's builds fitted to a memory budget (fit_memory_of), one row per budget: budget
    (the column's text), theta, mem_mb and the MRPS of each ray kind as a column; empty if none."""
    sel = runs_t[(runs_t["model"] == model) & (runs_t["variant"] == variant) & (runs_t["fit_memory_of"] != "")]
    table = builds(sel)[["fit_memory_of", "theta", "mem_total"]].rename(columns={"fit_memory_of": "budget"})
    table["mem_mb"] = table.pop("mem_total") / MB
    for kind in dict.fromkeys(sel["ray_kind"]):
        mrps = sel.loc[sel["ray_kind"] == kind, ["fit_memory_of", "mrps"]]
        table = table.merge(mrps.rename(columns={"fit_memory_of": "budget", "mrps": kind}), on="budget", how="left")
    return table


def skipped(what: str, why: str) -> None:
    print(f"skipped {what}: {why}")
