import numpy as np

from taskgrasp.wrench.benchmark import format_rows, run_all


def test_benchmark_functions_return_consistent_rows():
    res = run_all(seed=3, quick=True)
    assert set(res) == {"evaluation", "coverage_curve", "batch"}
    ev = res["evaluation"]
    assert [r["n_contacts"] for r in ev] == [3, 4]
    for r in ev:
        assert r["lp_agreement"] == 1.0 and r["force_closure"]
        assert r["lp_subsampled"] and r["lp_n_measured"] == 10
        assert r["ratio_eval_vs_hull"] == r["t_eval_s"] / r["t_hull_s"] > 0
        assert 0.0 <= r["coverage_k0"] <= 1.0
    (cc,) = res["coverage_curve"]
    assert cc["n_wrenches"] == 200 and cc["t_curve_s"] > 0
    (b,) = res["batch"]
    assert b["identical"] and b["backend"] == "threads" and np.isfinite(b["speedup"])
    table = format_rows(ev)
    assert table.splitlines()[0].split()[:2] == ["benchmark", "n_contacts"]
    assert len(table.splitlines()) == 2 + len(ev)
