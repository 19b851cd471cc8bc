"""python -m hairbench_analysis {all,fig4,fig5,fig6,table1,build-time,claims,bench,scaling,paper,ablations} RESULTS_DIR [--out ...]"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import ablations, bench, build_time, claims, fig1, fig4, fig5, fig6, paper, scaling, table1
from .results import FIGURES_DIR, QUANT_BT, Missing, ResultsError, load_rounds, skipped

COMMANDS = {
    "all": "everything below (and fig1 if RESULTS_DIR/renders/*.png exist) into --out DIR",
    "fig4": "memory by category over θ per model (fig4_<model>.pdf/png), the paper's Figure 4",
    "fig5": "MRPS over θ per ray kind (fig5.pdf/png), the paper's Figure 5; --x segments-per-curve: over "
            "segments per curve (fig5_segments_per_curve.pdf/png); all draws both",
    "fig6": "nodes visited by type over θ (fig6.pdf/png), the paper's Figure 6",
    "table1": "equal memory / equal performance (table1.csv, .md, .tex), the paper's Table 1",
    "build-time": "build time over primitives with a linear fit per variant (build_time.pdf/png/csv)",
    "claims": "the paper's claims, PASS / FAIL / CANNOT JUDGE (claims.md)",
    "bench": "issue #27's performance targets on a configs/bench.json run, PASS / FAIL (bench.md; bench.png: each row against embree; not in all)",
    "scaling": "thread scaling per case and per round: each round's median of the pass-by-pass ratios "
               "of the most threads over 1, their range, and every pass drawn (scaling.md, scaling.pdf/png; "
               "not in all)",
    "paper": "the paper's quantitative statements against one or more runs, one Markdown report with "
             "the figures (--out FILE.md; not in all); with --ablations, which switch explains each that "
             "does not hold",
    "ablations": "every statement of paper again per VARIANT@TAG switch of an ablation sweep "
                 "(configs/ablations.json), per model (RESULTS_DIR/ablations.md; not in all)",
}


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m hairbench_analysis",
                                description="Figures, Table 1 and the paper's claims from a hairbench sweep "
                                            "(RESULTS_DIR/results.csv and meta.json).")
    # Options a command lacks read as their defaults.
    p.set_defaults(threads=None, variant=QUANT_BT, model=None, budget_mb=None, target_mrps=None, models=None,
                   x="theta", cache=None)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, help in COMMANDS.items():
        s = sub.add_parser(name, help=help, description=help)
        if name == "paper":
            s.add_argument("results_dir", type=Path, metavar="RESULTS_DIR", nargs="+",
                           help="one or more sweeps' results, each judged on its own")
        elif name in ("bench", "scaling"):
            s.add_argument("results_dir", type=Path, metavar="RESULTS_DIR", nargs="+",
                           help="a sweep's results, or several rounds of one config (scripts/bench): "
                                "each row's medians are then over the repetitions of all rounds")
        else:
            s.add_argument("results_dir", type=Path, metavar="RESULTS_DIR")
        if name == "paper":
            s.add_argument("--out", type=Path, metavar="FILE.md", required=True, help="the report")
            s.add_argument("--ablations", type=Path, metavar="DIR",
                           help="an ablation sweep's results (configs/ablations.json): the report names the "
                                "switches that flip each statement that does not hold; DIR/ablations.md too")
            s.add_argument("--build-size", type=Path, metavar="DIR",
                           help="a sweep of one model at several sizes (configs/ablations-build-size.json): "
                                "§4.1's linear build time on one model")
        elif name == "ablations":
            s.add_argument("--out", type=Path, metavar="FILE.md", help="default RESULTS_DIR/ablations.md")
        elif name == "bench":
            s.add_argument("--out", type=Path, metavar="DIR", help="where bench.md and bench.png go (default RESULTS_DIR/figures)")
            s.add_argument("--cache", type=Path, metavar="FILE.csv",
                           help="callgrind's figures per ray (scripts/bench writes them; default DIR/cache.csv "
                                "where it exists)")
        elif name == "table1":
            s.add_argument("--out", type=Path, metavar="FILE.csv", help="the CSV; .md and .tex are written "
                           "beside it (default RESULTS_DIR/figures/table1.csv)")
        else:
            s.add_argument("--out", type=Path, metavar="DIR",
                           help="output directory (default RESULTS_DIR/figures)")
        if name in ("all", "fig5", "table1", "claims", "paper", "ablations"):
            s.add_argument("--threads", type=int,
                           help="MRPS measured with this many threads (default: the most in the run)")
        if name == "fig5":
            s.add_argument("--x", choices=tuple(fig5.X_AXES), default="theta",
                           help="the x axis: θ (the paper's) or segments per curve (segments / curves)")
        if name in ("all", "fig6"):
            s.add_argument("--variant", default=QUANT_BT, help=f"fig6's variant (default {QUANT_BT})")
            s.add_argument("--model", help="fig6's model (default: the first of style curly, else the first)")
        if name in ("all", "table1"):
            s.add_argument("--budget-mb", type=float, help="equal-memory budget in MB = 1e6 bytes "
                           "(default: the largest every variant reaches, per model)")
            s.add_argument("--target-mrps", type=float, help="equal-performance coherent MRPS "
                           "(default: the largest every variant reaches, per model)")
        if name == "table1":
            s.add_argument("--models", type=lambda s: s.split(","), metavar="A,B",
                           help="only these models, comma-separated (default all)")
    return p


def steps(args, res, out: Path, table_csv: Path) -> dict:
    """The commands as calls with their options; `all` runs them in this order."""
    return {
        "fig4": lambda: fig4.run(res, out),
        "fig5": lambda: (fig5.run(res, out, args.threads, args.x) if args.command != "all" else
                         [p for x in fig5.X_AXES for p in fig5.run(res, out, args.threads, x)]),
        "fig6": lambda: fig6.run(res, out, args.variant, args.model),
        "table1": lambda: table1.run(res, table_csv, args.budget_mb, args.target_mrps, args.threads,
                                     args.models),
        "build-time": lambda: build_time.run(res, out),
        "claims": lambda: claims.run(res, out, args.threads),
        "bench": lambda: bench.run(res, out, args.cache),
        "scaling": lambda: scaling.run(res, out, bench.SCALING),
        "ablations": lambda: ablations.run(res.dir, args.out, args.threads),
    }


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if args.command == "paper":  # several folders, each loaded on its own, not pooled as rounds
        try:
            for path in paper.run(args.results_dir, args.out, args.threads, args.ablations, args.build_size):
                print(f"wrote {path}")
        except ResultsError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        return 0
    try:
        dirs = args.results_dir if isinstance(args.results_dir, list) else [args.results_dir]
        res = load_rounds(dirs)
    except ResultsError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.command == "table1":
        out = res.dir / FIGURES_DIR
        table_csv = args.out or out / "table1.csv"
    else:
        out = args.out or res.dir / FIGURES_DIR
        table_csv = out / "table1.csv"
    todo = steps(args, res, out, table_csv)
    if args.command == "all":
        todo = {"fig1": lambda: fig1.run(res, out)} | {k: v for k, v in todo.items() if k not in ("bench", "scaling", "ablations")}
    else:
        todo = {args.command: todo[args.command]}
    status = 0
    for name, step in todo.items():
        try:
            for path in step():
                print(f"wrote {path}")
        except Missing as e:
            skipped(name, str(e))
            status = status if args.command == "all" else 1
        except ResultsError as e:
            if args.command != "all":
                print(f"error: {e}", file=sys.stderr)
                return 2
            skipped(name, str(e))
    return status
