"""Report sections of the foundation: the glove dataset and the dataset-store benchmark."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="glove_summary",
        title="Glove grasp trajectories (dataset summary)",
        text=(
            "Data-glove trajectories from open hand to grasp, 14 sensors of a 5DT Data Glove "
            "14 Ultra (0 open .. 1 closed), 100 Hz, for the dissertation's 12 grasp types "
            "(section 6.4.1, Fig. 41). The built-in version is produced by taskgrasp's "
            "synthetic hand-motion model: it is not the dissertation's recording."
        ),
        tables=(("tables/glove_summary.csv", "Trajectories per grasp type"),),
        figures=(
            (
                "figures/glove_trajectories_by_grasp_type.png",
                "Selected sensor trajectories per grasp type",
            ),
        ),
        metrics=(("frames", "frames"), ("trajectories", "trajectories")),
    ),
    Section(
        experiment="benchmark_datasets",
        title="Benchmark: dataset store",
        text=(
            "Build time of the glove dataset, and load throughput with full sha256 "
            "verification against a bare pyarrow.parquet.read_table of the same files, run "
            "side by side (goal: verification costs under 1.5x a bare read)."
        ),
        tables=(
            ("tables/build_time.csv", "Build time (median over builds)"),
            ("tables/load_throughput.csv", "Load throughput (median over repeats)"),
        ),
        metrics=(
            ("verify_over_bare_ratio", "load with verification / bare read"),
            ("load_verify_mb_per_s", "load with verification, MB/s"),
        ),
    ),
)
