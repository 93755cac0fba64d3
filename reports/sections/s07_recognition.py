"""Report sections of recognition (issues 7, 16): Table 2 per dataset, Figs. 43 and 33, Table 3."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="recognition_cv",
        title="Recognition from glove trajectories (Table 2, Fig. 43, Fig. 33)",
        text=(
            "Cross-validated recognition of the classes of the glove dataset named in the "
            "tables (dissertation 6.4.1). What was run on what is in the first table: the "
            "dataset and its source (synthetic, recorded or imported, from its provenance), "
            "the label kind (grasp type or object), the class count, the channel names (the "
            "dataset's own) and the sessions. Methods: supervised LPP of all training frames "
            "to 3-D + Hausdorff 5-NN (the dissertation's configuration), Hausdorff 5-NN in the "
            "sensor space, the same behind channel screening + min-max scaling, and the "
            "final-pose baselines (LDA to 3-D + 5-NN as in the dissertation; LDA's own "
            "classifier). Cells are recognition rates with Wilson 95% intervals; the protocol "
            "column names the protocol with the parameters and the number of folds it ran. "
            "'max accuracy' is the best rate the folds allow when a test part holds classes "
            "its training part lacks (the fold table lists them). The dissertation's published "
            "rates (a real 5DT glove, 4 subjects, 12 grasp types) stand only beside protocols "
            "run as theirs on grasp-type labels; '-' elsewhere (e.g. session protocols, object "
            "labels). 'trajectory - baseline' is ours (LPP + Hausdorff) minus ours (LDA 3-D + "
            "kNN). A cell a method could not fit reads 'not evaluable', with the reason in the "
            "notes; an LDA dimension capped at classes - 1 is noted per fold. Screening and "
            "scaling are fitted on training folds only; the screening table is the whole "
            "dataset's, for the record. The history table holds the newest finished run per "
            "(dataset, protocol set), so a run on other data or protocols does not hide it. "
            "Model selection (when run): nested CV over the candidates, the selected pipeline's "
            "outer-fold score beside the dissertation's configuration."
        ),
        tables=(
            ("tables/recognition_data.csv", "Data of the newest run: dataset, labels, channels"),
            ("tables/recognition_table.csv", "Table 2 layout: ours beside the dissertation's"),
            (
                "tables/recognition_history.csv",
                "Table 2, newest finished run of",
                ("dataset", "protocol_set"),
            ),  # fmt: skip
            ("tables/recognition_scores.csv", "All protocol x method scores"),
            ("tables/recognition_folds.csv", "Folds: classes missing from training, ceiling"),
            ("tables/recognition_notes.csv", "Notes: cells not evaluable, capped dimensions"),
            ("tables/selection_summary.csv", "Model selection: selected vs dissertation config"),
            ("tables/selection_candidates.csv", "Model selection (nested CV) candidates"),
            ("tables/channel_screening.csv", "Channel screening of the dataset, per channel"),
            ("tables/dropped_channels.csv", "Channels dropped in the training folds, and why"),
            ("tables/type_mapping.csv", "Table 3: human grasp type -> Barrett / Shadow type"),
        ),
        figures=(
            ("figures/per_type_rates.png", "Fig. 43 analogue: recognition rate per class"),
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
