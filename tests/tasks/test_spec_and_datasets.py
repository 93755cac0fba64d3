"""Task configs and the twc/tms dataset builders."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pytest

from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import TMS, TWC
from taskgrasp.data.store import DatasetStore
from taskgrasp.tasks.datasets import tms_dataset, twc_dataset
from taskgrasp.tasks.spec import TaskSpec, TaskSpecError, load_task, task_names
from taskgrasp.tasks.tms import tms_poses
from taskgrasp.tasks.twc import twc_arrays

BASE = dict(
    name="t",
    tool="pencil",
    environment="table",
    trajectory="writing",
    variation={"speed": [0.1, 0.2], "pressure": [1, 2], "angle": [0, 0.1], "path": [0, 0]},
)


@pytest.mark.parametrize("name", task_names())
def test_every_task_config_loads(name):
    spec = load_task(name)
    assert spec.name == name


def test_the_table1_tasks_and_writing_exist():
    assert {"mouse_sliding", "plug_insertion", "bulb_screwing", "pencil_writing"} <= set(
        task_names()
    )


def test_unknown_object_is_a_clear_error():
    with pytest.raises(TaskSpecError, match="tool 'pencl' is not in the object library"):
        TaskSpec(**{**BASE, "tool": "pencl"})


def test_unknown_environment_is_a_clear_error():
    with pytest.raises(TaskSpecError, match="environment 'desk' is unknown.*table"):
        TaskSpec(**{**BASE, "environment": "desk"})


def test_bad_variation_and_keys_are_errors():
    with pytest.raises(TaskSpecError, match="lacks \\['path'\\]"):
        TaskSpec(**{**BASE, "variation": {k: v for k, v in BASE["variation"].items()
                                           if k != "path"}})  # fmt: skip
    with pytest.raises(TaskSpecError, match="low <= high"):
        TaskSpec(**{**BASE, "variation": {**BASE["variation"], "speed": [2, 1]}})
    with pytest.raises(TaskSpecError, match="unknown keys \\['colour'\\]"):
        TaskSpec.from_dict({**BASE, "colour": "red"})
    with pytest.raises(TaskSpecError, match="does not exist"):
        load_task("no_such_task")


PARAMS = {"tasks": ["mouse_sliding"], "demonstrators": 1, "trials": 1, "dt": 0.001}


@pytest.fixture(scope="module")
def tables():
    return twc_dataset(PARAMS, np.random.default_rng(5)), tms_dataset(
        PARAMS, np.random.default_rng(5)
    )


def test_builders_are_deterministic_and_match_their_schemas(tables, tmp_path):
    twc, tms = tables
    assert twc.schema.equals(TWC) and tms.schema.equals(TMS)
    again = twc_dataset(PARAMS, np.random.default_rng(5))
    assert again.equals(twc)
    other = twc_dataset(PARAMS, np.random.default_rng(6))
    assert not np.allclose(twc_arrays(other)[:50], twc_arrays(twc)[:50])
    store = DatasetStore(tmp_path)
    prov = Provenance(generator="simulated_twc", source="simulated", config=PARAMS, seed=5)
    store.write("twc", "1.0.0", twc, kind="twc", provenance=prov)
    assert store.load("twc@1.0.0").equals(twc)


def test_twc_and_tms_describe_the_same_trials(tables):
    twc, tms = tables
    assert twc.num_rows == tms.num_rows
    for col in ("task", "demonstrator", "trial", "step", "time_s"):
        assert twc[col].equals(tms[col])
    w = twc_arrays(twc)
    np.testing.assert_allclose(
        w, twc_arrays(twc, column="contact_wrench") + twc_arrays(twc, column="noncontact_wrench")
    )
    T = tms_poses(tms)
    np.testing.assert_allclose(np.linalg.det(T[:, :3, :3]), 1.0, atol=1e-9)
    with pytest.raises(KeyError, match="no rows"):
        twc_arrays(twc, task="hammer_strike")
    assert isinstance(twc, pa.Table)


def test_a_simulated_trial_becomes_a_task_motion(tables):
    from taskgrasp.tasks.tms import task_motion

    twc, tms = tables
    motion = task_motion(tms, twc, "mouse_sliding", "d00", 0)
    assert motion.source == "simulated" and motion.T_task_object.shape == (twc.num_rows, 4, 4)
    np.testing.assert_allclose(motion.wrench, twc_arrays(twc, column="contact_wrench"))
    with pytest.raises(KeyError, match="no rows"):
        task_motion(tms, twc, "mouse_sliding", "d09", 0)


def test_a_tasks_trials_do_not_depend_on_the_other_tasks(tables):
    twc, _ = tables
    both = twc_dataset({**PARAMS, "tasks": ["hammer_strike", "mouse_sliding"]},
                       np.random.default_rng(5))  # fmt: skip
    import pyarrow.compute as pc

    mouse = both.filter(pc.equal(both["task"], "mouse_sliding"))
    assert mouse.equals(twc)
