"""Shared helpers of the simulator tests: hands, primitives and a grasp from a palm pose."""

from __future__ import annotations

import pytest

from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object


@pytest.fixture(scope="session")
def hands():
    return {name: build() for name, build in HANDS.items()}


@pytest.fixture(scope="session")
def objects():
    return {name: get_object(name) for name in ("sphere", "cylinder", "hammer", "mug")}
