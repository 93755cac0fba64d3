"""Report sections of grasp-type recognition (issue 7): Table 2, Figs. 43 and 33, Table 3."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="recognition_cv",
        title="Grasp-type recognition from glove trajectories (Table 2, Fig. 43, Fig. 33)",
        text=(
            "Cross-validated recognition of the 12 grasp types (dissertation 6.4.1). Ours: "
            "supervised LPP of all training frames to 3-D + Hausdorff 5-NN (the dissertation's "
            "configuration), Hausdorff 5-NN in the raw sensor space, and the final-pose "
            "baselines (LDA to 3-D + 5-NN, as in the dissertation; LDA's own classifier). "
            "Cells are recognition rates with Wilson 95% intervals; the dissertation's published "
            "rates (recorded with a real 5DT glove, 4 subjects) stand beside them. Our rows are "
            "computed on the data named in the 'data' column (SYNTHETIC: taskgrasp's hand-motion "
            "model, not the dissertation's recording), so they test the pipeline, not the "
            "dissertation's claim. 'trajectory - baseline' is ours (LPP + Hausdorff) minus "
            "ours (LDA 3-D + kNN): a negative value means the dissertation's finding that "
            "trajectories beat final poses is not reproduced for that protocol on these data. "
            "Known objects: stratified 10-fold over trajectories by default (the dissertation's "
            "leave-one-trajectory-out is the protocol option known_objects). Every preprocessing "
            "fit sees training folds only; the dropped-channels table is the record of what it "
            "removed and why."
        ),
        tables=(
            ("tables/recognition_table.csv", "Table 2 layout: ours beside the dissertation's"),
            ("tables/recognition_scores.csv", "All protocol x method scores"),
            ("tables/selection_candidates.csv", "Model selection (nested CV) candidates"),
            ("tables/dropped_channels.csv", "Channels dropped by preprocessing, and why"),
            ("tables/type_mapping.csv", "Table 3: human grasp type -> Barrett / Shadow type"),
        ),
        figures=(
            ("figures/per_type_rates.png", "Fig. 43 analogue: recognition rate per grasp type"),
            ("figures/lpp_embedding_3d.png", "Fig. 33 analogue: trajectories in 3-D LPP space"),
            ("figures/confusion_matrices.png", "Confusion matrices (row-normalised)"),
        ),
        metrics=(
            ("known_objects_kfold.lpp_hausdorff.accuracy", "known objects, LPP + Hausdorff"),
            ("known_objects_kfold.lda_final_pose_knn.accuracy", "known objects, LDA final pose"),
            ("unknown_objects.lpp_hausdorff.accuracy", "unknown objects, LPP + Hausdorff"),
            ("unknown_objects.lda_final_pose_knn.accuracy", "unknown objects, LDA final pose"),
            ("unknown_users.lpp_hausdorff.accuracy", "unknown users, LPP + Hausdorff"),
            ("selection.nested_accuracy", "nested-CV accuracy of the selected configuration"),
            ("total_seconds", "run wall time, s"),
        ),
    ),
    Section(
        experiment="benchmark_recognition",
        title="Benchmark: all-pairs Hausdorff and LPP fit",
        text=(
            "All-pairs Hausdorff matrix of 1,000 trajectories x 150 frames in 3-D (synthetic "
            "glove trajectories projected by LPP; and 3-D random walks) against a Python loop "
            "over scipy.spatial.distance.directed_hausdorff, run side by side: the scipy loop "
            "is timed on all pairs of a 60-trajectory subset and extrapolated to all pairs, and "
            "its subset matrix must equal ours bit for bit (goal: >= 40x). LPP fit on 20,000 x "
            "14 glove frames (goal < 0.5 s) and the fit's peak memory for growing N (constant "
            "bytes per frame = linear memory; a dense N x N graph shown for scale). Timings on "
            "a shared 2-core machine are noisy."
        ),
        tables=(
            ("tables/hausdorff_benchmark.csv", "All-pairs Hausdorff vs the scipy loop"),
            ("tables/lpp_benchmark.csv", "LPP fit time and peak memory"),
        ),
        metrics=(
            ("hausdorff_speedup_glove", "Hausdorff speed-up, glove trajectories"),
            ("hausdorff_speedup_random_walk", "Hausdorff speed-up, random walks"),
            ("lpp_fit_s", "LPP fit 20,000 x 14, s"),
            ("lpp_peak_mb", "LPP fit peak memory, MB"),
        ),
    ),
)
