"""Nested cross-validation: the chosen candidate is scored on folds it was not chosen on."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.protocols import PROTOCOLS
from taskgrasp.recognition.selection import Candidate, nested_cv
from taskgrasp.recognition.trajectories import trajectories_from_table

OBJECTS = ("screwdriver", "water_bottle", "tennis_ball", "key", "pen", "hammer")


def test_nested_cv_picks_the_better_candidate_and_reports_every_point():
    table = generate_glove_trajectories(
        GloveSynthConfig(n_subjects=2, n_trials=2, objects=OBJECTS), np.random.default_rng(2)
    )
    tset = trajectories_from_table(table)
    candidates = [
        Candidate("dissertation", "lpp_hausdorff", {"frame_stride": 2}),
        Candidate("lpp_1d", "lpp_hausdorff", {"n_components": 1, "frame_stride": 2}),
        Candidate("lda_pose", "lda_final_pose", {}),
    ]
    result = nested_cv(tset, candidates, PROTOCOLS["unknown_objects"], np.random.default_rng(0))
    assert len(result.folds) == len(OBJECTS)
    assert result.candidates["candidate"].tolist() == ["dissertation", "lpp_1d", "lda_pose"]
    assert result.candidates["times_chosen"].sum() == len(OBJECTS)
    table = result.candidates.set_index("candidate")
    assert table.loc["lpp_1d", "times_chosen"] == 0  # a 1-D projection is never the best
    # the nested score is the chosen candidates' outer scores, fold by fold
    assert result.nested_accuracy == pytest.approx(
        result.folds["outer_correct"].sum() / result.folds["outer_n"].sum()
    )
    lo, hi = result.nested_ci
    assert lo <= result.nested_accuracy <= hi
    assert result.nested_accuracy <= table["outer_accuracy"].max() + 1e-12


def test_candidate_names_must_be_unique():
    with pytest.raises(ValueError, match="unique"):
        nested_cv(None, [Candidate("a", "lda_final_pose", {})] * 2, PROTOCOLS["unknown_objects"],
                  np.random.default_rng(0))  # fmt: skip
