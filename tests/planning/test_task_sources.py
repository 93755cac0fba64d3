"""Where a plan's task wrenches come from: a demonstrated task of this object, a task mapped
from its tool explicitly, or a wrench specification built for any object."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.data.manifest import Provenance
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import get_object
from taskgrasp.planning import PlanningInputError
from taskgrasp.planning.inputs import default_ref, load_task, load_task_motion
from taskgrasp.tasks.datasets import twc_dataset
from taskgrasp.tasks.mapping import TaskToolMismatchError

G = 9.81


@pytest.fixture(scope="module")
def mouse_store(tmp_path_factory):
    """A store with a one-trial simulated twc of the mouse task (the recipe's version)."""
    store = DatasetStore(tmp_path_factory.mktemp("mouse_twc"))
    params = {"tasks": ["mouse_sliding"], "demonstrators": 1, "trials": 1}
    table = twc_dataset(params, np.random.default_rng(0))
    prov = Provenance("simulated_twc", "simulated", config=params, seed=0)
    store.write("twc", default_ref("twc").split("@")[1], table, kind="twc", provenance=prov)
    return store


def _raw(task):
    """The task's wrenches on the tool, torques over the characteristic length (undo the
    negation of from_twc)."""
    return -task.required


def test_a_weight_spec_needs_the_objects_weight_at_its_com(tmp_path):
    mug = get_object("mug")
    task = load_task(DatasetStore(tmp_path), "wrench:lift_hold", mug, f_max=20.0, n=200)
    assert task.source == "specified" and task.required.shape == (200, 6)
    np.testing.assert_allclose(np.linalg.norm(task.required[:, :3], axis=1), mug.mass * G,
                               rtol=1e-3)  # fmt: skip
    np.testing.assert_allclose(task.required[:, 3:], 0.0, atol=1e-12)


def test_task_from_scales_the_tools_wrenches_onto_another_object(mouse_store):
    mouse, box = get_object("computer_mouse"), get_object("box")
    own = load_task(mouse_store, "mouse_sliding", mouse, f_max=20.0, n=100, seed=3)
    mapped = load_task(mouse_store, "mouse_sliding", box, f_max=20.0, n=100, seed=3,
                       task_from="computer_mouse")  # fmt: skip
    assert mapped.source == "mapped from simulated"
    k_f = box.mass / mouse.mass
    k_t = k_f * box.characteristic_length / mouse.characteristic_length
    a, b = _raw(own), _raw(mapped)
    np.testing.assert_allclose(b[:, :3], k_f * a[:, :3], rtol=1e-12, atol=1e-12)
    # required torques are divided by each object's own characteristic length
    np.testing.assert_allclose(b[:, 3:] * box.characteristic_length,
                               k_t * a[:, 3:] * mouse.characteristic_length, rtol=1e-9,
                               atol=1e-12)  # fmt: skip


def test_another_tools_task_is_refused_unless_mapped(mouse_store):
    box = get_object("box")
    with pytest.raises(TaskToolMismatchError, match="task_from=computer_mouse"):
        load_task(mouse_store, "mouse_sliding", box, f_max=20.0)
    with pytest.raises(PlanningInputError, match="give task_from=computer_mouse"):
        load_task(mouse_store, "mouse_sliding", box, f_max=20.0, task_from="mug")


def test_a_wrench_spec_has_no_tool_to_map_and_no_motion(tmp_path):
    store, mug = DatasetStore(tmp_path), get_object("mug")
    with pytest.raises(PlanningInputError, match="drop it"):
        load_task(store, "wrench:lift_hold", mug, f_max=20.0, task_from="mug")
    with pytest.raises(PlanningInputError, match="has no motion"):
        load_task_motion(store, "wrench:lift_hold", mug)
