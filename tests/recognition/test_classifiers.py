"""Final-pose LDA baselines, and trajectories vs final poses on unknown objects (synthetic)."""

from __future__ import annotations

import numpy as np
import pytest
from omegaconf import OmegaConf
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.neighbors import KNeighborsClassifier

from taskgrasp import paths
from taskgrasp.catalog import generate_table
from taskgrasp.data.recipes import DatasetRecipe
from taskgrasp.recognition.classifiers import DISSERTATION_CONFIG, FinalPose, build_method
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.protocols import PROTOCOLS, evaluate
from taskgrasp.recognition.trajectories import final_poses, trajectories_from_table


@pytest.fixture(scope="module")
def small():
    table = generate_glove_trajectories(
        GloveSynthConfig(n_subjects=2, n_trials=2), np.random.default_rng(3)
    )
    return trajectories_from_table(table)


def test_final_pose_is_the_last_frame(small):
    poses = FinalPose().fit(small.X).transform(small.X)
    assert poses.shape == (len(small), 14)
    for pose, traj in zip(poses, small.X, strict=True):
        np.testing.assert_array_equal(pose, traj[-1])


def test_lda_baselines_equal_sklearn_on_final_poses(small):
    train, test = np.arange(len(small)) % 3 != 0, np.arange(len(small)) % 3 == 0
    poses = final_poses(small.X)
    # LDA's own classifier on the full final pose
    pipe = build_method("lda_final_pose").fit(small.X[train], small.y[train])
    direct = LinearDiscriminantAnalysis().fit(poses[train], small.y[train])
    np.testing.assert_array_equal(pipe.predict(small.X[test]), direct.predict(poses[test]))
    # LDA to 3 dimensions, then kNN (k = 5) in that space
    pipe = build_method("lda_final_pose_knn").fit(small.X[train], small.y[train])
    lda3 = LinearDiscriminantAnalysis(n_components=3).fit(poses[train], small.y[train])
    assert pipe.named_steps["lda"].transform(poses[:4]).shape == (4, 3)
    knn = KNeighborsClassifier(5).fit(lda3.transform(poses[train]), small.y[train])
    np.testing.assert_array_equal(
        pipe.predict(small.X[test]), knn.predict(lda3.transform(poses[test]))
    )


def test_dissertation_configuration_is_d3_k5_hausdorff():
    pipe = build_method(DISSERTATION_CONFIG["method"], **DISSERTATION_CONFIG["params"])
    assert pipe.named_steps["lpp"].n_components == 3
    assert pipe.named_steps["knn"].n_neighbors == 5
    assert pipe.named_steps["knn"].metric == "hausdorff"
    assert "prep" not in pipe.named_steps


# Observed on the synthetic dataset glove_trajectories@1.0.0 (recipe seed 20140501), leave one
# object out, LPP fitted on every 3rd frame: the values these tests were written against.
OBSERVED_UNKNOWN_OBJECTS = {"lpp_hausdorff": 0.833, "raw_hausdorff": 0.938,
                            "lda_final_pose_knn": 0.895, "lda_final_pose": 0.940}  # fmt: skip


@pytest.fixture(scope="module")
def unknown_objects():
    recipe = DatasetRecipe.from_dict(
        OmegaConf.to_container(
            OmegaConf.load(paths.conf_dir() / "dataset" / "glove_trajectories.yaml"), resolve=True
        )
    )
    tset = trajectories_from_table(generate_table(recipe))
    protocol = PROTOCOLS["unknown_objects"]
    splits = protocol.splits(tset, np.random.default_rng(0))
    methods = {
        "lpp_hausdorff": build_method("lpp_hausdorff", frame_stride=3),
        "raw_hausdorff": build_method("raw_hausdorff"),
        "lda_final_pose_knn": build_method("lda_final_pose_knn"),
        "lda_final_pose": build_method("lda_final_pose"),
    }
    return {
        name: evaluate(pipe, tset, protocol, np.random.default_rng(0), splits=splits).accuracy()[
            "accuracy"
        ]
        for name, pipe in methods.items()
    }


def test_unknown_objects_accuracies_are_the_observed_ones(unknown_objects):
    print({k: round(v, 3) for k, v in unknown_objects.items()})
    for name, value in OBSERVED_UNKNOWN_OBJECTS.items():
        assert unknown_objects[name] == pytest.approx(value, abs=0.01), name


def test_trajectory_knn_in_sensor_space_beats_final_pose_lda_on_unknown_objects(unknown_objects):
    """Hausdorff 5-NN over whole trajectories (raw sensors) vs the final-pose LDA 3-D + 5-NN
    baseline: observed margin +0.043 (0.938 vs 0.895) on the synthetic set."""
    assert unknown_objects["raw_hausdorff"] - unknown_objects["lda_final_pose_knn"] > 0.03


@pytest.mark.xfail(
    strict=True,
    reason=(
        "Dissertation Table 2 (85% vs 74%) is NOT reproduced on the synthetic set: the "
        "trajectory method (LPP d=3 + Hausdorff 5-NN) scores 0.833 on unknown objects, below "
        "the final-pose LDA 3-D + 5-NN baseline (0.895), margin -0.062 (LDA classifier 0.940). "
        "Reported to the lead; glove_synth.py is not tuned to make it pass."
    ),
)
def test_trajectory_method_beats_final_pose_lda_on_unknown_objects(unknown_objects):
    assert unknown_objects["lpp_hausdorff"] > unknown_objects["lda_final_pose_knn"]
