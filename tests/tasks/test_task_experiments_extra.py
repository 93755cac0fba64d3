"""The recorded-vs-simulated TWC comparison and the force + motion LfD experiments end to end
(temporary stores)."""

from __future__ import annotations

import mlflow
import numpy as np
import pandas as pd
import pytest

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from taskgrasp.tasks.datasets import twc_dataset
from taskgrasp.tasks.ft_import import FtCsvOptions, write_ft_dataset
from taskgrasp.tasks.ft_synth import FT_COLUMNS, SENSOR_T_TOOL_SENSOR

pytestmark = pytest.mark.slow


def _artifacts(uri, run_id):
    client = mlflow.MlflowClient(uri)
    return {a.path for d in ("tables", "figures") for a in client.list_artifacts(run_id, d)}


def _table(uri, run_id, name):
    path = mlflow.MlflowClient(uri).download_artifacts(run_id, f"tables/{name}.csv")
    return pd.read_csv(path)


def test_twc_recorded_comparison_default_is_labelled_synthetic(experiment):
    params = {"tasks": ["screwdriver_screwing"], "demonstrators": 1, "trials": 1}
    table = twc_dataset(params, np.random.default_rng(0))
    prov = Provenance("simulated_twc", "simulated", config=params, seed=0)
    experiment.store.write("twc", "1.1.0", table, kind="twc", provenance=prov)

    proc = experiment("twc_recorded_comparison", "sampling.n=500")
    assert "twc_ft_synthesised@1.0.0 (synthetic)" in proc.stdout
    manifest = experiment.store.manifest("twc_ft_synthesised@1.0.0")
    assert manifest.provenance.source == "synthetic"  # never passed off as recorded
    (run,) = mlflow.search_runs(experiment_names=["twc_recorded_comparison"],
                                output_format="list")  # fmt: skip
    assert run.data.tags["taskgrasp.data_source"] == "simulated,synthetic"
    assert {"tables/twc_comparison.csv", "figures/qq_recorded_vs_simulated.png",
            "figures/force_traces.png"} <= _artifacts(experiment.uri, run.info.run_id)  # fmt: skip
    comp = _table(experiment.uri, run.info.run_id, "twc_comparison")
    assert list(comp.component) == ["fx", "fy", "fz", "tx", "ty", "tz"]
    assert set(comp.recorded_source) == {"synthetic"}
    assert comp.ks.between(0, 1).all() and comp.qq_r.between(-1, 1).all()
    # the screwdriver's axial push is the largest force on both sides
    assert comp.mean_simulated[0] < -1 and comp.mean_recorded[0] < -1

    # a user's own imported recording, named by config, is labelled as recorded
    opts = FtCsvOptions(time_column="time_ms", time_scale_s=1e-3, wrench_columns=FT_COLUMNS,
                        force_scale_n=1e-3, torque_scale_nm=1e-3,
                        T_tool_sensor=SENSOR_T_TOOL_SENSOR.tolist(), mass_kg=0.097,
                        orientation_columns=("qx", "qy", "qz", "qw"), trial_column="trial",
                        task="screwdriver_screwing", tool="screwdriver")  # fmt: skip
    csv = paths.project_root() / "data/synthesised_ft_recording/SYNTHESISED_screwdriver_ft.csv"
    write_ft_dataset(experiment.store, "my_ft", "1.0.0", csv, opts, source="recorded")
    proc = experiment("twc_recorded_comparison", "sampling.n=500",
                      "recorded.dataset={name: my_ft, version: 1.0.0}")  # fmt: skip
    assert "my_ft@1.0.0 (recorded)" in proc.stdout


def test_force_motion_lfd_fits_four_components(experiment):
    proc = experiment("force_motion_lfd", "demos.n=2")
    assert "simulated" in proc.stdout
    (run,) = mlflow.search_runs(experiment_names=["force_motion_lfd"], output_format="list")
    m = run.data.metrics
    assert m["demonstrations"] == 2 and m["components"] == 4
    assert 0.25 < m["stage_agreement"] <= 1  # better than chance over 4 stages
    assert m["gmr_rms_z"] < 0.05  # metres: the GMR mean follows the demonstrated height
    assert run.data.tags["taskgrasp.data_source"] == "simulated"
    assert {"tables/gmm_components.csv", "tables/gmr_profile.csv",
            "figures/gmm_gmr.png"} <= _artifacts(experiment.uri, run.info.run_id)  # fmt: skip
    comps = _table(experiment.uri, run.info.run_id, "gmm_components")
    assert len(comps) == 4 and comps.weight.sum() == pytest.approx(1)
    assert np.all(np.diff(comps.mean_time_s) > 0)  # ordered in time
    bad = experiment("force_motion_lfd", "demos.n=1", "gmm.features=[z,grip]", check=False)
    assert bad.returncode != 0 and "the first must be 'time'" in bad.stderr
