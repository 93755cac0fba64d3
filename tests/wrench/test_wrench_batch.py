import numpy as np
import pytest
from _wrench_testlib import CHAR_LENGTH, random_grasp, random_task_wrenches

from taskgrasp.wrench import WrenchInputError, evaluate_grasp, evaluate_grasps, k0

FIELDS = ("force_closure", "epsilon_l1", "volume", "k_min", "coverage", "n_facets")


@pytest.fixture(scope="module")
def workload():
    rng = np.random.default_rng(51)
    grasps = [
        random_grasp(rng, nc, require_force_closure=bool(i % 3))
        for i, nc in enumerate([3, 4, 5, 3, 4, 6, 3, 4, 3, 5, 4, 3])
    ]
    # a degenerate grasp (two hard fingers) in the middle
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    grasps.insert(5, (p, -p / 0.05))
    w = random_task_wrenches(rng, 500)
    serial = evaluate_grasps(grasps, w, char_length=CHAR_LENGTH, k=k0(w, 20.0), return_curves=True)
    return grasps, w, serial


def _same(a, b):
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)
    np.testing.assert_array_equal(a.reason, b.reason)


@pytest.mark.parametrize(
    "backend, workers, chunk",
    [("threads", 2, None), ("threads", 2, 1), ("threads", 3, 5), ("processes", 2, 4)],
)
def test_parallel_equals_serial_bit_for_bit(workload, backend, workers, chunk):
    grasps, w, serial = workload
    par = evaluate_grasps(
        grasps,
        w,
        char_length=CHAR_LENGTH,
        k=k0(w, 20.0),
        workers=workers,
        backend=backend,
        chunk_size=chunk,
    )
    _same(serial, par)


def test_user_executor_is_used_and_equals_serial(workload):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    grasps, w, serial = workload
    kw = dict(char_length=CHAR_LENGTH, k=k0(w, 20.0), workers=2)
    with ThreadPoolExecutor(2) as ex:
        _same(serial, evaluate_grasps(grasps, w, executor=ex, **kw))
    ctx = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(2, mp_context=ctx) as ex:
        _same(serial, evaluate_grasps(grasps, w, executor=ex, **kw))
        _same(serial, evaluate_grasps(grasps, w, executor=ex, chunk_size=3, **kw))


def test_batch_equals_single_grasp_evaluation(workload):
    grasps, w, serial = workload
    for i in (0, 1, 7):
        ev = evaluate_grasp(*grasps[i], w, char_length=CHAR_LENGTH, k=k0(w, 20.0))
        assert ev.epsilon_l1 == serial.epsilon_l1[i] and ev.volume == serial.volume[i]
        assert ev.k_min == serial.k_min[i] and ev.coverage == serial.coverage[i]
        np.testing.assert_array_equal(ev.curve.lower, serial.curves[i].lower)


def test_degenerate_grasp_gives_nan_and_reason(workload):
    _, _, serial = workload
    assert len(serial) == 13
    assert serial.reason[5].startswith("rank_deficient:")
    assert np.isnan(serial.epsilon_l1[5]) and np.isnan(serial.coverage[5])
    assert serial.n_facets[5] == -1 and not serial.force_closure[5]
    assert serial.curves[5] is None
    ok = np.delete(np.arange(13), 5)
    assert np.all(serial.reason[ok] == "") and np.all(np.isfinite(serial.epsilon_l1[ok]))
    assert not serial.force_closure[ok].all() and serial.force_closure[ok].any()
    assert np.all(serial.epsilon_l1[ok][~serial.force_closure[ok]] <= 0)
    rows = serial.to_rows()
    assert rows[5]["reason"] == serial.reason[5] and rows[0]["n_facets"] == serial.n_facets[0]


def test_malformed_grasp_names_its_index(workload):
    grasps, w, _ = workload
    bad = list(grasps[:3]) + [(np.full((3, 3), np.nan), np.eye(3))]
    with pytest.raises(WrenchInputError, match=r"grasps\[3\]"):
        evaluate_grasps(bad, w, char_length=CHAR_LENGTH, workers=2)
    with pytest.raises(WrenchInputError, match="backend"):
        evaluate_grasps(grasps, w, char_length=CHAR_LENGTH, backend="gpu")
