"""Table 3: human grasp types -> Barrett types; Shadow keeps the human types."""

from __future__ import annotations

import pytest

from taskgrasp.data.schemas import GRASP_TYPES
from taskgrasp.recognition.type_mapping import (
    BARRETT_TYPES,
    HUMAN_TO_BARRETT,
    barrett_type,
    shadow_type,
    type_mapping_table,
)


def test_table3_rows():
    expected = {  # dissertation Table 3
        "large_wrap": "power", "medium_wrap": "power", "small_wrap": "power",
        "power_sphere": "power_sphere", "precision_sphere": "precision_sphere",
        "tripod": "precision_sphere", "four_finger_thumb": "precision",
        "three_finger_thumb": "precision", "two_finger_thumb": "precision",
        "lateral_pinch": "lateral_pinch",
    }  # fmt: skip
    for human, barrett in expected.items():
        assert HUMAN_TO_BARRETT[human] == barrett
    table = type_mapping_table()
    assert table["human_type"].tolist() == list(GRASP_TYPES)
    assert set(table.loc[table["in_table3"], "human_type"]) == set(expected)
    assert set(HUMAN_TO_BARRETT.values()) == set(BARRETT_TYPES)  # all five Barrett types used


def test_search_constraints_and_shadow():
    assert barrett_type("medium_wrap").palm_contact
    assert not barrett_type("tripod").palm_contact and barrett_type("tripod").search_spread
    assert not barrett_type("two_finger_thumb").search_spread
    assert all(shadow_type(t) == t for t in GRASP_TYPES)
    with pytest.raises(KeyError, match="unknown human grasp type"):
        barrett_type("fist")
