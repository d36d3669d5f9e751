"""Shared fixtures of the Python tests: the repository's paths and one small barge run.

The barge run (the built-in barge fixture, 8 frequencies, 300 panels, 20 s) is made once
per session with the files in memory and no cache, so that every test sees a fresh solve.
"""

from __future__ import annotations

import pathlib

import pytest

import seaload

REPO = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = REPO / "fixtures"

BARGE = {
    "model": {"fixture": "barge"},
    "hydro": {"omega": {"min": 0.2, "max": 1.8, "count": 8}, "panels": 300},
    "sea": {"hs": 6.0, "tp": 10.0, "components": 40},
    "simulation": {"duration": 20.0, "dt": 0.1},
}


@pytest.fixture(scope="session")
def barge_config() -> seaload.Config:
    return seaload.Config(**BARGE)


@pytest.fixture(scope="session")
def barge_run(barge_config) -> seaload.Run:
    return seaload.run(barge_config, until="check", progress=False, cache=False)
