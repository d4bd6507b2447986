"""Shared helpers: small cases built in code, and the reference data in tests/reference."""
from __future__ import annotations

import copy
from pathlib import Path

import pytest

from sphflume.case import case_from_dict

ROOT = Path(__file__).resolve().parents[1]
# published data the validation compares with, kept in the repository (sources in each file's header)
REFERENCE = ROOT / "tests" / "reference"


def base_case_dict(**sections) -> dict:
    raw = {
        "case": {"name": "test"},
        "tank": {"length": 1.0, "height": 1.2},
        "water": [{"x": 0.0, "z": 0.0, "width": 1.0, "height": 1.0}],
        "resolution": {"dx": 0.02},
        "time": {"t_end": 0.1},
        "output": {"progress": False},
    }
    for name, value in sections.items():
        if isinstance(value, dict) and isinstance(raw.get(name), dict):
            raw[name] = {**raw[name], **value}
        else:
            raw[name] = value
    return copy.deepcopy(raw)


def make_case(**sections):
    return case_from_dict(base_case_dict(**sections))


@pytest.fixture
def reference_front_csv() -> Path:
    return REFERENCE / "dambreak_front_koshizuka_oka_1996.csv"
