"""Smoke test on a real sweep: the C++ `hairbench sweep` on a tiny config, then `all` on its output.

The synthetic tests check the numbers; this one checks that what the C++ side writes is what the
analysis reads (columns, θ text, empty cells, renders)."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

from hairbench_analysis.cli import main
from hairbench_analysis.results import load

ROOT = Path(__file__).resolve().parents[2]
CLI = ROOT / "build" / "bin" / "hairbench"

CONFIG = {
    "name": "smoke",
    "models": [
        {"name": "curly-t", "generate": {"style": "curly", "strands": 60, "seed": 1}, "thetas": [0.05, 0.025, 0.015]},
        {"name": "fur-t", "generate": {"style": "fur", "strands": 400, "seed": 1}, "thetas": [0.15, 0.1, 0.075]},
    ],
    "variants": ["aabb-b", "woop-b", "aabb-bt", "woop-bt", "quant-bt", "embree"],
    "rays": {"coherent": {"width": 48, "height": 48}, "incoherent": {}},
    "threads": [1], "warmup": 0, "repetitions": 2, "renders": True,
}


def test_all_on_a_real_sweep(tmp_path, capsys):
    config = tmp_path / "smoke.json"
    config.write_text(json.dumps(CONFIG))
    out = tmp_path / "run"
    subprocess.run([str(CLI), "sweep", str(config), "--out", str(out)], check=True, capture_output=True)
    res = load(out)
    assert set(res.models) == {"curly-t", "fur-t"}
    assert main(["all", str(out)]) == 0
    written = {p.name for p in (out / "figures").iterdir()}
    for name in ("fig1.png", "fig4_curly-t.png", "fig4_fur-t.png", "fig5.png", "fig6.png", "build_time.png",
                 "claims.md"):
        assert name in written, f"{name} missing; printed:\n{capsys.readouterr().out}"
    claims = (out / "figures" / "claims.md").read_text()
    assert "PASS" in claims or "FAIL" in claims
