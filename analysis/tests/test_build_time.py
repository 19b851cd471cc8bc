"""The build-time fit: exact on linear data, undefined with too few primitive counts."""
from __future__ import annotations

import math

import numpy as np
import pytest

from hairbench_analysis import build_time
from synthetic import SPEC


def test_linear_builds_fit_with_r2_of_one(results):
    fits = build_time.fits(results).set_index("variant")
    for variant in ("aabb-b", "quant-bt", "embree"):
        f, line = fits.loc[variant], SPEC[variant].build
        assert f["r2"] == pytest.approx(1.0, abs=1e-12)
        assert f["slope_s_per_mprim"] == pytest.approx(line.b * 1e6, rel=1e-9)
        assert f["intercept_s"] == pytest.approx(line.a, abs=1e-9)
    assert fits.loc["quant-bt", "points"] == 3 * 4  # models × θ


def test_fit_needs_two_distinct_primitive_counts():
    assert all(math.isnan(v) for v in build_time.fit(np.array([5.0, 5.0]), np.array([1.0, 2.0])))
    slope, intercept, r2 = build_time.fit(np.array([1.0, 2.0, 3.0]), np.array([1.0, 3.0, 2.0]))
    assert (slope, r2) == (pytest.approx(0.5), pytest.approx(0.25))
