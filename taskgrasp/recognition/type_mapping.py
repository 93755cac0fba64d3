"""Human-to-robot grasp-type mapping (dissertation section 6.4.1, Table 3).

The Barrett hand has five grasp types. Whether a type is a power type decides whether the
object must touch the palm; whether it is a sphere type decides whether the spread angle is
searched (otherwise the fingers stay adducted). The Shadow hand keeps the human types.

Table 3 lists ten of the twelve human types. The other two are mapped here by their place in
Cutkosky's taxonomy and marked ``in_table3 = False``: the adducted-thumb grasp is a power
(palm) grasp, and the one-finger-thumb precision grasp joins the other finger-thumb precision
grasps (the text groups "four-, three- and two-finger-thumb" as precision).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import pandas as pd

from taskgrasp.data.schemas import GRASP_TYPES

__all__ = [
    "BARRETT_TYPES",
    "HUMAN_TO_BARRETT",
    "BarrettType",
    "barrett_type",
    "shadow_type",
    "type_mapping_table",
]


@dataclass(frozen=True)
class BarrettType:
    """A Barrett-hand grasp type and how it constrains the planner's search.

    Parameters
    ----------
    name : str
    palm_contact : bool
        Power types: the object must touch the palm.
    search_spread : bool
        Sphere types: the spread angle is searched; otherwise the fingers are fully adducted.
    """

    name: str
    palm_contact: bool
    search_spread: bool


#: The five Barrett types (Table 3, right column).
BARRETT_TYPES: MappingProxyType = MappingProxyType(
    {
        "power": BarrettType("power", palm_contact=True, search_spread=False),
        "power_sphere": BarrettType("power_sphere", palm_contact=True, search_spread=True),
        "precision": BarrettType("precision", palm_contact=False, search_spread=False),
        "precision_sphere": BarrettType("precision_sphere", palm_contact=False, search_spread=True),
        "lateral_pinch": BarrettType("lateral_pinch", palm_contact=False, search_spread=False),
    }
)

#: Human type -> (Barrett type, listed in Table 3).
_MAPPING: dict[str, tuple[str, bool]] = {
    "large_wrap": ("power", True),
    "medium_wrap": ("power", True),
    "small_wrap": ("power", True),
    "adducted_thumb": ("power", False),
    "power_sphere": ("power_sphere", True),
    "precision_sphere": ("precision_sphere", True),
    "tripod": ("precision_sphere", True),
    "lateral_pinch": ("lateral_pinch", True),
    "four_finger_thumb": ("precision", True),
    "three_finger_thumb": ("precision", True),
    "two_finger_thumb": ("precision", True),
    "one_finger_thumb": ("precision", False),
}

#: Human grasp type -> Barrett grasp type name.
HUMAN_TO_BARRETT: MappingProxyType = MappingProxyType({h: b for h, (b, _) in _MAPPING.items()})


def barrett_type(human_type: str) -> BarrettType:
    """The Barrett type of a human grasp type (one of GRASP_TYPES)."""
    if human_type not in HUMAN_TO_BARRETT:
        raise KeyError(
            f"unknown human grasp type {human_type!r}; expected one of {', '.join(GRASP_TYPES)}."
        )
    return BARRETT_TYPES[HUMAN_TO_BARRETT[human_type]]


def shadow_type(human_type: str) -> str:
    """The Shadow-hand type: the human type itself (it has the human hand's dexterity)."""
    if human_type not in HUMAN_TO_BARRETT:
        raise KeyError(
            f"unknown human grasp type {human_type!r}; expected one of {', '.join(GRASP_TYPES)}."
        )
    return human_type


def type_mapping_table() -> pd.DataFrame:
    """Table 3 as a DataFrame: one row per human type (GRASP_TYPES order)."""
    rows = []
    for human in GRASP_TYPES:
        barrett, listed = _MAPPING[human]
        kind = BARRETT_TYPES[barrett]
        rows.append(
            {
                "human_type": human,
                "barrett_type": barrett,
                "shadow_type": shadow_type(human),
                "palm_contact": kind.palm_contact,
                "search_spread": kind.search_spread,
                "in_table3": listed,
            }
        )
    return pd.DataFrame(rows)
