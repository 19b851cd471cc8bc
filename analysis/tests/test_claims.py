"""Claims on crafted synthetic results: all pass by default, each flips on data made to break it,
and missing data is CANNOT JUDGE, never a crash."""
from __future__ import annotations

import pytest

from hairbench_analysis import claims
from hairbench_analysis.claims import CANNOT, FAIL, PASS
from synthetic import SPEC, Line, replace


def statuses(res) -> dict[int, str]:
    return {c.number: c.status for c in claims.evaluate(res)[0]}


def test_every_claim_passes_on_the_default_data(results):
    assert statuses(results) == {n: PASS for n in range(1, 9)}


class Jumpy:
    """Build seconds that jump about with the primitive count: not linear."""

    def __call__(self, n: int) -> float:
        return [1.0, 5.0, 2.0][(n // 100) % 3]


@pytest.mark.parametrize("number, overrides", [
    (1, {"quant-bt": replace(SPEC["quant-bt"], mem=Line(160, -1000))}),      # 1.4× Woop(B)
    (2, {"woop-bt": replace(SPEC["woop-bt"], mem=Line(150, -500))}),         # 1.4× Woop(B)
    (3, {"aabb-b": replace(SPEC["aabb-b"], coh=Line(50))}),                  # AABB(B) fastest
    (4, {("wavy-t", "woop-b"): SPEC["woop-b"]}),                             # slow Woop(B) on wavy
    (5, {"woop-bt": replace(SPEC["woop-bt"], coh=Line(40, -100))}),          # Woop(Bθ) fastest
    (6, {"quant-bt": replace(SPEC["quant-bt"], mem=Line(238, -1000))}),      # Quant(Bθ) needs 0.69×
    (7, {"quant-bt": replace(SPEC["quant-bt"], build=Jumpy())}),
    (8, {"quant-bt": replace(SPEC["quant-bt"], parts={"mem_aabb": 0.1, "mem_obb": 0.7, "mem_curves": 0.2})}),
])
def test_a_claim_fails_on_data_that_breaks_it(make_results, number, overrides):
    got = statuses(make_results(overrides=overrides))
    assert got[number] == FAIL


def test_a_missing_model_or_variant_cannot_be_judged(make_results):
    res = make_results(models=("wavy-t", "curly-t"), drop=(("curly-t", "woop-b"),))
    result = {c.number: c for c in claims.evaluate(res)[0]}
    assert result[1].status == CANNOT
    by_subject = {v.subject: v for v in result[1].verdicts}
    assert by_subject["wavy-t"].status == PASS
    assert by_subject["curly-t"].status == CANNOT
    assert by_subject["curly-t"].detail == "no rows of woop-b on model curly-t"
    fur = {v.subject: v for v in result[5].verdicts}["fur"]
    assert (fur.status, fur.detail) == (CANNOT, "no model with style fur in this run")
    assert result[5].status == CANNOT


def test_a_run_of_variants_over_b_only_is_judged_without_crashing(make_results, tmp_path):
    res = make_results(models=("curly-t",), variants=("aabb-b", "woop-b", "embree"))
    got = statuses(res)
    assert set(got.values()) == {CANNOT}  # claim 7: one build per variant, one primitive count
    paths = claims.run(res, tmp_path)
    assert "CANNOT JUDGE" in paths[0].read_text()


def test_a_failure_outweighs_missing_data(make_results):
    # AABB(B) faster than everything, and Quant(Bθ) missing on one model: still FAIL.
    res = make_results(overrides={"aabb-b": replace(SPEC["aabb-b"], coh=Line(50))},
                       drop=(("wavy-t", "quant-bt"),))
    assert statuses(res)[3] == FAIL
