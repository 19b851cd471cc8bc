"""Round trips between the C++ command line and the Python readers."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from hairbench_analysis.files import NO_HIT, read_curves, read_hits, read_rays

ROOT = Path(__file__).resolve().parents[2]
CLI = ROOT / "build" / "bin" / "hairbench"


def run(*args: str) -> str:
    return subprocess.run([str(CLI), *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def model(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("model") / "curly.hair"
    run("generate", "--style", "curly", "--strands", "60", "--seed", "3", "--out", str(path))
    return path


def test_exported_curves_match_info(model: Path, tmp_path: Path):
    info = json.loads(run("info", str(model)))
    out = tmp_path / "curves.bin"
    run("export-curves", str(model), "--out", str(out))
    cp = read_curves(out)
    assert cp.shape == (info["curves"], 4, 4)
    # Connected: each curve of a strand starts where the previous one ended.
    per_strand = info["curves"] // info["strands"]
    first = cp[1:per_strand, 0, :]
    last = cp[: per_strand - 1, 3, :]
    np.testing.assert_array_equal(first, last)
    lo, hi = np.array(info["bbox"][0]), np.array(info["bbox"][1])
    assert np.all(cp[:, [0, 3], :3] >= lo - 1e-4) and np.all(cp[:, [0, 3], :3] <= hi + 1e-4)


def test_rays_and_hits_round_trip(model: Path, tmp_path: Path):
    rays_path, bf_path, bvh_path = tmp_path / "rays.bin", tmp_path / "bf.bin", tmp_path / "bvh.bin"
    run("rays", str(model), "--kind", "coherent", "--width", "32", "--height", "24", "--out", str(rays_path))
    rays = read_rays(rays_path)
    assert len(rays) == 32 * 24
    np.testing.assert_allclose(np.linalg.norm(rays["dir"], axis=1), 1.0, rtol=1e-5)
    assert np.all(np.isinf(rays["tfar"]))
    run("trace", str(model), "--variant", "brute-force", "--rays", str(rays_path), "--out", str(bf_path))
    stats = tmp_path / "stats.json"
    run("trace", str(model), "--variant", "quant-bt", "--theta", "0.025", "--rays", str(rays_path),
        "--out", str(bvh_path), "--stats", str(stats))
    bf, bvh = read_hits(bf_path), read_hits(bvh_path)
    assert len(bf) == len(rays)
    miss = bf["curve"] == NO_HIT
    assert np.all(np.isinf(bf["t"][miss])) and np.all(np.isfinite(bf["t"][~miss]))
    assert 0 < miss.sum() < len(bf), "the camera must see hair and background"
    np.testing.assert_array_equal(bf["curve"], bvh["curve"])
    np.testing.assert_array_equal(bf["t"], bvh["t"])
    s = json.loads(stats.read_text())
    m = s["memory_bytes"]
    assert m["total"] == m["aabb"] + m["quant"] + m["obb"] + m["leaf"] + m["curves"]
    assert s["hits"] == int((~miss).sum())
    # The hull cull skips segments no piece can hit: at most 2^L pieces per
    # segment reached, and some wherever a ray hits.
    c = s["counters"]
    assert c["segment_tests"] > 0 and 0 < c["piece_tests"] <= c["segment_tests"] << s["levels"]


def test_bad_model_is_a_clear_error(tmp_path: Path):
    bad = tmp_path / "bad.hair"
    bad.write_bytes(b"NOPE" + bytes(124))
    proc = subprocess.run([str(CLI), "info", str(bad)], capture_output=True, text=True)
    assert proc.returncode != 0
    assert str(bad) in proc.stderr


@pytest.mark.parametrize("variant, option", [
    (["embree"], ["--leaf", "obbs"]),
    (["embree"], ["--width", "8"]),
    (["woop-b"], ["--hair-accel", "bvh4obb.virtualcurve4v"]),
    (["woop-b"], ["--quant-frame", "own"]),
    (["quant-bt", "--theta", "0.05"], ["--width", "5"]),
    (["brute-force"], ["--leaf", "obbs"]),
])
def test_trace_refuses_options_its_variant_does_not_take(model: Path, tmp_path: Path, variant, option):
    rays_path = tmp_path / "rays.bin"
    run("rays", str(model), "--kind", "coherent", "--width", "8", "--height", "8", "--out", str(rays_path))
    r = subprocess.run([str(CLI), "trace", str(model), "--variant", *variant, *option, "--rays", str(rays_path),
                        "--out", str(tmp_path / "hits.bin")], capture_output=True, text=True)
    assert r.returncode != 0
    flag = option[0]
    expected = "option width: must be one of 4, 8" if option == ["--width", "5"] else f"takes no {flag}"
    assert expected in r.stderr, r.stderr
