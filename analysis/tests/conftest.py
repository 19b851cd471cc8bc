"""Fixtures over synthetic sweep results (synthetic.py)."""
from __future__ import annotations

import pytest

import synthetic
from hairbench_analysis.results import load


@pytest.fixture
def make_results(tmp_path):
    """make_results(**synthetic.write options) -> Results, each call in a new directory."""
    count = 0

    def make(**options):
        nonlocal count
        count += 1
        return load(synthetic.write(tmp_path / f"run{count}", **options))
    return make


@pytest.fixture
def results(make_results):
    return make_results()


def pytest_configure(config):
    # matplotlib 3.9 calls pyparsing names that pyparsing 3.3 deprecates; not ours to fix.
    config.addinivalue_line("filterwarnings", "ignore:.*deprecated - use:DeprecationWarning")
